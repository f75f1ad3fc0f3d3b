// Spectral channel names (io/spectral_channels.h). std::to_chars / std::from_chars, not printf
// or strtod, because those follow the C locale's decimal point and these names must not.
#include "io/spectral_channels.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace terrell {

namespace {
constexpr const char* kPrefix = "S0.";
constexpr size_t kPrefixLength = 3;
constexpr const char* kSuffix = "nm";
constexpr size_t kSuffixLength = 2;
constexpr size_t kDecimals = 6;

bool allDigits(const std::string& s, size_t from, size_t to) {
    if (from >= to) return false;
    for (size_t i = from; i < to; ++i)
        if (s[i] < '0' || s[i] > '9') return false;
    return true;
}
}  // namespace

std::string spectralChannelName(double nm) {
    if (!(std::isfinite(nm) && nm > 0))
        throw std::invalid_argument("spectralChannelName: wavelength " + std::to_string(nm) +
                                    " nm is not finite and positive");
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, nm, std::chars_format::fixed, int(kDecimals));
    if (r.ec != std::errc())
        throw std::invalid_argument("spectralChannelName: wavelength out of range");
    std::string value(buf, r.ptr);
    value[value.size() - kDecimals - 1] = ',';  // to_chars always writes '.'
    return kPrefix + value + kSuffix;
}

std::optional<double> parseSpectralChannel(const std::string& name) {
    const size_t n = name.size();
    if (n < kPrefixLength + 1 + 1 + kDecimals + kSuffixLength) return std::nullopt;
    if (name.compare(0, kPrefixLength, kPrefix) != 0) return std::nullopt;
    if (name.compare(n - kSuffixLength, kSuffixLength, kSuffix) != 0) return std::nullopt;
    const size_t comma = n - kSuffixLength - kDecimals - 1;
    if (name[comma] != ',' || !allDigits(name, kPrefixLength, comma) ||
        !allDigits(name, comma + 1, n - kSuffixLength))
        return std::nullopt;
    std::string number = name.substr(kPrefixLength, n - kSuffixLength - kPrefixLength);
    number[comma - kPrefixLength] = '.';
    double nm = 0;
    const auto r = std::from_chars(number.data(), number.data() + number.size(), nm);
    if (r.ec != std::errc() || r.ptr != number.data() + number.size() || !(nm > 0))
        return std::nullopt;
    return nm;
}

}  // namespace terrell
