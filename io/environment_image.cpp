#include "io/environment_image.h"

#include <png.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/texture.h"
#include "io/exr_reader.h"
#include "io/messages.h"
#include "io/one_line.h"
#include "util/error.h"

namespace terrell {
namespace {

[[noreturn]] void bad(const std::string& reason) { throw std::runtime_error(oneLine(reason)); }

void checkSize(long long w, long long h) {
    if (!imageSizeInRange(w, h))
        bad(std::to_string(w) + "x" + std::to_string(h) + ": image size out of range (at most " +
            std::to_string(kMaxImageSide) + " per side and 2^27 texels)");
}

bool startsWith(const std::string& bytes, const char* magic, size_t n) {
    return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

// ---- OpenEXR: R, G, B (or Y alone, as grey) of the first part's data window ----
RgbImage decodeExr(const std::string& path) {
    ExrImage header, image;
    try {
        header = readExrHeader(path);
        checkSize(header.width, header.height);
        image = readExr(path);
    } catch (const InputError& e) {
        // "PATH: cannot read EXR: REASON" -> "cannot read EXR: REASON": the caller names the file.
        std::string m = e.what();
        size_t at = m.find("cannot read EXR");
        bad(at == std::string::npos ? m : m.substr(at));
    }
    const ExrChannel* c[3] = {image.channel("R"), image.channel("G"), image.channel("B")};
    const ExrChannel* grey = image.channel("Y");
    if (!(c[0] && c[1] && c[2])) {
        if (!grey) bad("EXR has no R, G, B (or Y) channels");
        c[0] = c[1] = c[2] = grey;
    }
    RgbImage out{image.width, image.height, {}};
    const size_t n = size_t(image.width) * size_t(image.height);
    out.rgb.resize(3 * n);
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) out.rgb[3 * i + size_t(k)] = c[k]->pixels[i];
    return out;
}

// ---- Radiance HDR: "#?RADIANCE" (or "#?RGBE"), header lines, a blank line, "-Y H +X W",
// scanlines flat or in the new run-length encoding (stb_image reads the same subset) ----
RgbImage decodeHdr(const std::string& b) {
    size_t i = 0;
    auto line = [&]() {
        size_t end = b.find('\n', i);
        if (end == std::string::npos) bad("Radiance HDR: truncated header");
        std::string l = b.substr(i, end - i);
        i = end + 1;
        return l;
    };
    const std::string first = line();
    if (first != "#?RADIANCE" && first != "#?RGBE") bad("Radiance HDR: unknown signature " + first);
    for (std::string l = line(); !l.empty(); l = line())
        if (l.compare(0, 7, "FORMAT=") == 0 && l != "FORMAT=32-bit_rle_rgbe")
            bad("Radiance HDR: " + l + " not supported (only 32-bit_rle_rgbe)");
    const std::string res = line();
    long long h = 0, w = 0;
    char tail = 0;
    if (std::sscanf(res.c_str(), "-Y %lld +X %lld%c", &h, &w, &tail) != 2)
        bad("Radiance HDR: resolution \"" + res + "\" not supported (only \"-Y H +X W\")");
    checkSize(w, h);
    const size_t W = size_t(w);
    RgbImage out{int(w), int(h), std::vector<float>(3 * W * size_t(h))};
    std::vector<unsigned char> row(4 * W);
    auto truncated = [&](long long y) { bad("Radiance HDR: truncated or corrupt at scanline " + std::to_string(y)); };
    for (long long y = 0; y < h; ++y) {
        const bool rle = W >= 8 && W < 32768 && i + 4 <= b.size() && b[i] == 2 && b[i + 1] == 2 &&
                         ((size_t((unsigned char)b[i + 2]) << 8) | (unsigned char)b[i + 3]) == W;
        if (!rle) {
            if (b.size() - i < 4 * W) truncated(y);
            std::memcpy(row.data(), b.data() + i, 4 * W);
            i += 4 * W;
        } else {
            i += 4;
            for (size_t ch = 0; ch < 4; ++ch) {
                size_t x = 0;
                while (x < W) {
                    if (i >= b.size()) truncated(y);
                    size_t count = (unsigned char)b[i++];
                    const bool run = count > 128;
                    if (run) count -= 128;
                    if (count == 0 || x + count > W || i + (run ? 1 : count) > b.size()) truncated(y);
                    for (size_t k = 0; k < count; ++k)
                        row[4 * (x + k) + ch] = (unsigned char)b[run ? i : i + k];
                    i += run ? 1 : count;
                    x += count;
                }
            }
        }
        for (size_t x = 0; x < W; ++x) {
            const unsigned char* p = &row[4 * x];
            const float f = p[3] == 0 ? 0.0f : float(std::ldexp(1.0, int(p[3]) - 136));
            for (int k = 0; k < 3; ++k) out.rgb[3 * (size_t(y) * W + x) + size_t(k)] = p[k] * f;
        }
    }
    return out;
}

// ---- PNG (libpng's simplified API), 8-bit sRGB RGBA, alpha dropped ----
RgbImage decodePng(const std::string& b) {
    png_image img;
    std::memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&img, b.data(), b.size())) {
        std::string m = img.message;
        png_image_free(&img);
        bad("PNG: " + m);
    }
    try {
        checkSize(img.width, img.height);
    } catch (...) {
        png_image_free(&img);
        throw;
    }
    img.format = PNG_FORMAT_RGBA;
    std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) {
        std::string m = img.message;
        png_image_free(&img);
        bad("PNG: " + m);
    }
    RgbImage out{int(img.width), int(img.height), {}};
    const size_t n = size_t(out.width) * size_t(out.height);
    out.rgb.resize(3 * n);
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < 3; ++k) out.rgb[3 * i + k] = float(srgbToLinear(px[4 * i + k] / 255.0));
    return out;
}

}  // namespace

RgbImage decodeEnvironmentImage(const std::string& bytes, const std::string& path) {
    static const char exr[4] = {0x76, 0x2f, 0x31, 0x01};
    static const char png[8] = {char(0x89), 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    RgbImage image;
    if (startsWith(bytes, exr, 4)) image = decodeExr(path);
    else if (startsWith(bytes, "#?", 2)) image = decodeHdr(bytes);
    else if (startsWith(bytes, png, 8)) image = decodePng(bytes);
    else bad("not an OpenEXR, Radiance HDR or PNG image");
    for (size_t i = 0; i < image.rgb.size(); ++i) {
        const float v = image.rgb[i];
        if (!std::isfinite(v) || v < 0) {
            const size_t t = i / 3, w = size_t(image.width);
            bad("texel (" + std::to_string(t % w) + ", " + std::to_string(t / w) + ") has " +
                "RGB"[i % 3] + " = " + fmtNum(v) + ": texels must be finite and >= 0");
        }
    }
    return image;
}

}  // namespace terrell
