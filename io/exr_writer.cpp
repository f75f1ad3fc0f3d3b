// EXR (OpenEXR 3 C++ API) and PNG (libpng) output. Both are written to a temporary file in
// the target folder and renamed into place, so a reader never sees a half-written image and a
// failed write leaves nothing behind.
#include "io/exr_writer.h"

#include <ImfChannelList.h>
#include <ImfChromaticities.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <half.h>
#include <png.h>
#include <tbb/global_control.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <random>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "io/one_line.h"
#include "util/error.h"

namespace terrell {

namespace {

bool isColourChannel(const std::string& name) { return name == "R" || name == "G" || name == "B"; }

// The standard `chromaticities` attribute for the colour spaces terrell writes (primaries and
// the chromaticity of RGB = (1,1,1)). Returns false for an unknown space.
bool chromaticitiesFor(const std::string& space, Imf::Chromaticities& c) {
    using V = Imath::V2f;
    const V d65(0.3127f, 0.3290f), aces(0.32168f, 0.33767f);
    if (space == "Linear Rec.709 (sRGB)") {  // ITU-R BT.709
        c = Imf::Chromaticities(V(0.640f, 0.330f), V(0.300f, 0.600f), V(0.150f, 0.060f), d65);
    } else if (space == "ACEScg") {  // AP1, SMPTE S-2014-004
        c = Imf::Chromaticities(V(0.713f, 0.293f), V(0.165f, 0.830f), V(0.128f, 0.044f), aces);
    } else if (space == "ACES2065-1") {  // AP0, SMPTE ST 2065-1
        c = Imf::Chromaticities(V(0.7347f, 0.2653f), V(0.0f, 1.0f), V(0.0001f, -0.0770f), aces);
    } else if (space == "CIE-XYZ-D65") {
        // XYZ itself: the "primaries" are the XYZ axes and RGB = (1,1,1) is illuminant E. The
        // D65 in the name is where the neutral axis sits, not the chromaticity of (1,1,1).
        c = Imf::Chromaticities(V(1.0f, 0.0f), V(0.0f, 1.0f), V(0.0f, 0.0f),
                                V(1.0f / 3.0f, 1.0f / 3.0f));
    } else {
        return false;
    }
    return true;
}

[[noreturn]] void exrFail(const std::string& path, const std::string& reason) {
    throw InputError(path + ": cannot write EXR: " + oneLine(reason));
}

[[noreturn]] void pngFail(const std::string& path, const std::string& reason) {
    throw InputError(path + ": cannot write PNG: " + oneLine(reason));
}

// ---- libpng, kept free of C++ objects with destructors because of setjmp/longjmp ----

struct PngErrorState {
    char message[256];
};

extern "C" void pngError(png_structp png, png_const_charp msg) {
    auto* st = static_cast<PngErrorState*>(png_get_error_ptr(png));
    std::snprintf(st->message, sizeof st->message, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

extern "C" void pngWarning(png_structp, png_const_charp) {}

// Writes 8-bit RGB rows to `fp`; returns false with `err` filled on failure.
bool pngWriteRows(FILE* fp, int width, int height, png_bytep* rows, PngErrorState* err,
                  const std::map<std::string, std::string>& text) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, pngError, pngWarning);
    if (!png) {
        std::snprintf(err->message, sizeof err->message, "out of memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        std::snprintf(err->message, sizeof err->message, "out of memory");
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    // Tag as sRGB (also writes the matching gAMA and cHRM chunks).
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    std::vector<png_text> chunks;
    for (const auto& [key, value] : text) {
        png_text t{};
        t.compression = PNG_TEXT_COMPRESSION_NONE;
        t.key = const_cast<char*>(key.c_str());  // libpng copies; keys of 1..79 Latin-1 bytes
        t.text = const_cast<char*>(value.c_str());
        chunks.push_back(t);
    }
    if (!chunks.empty()) png_set_text(png, info, chunks.data(), int(chunks.size()));
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

// OpenEXR addresses a slice by absolute pixel coordinates: the base pointer is shifted by the
// data window's origin so that pixel (x0, y0) lands on element 0.
template <class T>
char* originShifted(T* pixels, const ExrImage& image) {
    return reinterpret_cast<char*>(pixels) -
           (std::ptrdiff_t(image.x0) + std::ptrdiff_t(image.y0) * image.width) * std::ptrdiff_t(sizeof(T));
}

}  // namespace

void checkWritable(const std::string& path) {
    const std::string problem = targetProblem(path);
    if (!problem.empty()) throw InputError(path + ": cannot write output: " + problem);
    const std::string tmp = temporaryPathFor(path);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        const int e = errno;
        throw InputError(path + ": cannot write output: cannot create a file in " +
                         splitPath(path).dir + ": " + std::strerror(e));
    }
    ::close(fd);
    ::unlink(tmp.c_str());
}

void writeExr(const std::string& path, const ExrImage& image) {
    // Validate before touching the file system.
    if (image.width <= 0 || image.height <= 0) {
        std::ostringstream s;
        s << "invalid size " << image.width << "x" << image.height;
        exrFail(path, s.str());
    }
    if (image.channels.empty()) exrFail(path, "no channels");
    if (image.displayWidth > 0 &&
        (image.x0 < 0 || image.y0 < 0 || image.x0 + image.width > image.displayWidth ||
         image.y0 + image.height > image.displayHeight))
        exrFail(path, "data window outside the display window");
    const size_t pixelCount = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
    std::set<std::string> seen;
    for (const ExrChannel& ch : image.channels) {
        if (ch.name.empty()) exrFail(path, "channel with an empty name");
        if (!seen.insert(ch.name).second) exrFail(path, "duplicate channel '" + ch.name + "'");
        if (ch.pixels.size() != pixelCount) {
            std::ostringstream s;
            s << "channel '" << ch.name << "' has " << ch.pixels.size() << " values, expected "
              << pixelCount;
            exrFail(path, s.str());
        }
    }
    const std::string problem = targetProblem(path);
    if (!problem.empty()) exrFail(path, problem);

    // Half copies of R, G, B when asked; everything else is written from the caller's floats.
    std::vector<std::vector<half>> halves;
    halves.reserve(image.channels.size());

    const std::string tmp = temporaryPathFor(path);
    try {
        const Imath::Box2i data(Imath::V2i(image.x0, image.y0),
                                Imath::V2i(image.x0 + image.width - 1, image.y0 + image.height - 1));
        const Imath::Box2i display =
            image.displayWidth > 0
                ? Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(image.displayWidth - 1, image.displayHeight - 1))
                : data;
        Imf::Header header(display, data);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const auto& [key, value] : image.strings)
            header.insert(key, Imf::StringAttribute(value));
        for (const auto& [key, value] : image.doubles)
            header.insert(key, Imf::DoubleAttribute(value));
        for (const auto& [key, value] : image.ints) header.insert(key, Imf::IntAttribute(value));
        auto cs = image.strings.find("oiio:ColorSpace");
        Imf::Chromaticities chroma;
        if (cs != image.strings.end() && !Imf::hasChromaticities(header) &&
            chromaticitiesFor(cs->second, chroma))
            Imf::addChromaticities(header, chroma);

        Imf::FrameBuffer fb;
        const size_t rowFloats = static_cast<size_t>(image.width);
        for (const ExrChannel& ch : image.channels) {
            if (image.halfFloat && isColourChannel(ch.name)) {
                std::vector<half>& h = halves.emplace_back(pixelCount);
                for (size_t i = 0; i < pixelCount; ++i) h[i] = half(ch.pixels[i]);
                header.channels().insert(ch.name, Imf::Channel(Imf::HALF));
                fb.insert(ch.name, Imf::Slice(Imf::HALF, originShifted(h.data(), image),
                                              sizeof(half), sizeof(half) * rowFloats));
            } else {
                header.channels().insert(ch.name, Imf::Channel(Imf::FLOAT));
                // OpenEXR only reads through the pointer when writing.
                char* base = originShifted(const_cast<float*>(ch.pixels.data()), image);
                fb.insert(ch.name,
                          Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * rowFloats));
            }
        }

        {
            // The ZIP blocks are compressed on OpenEXR's own threads, idle while the render
            // runs, as many as the render may use. Each block is compressed alone and written in
            // order whatever the count, so the file does not depend on it.
            const int threads = int(tbb::global_control::active_value(
                tbb::global_control::max_allowed_parallelism));
            const int helpers = threads > 1 ? threads : 0;  // 0: in this thread
            if (Imf::globalThreadCount() != helpers) Imf::setGlobalThreadCount(helpers);
            Imf::OutputFile file(tmp.c_str(), header, helpers);
            file.setFrameBuffer(fb);
            file.writePixels(image.height);
        }  // closed (and flushed) here
    } catch (const std::exception& e) {
        std::remove(tmp.c_str());
        exrFail(path, e.what());
    } catch (...) {
        std::remove(tmp.c_str());
        exrFail(path, "unknown error");
    }
    const std::string reason = renameIntoPlace(tmp, path);
    if (!reason.empty()) exrFail(path, reason);
}

void writePng(const std::string& path, int width, int height, const std::vector<float>& rgb,
              const std::map<std::string, std::string>& text) {
    if (width <= 0 || height <= 0) {
        std::ostringstream s;
        s << "invalid size " << width << "x" << height;
        pngFail(path, s.str());
    }
    const size_t count = static_cast<size_t>(width) * static_cast<size_t>(height) * 3;
    if (rgb.size() != count) {
        std::ostringstream s;
        s << "got " << rgb.size() << " values, expected " << count << " (" << width << "x"
          << height << " RGB)";
        pngFail(path, s.str());
    }
    const std::string problem = targetProblem(path);
    if (!problem.empty()) pngFail(path, problem);

    std::vector<unsigned char> bytes(count);
    for (size_t i = 0; i < count; ++i) {
        float v = rgb[i];
        if (!(v > 0.0f)) v = 0.0f;  // NaN and negatives
        if (v > 1.0f) v = 1.0f;
        bytes[i] = static_cast<unsigned char>(std::lround(v * 255.0f));
    }
    std::vector<png_bytep> rows(static_cast<size_t>(height));
    for (int y = 0; y < height; ++y)
        rows[static_cast<size_t>(y)] = bytes.data() + static_cast<size_t>(y) * width * 3;

    const std::string tmp = temporaryPathFor(path);
    FILE* fp = std::fopen(tmp.c_str(), "wb");
    if (!fp) pngFail(path, "cannot create " + tmp + ": " + std::strerror(errno));
    PngErrorState err{};
    const bool ok = pngWriteRows(fp, width, height, rows.data(), &err, text);
    const bool closed = std::fclose(fp) == 0;
    if (!ok || !closed) {
        const int e = errno;
        std::remove(tmp.c_str());
        pngFail(path, ok ? std::string("cannot close file: ") + std::strerror(e) : err.message);
    }
    const std::string reason = renameIntoPlace(tmp, path);
    if (!reason.empty()) pngFail(path, reason);
}

}  // namespace terrell
