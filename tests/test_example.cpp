// The README's minimal scene (examples/minimal_scene.py) is the file in the repository, and it
// works as the README says: the sphere it sends past the camera at 0.5 c is seen at the centre
// of the image, where seen_at() placed it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.h"
#include "io/exr_reader.h"

using namespace terrell;
using namespace terrell::test;
namespace fs = std::filesystem;

namespace {
const std::string kSource = std::string(TERRELL_TEST_DATA) + "/../..";

std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

TEST(Example, ReadmeShowsTheScriptInTheRepository) {
    const std::string readme = read(kSource + "/README.md"), script = read(kSource + "/examples/minimal_scene.py");
    ASSERT_FALSE(script.empty());
    const std::string marker = "```python\n# A sphere passing the camera";
    size_t start = readme.find(marker);
    ASSERT_NE(start, std::string::npos) << "README.md has no block starting with the script's first line";
    start += std::string("```python\n").size();
    size_t end = readme.find("```", start);
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(readme.substr(start, end - start), script);
}

TEST(Example, MinimalSceneShowsTheSphereWhereSeenAtPutIt) {
    const std::string dir = std::string(TERRELL_TEST_OUT) + "/example";
    fs::create_directories(dir);
    const std::string gltf = dir + "/minimal.gltf", exr = dir + "/minimal.exr";
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    std::string command = "cd '" + kSource + "' && " + python + " examples/minimal_scene.py '" + gltf + "'";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::vector<std::string> args = {"render", gltf, "-o", exr, "--width", "64", "--spp", "4",
                                     "--aov", "object", "-q"};
    RunResult r = runCli(args);
    ASSERT_EQ(r.exitCode, 0) << describe(args) << "\n" << r.err;
    ExrImage img = readExr(exr);
    const std::vector<float>* object = nullptr;
    for (const auto& c : img.channels)
        if (c.name == "object.id") object = &c.pixels;
    ASSERT_NE(object, nullptr);
    // The ball is node 0; the centroid of its pixels is the image centre (the camera looks at
    // where the ball is seen), within a pixel.
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if ((*object)[size_t(y) * img.width + x] == 0.0f) {
                sx += x + 0.5;
                sy += y + 0.5;
                ++n;
            }
    ASSERT_GT(n, 50);
    EXPECT_NEAR(sx / n, img.width / 2.0, 1.0);
    EXPECT_NEAR(sy / n, img.height / 2.0, 1.0);
}
