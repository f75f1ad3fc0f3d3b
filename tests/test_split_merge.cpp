// A render split by sample range and by tile, merged, resumed: each equals the single-process
// render of the same options up to float summation order (README "Rendering on a cluster").
// The reference here is always a render by the same binary in one process; the splits are
// tables, and the invariant holds for every row.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "io/exr_reader.h"
#include "tests/cli_runner.h"

namespace fs = std::filesystem;
using namespace terrell;
using namespace terrell::test;

namespace {

const std::string kScenes = std::string(TERRELL_TEST_DATA) + "/../../data/scenes";
const std::string kOut = std::string(TERRELL_TEST_OUT) + "/split";

std::string out(const std::string& name) { return kOut + "/" + name; }

void render(std::vector<std::string> args) {
    args.insert(args.begin(), "render");
    args.push_back("-q");
    RunResult r = runCli(args, 120);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
}

// Renders `base` + `extra` to out(name); returns that path.
std::string renderTo(std::vector<std::string> base, const std::vector<std::string>& extra,
                     const std::string& name) {
    base.insert(base.end(), extra.begin(), extra.end());
    base.insert(base.end(), {"-o", out(name)});
    render(base);
    return out(name);
}

// Every channel of `merged` equals the reference's per pixel within float summation order:
// 1e-6 of the pixel's value — for R, G, B, of its largest channel, since a part's CIE XYZ is
// stored as float means and a small channel of a saturated colour is a difference of them.
void expectSameImage(const ExrImage& reference, const ExrImage& merged, const std::string& what) {
    ASSERT_EQ(reference.width, merged.width) << what;
    ASSERT_EQ(reference.height, merged.height) << what;
    ASSERT_EQ(reference.channels.size(), merged.channels.size()) << what;
    std::vector<double> rgbScale(size_t(reference.width) * reference.height, 0.0);
    for (const ExrChannel& c : reference.channels)
        if (c.name == "R" || c.name == "G" || c.name == "B")
            for (size_t i = 0; i < c.pixels.size(); ++i) rgbScale[i] = std::max(rgbScale[i], double(std::fabs(c.pixels[i])));
    for (size_t c = 0; c < reference.channels.size(); ++c) {
        const ExrChannel &a = reference.channels[c], &b = merged.channels[c];
        ASSERT_EQ(a.name, b.name) << what;
        // R, G, B and their standard errors scale with the pixel's colour; a normal is a sum of
        // unit vectors, so its rounding is of order 1e-6 however short the mean.
        const bool rgb = a.name == "R" || a.name == "G" || a.name == "B" || a.name.rfind("stderr.", 0) == 0;
        const bool unit = a.name.rfind("normal.", 0) == 0;
        int bad = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            const double scale = rgb    ? rgbScale[i]
                                 : unit ? 1.0
                                        : std::max(std::fabs(a.pixels[i]), std::fabs(b.pixels[i]));
            if (std::fabs(a.pixels[i] - b.pixels[i]) > 1e-6 * scale + 1e-12 && ++bad <= 3)
                ADD_FAILURE() << what << ": " << a.name << "[" << i << "] " << a.pixels[i] << " vs " << b.pixels[i];
        }
    }
}

struct Split {
    const char* name;
    std::vector<std::vector<std::string>> parts;  // extra arguments of each part
};

// Parts listed out of order on purpose: the merge sorts ranges and places tiles itself.
const std::vector<Split> kSplits = {
    {"two sample ranges", {{"--samples", "7:16"}, {"--samples", "0:7"}}},
    {"three uneven sample ranges", {{"--samples", "0:1"}, {"--samples", "2:16"}, {"--samples", "1:2"}}},
    {"four tiles", {{"--crop", "0,0,20,12"}, {"--crop", "20,0,40,12"}, {"--crop", "0,12,20,22"},
                    {"--crop", "20,12,40,22"}}},
    {"tiles and ranges mixed",
     {{"--crop", "0,0,13,22", "--samples", "3:16"}, {"--crop", "13,0,40,22"},
      {"--crop", "0,0,13,22", "--samples", "0:3"}}},
};

const std::vector<std::vector<std::string>> kModels = {{"--model", "lorentz"}, {"--model", "sfarti2009"}};

std::vector<std::string> baseArgs(const std::vector<std::string>& model) {
    std::vector<std::string> a = {kScenes + "/terrell-cube.gltf", "--width", "40", "--height", "22", "--spp", "16",
                                  "--aov", "alpha,depth,normal,object,doppler,time,stderr", "--spectral", "400:700:100"};
    a.insert(a.end(), model.begin(), model.end());
    return a;
}

}  // namespace

// Every split × both models: the merge of the parts (each rendered on one thread) is the
// two-thread single-process render, channel by channel, and says so in its metadata.
TEST(SplitMerge, EverySplitMergesToTheSingleProcessRender) {
    fs::create_directories(kOut);
    for (size_t m = 0; m < kModels.size(); ++m) {
        std::vector<std::string> base = baseArgs(kModels[m]);
        const std::string full = out("full" + std::to_string(m) + ".exr");
        std::vector<std::string> fullArgs = base;
        fullArgs.insert(fullArgs.end(), {"-o", full, "--threads", "2"});
        render(fullArgs);
        const ExrImage reference = readExr(full);
        for (const Split& split : kSplits) {
            const std::string what = std::string(split.name) + ", " + kModels[m][1];
            std::vector<std::string> mergeArgs = {"merge", out("merged.exr")};
            for (size_t p = 0; p < split.parts.size(); ++p) {
                std::vector<std::string> args = base;
                args.insert(args.end(), split.parts[p].begin(), split.parts[p].end());
                const std::string part = out("part" + std::to_string(p) + ".exr");
                args.insert(args.end(), {"-o", part, "--threads", "1"});
                render(args);
                mergeArgs.push_back(part);
            }
            RunResult r = runCli(mergeArgs);
            ASSERT_EQ(r.exitCode, 0) << what << ": " << describe(mergeArgs) << "\nstderr: " << r.err;
            const ExrImage merged = readExr(out("merged.exr"));
            expectSameImage(reference, merged, what);
            EXPECT_EQ(merged.strings.at("terrell:samples"), "0:16") << what;
            EXPECT_EQ(merged.ints.at("terrell:spp"), 16) << what;
            EXPECT_EQ(merged.ints.at("terrell:parts"), int(split.parts.size())) << what;
            EXPECT_EQ(merged.strings.at("terrell:sceneHash"), reference.strings.at("terrell:sceneHash")) << what;
            if (reference.doubles.count("terrell:lostPixelShare") > 0) {
                EXPECT_NEAR(merged.doubles.at("terrell:lostPixelShare"),
                            reference.doubles.at("terrell:lostPixelShare"), 1e-12) << what;
                EXPECT_NEAR(merged.doubles.at("terrell:smearedPixelShare"),
                            reference.doubles.at("terrell:smearedPixelShare"), 1e-12) << what;
            }
            for (const auto& [key, value] : reference.strings) {
                if (key.rfind("terrell:outsideData:", 0) == 0) {
                    EXPECT_EQ(merged.strings.at(key), value) << what << ": " << key;
                }
            }
            // A merged image is complete: no film state left in it.
            for (const ExrChannel& c : merged.channels) EXPECT_NE(c.name.rfind("terrell.", 0), 0u) << c.name;
        }
    }
}

// Parts that do not belong together, or do not cover the render, are refused with one line
// naming the part and the field, exit 1, and no output file.
TEST(SplitMerge, PartsThatDoNotBelongTogetherAreRefused) {
    fs::create_directories(kOut);
    const std::vector<std::string> base = baseArgs({});
    auto part = [&](const std::string& name, const std::vector<std::string>& extra) {
        return renderTo(base, extra, name);
    };
    const std::string a = part("a.exr", {"--samples", "0:8"}), b = part("b.exr", {"--samples", "8:16"});
    // The same scene with other bytes (its generator string): the same render but for content.
    const std::string edited = out("terrell-cube-edited.gltf");
    {
        std::ifstream in(kScenes + "/terrell-cube.gltf");
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string from = "\"generator\":\"";
        ASSERT_NE(text.find(from), std::string::npos);
        text.insert(text.find(from) + from.size(), "edited ");
        std::ofstream(edited) << text;
    }
    std::vector<std::string> editedArgs = base;
    editedArgs[0] = edited;
    editedArgs.insert(editedArgs.end(), {"--samples", "8:16", "-o", out("edited.exr")});
    render(editedArgs);

    struct Row {
        const char* what;
        std::vector<std::string> parts;
        std::string named, field;
    };
    const std::vector<Row> rows = {
        {"another seed", {a, part("seed.exr", {"--samples", "8:16", "--seed", "3"})}, "seed.exr", "terrell:seed"},
        {"another model", {a, part("model.exr", {"--samples", "8:16", "--model", "sfarti2009"})}, "model.exr",
         "terrell:doppler"},
        {"another spp", {a, part("spp.exr", {"--samples", "8:32", "--spp", "32"})}, "spp.exr",
         "terrell:sppRequested"},
        {"another size", {a, part("size.exr", {"--samples", "8:16", "--width", "41"})}, "size.exr", "image size"},
        {"another colour space", {a, part("acescg.exr", {"--samples", "8:16", "--colorspace", "ACEScg"})},
         "acescg.exr", "oiio:ColorSpace"},
        {"another wavelength count", {a, part("wl.exr", {"--samples", "8:16", "--wavelengths", "8"})}, "wl.exr",
         "terrell:wavelengths"},
        {"other scene content", {a, out("edited.exr")}, "edited.exr", "terrell:sceneHash"},
        {"overlapping ranges", {a, part("overlap.exr", {"--samples", "4:16"})}, "overlap.exr", "overlap"},
        {"a missing range", {a, part("gap.exr", {"--samples", "9:16"})}, "gap.exr", "samples 8:9"},
        {"a missing end", {a}, "a.exr", "samples 8:16 of 16 missing"},
        {"a complete render", {a, part("whole.exr", {})}, "whole.exr", "not a part"},
        {"an incomplete part", {a, part("cut.exr", {"--samples", "8:16", "--time-limit", "1e-9"})}, "cut.exr",
         "incomplete"},
        {"a missing tile", {part("left.exr", {"--crop", "0,0,20,22"})}, "merge", "in no part"},
        {"overlapping tiles",
         {out("left.exr"), part("right.exr", {"--crop", "19,0,40,22"})}, "right.exr", "overlap"},
    };
    for (const Row& row : rows) {
        const std::string merged = out("refused.exr");
        fs::remove(merged);
        std::vector<std::string> args = {"merge", merged};
        args.insert(args.end(), row.parts.begin(), row.parts.end());
        RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 1) << row.what << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << row.what << ": " << r.err;
        EXPECT_NE(r.err.find(row.named), std::string::npos) << row.what << ": " << r.err;
        EXPECT_NE(r.err.find(row.field), std::string::npos) << row.what << ": " << r.err;
        EXPECT_FALSE(fs::exists(merged)) << row.what;
    }
    // And the two parts that do belong together merge.
    RunResult ok = runCli({"merge", out("ok.exr"), b, a});
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
}

// A render cut short by --time-limit continues with --resume to the image the uninterrupted
// render makes; a file of another render, or a complete one, is refused.
TEST(SplitMerge, ResumeContinuesACutRenderExactly) {
    fs::create_directories(kOut);
    std::vector<std::string> base = baseArgs({});
    base[6] = "64";  // --spp
    std::vector<std::string> full = base, cut = base, resumed = base;
    full.insert(full.end(), {"-o", out("whole64.exr")});
    render(full);
    cut.insert(cut.end(), {"-o", out("cut64.exr"), "--time-limit", "1e-9"});
    render(cut);
    const ExrImage partial = readExr(out("cut64.exr"));
    ASSERT_LT(partial.ints.at("terrell:spp"), 64);
    resumed.insert(resumed.end(), {"--resume", out("cut64.exr"), "-o", out("resumed64.exr")});
    render(resumed);
    const ExrImage reference = readExr(out("whole64.exr")), done = readExr(out("resumed64.exr"));
    expectSameImage(reference, done, "resumed");
    EXPECT_EQ(done.ints.at("terrell:spp"), 64);

    std::vector<std::string> other = base;
    other.insert(other.end(), {"--seed", "5", "--resume", out("cut64.exr"), "-o", out("other.exr")});
    other.insert(other.begin(), "render");
    RunResult r = runCli(other);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("terrell:seed"), std::string::npos) << r.err;
    std::vector<std::string> complete = base;
    complete.insert(complete.begin(), "render");
    complete.insert(complete.end(), {"--resume", out("whole64.exr"), "-o", out("other.exr")});
    r = runCli(complete);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("nothing to continue"), std::string::npos) << r.err;
}

// Nothing is lost when a node dies: with --checkpoint the output holds the film so far, so a
// render killed without warning (SIGKILL, no chance to write) resumes from its last checkpoint
// to the uninterrupted image.
TEST(SplitMerge, CheckpointSurvivesSigkill) {
    fs::create_directories(kOut);
    const std::vector<std::string> base = {std::string(TERRELL_TEST_DATA) + "/cornell.gltf", "--width", "96",
                                           "--height", "72", "--spp", "128", "--aov", "alpha,object"};
    std::vector<std::string> full = base;
    full.insert(full.end(), {"-o", out("cornell128.exr")});
    render(full);
    const std::string ck = out("checkpoint.exr");
    fs::remove(ck);
    std::vector<std::string> args = base;
    args.insert(args.begin(), "render");
    args.insert(args.end(), {"-o", ck, "--checkpoint", "0.1", "-q"});
    const std::string cli = TERRELL_CLI;
    std::vector<char*> argv{const_cast<char*>(cli.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = fork();
    if (pid == 0) {
        execv(argv[0], argv.data());
        _exit(127);
    }
    // Killed as soon as the first checkpoint is in place (the render takes seconds more).
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(ck) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the render finished before it could be killed";
    const ExrImage checkpoint = readExr(ck);
    EXPECT_GT(checkpoint.ints.at("terrell:spp"), 0);
    EXPECT_LT(checkpoint.ints.at("terrell:spp"), 128);
    std::vector<std::string> resumed = base;
    resumed.insert(resumed.end(), {"--resume", ck, "-o", out("cornell-resumed.exr")});
    render(resumed);
    expectSameImage(readExr(out("cornell128.exr")), readExr(out("cornell-resumed.exr")), "after SIGKILL");
}

// --frame-range K0:K1 renders those frames of the motion picture, named and timed as in the
// whole sequence.
TEST(SplitMerge, FrameRangeRendersThoseFramesOfTheSequence) {
    fs::create_directories(kOut + "/frames");
    std::vector<std::string> base = {kScenes + "/terrell-cube.gltf", "--width", "24", "--height", "14", "--spp",
                                     "4", "--frames", "3", "--frame-dt", "0.5"};
    std::vector<std::string> all = base, some = base;
    all.insert(all.end(), {"-o", out("frames/all.exr")});
    render(all);
    some.insert(some.end(), {"-o", out("frames/some.exr"), "--frame-range", "1:3"});
    render(some);
    EXPECT_FALSE(fs::exists(out("frames/some.0000.exr")));
    for (const char* k : {"0001", "0002"}) {
        const ExrImage a = readExr(out(std::string("frames/all.") + k + ".exr"));
        const ExrImage b = readExr(out(std::string("frames/some.") + k + ".exr"));
        expectSameImage(a, b, std::string("frame ") + k);
        EXPECT_EQ(a.doubles.at("terrell:cameraTime"), b.doubles.at("terrell:cameraTime"));
    }
    std::vector<std::string> bad = base;
    bad.insert(bad.begin(), "render");
    bad.insert(bad.end(), {"--frame-range", "2:5", "-o", out("frames/bad.exr")});
    RunResult r = runCli(bad);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("--frame-range"), std::string::npos) << r.err;
}

// --dry-run prints the two scripts and the plan and writes nothing; options the farm sets per
// task are refused; a folder without a manifest is one line naming it.
TEST(Farm, DryRunPrintsBothScriptsAndWritesNothing) {
    fs::create_directories(kOut);
    const std::string output = out("farm/cube.exr");
    fs::remove_all(out("farm"));
    RunResult r = runCli({"farm", "slurm", kScenes + "/terrell-cube.gltf", "--spp", "16", "-o", output, "--tasks", "4",
                          "--partition", "short", "--dry-run"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* want : {"#SBATCH --array=0-3", "#SBATCH --requeue", "#SBATCH --partition=short",
                             "farm task", "farm finish", "--dependency=afterok", "samples 12:16"})
        EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out("farm")));
    r = runCli({"farm", "slurm", kScenes + "/terrell-cube.gltf", "--samples", "0:4", "-o", output, "--tasks", "2"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("--samples: set by the farm"), std::string::npos) << r.err;
    r = runCli({"farm", "slurm", kScenes + "/terrell-cube.gltf", "--spp", "2", "-o", output, "--tasks", "3"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("more tasks than samples"), std::string::npos) << r.err;
    r = runCli({"farm", "status", out("nowhere.exr")});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("nowhere.parts/manifest.json"), std::string::npos) << r.err;
}

// Stars (physics.md 10.4) are added to every camera sample of their pixel: the flight through
// the starfield at β = 0.9, split by sample range and by tile, merges to the single render, and
// one thread gives the bits of two.
TEST(SplitMerge, StarsSplitAndMergeToTheSingleRender) {
    fs::create_directories(kOut);
    const std::vector<std::string> base = {kScenes + "/starfield.gltf", "--width", "40", "--height", "22",
                                           "--spp", "16", "--spectral", "400:700:100"};
    auto run = [&](const std::string& name, const std::vector<std::string>& extra) {
        return renderTo(base, extra, name);
    };
    const ExrImage two = readExr(run("stars-2.exr", {"--threads", "2"}));
    const ExrImage one = readExr(run("stars-1.exr", {"--threads", "1"}));
    ASSERT_EQ(two.channels.size(), one.channels.size());
    for (size_t c = 0; c < two.channels.size(); ++c)
        EXPECT_EQ(two.channels[c].pixels, one.channels[c].pixels) << two.channels[c].name;
    int lit = 0;
    for (const ExrChannel& c : two.channels)
        if (c.name == "G")
            for (float v : c.pixels) lit += v > 0;
    EXPECT_GT(lit, 100);  // the stars show, in most of the 880 pixels
    for (const Split& split : std::vector<Split>{
             {"stars, two sample ranges", {{"--samples", "8:16"}, {"--samples", "0:8"}}},
             {"stars, two tiles", {{"--crop", "20,0,40,22"}, {"--crop", "0,0,20,22"}}}}) {
        std::vector<std::string> mergeArgs = {"merge", out("stars-merged.exr")};
        for (size_t p = 0; p < split.parts.size(); ++p) {
            std::vector<std::string> extra = split.parts[p];
            extra.insert(extra.end(), {"--threads", "1"});
            mergeArgs.push_back(run("stars-part" + std::to_string(p) + ".exr", extra));
        }
        RunResult r = runCli(mergeArgs);
        ASSERT_EQ(r.exitCode, 0) << split.name << ": " << r.err;
        expectSameImage(two, readExr(out("stars-merged.exr")), split.name);
    }
}
