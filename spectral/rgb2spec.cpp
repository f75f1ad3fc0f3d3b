// Runtime lookup of the rgb2spec coefficient table (layout in rgb2spec.h).
#include "spectral/rgb2spec.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/data_path.h"
#include "core/error.h"

namespace terrell {
namespace {

// The table is mapped, not read: reading copied its 9.4 MB into freshly zeroed memory, about
// 60 ms of the 0.14 s a tiny render took (BENCHMARKS.md 2), where a mapping shares the page
// cache.
struct Rgb2SpecTable {
    int res = 0;
    std::vector<float> z;             // res
    const float* coeffs = nullptr;    // 3 * res³ * 3, in the mapping, kept for the process
};

[[noreturn]] void fail(const std::string& path, const std::string& why) {
    throw InputError("rgb2spec table '" + path + "' " + why +
                     "; build the `rgb2spec_table` target (cmake --build <build> --target "
                     "rgb2spec_table) or set TERRELL_GENERATED_DIR");
}

Rgb2SpecTable load() {
    const std::string path = rgb2specTablePath();
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, "is missing");
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        ::close(fd);
        fail(path, "cannot be read");
    }
    const std::size_t size = std::size_t(st.st_size);
    // MAP_POPULATE maps every page now, from the page cache, rather than one fault at a time
    // in the coefficient check below.
    void* map = size >= 16 ? ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0)
                           : MAP_FAILED;
    ::close(fd);
    if (map == MAP_FAILED) fail(path, size < 16 ? "is corrupt (truncated)" : "cannot be mapped");
    const char* bytes = static_cast<const char*>(map);
    // Unmapped on every failure below; on success the mapping lives as long as the process.
    struct Unmap {
        void* map;
        std::size_t size;
        ~Unmap() {
            if (map) ::munmap(map, size);
        }
    } unmap{map, size};
    std::uint32_t version = 0, res = 0;
    std::memcpy(&version, bytes + 8, 4);
    std::memcpy(&res, bytes + 12, 4);
    if (std::memcmp(bytes, kRgb2SpecMagic, 8) != 0) fail(path, "is corrupt (bad magic)");
    if (version != kRgb2SpecVersion)
        fail(path, "has version " + std::to_string(version) + ", expected " +
                       std::to_string(kRgb2SpecVersion));
    if (res < 2 || res > 1024) fail(path, "is corrupt (resolution " + std::to_string(res) + ")");
    const std::size_t count = std::size_t(9) * res * res * res;
    const std::size_t expected = 16 + sizeof(float) * (res + count);
    if (size < expected) fail(path, "is corrupt (truncated)");
    if (size > expected) fail(path, "is corrupt (trailing bytes)");
    Rgb2SpecTable t;
    t.res = int(res);
    t.z.resize(res);
    std::memcpy(t.z.data(), bytes + 16, sizeof(float) * res);
    // 16 + 4 res bytes in: float-aligned, as the mapping starts on a page.
    t.coeffs = reinterpret_cast<const float*>(bytes + 16 + sizeof(float) * res);
    if (t.z.front() != 0.0f || t.z.back() != 1.0f) fail(path, "is corrupt (z grid)");
    for (std::size_t k = 1; k < t.z.size(); ++k)
        if (!(t.z[k] > t.z[k - 1])) fail(path, "is corrupt (z grid not ascending)");
    // Without an early exit, on the bits (a float is not finite when its exponent is all ones),
    // so that the compiler vectorises the loop over the table's 2.4 million floats.
    std::uint32_t notFinite = 0;
    for (std::size_t k = 0; k < count; ++k) {
        std::uint32_t bits;
        std::memcpy(&bits, t.coeffs + k, 4);
        notFinite |= (bits & 0x7f800000u) == 0x7f800000u;
    }
    if (notFinite) fail(path, "is corrupt (non-finite coefficient)");
    unmap.map = nullptr;  // kept
    return t;
}

const Rgb2SpecTable& table() {
    static const Rgb2SpecTable t = load();  // thread-safe; retried if it threw
    return t;
}

}  // namespace

std::string rgb2specTablePath() { return generatedDataPath(kRgb2SpecFile); }

void preloadRgb2SpecTable() { (void)table(); }

SigmoidCoefficients rgbToSigmoid(double r, double g, double b) {
    auto clamp01 = [](double v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; };  // NaN -> 0
    r = clamp01(r);
    g = clamp01(g);
    b = clamp01(b);
    if (r == g && g == b) {
        SigmoidCoefficients c;
        const double inf = std::numeric_limits<double>::infinity();
        c.c2 = r <= 0.0 ? -inf : r >= 1.0 ? inf : (r - 0.5) / std::sqrt(r * (1.0 - r));
        return c;
    }
    const Rgb2SpecTable& t = table();
    const double rgb[3] = {r, g, b};
    const int m = (r > g) ? (r > b ? 0 : 2) : (g > b ? 1 : 2);
    const double z = rgb[m];  // > 0: not all equal, so the largest is positive
    const int res = t.res;
    const double x = rgb[(m + 1) % 3] / z * (res - 1);
    const double y = rgb[(m + 2) % 3] / z * (res - 1);
    const int xi = std::min(int(x), res - 2), yi = std::min(int(y), res - 2);
    // Largest k with z[k] <= z, at most res - 2.
    const int zi = std::min(int(std::upper_bound(t.z.begin(), t.z.end(), float(z)) - t.z.begin()) - 1,
                            res - 2);
    const double dx = x - xi, dy = y - yi;
    const double dz = std::min(std::max((z - t.z[zi]) / (double(t.z[zi + 1]) - t.z[zi]), 0.0), 1.0);
    double out[3];
    for (int c = 0; c < 3; ++c) {
        auto at = [&](int dk, int dj, int di) {
            return double(t.coeffs[rgb2specIndex(res, m, zi + dk, yi + dj, xi + di) + c]);
        };
        const double c00 = (1 - dx) * at(0, 0, 0) + dx * at(0, 0, 1);
        const double c01 = (1 - dx) * at(0, 1, 0) + dx * at(0, 1, 1);
        const double c10 = (1 - dx) * at(1, 0, 0) + dx * at(1, 0, 1);
        const double c11 = (1 - dx) * at(1, 1, 0) + dx * at(1, 1, 1);
        const double c0 = (1 - dy) * c00 + dy * c01;
        const double c1 = (1 - dy) * c10 + dy * c11;
        out[c] = (1 - dz) * c0 + dz * c1;
    }
    return {out[0], out[1], out[2]};
}

}  // namespace terrell
