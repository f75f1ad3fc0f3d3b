// Runtime lookup of the rgb2spec coefficient table (layout in rgb2spec.h).
#include "spectral/rgb2spec.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <vector>

#include "util/data_path.h"
#include "util/error.h"

namespace terrell {
namespace {

// Reading the table's 9.4 MB into a std::vector took about 60 ms of the 0.14 s a tiny render
// took (BENCHMARKS.md 3), nearly all of it 2,300 page faults, one per 4 KB page of new memory:
// reading into memory not zeroed first saved almost nothing, pages of 2 MB (below) the 60 ms.
// Mapping the file would do as well, but a process holding the mapping dies of SIGBUS when the
// file is truncated under it (a `cp` over the table).
struct Rgb2SpecTable {
    int res = 0;
    std::vector<float> z;             // res
    std::unique_ptr<float[], void (*)(float*)> coeffs{nullptr, [](float* p) { std::free(p); }};
};

// Room for n floats, not zeroed, in pages of 2 MB where the kernel gives them (transparent huge
// pages on request, Debian's default): a few page faults for the table instead of 2,300.
float* tableMemory(std::size_t n) {
    constexpr std::size_t kHuge = std::size_t(2) << 20;
    const std::size_t bytes = (n * sizeof(float) + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, bytes);
    if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    ::madvise(p, bytes, MADV_HUGEPAGE);  // advice: without it, ordinary pages
#endif
    return static_cast<float*>(p);
}

[[noreturn]] void fail(const std::string& path, const std::string& why) {
    throw InputError("rgb2spec table '" + path + "' " + why +
                     "; build the `rgb2spec_table` target (cmake --build <build> --target "
                     "rgb2spec_table) or set TERRELL_GENERATED_DIR");
}

// Reads `size` bytes at `offset`; false if the file ends first.
bool readAt(int fd, void* to, std::size_t size, off_t offset) {
    char* p = static_cast<char*>(to);
    while (size > 0) {
        const ssize_t n = ::pread(fd, p, size, offset);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        size -= std::size_t(n);
        offset += n;
    }
    return true;
}

Rgb2SpecTable load() {
    const std::string path = rgb2specTablePath();
    // O_NONBLOCK: a FIFO at the path is refused below instead of waiting for a writer.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) fail(path, "is missing");
    struct Close {
        int fd;
        ~Close() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(path, "cannot be read");
    if (!S_ISREG(st.st_mode)) fail(path, "is not a regular file");
    const std::size_t size = std::size_t(st.st_size);
    char header[16];
    if (!readAt(fd, header, 16, 0)) fail(path, "is corrupt (truncated)");
    std::uint32_t version = 0, res = 0;
    std::memcpy(&version, header + 8, 4);
    std::memcpy(&res, header + 12, 4);
    if (std::memcmp(header, kRgb2SpecMagic, 8) != 0) fail(path, "is corrupt (bad magic)");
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
    t.coeffs.reset(tableMemory(count));  // every float is read into it
    if (!readAt(fd, t.z.data(), sizeof(float) * res, 16) ||
        !readAt(fd, t.coeffs.get(), sizeof(float) * count, off_t(16 + sizeof(float) * res)))
        fail(path, "is corrupt (truncated)");  // it shrank since fstat
    if (t.z.front() != 0.0f || t.z.back() != 1.0f) fail(path, "is corrupt (z grid)");
    for (std::size_t k = 1; k < t.z.size(); ++k)
        if (!(t.z[k] > t.z[k - 1])) fail(path, "is corrupt (z grid not ascending)");
    // Without an early exit, on the bits (a float is not finite when its exponent is all ones),
    // so that the compiler vectorises the loop over the table's 2.4 million floats.
    std::uint32_t notFinite = 0;
    for (std::size_t k = 0; k < count; ++k) {
        std::uint32_t bits;
        std::memcpy(&bits, &t.coeffs[k], 4);
        notFinite |= (bits & 0x7f800000u) == 0x7f800000u;
    }
    if (notFinite) fail(path, "is corrupt (non-finite coefficient)");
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
