#include "apps/job/option_values.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace terrell {

int parseInt(const std::string& option, const std::string& value, long lo, long hi) {
    char* end = nullptr;
    errno = 0;
    long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno == ERANGE)
        throw InputError(option + ": '" + value + "': not an integer");
    if (v < lo || v > hi)
        throw InputError(option + ": '" + value + "': must be in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    return int(v);
}

uint64_t parseSeed(const std::string& option, const std::string& value) {
    char* end = nullptr;
    errno = 0;
    unsigned long long v = std::strtoull(value.c_str(), &end, 10);
    if (value.empty() || value[0] == '-' || *end != '\0' || errno == ERANGE)
        throw InputError(option + ": '" + value + "': not a non-negative integer");
    return uint64_t(v);
}

double parseDouble(const std::string& option, const std::string& value) {
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw InputError(option + ": '" + value + "': not a finite number");
    return v;
}

std::optional<double> parseExposure(const std::string& option, const std::string& value) {
    if (value == "auto") return std::nullopt;
    return parseDouble(option, value);
}

namespace {

// The β in `rest`, "bx,by,bz", of the option's `value` (which `expected` describes).
Vec3 betaIn(const std::string& option, const std::string& value, const std::string& rest,
            const char* expected) {
    std::vector<double> c;
    std::stringstream ss(rest);
    std::string part;
    while (std::getline(ss, part, ',')) {
        try {
            c.push_back(parseDouble(option, part));
        } catch (const InputError&) {
            throw InputError(option + ": '" + value + "': '" + part + "' is not a finite number");
        }
    }
    if (c.size() != 3 || rest.empty() || rest.back() == ',')
        throw InputError(option + ": '" + value + "': expected " + expected + " (three numbers)");
    Vec3 beta(c[0], c[1], c[2]);
    if (!(length(beta) < 1.0))
        throw InputError(option + ": '" + value + "': |beta| = " + std::to_string(length(beta)) +
                         " must be < 1");
    return beta;
}

}  // namespace

std::pair<std::string, Vec3> parseVelocity(const std::string& option, const std::string& value) {
    size_t eq = value.rfind('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError(option + ": '" + value + "': expected NAME=bx,by,bz");
    return {value.substr(0, eq), betaIn(option, value, value.substr(eq + 1), "NAME=bx,by,bz")};
}

Vec3 parseBeta(const std::string& option, const std::string& value) {
    return betaIn(option, value, value, "bx,by,bz");
}

}  // namespace terrell
