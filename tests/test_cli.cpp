// The terrell CLI as a user meets it: the binary (TERRELL_CLI) is run in a child process for a
// table of bad invocations — each must exit 1 with ONE line on stderr naming the option or key
// and the value, and write no image — and for a few good ones: a tiny render, `help render`,
// and bit-identical pixels whatever the thread count. Outputs go to TERRELL_TEST_OUT/cli.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "core/vecmath.h"
#include "io/exr_reader.h"

namespace terrell {
namespace {

namespace fs = std::filesystem;

const std::string kData = TERRELL_TEST_DATA;
const std::string kOut = std::string(TERRELL_TEST_OUT) + "/cli";

// ---------------------------------------------------------------------------------------
// Running the binary

using test::describe;
using test::RunResult;
using test::runCli;

std::string outFile(const std::string& name) { return kOut + "/" + name; }

std::string safeName(std::string n) {
    for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return n;
}

// Writes a file atomically (temp name, then rename), so CTest's parallel processes never
// read another's half-written copy.
void writeAtomically(const std::string& path, const char* data, size_t size) {
    const std::string tmp = path + ".tmp" + std::to_string(getpid());
    std::ofstream(tmp, std::ios::binary).write(data, std::streamsize(size));
    fs::rename(tmp, path);
}

// Files the bad rows need: a text file that is no scene, and a .glb cut short.
void makeInputs() {
    fs::create_directories(kOut);
    const std::string notes = "These are notes, not a glTF scene.\n";
    writeAtomically(outFile("notes.txt"), notes.data(), notes.size());
    std::ifstream in(kData + "/loader_hierarchy.glb", std::ios::binary);
    std::vector<char> glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(glb.size(), 200u);
    writeAtomically(outFile("truncated_cli.glb"), glb.data(), 200);
}

// ---------------------------------------------------------------------------------------
// Bad invocations: exit 1, one line on stderr with every part, no image written.

struct BadInvocation {
    std::string name;
    std::vector<std::string> args;   // after "render"; {scene} and {out} are substituted
    std::vector<std::string> parts;  // each must appear in the one stderr line
    std::string mustNotExist;        // a file that must not be created (besides the -o file)
};

BadInvocation row(std::string name, std::vector<std::string> args, std::vector<std::string> parts,
                  std::string mustNotExist = "") {
    return {std::move(name), std::move(args), std::move(parts), std::move(mustNotExist)};
}

// Every row renders a 16 x 16, 1 spp image of a tiny scene if it is (wrongly) accepted, so a
// missing check costs milliseconds, not minutes. Later options override earlier ones.
const std::vector<std::string> kTiny = {"--width", "16", "--height", "16", "--spp", "1"};

std::vector<BadInvocation> badInvocations() {
    const std::string furnace = kData + "/furnace_lambert.gltf";
    std::vector<BadInvocation> rows = {
        row("spp_zero", {"--spp", "0"}, {"--spp", "0"}),
        row("spp_not_a_number", {"--spp", "abc"}, {"--spp", "abc"}),
        row("width_negative", {"--width", "-1"}, {"--width", "-1"}),
        row("height_zero", {"--height", "0"}, {"--height", "0"}),
        row("wavelengths_17", {"--wavelengths", "17"}, {"--wavelengths", "17"}),
        row("max_depth_zero", {"--max-depth", "0"}, {"--max-depth", "0"}),
        row("velocity_speed_of_light", {"--velocity", "Car=1,0,0"}, {"--velocity", "Car=1,0,0"}),
        row("velocity_no_equals", {"--velocity", "Car"}, {"--velocity", "Car"}),
        row("velocity_two_numbers", {"--velocity", "Car=0.1,0.2"}, {"--velocity", "Car=0.1,0.2"}),
        row("velocity_not_numbers", {"--velocity", "Car=a,b,c"}, {"--velocity", "Car=a,b,c"}),
        row("velocity_no_such_node", {"--velocity", "Nobody=0.1,0,0"},
            {"--velocity", "Nobody", "nodes:", "\"Sphere\""}),
        row("colorspace_unknown", {"--colorspace", "Nope"}, {"--colorspace", "Nope", "ACEScg"}),
        row("view_unknown", {"--view", "Filmic"}, {"--view", "Filmic", "ACES 1.0 - SDR Video"}),
        row("exposure_not_a_number", {"--exposure", "bright"}, {"--exposure", "bright"}),
        row("colorspace_display", {"--colorspace", "sRGB - Display"},
            {"--colorspace", "sRGB - Display", "not scene-linear", "Linear Rec.709 (sRGB)"}),
        row("ocio_config_missing", {"--ocio-config", "/nonexistent.ocio"},
            {"--ocio-config", "/nonexistent.ocio"}),
        row("aov_unknown", {"--aov", "bogus"}, {"--aov", "bogus"}),
        row("camera_unknown", {"--camera", "Nope"}, {"--camera", "Nope"}),
        row("output_not_exr", {"-o", "{out}/out.png"}, {"output", "out.png"}, "{out}/out.png"),
        // Unwritable output must be refused before rendering: the row asks for 100000 spp at
        // 256 x 256, which would run for many minutes, so a quick exit 1 shows the order.
        row("output_unwritable",
            {"--width", "256", "--height", "256", "--spp", "100000", "-o", "/nonexistent-dir/x.exr"},
            {"output", "/nonexistent-dir/x.exr"}, "/nonexistent-dir/x.exr"),
        row("unknown_option", {"--frobnicate", "3"}, {"--frobnicate"}),
        row("time_limit_zero", {"--time-limit", "0"}, {"--time-limit", "0"}),
        row("model_unknown", {"--model", "newton"}, {"--model", "newton"}),
        row("geometry_unknown", {"--geometry", "warped"}, {"--geometry", "warped"}),
        row("doppler_unknown", {"--doppler", "half"}, {"--doppler", "half"}),
        row("light_sampling_unknown", {"--light-sampling", "nee"}, {"--light-sampling", "nee"}),
        row("camera_velocity_speed_of_light", {"--camera-velocity", "0,0.8,0.6"},
            {"--camera-velocity", "0,0.8,0.6", "< 1"}),
        row("camera_velocity_two_numbers", {"--camera-velocity", "0.1,0.2"},
            {"--camera-velocity", "0.1,0.2", "bx,by,bz"}),
        row("camera_velocity_not_numbers", {"--camera-velocity", "fast"}, {"--camera-velocity", "fast"}),
        // A moving camera needs the light-cone geometry and a Doppler rule that knows it moves.
        row("camera_velocity_sfarti2009", {"--camera-velocity", "0,0,-0.5", "--model", "sfarti2009"},
            {"--model sfarti2009", "moving camera", "0,0,-0.5"}),
        row("camera_velocity_snapshot", {"--camera-velocity", "0.5,0,0", "--geometry", "snapshot"},
            {"--geometry snapshot", "moving camera"}),
        row("camera_velocity_galilean", {"--camera-velocity", "0.5,0,0", "--geometry", "galilean"},
            {"--geometry galilean", "moving camera"}),
        row("camera_velocity_contracted", {"--camera-velocity", "0.5,0,0", "--geometry", "contracted"},
            {"--geometry contracted", "moving camera"}),
        row("camera_velocity_doppler_paper", {"--camera-velocity", "0.5,0,0", "--doppler", "paper"},
            {"--doppler paper", "moving camera"}),
        row("slice_dt_without_snapshot", {"--slice-dt", "0.1"}, {"--slice-dt", "snapshot"}),
        row("slice_dt_negative", {"--model", "sfarti2009", "--slice-dt", "-1"}, {"--slice-dt", "-1"}),
        row("frames_zero", {"--frames", "0"}, {"--frames", "0"}),
        row("spectral_not_a_range", {"--spectral", "400-700"}, {"--spectral", "400-700"}),
        row("spectral_below_360", {"--spectral", "300:700:10"}, {"--spectral", "300:700:10", "360"}),
        row("spectral_step_zero", {"--spectral", "400:700:0"}, {"--spectral", "400:700:0", "STEP"}),
        row("spectral_reversed", {"--spectral", "700:400:10"}, {"--spectral", "700:400:10"}),
        row("frames_without_frame_dt", {"--frames", "2"}, {"--frames 2", "--frame-dt"}),
        row("frame_dt_without_frames", {"--frame-dt", "0.5"}, {"--frame-dt", "--frames"}),
        row("missing_value", {"--spp"}, {"--spp", "missing"}),
    };
    for (auto& r : rows) r.args.insert(r.args.begin(), furnace);
    rows.push_back(row("scene_missing", {kData + "/no_such_scene.gltf"}, {"no_such_scene.gltf"}));
    rows.push_back(row("scene_not_gltf", {"{out}/notes.txt"}, {"notes.txt"}));
    rows.push_back(row("scene_truncated_glb", {"{out}/truncated_cli.glb"}, {"truncated_cli.glb"}));
    rows.push_back(row("no_scene", {"--spp", "2"}, {"no scene"}));
    return rows;
}

// One row per file in tests/data/bad/ (the loader's table): exit 1, one line naming the file.
std::vector<BadInvocation> badSceneFiles() {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(kData + "/bad"))
        if (e.is_regular_file()) files.push_back(e.path().filename().string());
    std::sort(files.begin(), files.end());
    std::vector<BadInvocation> rows;
    for (const auto& f : files) rows.push_back(row(f, {kData + "/bad/" + f}, {f}));
    return rows;
}

std::string substitute(std::string s) {
    for (size_t at; (at = s.find("{out}")) != std::string::npos;) s.replace(at, 5, kOut);
    return s;
}

void checkBadInvocation(const BadInvocation& row) {
    makeInputs();
    const std::string exr = outFile("bad_" + safeName(row.name) + ".exr");
    fs::remove(exr);
    std::vector<std::string> args = {"render", "-o", exr};
    args.insert(args.end(), kTiny.begin(), kTiny.end());
    for (const auto& a : row.args) args.push_back(substitute(a));
    const std::string mustNotExist = substitute(row.mustNotExist);
    if (!mustNotExist.empty()) fs::remove(mustNotExist);

    RunResult r = runCli(args);
    SCOPED_TRACE(describe(args) + "\nstderr: " + r.err);
    ASSERT_FALSE(r.timedOut) << "still running after 30 s (the bad option was not refused)";
    EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
    EXPECT_EQ(r.exitCode, 1) << "exit status";
    ASSERT_FALSE(r.err.empty()) << "nothing on stderr";
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr is not one line";
    EXPECT_EQ(r.err.back(), '\n');
    EXPECT_EQ(r.err.rfind("terrell: error: ", 0), 0u) << "does not start with 'terrell: error: '";
    for (const auto& part : row.parts) {
        EXPECT_NE(r.err.find(substitute(part)), std::string::npos)
            << "expected \"" << part << "\" in the message";
    }
    EXPECT_FALSE(fs::exists(exr)) << exr << " was written";
    if (!mustNotExist.empty()) {
        EXPECT_FALSE(fs::exists(mustNotExist)) << mustNotExist << " was written";
    }
}

void PrintTo(const BadInvocation& row, std::ostream* os) { *os << row.name; }

class CliBadInvocation : public ::testing::TestWithParam<BadInvocation> {};
TEST_P(CliBadInvocation, ExitsOneWithOneLineNamingOptionAndValue) { checkBadInvocation(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Cli, CliBadInvocation, ::testing::ValuesIn(badInvocations()),
                         [](const auto& info) { return info.param.name; });

class CliBadSceneFile : public ::testing::TestWithParam<BadInvocation> {};
TEST_P(CliBadSceneFile, ExitsOneWithOneLineNamingTheFile) { checkBadInvocation(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Cli, CliBadSceneFile, ::testing::ValuesIn(badSceneFiles()),
                         [](const auto& info) { return safeName(info.param.name); });

// The RGB-to-spectrum table (spectral/rgb2spec.h) as TERRELL_GENERATED_DIR finds it: a table of
// broken files, each refused with one line naming the file and what is wrong with it, and the
// smallest valid table (res = 2), which renders.
TEST(CliBadTable, EachBrokenRgb2SpecTableIsRefusedNamingTheFile) {
    struct Table {
        std::string name, fault;  // fault empty: the table is valid
        std::string bytes;
    };
    auto put = [](std::string& b, const void* p, size_t n) { b.append(static_cast<const char*>(p), n); };
    // A table of resolution z.size() whose coefficient 5 is `coeff`, the others 0.
    auto table = [&](const char* magic, uint32_t version, std::vector<float> z, float coeff,
                     uint32_t res = 0) {
        res = res ? res : uint32_t(z.size());
        std::string b(magic, 8);
        put(b, &version, 4);
        put(b, &res, 4);
        for (float v : z) put(b, &v, 4);
        for (size_t k = 0; k < size_t(9) * res * res * res; ++k) {
            const float c = k == 5 ? coeff : 0.0f;
            put(b, &c, 4);
        }
        return b;
    };
    const std::string good = table("TRLR2SPC", 1, {0, 1}, 0);
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<Table> tables = {
        {"valid", "", good},
        {"missing", "is missing", ""},
        {"a_directory", "is not a regular file", ""},
        {"a_fifo", "is not a regular file", ""},
        {"eight_bytes", "truncated", good.substr(0, 8)},
        {"bad_magic", "bad magic", table("TRLR2SPX", 1, {0, 1}, 0)},
        {"version_2", "has version 2", table("TRLR2SPC", 2, {0, 1}, 0)},
        {"resolution_1", "resolution 1", table("TRLR2SPC", 1, {0}, 0)},
        {"cut_short", "truncated", good.substr(0, good.size() - 4)},
        {"trailing", "trailing bytes", good + "xxxx"},
        {"z_grid_ends", "(z grid)", table("TRLR2SPC", 1, {0.5f, 1}, 0)},
        {"z_grid_not_ascending", "z grid not ascending", table("TRLR2SPC", 1, {0, 1, 1}, 0)},
        {"a_nan", "non-finite", table("TRLR2SPC", 1, {0, 1}, std::nanf(""))},
        {"an_infinity", "non-finite", table("TRLR2SPC", 1, {0, 1}, -inf)},
    };
    for (const Table& t : tables) {
        SCOPED_TRACE(t.name);
        const std::string dir = outFile("rgb2spec_" + t.name);
        fs::remove_all(dir);
        fs::create_directories(dir);
        const std::string file = dir + "/rgb2spec_srgb.bin";
        if (t.name == "a_directory") fs::create_directory(file);
        else if (t.name == "a_fifo") ASSERT_EQ(mkfifo(file.c_str(), 0600), 0);
        else if (t.name != "missing") writeAtomically(file, t.bytes.data(), t.bytes.size());
        const std::string exr = outFile("rgb2spec_" + t.name + ".exr");
        fs::remove(exr);
        std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o", exr};
        args.insert(args.end(), kTiny.begin(), kTiny.end());
        RunResult r = runCli(args, 30, -1, SIGINT, {"TERRELL_GENERATED_DIR=" + dir});
        SCOPED_TRACE(describe(args) + "\nstderr: " + r.err);
        ASSERT_FALSE(r.timedOut);
        if (t.fault.empty()) {
            EXPECT_EQ(r.exitCode, 0);
            EXPECT_TRUE(fs::exists(exr));
            continue;
        }
        EXPECT_EQ(r.exitCode, 1);
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr is not one line";
        EXPECT_EQ(r.err.rfind("terrell: error: ", 0), 0u);
        EXPECT_NE(r.err.find(file), std::string::npos) << "the message does not name the file";
        EXPECT_NE(r.err.find(t.fault), std::string::npos) << "expected \"" << t.fault << "\"";
        EXPECT_FALSE(fs::exists(exr));
    }
}

// ---------------------------------------------------------------------------------------
// Good invocations

TEST(CliRender, TinyFurnaceRenderExitsZeroAndWritesTheExr) {
    fs::create_directories(kOut);
    const std::string exr = outFile("furnace_tiny.exr");
    fs::remove(exr);
    std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o", exr,
                                     "--width", "16", "--height", "16", "--spp", "2"};
    RunResult r = runCli(args);
    ASSERT_FALSE(r.timedOut) << describe(args);
    EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    ASSERT_TRUE(fs::exists(exr)) << describe(args);
    Imf::InputFile in(exr.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    EXPECT_EQ(dw.max.x - dw.min.x + 1, 16);
    EXPECT_EQ(dw.max.y - dw.min.y + 1, 16);
    for (const char* c : {"R", "G", "B"}) EXPECT_NE(in.header().channels().findChannel(c), nullptr) << c;
    // The summary is the last stderr line and names the file written.
    EXPECT_NE(r.err.find("furnace_tiny.exr"), std::string::npos) << r.err;
}

// --spectral writes one channel per bin in Fichet et al.'s layout, with its attributes, and
// keeps R, G, B.
TEST(CliRender, SpectralChannelsInTheFichetLayout) {
    fs::create_directories(kOut);
    const std::string exr = outFile("furnace_spectral.exr");
    fs::remove(exr);
    std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o", exr, "--width",
                                     "8", "--height", "8", "--spp", "4", "--spectral", "400:700:50"};
    RunResult r = runCli(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    ExrImage img = readExr(exr);
    std::vector<std::string> names;
    for (const auto& c : img.channels) names.push_back(c.name);
    for (const char* c : {"R", "G", "B", "S0.400,000000nm", "S0.450,000000nm", "S0.700,000000nm"})
        EXPECT_NE(std::find(names.begin(), names.end(), c), names.end()) << c;
    EXPECT_EQ(names.size(), 3u + 7u);
    EXPECT_EQ(img.strings["spectralLayoutVersion"], "1.0");
    EXPECT_EQ(img.strings["emissiveUnits"], "W.m^-2.sr^-1");
    EXPECT_EQ(img.strings["terrell:spectral"], "400:700:50");
}

// --light-sampling: each strategy is recorded in the EXR (so parts rendered with different
// strategies are not merged) and is used: on the white furnace (Lambert under a uniform sky,
// which cosine-weighted BSDF and sky samples both estimate without variance) all three give the
// same image mean; on the small Cornell box (an emissive ceiling quad and a point light) their
// noise differs, so their pixels do, and their means agree within it.
TEST(CliRender, EachLightSamplingStrategyIsRecordedAndUsed) {
    fs::create_directories(kOut);
    auto render = [&](const std::string& scene, const char* strategy, const char* spp) {
        const std::string exr = outFile(std::string("strategy_") + strategy + ".exr");
        fs::remove(exr);
        std::vector<std::string> args = {"render", kData + "/" + scene, "-o", exr, "--width", "16",
                                         "--height", "16", "--spp", spp, "--light-sampling", strategy};
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        ExrImage img = readExr(exr);
        EXPECT_EQ(img.strings["terrell:lightSampling"], strategy);
        return img;
    };
    auto meanY = [](const ExrImage& img) {
        double Y = 0;
        for (const ExrChannel& c : img.channels) {
            const double w = c.name == "R" ? 0.2126 : c.name == "G" ? 0.7152 : c.name == "B" ? 0.0722 : 0;
            for (float v : c.pixels) Y += w * v / double(c.pixels.size());
        }
        return Y;
    };
    const double furnace = meanY(render("furnace_lambert.gltf", "mis", "8"));
    const ExrImage mis = render("cornell.gltf", "mis", "64");
    for (const char* strategy : {"bsdf", "light"}) {
        // 8 samples per pixel are two per replicate (docs/physics.md 12): 2e-4 apart.
        EXPECT_NEAR(meanY(render("furnace_lambert.gltf", strategy, "8")), furnace, 1e-3 * furnace) << strategy;
        const ExrImage other = render("cornell.gltf", strategy, "64");
        EXPECT_NE(other.channels[0].pixels, mis.channels[0].pixels) << strategy << ": the same pixels as mis";
        EXPECT_NEAR(meanY(other), meanY(mis), 0.05 * meanY(mis)) << strategy;
    }
}

// --camera-velocity moves the camera (physics.md 10): recorded in the EXR and shown in the
// summary. A camera at rest sees the furnace scene's uniform equal-energy sky alike in both top
// corners; moving along +x, it sees the sky's D⁵ L(Dλ) brighter ahead than behind; under
// --doppler none (aberration alone: the sphere moves towards +x on the image) the sky is unshifted.
TEST(CliRender, CameraVelocityMovesTheCameraAndDopplerNoneKeepsOnlyAberration) {
    fs::create_directories(kOut);
    auto render = [&](const char* name, std::vector<std::string> extra) {
        const std::string exr = outFile(std::string("camera_velocity_") + name + ".exr");
        fs::remove(exr);
        std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o", exr, "--width",
                                         "16", "--height", "16", "--spp", "64"};
        args.insert(args.end(), extra.begin(), extra.end());
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        return std::make_pair(readExr(exr), r.err);
    };
    // G of a top corner, where every render sees the sky: left (behind the camera's motion
    // along +x) or right (ahead of it).
    auto corner = [](const ExrImage& img, bool right) {
        for (const ExrChannel& c : img.channels)
            if (c.name == "G") return double(c.pixels[right ? 15 : 0]);
        return 0.0;
    };
    auto [rest, restLog] = render("rest", {});
    EXPECT_EQ(rest.strings["terrell:cameraVelocity"], "0,0,0");
    auto [moving, movingLog] = render("moving", {"--camera-velocity", "0.3,0,0"});
    EXPECT_EQ(moving.strings["terrell:cameraVelocity"], "0.29999999999999999,0,0");
    EXPECT_NE(movingLog.find("camera  moving at (0.3, 0, 0) c"), std::string::npos) << movingLog;
    const ExrImage none = render("none", {"--camera-velocity", "0.3,0,0", "--doppler", "none"}).first;
    EXPECT_NEAR(corner(rest, true) / corner(rest, false), 1.0, 0.01);
    EXPECT_GT(corner(moving, true) / corner(moving, false), 2.0) << "beamed ahead, dimmed behind";
    // (The sphere's edge reaches the right corner under aberration.)
    EXPECT_NEAR(corner(none, false) / corner(rest, false), 1.0, 0.01);
    // Aberration kept: the sphere moves ahead (+x) on the image, so more of the left half is sky.
    auto leftHalf = [](const ExrImage& img) {
        double sum = 0;
        for (const ExrChannel& c : img.channels)
            if (c.name == "G")
                for (size_t i = 0; i < c.pixels.size(); ++i) sum += i % 16 < 8 ? c.pixels[i] / 128.0 : 0.0;
        return sum;
    };
    EXPECT_GT(leftHalf(none) / leftHalf(rest), 1.02);
}

// A colour space named in any case is written under the config's own name, with the
// standard chromaticities that go with it (ACEScg: AP1 primaries, ACES white).
TEST(CliRender, ColourSpaceNameIsResolvedToItsCanonicalForm) {
    fs::create_directories(kOut);
    const std::string exr = outFile("furnace_acescg.exr");
    std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o", exr, "--width", "8",
                                     "--height", "8", "--spp", "1", "--colorspace", "acescg"};
    RunResult r = runCli(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    Imf::InputFile in(exr.c_str());
    const auto* space = in.header().findTypedAttribute<Imf::StringAttribute>("oiio:ColorSpace");
    ASSERT_NE(space, nullptr);
    EXPECT_EQ(space->value(), "ACEScg");
    ASSERT_TRUE(Imf::hasChromaticities(in.header()));
    EXPECT_FLOAT_EQ(Imf::chromaticities(in.header()).red.x, 0.713f);
    EXPECT_FLOAT_EQ(Imf::chromaticities(in.header()).white.x, 0.32168f);
}

// glTF's photometric units: a point light of I = 54,351 cd 2 m above a white Lambertian floor
// (ρ = 0.8) gives it the luminance ρ/π · I/h² = 3,460 cd/m² (by hand), which the absolute EXR
// holds as Y · terrell:luminancePerY. The light's colour scales as well as tints: intensity ·
// Y(colour), with Y = 0.2126 R + 0.7152 G + 0.0722 B (linear Rec.709).
TEST(CliRender, PhotometricPointLightOnAWhiteFloor) {
    fs::create_directories(kOut);
    std::ifstream in(kData + "/photometric_floor.gltf");
    const std::string white((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string whiteColour = "\"color\":[1,1,1]";
    ASSERT_NE(white.find(whiteColour), std::string::npos);
    struct Row { const char* colour; double luminanceOfColour; };
    for (Row row : {Row{"[1,1,1]", 1.0}, Row{"[0.5,0.5,0.5]", 0.5}, Row{"[1,0,0]", 0.2126},
                    Row{"[0,0,1]", 0.0722}}) {
        std::string gltf = white;
        gltf.replace(gltf.find(whiteColour), whiteColour.size(), std::string("\"color\":") + row.colour);
        const std::string scene = outFile("photometric_floor.gltf");
        std::ofstream(scene) << gltf;
        const std::string exr = outFile("photometric_floor.exr");
        std::vector<std::string> args = {"render", scene, "-o", exr, "--width", "4", "--height", "4",
                                         "--spp", "64", "--colorspace", "CIE-XYZ-D65"};
        RunResult r = runCli(args);
        ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        ExrImage img = readExr(exr);
        double Y = 0;
        for (const auto& c : img.channels)
            if (c.name == "G")  // CIE-XYZ-D65: G holds Y
                for (float v : c.pixels) Y += v / c.pixels.size();
        const double expected = row.luminanceOfColour * 0.8 / kPi * 54351.0 / (2.0 * 2.0);
        EXPECT_NEAR(img.doubles["terrell:luminancePerY"], 683 * 106.856917, 0.01);
        EXPECT_NEAR(Y * img.doubles["terrell:luminancePerY"], expected, 0.03 * expected) << row.colour;
    }
}

// --progress log is for log files: plain lines, rising percentages, the last one 100 %; none
// and --quiet print no progress.
TEST(CliRender, ProgressLogIsPlainLinesEndingAtOneHundredPercent) {
    fs::create_directories(kOut);
    auto run = [&](std::vector<std::string> extra) {
        std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o",
                                         outFile("progress.exr"), "--width", "16", "--height", "16",
                                         "--spp", "16"};
        args.insert(args.end(), extra.begin(), extra.end());
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        std::vector<double> percents;
        std::istringstream lines(r.err);
        for (std::string line; std::getline(lines, line);) {
            EXPECT_EQ(line.find('\r'), std::string::npos) << line;
            double p;
            if (std::sscanf(line.c_str(), "terrell: render %lf%%", &p) == 1) percents.push_back(p);
        }
        return percents;
    };
    std::vector<double> log = run({"--progress", "log"});
    ASSERT_FALSE(log.empty());
    EXPECT_DOUBLE_EQ(log.back(), 100.0);
    EXPECT_TRUE(std::is_sorted(log.begin(), log.end()));
    EXPECT_TRUE(run({"--progress", "none"}).empty());
    EXPECT_TRUE(run({"--progress", "log", "--quiet"}).empty());
}

// The preview's exposure is the preview's: the EXR's pixels are the same at any --exposure, the
// PNG is brighter, and its text and the EXR's metadata say the EV used.
TEST(CliRender, ExposureChangesThePreviewNotTheExr) {
    fs::create_directories(kOut);
    auto render = [&](const std::string& name, const std::string& ev) {
        std::vector<std::string> args = {"render", kData + "/furnace_lambert.gltf", "-o", outFile(name + ".exr"),
                                         "--preview", outFile(name + ".png"), "--width", "8", "--height", "8",
                                         "--spp", "2", "--exposure", ev};
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        std::ifstream png(outFile(name + ".png"), std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
    };
    std::string dark = render("exposure_m2", "-2"), bright = render("exposure_p1", "1");
    ExrImage a = readExr(outFile("exposure_m2.exr")), b = readExr(outFile("exposure_p1.exr"));
    for (size_t c = 0; c < a.channels.size(); ++c) EXPECT_EQ(a.channels[c].pixels, b.channels[c].pixels);
    EXPECT_NEAR(a.doubles["terrell:previewExposure"], -2, 1e-12);
    EXPECT_NEAR(b.doubles["terrell:previewExposure"], 1, 1e-12);
    EXPECT_NE(dark.find(std::string("terrell:exposure\0-2.000", 23)), std::string::npos);
    EXPECT_NE(bright.find(std::string("terrell:exposure\0+1.000", 23)), std::string::npos);
    EXPECT_NE(bright.find(std::string("terrell:view\0Standard", 21)), std::string::npos);
    EXPECT_NE(dark, bright);
}

// An orthographic camera's image has the aspect of its half extents: loader_hierarchy's
// OrthoCam has xmag 2, ymag 1, so 64 wide is 32 high.
TEST(CliRender, OrthographicCameraAspectFromItsMagnification) {
    fs::create_directories(kOut);
    const std::string exr = outFile("ortho_aspect.exr");
    std::vector<std::string> args = {"render", kData + "/loader_hierarchy.gltf", "-o", exr, "--camera",
                                     "OrthoCam", "--width", "64", "--spp", "1", "-q"};
    RunResult r = runCli(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    ExrImage img = readExr(exr);
    EXPECT_EQ(img.width, 64);
    EXPECT_EQ(img.height, 32);
}

// A scene in which nothing can emit renders black: said before rendering, not after.
TEST(CliRender, NothingEmitsIsAWarning) {
    fs::create_directories(kOut);
    const std::string gltf = outFile("dark.gltf");
    std::ofstream(gltf) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
"nodes":[{"mesh":0,"extensions":{}}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
    std::vector<std::string> args = {"render", gltf, "-o", outFile("dark.exr"), "--width", "8", "--spp", "1"};
    RunResult r = runCli(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find("warning: nothing in"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("extensions.KHR_lights_punctual.light"), std::string::npos) << r.err;
}

// Each frame of a motion picture reports its own spectral lookups: in a static scene two frames
// make the same lookups, so their counts must be equal (not the second twice the first).
TEST(CliRender, EachFrameCountsItsOwnLookups) {
    fs::create_directories(kOut);
    const std::string exr = outFile("cornell_frames.exr");
    std::vector<std::string> args = {"render", kData + "/cornell.gltf", "-o", exr, "--width", "8",
                                     "--height", "8", "--spp", "2", "--frames", "2", "--frame-dt", "1"};
    RunResult r = runCli(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    ExrImage a = readExr(outFile("cornell_frames.0000.exr")), b = readExr(outFile("cornell_frames.0001.exr"));
    int counted = 0;
    for (const auto& [key, value] : a.strings) {
        if (key.rfind("terrell:outsideData:", 0) != 0) continue;
        ++counted;
        EXPECT_EQ(b.strings[key], value) << key;
    }
    EXPECT_GT(counted, 0);
}

TEST(CliHelp, HelpRenderExitsZeroAndListsTheOptions) {
    RunResult r = runCli({"help", "render"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("usage: terrell render"), std::string::npos) << r.out;
    for (const char* opt : {"--spp", "--width", "--height", "--wavelengths", "--max-depth", "--seed",
                            "--threads", "--camera", "--velocity", "--colorspace", "--ocio-config",
                            "--aov", "--output", "--preview"})
        EXPECT_NE(r.out.find(opt), std::string::npos) << "help render does not mention " << opt;
}

std::vector<char> fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every channel, read as 32-bit float, in one vector per channel (name order).
std::vector<std::pair<std::string, std::vector<float>>> readChannels(const std::string& path) {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    std::vector<std::pair<std::string, std::vector<float>>> out;
    for (auto c = in.header().channels().begin(); c != in.header().channels().end(); ++c)
        out.emplace_back(c.name(), std::vector<float>(size_t(w) * size_t(h)));
    Imf::FrameBuffer fb;
    for (auto& [name, data] : out) {
        char* base = reinterpret_cast<char*>(data.data()) -
                     (size_t(dw.min.x) + size_t(dw.min.y) * size_t(w)) * sizeof(float);
        fb.insert(name.c_str(), Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * size_t(w)));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return out;
}

// Zeroes the value of the double attribute NAME in an EXR header held in memory (attribute
// layout: name\0 type\0 int32 size, value).
void maskDoubleAttribute(std::vector<char>& exr, const std::string& name) {
    const std::string key = name + std::string("\0double\0", 8);
    auto at = std::search(exr.begin(), exr.end(), key.begin(), key.end());
    if (at == exr.end()) return;
    size_t value = size_t(at - exr.begin()) + key.size() + 4;
    if (value + 8 <= exr.size()) std::fill(exr.begin() + value, exr.begin() + value + 8, 0);
}

// --frames moves a moving camera along its world line: arch-flight's camera flies at 0.8 c
// through the arches at rest, so two frames DT apart differ, and frame k is the render at
// --time T + k DT, pixel for pixel (the camera's translation is its place at t = 0).
TEST(CliRender, FramesMoveAMovingCameraAlongItsWorldLine) {
    fs::create_directories(kOut);
    const std::string scene = kData + "/../../data/scenes/arch-flight.gltf";
    const std::vector<std::string> tiny = {"--width", "24", "--height", "14", "--spp", "2", "-q"};
    auto render = [&](const std::string& exr, std::vector<std::string> more) {
        std::vector<std::string> args = {"render", scene, "-o", exr};
        args.insert(args.end(), tiny.begin(), tiny.end());
        args.insert(args.end(), more.begin(), more.end());
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
    };
    render(outFile("flight.exr"), {"--time", "1", "--frames", "2", "--frame-dt", "4"});
    render(outFile("flight_at_5.exr"), {"--time", "5"});
    const auto frame0 = readChannels(outFile("flight.0000.exr")), frame1 = readChannels(outFile("flight.0001.exr"));
    const auto single = readChannels(outFile("flight_at_5.exr"));
    ASSERT_EQ(frame1.size(), single.size());
    for (size_t c = 0; c < single.size(); ++c) {
        EXPECT_EQ(frame1[c].first, single[c].first);
        EXPECT_TRUE(frame1[c].second == single[c].second) << "channel " << single[c].first;
    }
    EXPECT_FALSE(frame0[0].second == frame1[0].second) << "the camera did not move between frames";
    ExrImage a = readExr(outFile("flight.0001.exr")), b = readExr(outFile("flight_at_5.exr"));
    EXPECT_EQ(a.strings["terrell:cameraVelocity"], b.strings["terrell:cameraVelocity"]);
    EXPECT_EQ(a.strings["terrell:cameraVelocity"], "0,0,-0.80000000000000004");
    EXPECT_EQ(a.doubles["terrell:cameraTime"], 5.0);
}

TEST(CliDeterminism, SameSeedGivesIdenticalImageWithOneOrTwoThreads) {
    fs::create_directories(kOut);
    std::string files[2];
    for (int t = 1; t <= 2; ++t) {
        files[t - 1] = outFile("cornell_threads" + std::to_string(t) + ".exr");
        fs::remove(files[t - 1]);
        std::vector<std::string> args = {"render", kData + "/cornell.gltf", "-o", files[t - 1],
                                         "--width", "32", "--height", "32", "--spp", "4",
                                         "--seed", "3", "--threads", std::to_string(t), "-q",
                                         "--aov", "alpha,depth,normal,object,doppler,time"};
        RunResult r = runCli(args);
        ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        ASSERT_TRUE(fs::exists(files[t - 1]));
    }
    std::vector<char> bytes[2] = {fileBytes(files[0]), fileBytes(files[1])};
    if (bytes[0] == bytes[1]) {
        RecordProperty("compared", "file bytes");
        return;
    }
    // The header carries the wall-clock terrell:renderSeconds; blank its 8-byte value and the
    // files must then be identical byte for byte.
    for (auto& b : bytes) maskDoubleAttribute(b, "terrell:renderSeconds");
    if (bytes[0] == bytes[1]) {
        RecordProperty("compared", "file bytes, except the value of terrell:renderSeconds");
        return;
    }
    // Something else differs: say whether it is the pixels.
    ADD_FAILURE() << "the EXR files differ in more than terrell:renderSeconds";
    auto a = readChannels(files[0]), b = readChannels(files[1]);
    ASSERT_EQ(a.size(), b.size());
    for (size_t c = 0; c < a.size(); ++c) {
        ASSERT_EQ(a[c].first, b[c].first);
        ASSERT_EQ(a[c].second.size(), b[c].second.size());
        size_t differing = 0, first = 0;
        for (size_t i = 0; i < a[c].second.size(); ++i)
            if (std::memcmp(&a[c].second[i], &b[c].second[i], sizeof(float)) != 0 && !differing++)
                first = i;
        EXPECT_EQ(differing, 0u) << "channel " << a[c].first << ": " << differing
                                 << " pixels differ, first at index " << first << " ("
                                 << a[c].second[first] << " vs " << b[c].second[first] << ")";
    }
}

}  // namespace
// --max-memory bounds the mesh data and Embree's BVHs: the 16k-triangle materials scene needs
// more than 1 MiB, and is refused with one line before anything is rendered or written.
TEST(CliLimits, MaxMemoryRefusesALargerScene) {
    fs::create_directories(kOut);
    const std::string exr = outFile("max_memory.exr");
    fs::remove(exr);
    std::vector<std::string> args = {"render", kData + "/../../data/scenes/materials.gltf", "-o", exr,
                                     "--max-memory", "1", "--spp", "1", "--width", "16"};
    RunResult r = runCli(args);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("--max-memory 1"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("materials.gltf"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(exr));
}

// ---------------------------------------------------------------------------------------
// No lost work: a time limit ends the render with a valid image; SIGINT writes the partial
// image with the spp it reached and exits 130.

namespace {
int intAttribute(const std::string& exr, const char* name) {
    Imf::InputFile in(exr.c_str());
    const auto* a = in.header().findTypedAttribute<Imf::IntAttribute>(name);
    return a ? a->value() : -1;
}
}  // namespace

TEST(CliNoLostWork, TimeLimitEndsWithAValidImage) {
    fs::create_directories(kOut);
    const std::string exr = outFile("time_limited.exr");
    fs::remove(exr);
    std::vector<std::string> args = {"render", kData + "/cornell.gltf", "-o", exr, "--width", "64",
                                     "--height", "64", "--spp", "1000000", "--time-limit", "1"};
    auto t0 = std::chrono::steady_clock::now();
    RunResult r = runCli(args, 30);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_FALSE(r.timedOut) << describe(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_LT(seconds, 15.0);
    ASSERT_TRUE(fs::exists(exr));
    EXPECT_EQ(intAttribute(exr, "terrell:timeLimited"), 1);
    int spp = intAttribute(exr, "terrell:spp");
    EXPECT_GE(spp, 1);
    EXPECT_LT(spp, 1000000);
}

TEST(CliNoLostWork, InterruptWritesThePartialImageAndExits130) {
    fs::create_directories(kOut);
    const std::string exr = outFile("interrupted.exr");
    fs::remove(exr);
    std::vector<std::string> args = {"render", kData + "/cornell.gltf", "-o", exr, "--width", "64",
                                     "--height", "64", "--spp", "1000000"};
    RunResult r = runCli(args, 60, 1500);
    ASSERT_FALSE(r.timedOut) << describe(args);
    EXPECT_EQ(r.exitCode, 130) << r.err;
    ASSERT_TRUE(fs::exists(exr)) << r.err;
    EXPECT_EQ(intAttribute(exr, "terrell:interrupted"), 1);
    EXPECT_LT(intAttribute(exr, "terrell:spp"), 1000000);
    EXPECT_EQ(intAttribute(exr, "terrell:sppRequested"), 1000000);
    for (const auto& e : fs::directory_iterator(kOut))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace terrell
