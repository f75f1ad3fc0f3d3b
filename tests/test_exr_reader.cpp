// EXR input (io/exr_reader.h): what writeExr writes comes back — channels, pixel values (half
// ones converted), attributes — and every unreadable file is one InputError line naming it.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "util/error.h"

namespace fs = std::filesystem;
using terrell::ExrChannel;
using terrell::ExrImage;
using terrell::InputError;
using terrell::readExr;
using terrell::writeExr;

namespace {

std::string freshDir(const std::string& name) {
    const fs::path dir = fs::path(TERRELL_TEST_OUT) / "exr_reader" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

// 5 x 3, channels given out of name order (the file stores them sorted), values that half
// cannot represent exactly.
ExrImage sample(bool halfFloat) {
    ExrImage img;
    img.width = 5;
    img.height = 3;
    img.halfFloat = halfFloat;
    const char* names[] = {"R", "G", "B", "Z", "normal.X", "S0.550,000000nm", "A"};
    for (int c = 0; c < 7; ++c) {
        ExrChannel ch{names[c], {}};
        for (int i = 0; i < img.width * img.height; ++i)
            ch.pixels.push_back(0.1234567f * float(c + 1) + 0.0371f * float(i) - 0.25f);
        img.channels.push_back(ch);
    }
    img.strings["oiio:ColorSpace"] = "ACEScg";
    img.strings["terrell:model"] = "lorentz";
    img.doubles["terrell:cameraTime"] = 1.0 / 3.0;
    img.ints["terrell:spp"] = 64;
    img.ints["terrell:seed"] = -7;
    return img;
}

const ExrChannel* find(const ExrImage& img, const std::string& name) {
    for (const ExrChannel& ch : img.channels)
        if (ch.name == name) return &ch;
    return nullptr;
}

// The message of the InputError readExr(path) throws ("" when it does not).
std::string readError(const std::string& path) {
    try {
        readExr(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

void expectOneLineNaming(const std::string& message, const std::string& path,
                         const std::string& reason) {
    EXPECT_EQ(message.rfind(path + ": cannot read EXR: ", 0), 0u) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

}  // namespace

TEST(ExrReader, FloatImageReadsBackEqual) {
    const std::string path = freshDir("float") + "/image.exr";
    const ExrImage written = sample(false);
    writeExr(path, written);
    const ExrImage read = readExr(path);

    EXPECT_EQ(read.width, written.width);
    EXPECT_EQ(read.height, written.height);
    EXPECT_FALSE(read.halfFloat);
    ASSERT_EQ(read.channels.size(), written.channels.size());
    // OpenEXR keeps channels sorted by name.
    EXPECT_TRUE(std::is_sorted(read.channels.begin(), read.channels.end(),
                               [](const auto& a, const auto& b) { return a.name < b.name; }));
    for (const ExrChannel& w : written.channels) {
        const ExrChannel* r = find(read, w.name);
        ASSERT_NE(r, nullptr) << w.name;
        EXPECT_EQ(r->pixels, w.pixels) << w.name;  // bit for bit
    }
    // Only what was written: the layout attributes and chromaticities are not reported.
    EXPECT_EQ(read.strings, written.strings);
    EXPECT_EQ(read.doubles, written.doubles);
    EXPECT_EQ(read.ints, written.ints);
}

TEST(ExrReader, HalfChannelsAreConvertedToFloat) {
    const std::string path = freshDir("half") + "/image.exr";
    const ExrImage written = sample(true);
    writeExr(path, written);
    const ExrImage read = readExr(path);
    EXPECT_TRUE(read.halfFloat);
    for (const ExrChannel& w : written.channels) {
        const ExrChannel* r = find(read, w.name);
        ASSERT_NE(r, nullptr) << w.name;
        const bool rgb = w.name == "R" || w.name == "G" || w.name == "B";
        for (size_t i = 0; i < w.pixels.size(); ++i) {
            // R, G, B went through half: exactly the nearest half; the rest is float as written.
            const float want = rgb ? float(half(w.pixels[i])) : w.pixels[i];
            EXPECT_EQ(r->pixels[i], want) << w.name << "[" << i << "]";
        }
    }
}

// A file written by OpenEXR directly: a data window not at the origin and a float attribute,
// which is reported as a double.
TEST(ExrReader, OffsetDataWindowAndFloatAttribute) {
    const std::string path = freshDir("window") + "/image.exr";
    const Imath::Box2i window(Imath::V2i(10, -2), Imath::V2i(12, -1));  // 3 x 2
    std::vector<float> y = {1, 2, 3, 4, 5, 6};
    {
        Imf::Header header(window, window);
        header.insert("exposure", Imf::FloatAttribute(0.5f));
        header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
        Imf::FrameBuffer fb;
        char* base = reinterpret_cast<char*>(y.data()) - (10 + (-2) * 3) * long(sizeof(float));
        fb.insert("Y", Imf::Slice(Imf::FLOAT, base, sizeof(float), 3 * sizeof(float)));
        Imf::OutputFile out(path.c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(2);
    }
    const ExrImage read = readExr(path);
    EXPECT_EQ(read.width, 3);
    EXPECT_EQ(read.height, 2);
    ASSERT_EQ(read.channels.size(), 1u);
    EXPECT_EQ(read.channels[0].pixels, y);
    ASSERT_EQ(read.doubles.count("exposure"), 1u);
    EXPECT_EQ(read.doubles.at("exposure"), 0.5);
}

// A tile of a bigger image (a crop, a split render's part) is its data window inside the
// display window, as OpenEXR itself records it; it reads back where it was written.
TEST(ExrReader, CropIsADataWindowInsideTheDisplayWindow) {
    const std::string path = freshDir("crop") + "/tile.exr";
    ExrImage tile;
    tile.width = 3;
    tile.height = 2;
    tile.x0 = 5;
    tile.y0 = 3;
    tile.displayWidth = 10;
    tile.displayHeight = 8;
    tile.channels.push_back({"Y", {1, 2, 3, 4, 5, 6}});
    writeExr(path, tile);
    {
        Imf::InputFile in(path.c_str());
        const Imath::Box2i dw = in.header().dataWindow(), disp = in.header().displayWindow();
        EXPECT_EQ(dw.min, Imath::V2i(5, 3));
        EXPECT_EQ(dw.max, Imath::V2i(7, 4));
        EXPECT_EQ(disp.min, Imath::V2i(0, 0));
        EXPECT_EQ(disp.max, Imath::V2i(9, 7));
    }
    const ExrImage read = readExr(path);
    EXPECT_EQ(read.x0, 5);
    EXPECT_EQ(read.y0, 3);
    EXPECT_EQ(read.displayWidth, 10);
    EXPECT_EQ(read.displayHeight, 8);
    ASSERT_EQ(read.channels.size(), 1u);
    EXPECT_EQ(read.channels[0].pixels, tile.channels[0].pixels);
    tile.x0 = 8;  // 8 + 3 > 10
    EXPECT_THROW(writeExr(path, tile), InputError);
}

TEST(ExrReader, MissingFileIsOneLineNamingIt) {
    const std::string path = freshDir("missing") + "/nothing.exr";
    expectOneLineNaming(readError(path), path, "No such file");
}

TEST(ExrReader, FolderIsRefused) {
    const std::string dir = freshDir("folder");
    expectOneLineNaming(readError(dir), dir, "folder");
}

TEST(ExrReader, TextFileIsNotAnExr) {
    const std::string path = freshDir("text") + "/notes.exr";
    std::ofstream(path) << "not an image\n";
    expectOneLineNaming(readError(path), path, "not an OpenEXR file");
}

TEST(ExrReader, TruncatedFileIsOneLine) {
    const std::string dir = freshDir("truncated");
    const std::string full = dir + "/full.exr", cut = dir + "/cut.exr";
    writeExr(full, sample(false));
    std::ifstream in(full, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 400u);
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() - 200));
    const std::string message = readError(cut);
    ASSERT_FALSE(message.empty()) << "a truncated file was read without an error";
    expectOneLineNaming(message, cut, "");
}
