// EXR and PNG output (io/exr_writer.h): channels, pixel types, metadata, atomic writes.
// Files go to TERRELL_TEST_OUT (a folder in the build tree), re-read with OpenEXR / libpng.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfChromaticities.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/exr_writer.h"
#include "util/error.h"

namespace fs = std::filesystem;
using terrell::ExrChannel;
using terrell::ExrImage;
using terrell::InputError;

namespace {

// A fresh, empty folder under TERRELL_TEST_OUT for one test.
std::string freshDir(const std::string& name) {
    const fs::path dir = fs::path(TERRELL_TEST_OUT) / "exr" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

std::vector<std::string> listDir(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
}

constexpr int kW = 7, kH = 5;

// Values that are not representable in half (so float exactness is really tested).
float pattern(int channel, int x, int y) {
    return 0.1234567f * static_cast<float>(channel + 1) + 1.0e-3f * static_cast<float>(x) -
           0.0371f * static_cast<float>(y) + 1.0e-7f * static_cast<float>(x * y);
}

ExrImage testImage(bool halfFloat) {
    ExrImage img;
    img.width = kW;
    img.height = kH;
    img.halfFloat = halfFloat;
    const char* names[] = {"R", "G", "B", "A", "Z", "normal.X", "normal.Y", "normal.Z", "object.id"};
    int c = 0;
    for (const char* n : names) {
        ExrChannel ch;
        ch.name = n;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                ch.pixels.push_back(std::string(n) == "object.id"
                                        ? static_cast<float>(x + kW * y)
                                        : (std::string(n) == "Z" ? 1.0e4f + pattern(c, x, y)
                                                                 : pattern(c, x, y)));
        img.channels.push_back(std::move(ch));
        ++c;
    }
    img.strings["oiio:ColorSpace"] = "Linear Rec.709 (sRGB)";
    img.strings["software"] = "terrell test";
    img.strings["terrell:scene"] = "scenes/cornell.json";
    img.doubles["terrell:renderSeconds"] = 12.3456789012345;
    img.doubles["terrell:exposure"] = -0.5;
    img.ints["terrell:spp"] = 256;
    img.ints["terrell:seed"] = -7;
    return img;
}

// Reads every channel of `path` as FLOAT (OpenEXR converts half on read).
std::vector<std::vector<float>> readChannels(const std::string& path, const ExrImage& like) {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    EXPECT_EQ(dw.min.x, 0);
    EXPECT_EQ(dw.min.y, 0);
    EXPECT_EQ(dw.max.x - dw.min.x + 1, like.width);
    EXPECT_EQ(dw.max.y - dw.min.y + 1, like.height);
    std::vector<std::vector<float>> out(like.channels.size(),
                                        std::vector<float>(size_t(like.width) * like.height, -1.f));
    Imf::FrameBuffer fb;
    for (size_t i = 0; i < like.channels.size(); ++i)
        fb.insert(like.channels[i].name,
                  Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(out[i].data()), sizeof(float),
                             sizeof(float) * like.width));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return out;
}

bool isRGB(const std::string& n) { return n == "R" || n == "G" || n == "B"; }

}  // namespace

TEST(Exr, FloatChannelsAndMetadataRoundTrip) {
    const std::string dir = freshDir("float");
    const std::string path = dir + "/image.exr";
    const ExrImage img = testImage(false);
    terrell::writeExr(path, img);

    Imf::InputFile in(path.c_str());
    const Imf::Header& h = in.header();
    EXPECT_EQ(h.compression(), Imf::ZIP_COMPRESSION);

    // Exactly our channels, all FLOAT.
    std::vector<std::string> names;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
        names.push_back(it.name());
        EXPECT_EQ(it.channel().type, Imf::FLOAT) << it.name();
    }
    std::vector<std::string> expected;
    for (const ExrChannel& c : img.channels) expected.push_back(c.name);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected);  // OpenEXR keeps channels sorted by name

    const auto px = readChannels(path, img);
    for (size_t c = 0; c < img.channels.size(); ++c)
        for (size_t i = 0; i < px[c].size(); ++i)
            ASSERT_EQ(px[c][i], img.channels[c].pixels[i]) << img.channels[c].name << " at " << i;

    // Metadata.
    for (const auto& [key, value] : img.strings) {
        const auto* a = h.findTypedAttribute<Imf::StringAttribute>(key);
        ASSERT_NE(a, nullptr) << key;
        EXPECT_EQ(a->value(), value) << key;
    }
    for (const auto& [key, value] : img.doubles) {
        const auto* a = h.findTypedAttribute<Imf::DoubleAttribute>(key);
        ASSERT_NE(a, nullptr) << key;
        EXPECT_EQ(a->value(), value) << key;
    }
    for (const auto& [key, value] : img.ints) {
        const auto* a = h.findTypedAttribute<Imf::IntAttribute>(key);
        ASSERT_NE(a, nullptr) << key;
        EXPECT_EQ(a->value(), value) << key;
    }
    // Standard chromaticities for Linear Rec.709 (sRGB): BT.709 primaries, D65.
    ASSERT_TRUE(Imf::hasChromaticities(h));
    const Imf::Chromaticities& ch = Imf::chromaticities(h);
    EXPECT_FLOAT_EQ(ch.red.x, 0.64f);
    EXPECT_FLOAT_EQ(ch.red.y, 0.33f);
    EXPECT_FLOAT_EQ(ch.green.x, 0.30f);
    EXPECT_FLOAT_EQ(ch.green.y, 0.60f);
    EXPECT_FLOAT_EQ(ch.blue.x, 0.15f);
    EXPECT_FLOAT_EQ(ch.blue.y, 0.06f);
    EXPECT_FLOAT_EQ(ch.white.x, 0.3127f);
    EXPECT_FLOAT_EQ(ch.white.y, 0.3290f);
}

TEST(Exr, HalfAppliesToColourChannelsOnly) {
    const std::string dir = freshDir("half");
    const std::string path = dir + "/image.exr";
    const ExrImage img = testImage(true);
    terrell::writeExr(path, img);

    Imf::InputFile in(path.c_str());
    const Imf::ChannelList& cl = in.header().channels();
    for (const ExrChannel& c : img.channels) {
        const Imf::Channel* info = cl.findChannel(c.name);
        ASSERT_NE(info, nullptr) << c.name;
        EXPECT_EQ(info->type, isRGB(c.name) ? Imf::HALF : Imf::FLOAT) << c.name;
    }
    const auto px = readChannels(path, img);
    for (size_t c = 0; c < img.channels.size(); ++c) {
        const ExrChannel& ch = img.channels[c];
        for (size_t i = 0; i < px[c].size(); ++i) {
            const float v = ch.pixels[i];
            if (isRGB(ch.name)) {
                // Exactly the nearest half, and within half precision (2^-11 relative).
                ASSERT_EQ(px[c][i], static_cast<float>(half(v))) << ch.name << " at " << i;
                ASSERT_NEAR(px[c][i], v, std::abs(v) * 4.9e-4f + 6.0e-8f) << ch.name;
            } else {
                ASSERT_EQ(px[c][i], v) << ch.name << " at " << i;
            }
        }
    }
}

TEST(Exr, ChromaticitiesFollowColourSpace) {
    const std::string dir = freshDir("chroma");
    struct Case {
        const char* space;
        float rx, gy, wx;
    };
    const Case cases[] = {{"ACEScg", 0.713f, 0.830f, 0.32168f},
                          {"ACES2065-1", 0.7347f, 1.0f, 0.32168f},
                          {"CIE-XYZ-D65", 1.0f, 1.0f, 1.0f / 3.0f}};
    for (const Case& k : cases) {
        ExrImage img = testImage(false);
        img.strings["oiio:ColorSpace"] = k.space;
        const std::string path = dir + "/" + k.space + ".exr";
        terrell::writeExr(path, img);
        Imf::InputFile in(path.c_str());
        ASSERT_TRUE(Imf::hasChromaticities(in.header())) << k.space;
        const Imf::Chromaticities& c = Imf::chromaticities(in.header());
        EXPECT_FLOAT_EQ(c.red.x, k.rx) << k.space;
        EXPECT_FLOAT_EQ(c.green.y, k.gy) << k.space;
        EXPECT_FLOAT_EQ(c.white.x, k.wx) << k.space;
    }
    // No colour space tag: no chromaticities claimed.
    ExrImage img = testImage(false);
    img.strings.clear();
    terrell::writeExr(dir + "/untagged.exr", img);
    Imf::InputFile in((dir + "/untagged.exr").c_str());
    EXPECT_FALSE(Imf::hasChromaticities(in.header()));
}

TEST(Exr, NoTemporaryFileRemainsAfterSuccess) {
    const std::string dir = freshDir("atomic-ok");
    const std::string path = dir + "/out.exr";
    terrell::writeExr(path, testImage(false));
    terrell::writeExr(path, testImage(true));  // replaces the existing file
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"out.exr"});
    Imf::InputFile in(path.c_str());
    EXPECT_EQ(in.header().channels().findChannel("R")->type, Imf::HALF);
}

TEST(Exr, MissingFolderThrowsNamingPathAndLeavesNothing) {
    const std::string dir = freshDir("atomic-missing");
    const std::string path = dir + "/does-not-exist/out.exr";
    try {
        terrell::writeExr(path, testImage(false));
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find("cannot write EXR"), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    EXPECT_FALSE(fs::exists(dir + "/does-not-exist"));
    EXPECT_TRUE(listDir(dir).empty());
}

TEST(Exr, InvalidImageThrowsAndLeavesNothing) {
    const std::string dir = freshDir("atomic-invalid");
    const std::string path = dir + "/out.exr";
    ExrImage img = testImage(false);
    img.channels[3].pixels.pop_back();  // A is one pixel short
    EXPECT_THROW(terrell::writeExr(path, img), InputError);
    img = testImage(false);
    img.channels.push_back(img.channels[0]);  // duplicate R
    EXPECT_THROW(terrell::writeExr(path, img), InputError);
    img = testImage(false);
    img.width = 0;
    EXPECT_THROW(terrell::writeExr(path, img), InputError);
    EXPECT_TRUE(listDir(dir).empty());
}

TEST(Exr, FailedWriteKeepsPreviousFileAndLeavesNoTemp) {
    // A header attribute clashing with a predefined one makes OpenEXR fail mid-way (after the
    // temporary file name was chosen): the old file must survive untouched.
    const std::string dir = freshDir("atomic-fail");
    const std::string path = dir + "/out.exr";
    terrell::writeExr(path, testImage(false));
    const auto before = fs::file_size(path);
    ExrImage bad = testImage(true);
    bad.strings["compression"] = "not a compression";  // wrong type for a standard attribute
    try {
        terrell::writeExr(path, bad);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": cannot write EXR:"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"out.exr"});
    EXPECT_EQ(fs::file_size(path), before);
    Imf::InputFile in(path.c_str());
    EXPECT_EQ(in.header().channels().findChannel("R")->type, Imf::FLOAT);
}

TEST(Exr, CheckWritable) {
    const std::string dir = freshDir("writable");
    EXPECT_NO_THROW(terrell::checkWritable(dir + "/ok.exr"));
    EXPECT_TRUE(listDir(dir).empty());  // leaves nothing behind

    const std::string missing = dir + "/nope/out.exr";
    try {
        terrell::checkWritable(missing);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    // Parent is a regular file.
    std::ofstream(dir + "/file.txt") << "x";
    EXPECT_THROW(terrell::checkWritable(dir + "/file.txt/out.exr"), InputError);
    // Target is a folder.
    fs::create_directories(dir + "/sub");
    EXPECT_THROW(terrell::checkWritable(dir + "/sub"), InputError);
    EXPECT_THROW(terrell::checkWritable(""), InputError);
    // A folder nobody, root included, can create files in.
    if (fs::is_directory("/proc")) {
        try {
            terrell::checkWritable("/proc/terrell-test.exr");
            FAIL() << "expected InputError";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("/proc/terrell-test.exr"), std::string::npos);
        }
        EXPECT_THROW(terrell::writeExr("/proc/terrell-test.exr", testImage(false)), InputError);
        EXPECT_THROW(terrell::writePng("/proc/terrell-test.png", 1, 1, {0.f, 0.f, 0.f}),
                     InputError);
    }
}

TEST(Exr, CheckWritableReadOnlyFolder) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions are not enforced";
    const std::string dir = freshDir("readonly");
    const std::string ro = dir + "/ro";
    fs::create_directories(ro);
    ::chmod(ro.c_str(), 0555);
    EXPECT_THROW(terrell::checkWritable(ro + "/out.exr"), InputError);
    EXPECT_THROW(terrell::writeExr(ro + "/out.exr", testImage(false)), InputError);
    EXPECT_THROW(terrell::writePng(ro + "/out.png", 1, 1, {0.f, 0.f, 0.f}), InputError);
    ::chmod(ro.c_str(), 0755);
    EXPECT_TRUE(listDir(ro).empty());
}

TEST(Png, WritesQuantisedSrgbBytes) {
    const std::string dir = freshDir("png");
    const std::string path = dir + "/preview.png";
    const int w = 4, h = 3;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> rgb(size_t(w) * h * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>(i) / (rgb.size() - 1);
    // Special values in the first pixels.
    const float special[] = {nan, -0.5f, 2.0f, 0.5f, 1.0f / 255.0f, 0.4f / 255.0f, inf, -inf,
                             0.6f / 255.0f};
    std::copy(std::begin(special), std::end(special), rgb.begin());
    terrell::writePng(path, w, h, rgb);
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"preview.png"});

    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    ASSERT_NE(png_image_begin_read_from_file(&image, path.c_str()), 0) << image.message;
    EXPECT_EQ(image.width, png_uint_32(w));
    EXPECT_EQ(image.height, png_uint_32(h));
    EXPECT_EQ(image.format & PNG_FORMAT_FLAG_COLOR, png_uint_32(PNG_FORMAT_FLAG_COLOR));
    EXPECT_EQ(image.format & PNG_FORMAT_FLAG_ALPHA, 0u);
    image.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> bytes(PNG_IMAGE_SIZE(image));
    ASSERT_NE(png_image_finish_read(&image, nullptr, bytes.data(), 0, nullptr), 0) << image.message;
    ASSERT_EQ(bytes.size(), rgb.size());

    const unsigned char expectedSpecial[] = {0, 0, 255, 128, 1, 0, 255, 0, 1};
    for (size_t i = 0; i < 9; ++i) EXPECT_EQ(int(bytes[i]), int(expectedSpecial[i])) << i;
    for (size_t i = 9; i < rgb.size(); ++i)
        EXPECT_EQ(int(bytes[i]), int(std::lround(rgb[i] * 255.0f))) << i;
    // Row order: top row first.
    EXPECT_EQ(int(bytes.back()), 255);
}

TEST(Png, ErrorsNameThePathAndLeaveNothing) {
    const std::string dir = freshDir("png-fail");
    const std::string path = dir + "/missing/preview.png";
    try {
        terrell::writePng(path, 2, 2, std::vector<float>(12, 0.5f));
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_THROW(terrell::writePng(dir + "/short.png", 2, 2, std::vector<float>(11, 0.5f)),
                 InputError);
    EXPECT_TRUE(listDir(dir).empty());
}
