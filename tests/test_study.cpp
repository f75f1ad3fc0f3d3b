// terrell study, run as a user would, at sizes that take seconds: each study writes its CSV
// with the columns apps/study_plot.py reads, reuses its cached reference, draws its chart when
// matplotlib is there, and refuses bad options with one line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

using namespace terrell::test;
namespace fs = std::filesystem;

namespace {

const std::string kSource = std::string(TERRELL_TEST_DATA) + "/../..";
const std::string kOut = std::string(TERRELL_TEST_OUT) + "/study";

std::vector<std::string> lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

// The cells of a CSV line (no quoted cells).
std::vector<std::string> cells(const std::string& line) {
    std::stringstream ss(line);
    std::vector<std::string> out;
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    return out;
}

bool matplotlibAvailable() {
    return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

RunResult study(std::vector<std::string> args) {
    args.insert(args.begin(), "study");
    return runCli(args, 300);
}

}  // namespace

TEST(Study, SpeedAccuracyWritesItsTableAndReusesItsReference) {
    const std::string dir = kOut + "/speed-accuracy";
    fs::remove_all(dir);
    std::vector<std::string> args = {"speed-accuracy", kSource + "/data/scenes/terrell-cube.gltf",
                                     "-o", dir, "--width", "16", "--spp", "1,4", "--wavelengths", "1,4",
                                     "--slice-factors", "1", "--reference-spp", "16"};
    if (!matplotlibAvailable()) args.push_back("--no-chart");
    RunResult r = study(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\n" << r.err;
    EXPECT_NE(r.err.find("rendering the reference"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("exact light cone against snapshot fusion"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fastest exact render with mean ΔE2000 < 1"), std::string::npos) << r.out;
    std::vector<std::string> csv = lines(dir + "/results.csv");
    ASSERT_GT(csv.size(), 1u);
    EXPECT_EQ(csv[0], "series,geometry,doppler,slice_dt,epsilon,spp,wavelengths,seconds,de2000_mean,"
                      "de2000_p95,spectral_relerr,rgb_relmse,holes,smear,pareto,de2000_estimated");
    // Every render of more than one sample carries its own error estimate (docs/physics.md 12).
    for (size_t i = 1; i < csv.size(); ++i) {
        // (A series name may hold a quoted comma: count from the end.)
        const std::vector<std::string> row = cells(csv[i]);
        ASSERT_GE(row.size(), 16u) << csv[i];
        if (row[row.size() - 11] != "1") {
            EXPECT_GT(std::stod(row.back()), 0.0) << csv[i];
        }
    }
    // exact at 2 spp counts x 2 wavelength counts, then 8 ablation series (snapshot at one δ with
    // ε = δ/2, δ/8 and 2δ; contracted; galilean; paper and no Doppler; sfarti2009) at the coarse
    // budgets (the powers of four among 1, 4: both): 4 + 8 * 2.
    EXPECT_EQ(csv.size(), 1u + 4 + 8 * 2);
    EXPECT_TRUE(fs::exists(dir + "/reference.exr"));
    if (matplotlibAvailable()) {
        EXPECT_TRUE(fs::exists(dir + "/chart.png"));
        EXPECT_TRUE(fs::exists(dir + "/chart.svg"));
    }
    // The second run finds its reference in the folder.
    args.push_back("--no-chart");
    RunResult again = study(args);
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_EQ(again.err.find("rendering the reference"), std::string::npos) << again.err;
}

TEST(Study, StabilityProbesEveryFailureMode) {
    const std::string dir = kOut + "/stability";
    fs::remove_all(dir);
    std::vector<std::string> args = {"stability", kSource + "/data/scenes/terrell-cube.gltf", "-o", dir,
                                     "--width", "12", "--spp", "1", "--no-chart"};
    RunResult r = study(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\n" << r.err;
    std::vector<std::string> csv = lines(dir + "/results.csv");
    ASSERT_GT(csv.size(), 1u);
    EXPECT_EQ(csv[0], "probe,parameter,value,seconds,nonfinite,holes,smear,outside_share,energy_ratio,"
                      "de2000_mean");
    std::string all;
    for (const auto& l : csv) all += l + "\n";
    for (const char* probe : {"\nspeed,", "\nwindow,", "\noffset,", "\ngrazing,", "\nin-plane mirror,",
                              "\nshift,"})
        EXPECT_NE(all.find(probe), std::string::npos) << probe;
    // The in-plane mirror reflects unshifted at every incidence: energy ratio 1.
    for (const auto& l : csv)
        if (l.rfind("in-plane mirror,", 0) == 0) {
            const std::vector<std::string> c = cells(l);
            ASSERT_EQ(c.size(), 10u);
            // The spectra are float (physics.md, "Precision"): 1e-6, not 1e-9.
            EXPECT_NEAR(std::stod(c[8]), 1.0, 1e-6) << l;
        }
}

TEST(Study, SweepFollowsOneBodyUnderBothModels) {
    const std::string dir = kOut + "/sweep";
    fs::remove_all(dir);
    std::vector<std::string> args = {"sweep", kSource + "/data/scenes/terrell-cube.gltf", "-o", dir,
                                     "--node", "MovingCube", "--beta", "0:0.6:3", "--width", "24",
                                     "--spp", "4"};
    if (!matplotlibAvailable()) args.push_back("--no-chart");
    RunResult r = study(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\n" << r.err;
    std::vector<std::string> csv = lines(dir + "/results.csv");
    ASSERT_EQ(csv.size(), 1u + 2 * 3);
    EXPECT_EQ(csv[0], "model,beta,x,y,Y,doppler,frame,centroid_x,centroid_y,x_se,y_se,Y_se");
    // The region's colour with its standard errors: small, positive, at 4 spp.
    for (size_t i = 1; i < csv.size(); ++i) {
        const std::vector<std::string> row = cells(csv[i]);
        ASSERT_EQ(row.size(), 12u) << csv[i];
        for (int k : {9, 10, 11}) EXPECT_GT(std::stod(row[size_t(k)]), 0.0) << csv[i];
        EXPECT_LT(std::stod(row[9]), 0.05) << csv[i];
    }
    EXPECT_EQ(csv[1].rfind("lorentz,0,", 0), 0u) << csv[1];
    EXPECT_EQ(csv[4].rfind("sfarti2009,0,", 0), 0u) << csv[4];
    EXPECT_TRUE(fs::exists(dir + "/frames/lorentz-002.png"));
    if (matplotlibAvailable()) {
        EXPECT_TRUE(fs::exists(dir + "/chart-contact.png"));
    }
}

TEST(Study, SweepFliesTheCameraThroughTheSceneAtRest) {
    // --node naming the camera's node: the camera flies along its view through arch-flight's
    // arches at rest, under the exact model alone. At rest every surface has D = 1; flying
    // forward the image is blue-shifted and brighter.
    const std::string dir = kOut + "/sweep-camera";
    fs::remove_all(dir);
    std::vector<std::string> args = {"sweep", kSource + "/data/scenes/arch-flight.gltf", "-o", dir,
                                     "--node", "Camera", "--beta", "0:0.6:3", "--width", "24",
                                     "--spp", "4", "--no-chart"};
    RunResult r = study(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\n" << r.err;
    for (const char* said : {"the camera 'Camera'", "sfarti2009 skipped", "the brightest body, 'World'"})
        EXPECT_NE(r.out.find(said), std::string::npos) << said << "\n" << r.out;
    std::vector<std::string> csv = lines(dir + "/results.csv");
    ASSERT_EQ(csv.size(), 1u + 3);
    EXPECT_EQ(csv[0], "model,beta,x,y,Y,doppler,frame,centroid_x,centroid_y,x_se,y_se,Y_se");
    std::vector<std::vector<std::string>> row;
    for (size_t i = 1; i < csv.size(); ++i) {
        row.push_back(cells(csv[i]));
        ASSERT_EQ(row.back().size(), 12u) << csv[i];
        EXPECT_EQ(row.back()[0], "lorentz") << csv[i];
    }
    EXPECT_EQ(row[0][1], "0");
    EXPECT_EQ(row[0][5], "1") << csv[1];  // every surface at rest: D = 1 exactly
    for (size_t k = 1; k < row.size(); ++k) {
        EXPECT_GT(std::stod(row[k][5]), std::stod(row[k - 1][5]) + 0.1) << csv[k + 1];  // D
        EXPECT_GT(std::stod(row[k][4]), std::stod(row[k - 1][4])) << csv[k + 1];        // Y
        EXPECT_LT(std::stod(row[k][2]), std::stod(row[k - 1][2])) << csv[k + 1];        // x: bluer
    }
    EXPECT_TRUE(fs::exists(dir + "/frames/lorentz-002.png"));
    EXPECT_FALSE(fs::exists(dir + "/frames/sfarti2009-000.png"));
}

TEST(Study, BadInvocationsAreOneLineErrors) {
    const std::string cube = kSource + "/data/scenes/terrell-cube.gltf";
    struct Bad {
        std::vector<std::string> args;
        std::string part;
    };
    for (const Bad& b : {Bad{{"mystery", cube}, "mystery"},
                         Bad{{"sweep", cube, "--beta", "0:0.5:3"}, "--node"},
                         Bad{{"sweep", cube, "--node", "MovingCube", "--beta", "0:1.2:3"}, "--beta"},
                         Bad{{"sweep", cube, "--node", "Nobody", "--beta", "0:0.5:3"}, "Nobody"},
                         Bad{{"sweep", cube, "--node", "Camera", "--beta", "0:0.5:3", "--model", "sfarti2009"},
                             "a moving camera needs the exact model"},
                         Bad{{"speed-accuracy", cube, "--spp", "0"}, "--spp"},
                         Bad{{"stability", cube, "--frobnicate"}, "--frobnicate"}}) {
        RunResult r = study(b.args);
        EXPECT_EQ(r.exitCode, 1) << describe(b.args) << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(b.part), std::string::npos) << r.err;
    }
}
