// EXR input (OpenEXR 3 C++ API). The file is checked for existence and the magic number first,
// so the common mistakes get a plain reason rather than OpenEXR's exception text.
#include "io/exr_reader.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <ImfTestFile.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>

#include "io/one_line.h"
#include "util/error.h"

namespace terrell {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
    throw InputError(path + ": cannot read EXR: " + oneLine(reason));
}

// Attributes that describe the file's layout rather than the image's content (see the header).
bool isLayoutAttribute(const std::string& name) {
    static const std::set<std::string> kLayout = {
        "channels", "compression", "dataWindow", "displayWindow", "lineOrder",
        "pixelAspectRatio", "screenWindowCenter", "screenWindowWidth", "tiles",
        "chromaticities", "name", "type", "version", "chunkCount"};
    return kLayout.count(name) != 0;
}

ExrImage readExrFile(const std::string& path, bool withPixels) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) fail(path, std::strerror(errno));
    if (S_ISDIR(st.st_mode)) fail(path, "is a folder");
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) std::fclose(f);
    else fail(path, std::strerror(errno));
    bool tiled = false, deep = false, multiPart = false;
    if (!Imf::isOpenExrFile(path.c_str(), tiled, deep, multiPart)) fail(path, "not an OpenEXR file");
    if (deep) fail(path, "deep data is not supported");

    ExrImage image;
    try {
        Imf::InputFile in(path.c_str());
        const Imf::Header& header = in.header();
        const Imath::Box2i dw = header.dataWindow();
        image.width = dw.max.x - dw.min.x + 1;
        image.height = dw.max.y - dw.min.y + 1;
        const Imath::Box2i disp = header.displayWindow();
        if (!(disp == dw)) {
            if (disp.min.x != 0 || disp.min.y != 0)
                fail(path, "a display window that does not start at (0, 0) is not supported");
            image.x0 = dw.min.x;
            image.y0 = dw.min.y;
            image.displayWidth = disp.max.x + 1;
            image.displayHeight = disp.max.y + 1;
        }
        const size_t w = size_t(image.width), pixels = w * size_t(image.height);

        for (auto c = header.channels().begin(); c != header.channels().end(); ++c) {
            const std::string name = c.name();
            if (c.channel().xSampling != 1 || c.channel().ySampling != 1)
                fail(path, "channel '" + name + "' is subsampled (not supported)");
            if (c.channel().type == Imf::HALF && (name == "R" || name == "G" || name == "B"))
                image.halfFloat = true;
            image.channels.push_back({name, std::vector<float>(withPixels ? pixels : 0)});
        }
        if (withPixels) {
            Imf::FrameBuffer fb;
            for (ExrChannel& ch : image.channels) {
                // OpenEXR addresses a slice by absolute pixel coordinates: shift the base by the
                // data window's origin so (min.x, min.y) lands on element 0.
                char* base = reinterpret_cast<char*>(ch.pixels.data()) -
                             (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * std::ptrdiff_t(w)) *
                                 std::ptrdiff_t(sizeof(float));
                fb.insert(ch.name, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * w));
            }
            in.setFrameBuffer(fb);
            in.readPixels(dw.min.y, dw.max.y);
        }

        for (auto a = header.begin(); a != header.end(); ++a) {
            const std::string name = a.name();
            if (isLayoutAttribute(name)) continue;
            const Imf::Attribute& attr = a.attribute();
            if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&attr))
                image.strings[name] = s->value();
            else if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&attr))
                image.doubles[name] = d->value();
            else if (auto* f = dynamic_cast<const Imf::FloatAttribute*>(&attr))
                image.doubles[name] = double(f->value());
            else if (auto* i = dynamic_cast<const Imf::IntAttribute*>(&attr))
                image.ints[name] = i->value();
        }
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        fail(path, e.what());
    }
    return image;
}

}  // namespace

ExrImage readExr(const std::string& path) { return readExrFile(path, true); }
ExrImage readExrHeader(const std::string& path) { return readExrFile(path, false); }

}  // namespace terrell
