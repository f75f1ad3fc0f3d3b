// io/gltf_loader: every malformed file ends in one InputError naming file, key and value;
// good files land in SceneDesc with world transforms, inherited velocities, materials,
// lights, cameras and warnings. Test data: data/scenes/make_scenes.py writes tests/data/.
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/gltf_loader.h"
#include "util/error.h"

namespace terrell {
namespace {

std::string dataFile(const std::string& rel) { return std::string(TERRELL_TEST_DATA) + "/" + rel; }

std::string loadError(const std::string& path, const LoadOptions& options = {}) {
    try {
        loadGltf(path, options);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

const MeshDesc& meshOf(const SceneDesc& s, const std::string& node) {
    for (const auto& m : s.meshes)
        if (m.nodeName == node) return m;
    throw std::runtime_error("no mesh for node " + node);
}

const MaterialDesc& materialOf(const SceneDesc& s, const std::string& name) {
    for (const auto& m : s.materials)
        if (m.name == name) return m;
    throw std::runtime_error("no material " + name);
}

bool hasWarning(const SceneDesc& s, const std::string& part) {
    for (const auto& w : s.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

void expectVec(const Vec3& v, double x, double y, double z, double tol = 1e-6) {
    EXPECT_NEAR(v.x, x, tol);
    EXPECT_NEAR(v.y, y, tol);
    EXPECT_NEAR(v.z, z, tol);
}

Vec3 vertex(const std::vector<float>& a, size_t i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }

// rgb spectra need the generated rgb2spec table; skip those checks when it is not built.
bool rgbAvailable() {
    try {
        Spectrum::rgbReflectance(0.5, 0.5, 0.5)(550.0);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

// ---------------------------------------------------------------------------------------
// Bad files

struct BadCase {
    const char* file;              // under tests/data/bad/
    std::vector<std::string> parts;  // each must appear in the message
};

class BadFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadFile, ThrowsOneLineInputErrorNamingFileKeyAndValue) {
    const BadCase& c = GetParam();
    const std::string path = dataFile(std::string("bad/") + c.file);
    std::string message;
    try {
        loadGltf(path);
        FAIL() << c.file << ": loaded without error";
    } catch (const InputError& e) {
        message = e.what();
    } catch (const std::exception& e) {
        FAIL() << c.file << ": threw a non-InputError: " << e.what();
    }
    EXPECT_NE(message.find(c.file), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    for (const auto& part : c.parts)
        EXPECT_NE(message.find(part), std::string::npos)
            << "expected \"" << part << "\" in: " << message;
}

const BadCase kBadCases[] = {
    {"missing_buffer.gltf", {"buffers[0]", "missing.bin", "not found"}},
    {"external_buffer.gltf", {"\"../x.bin\"", "--allow-external-files"}},
    {"absolute_buffer.gltf", {"\"/etc/hostname\"", "--allow-external-files"}},
    {"network_buffer.gltf", {"https://example.com/x.bin", "--allow-external-files"}},
    {"accessor_past_end.gltf", {"accessors[0]", "count 1000", "bufferViews[0]"}},
    {"bufferview_past_end.gltf", {"bufferViews[0]", "byteLength 4096", "buffers[0]"}},
    {"index_out_of_range.gltf", {"accessors[3]", "index 7", "out of range"}},
    {"nan_position.gltf", {"accessors[0]", "element 1", "nan"}},
    {"beta_one.gltf", {"nodes[0](Car).extras.velocity", "[1,0,0]", "|beta| must be < 1"}},
    {"beta_large.gltf", {"nodes[0](Car).extras.velocity", "[0.6,0.6,0.6]", "|beta| must be < 1"}},
    {"velocity_short.gltf", {"nodes[0](Car).extras.velocity", "[0.1,0.2]", "[bx, by, bz]"}},
    {"velocity_nan_string.gltf", {"nodes[0](Car).extras.velocity", "[\"NaN\",0,0]", "numbers"}},
    // nlohmann/json refuses 1e999 while parsing: no JSON path, but the value is named.
    {"velocity_inf.gltf", {"1e999", "number overflow"}},
    {"unknown_bsdf.gltf", {"materials[0](Paint).extras.terrell.bsdf", "\"plastic\"", "unknown bsdf"}},
    {"negative_temperature.gltf",
     {"materials[0](Paint).extras.terrell.emission.blackbody", "-100", "> 0"}},
    {"bad_rgb.gltf", {"materials[0](Paint).extras.terrell.reflectance.rgb", "[0.5,-0.2,0.1]", ">= 0"}},
    {"rgb_short.gltf", {"materials[0](Paint).extras.terrell.reflectance.rgb", "[0.5,0.2]", "[r, g, b]"}},
    {"table_descending.gltf",
     {"materials[0](Paint).extras.terrell.reflectance.table[1]", "[400,0.2]", "ascending"}},
    {"spectrum_file_outside.gltf",
     {"materials[0](Paint).extras.terrell.reflectance.file", "\"../secret.csv\"",
      "--allow-external-files"}},
    {"light_on_moving_node.gltf",
     {"nodes[1](Headlight).extensions.KHR_lights_punctual", "[0.5,0,0]", "emissive mesh"}},
    // Checked as numbers before tinygltf's int conversion (which truncates 0.5 to light 0 and
    // is undefined for 1e300).
    {"light_index_huge.gltf",
     {"nodes[1](Headlight).extensions.KHR_lights_punctual.light", "1e+300", "no such light"}},
    {"light_index_fraction.gltf",
     {"nodes[1](Headlight).extensions.KHR_lights_punctual.light", "0.5", "no such light"}},
    {"unknown_camera.gltf", {"scenes[0](Scene).extras.terrell.camera", "\"Nope\"", "no camera"}},
    {"missing_image.gltf", {"images[0](nothere.png)", "\"nothere.png\"", "missing or unreadable"}},
    {"deep_nesting.gltf", {"nested deeper than"}},
    {"truncated.glb", {"GLB"}},
    {"not_gltf.gltf", {"not a glTF file"}},
    {"empty.gltf", {"empty file"}},
};

std::string caseName(const ::testing::TestParamInfo<BadCase>& info) {
    std::string n = info.param.file;
    for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return n;
}

INSTANTIATE_TEST_SUITE_P(Loader, BadFile, ::testing::ValuesIn(kBadCases), caseName);

TEST(Loader, MissingFileIsAnInputError) {
    std::string m = loadError(dataFile("bad/does_not_exist.gltf"));
    EXPECT_NE(m.find("does_not_exist.gltf"), std::string::npos) << m;
}

TEST(Loader, VelocityOverrideNamingNoNodeIsAnError) {
    LoadOptions o;
    o.velocityOverrides["Nobody"] = Vec3(0.1, 0, 0);
    std::string m = loadError(dataFile("loader_hierarchy.gltf"), o);
    EXPECT_NE(m.find("loader_hierarchy.gltf"), std::string::npos) << m;
    EXPECT_NE(m.find("--velocity Nobody"), std::string::npos) << m;
    EXPECT_NE(m.find("no node"), std::string::npos) << m;
}

TEST(Loader, VelocityOverrideMustBeSlowerThanLight) {
    LoadOptions o;
    o.velocityOverrides["Car"] = Vec3(0, 1.0, 0);
    std::string m = loadError(dataFile("loader_hierarchy.gltf"), o);
    EXPECT_NE(m.find("--velocity Car"), std::string::npos) << m;
    EXPECT_NE(m.find("|beta| must be < 1"), std::string::npos) << m;
}

TEST(Loader, AllowExternalFilesLiftsTheRefusal) {
    LoadOptions o;
    o.allowExternalFiles = true;
    std::string m = loadError(dataFile("bad/external_buffer.gltf"), o);
    EXPECT_EQ(m.find("--allow-external-files"), std::string::npos) << m;
    EXPECT_NE(m.find("x.bin"), std::string::npos) << m;  // now simply not found
}

// The content hash covers the bytes a scene is made of, not where they lie: a copy of a scene
// folder hashes the same; one changed byte in an external buffer changes it.
TEST(Loader, ContentHashFollowsTheBytesNotThePath) {
    namespace fs = std::filesystem;
    auto write = [](const fs::path& dir, unsigned char last) {
        fs::create_directories(dir);
        std::ofstream(dir / "tri.gltf") << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36,"uri":"tri.bin"}]})";
        float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        unsigned char bytes[36];
        std::memcpy(bytes, v, 36);
        bytes[35] ^= last;
        std::ofstream(dir / "tri.bin", std::ios::binary).write(reinterpret_cast<char*>(bytes), 36);
        return (dir / "tri.gltf").string();
    };
    const fs::path out = fs::path(TERRELL_TEST_OUT) / "content_hash";
    std::string a = loadGltf(write(out / "a", 0)).contentHash;
    std::string b = loadGltf(write(out / "b", 0)).contentHash;
    std::string c = loadGltf(write(out / "c", 1)).contentHash;
    EXPECT_EQ(a.size(), 16u);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

// A scene of single-triangle meshes: `nodes` is the JSON array of nodes (mesh 0 is the
// triangle), `sceneExtras` the scene's extras object.
std::string triangleScene(const std::string& name, const std::string& nodes, const std::string& roots,
                          const std::string& sceneExtras = "{}") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(TERRELL_TEST_OUT) / "anchor";
    fs::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":)" << roots
                        << R"(,"extras":)" << sceneExtras << R"(}],"nodes":)" << nodes
                        << R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
    return path;
}

// extras.anchor is read on the node that sets the velocity and inherited by its children;
// bodies that state none take the scene's extras.terrell.anchor, else t0.
TEST(Loader, AnchorBelongsToTheBodyWithASceneDefault) {
    const std::string nodes =
        R"([{"name":"Body","mesh":0,"translation":[0,0,-5],"children":[1],
             "extras":{"velocity":[0.5,0,0],"anchor":"apparent"}},
            {"name":"Part","mesh":0,"translation":[1,0,0]},
            {"name":"Other","mesh":0,"translation":[0,2,-5],"extras":{"velocity":[0,0.3,0]}},
            {"name":"Still","mesh":0}])";
    SceneDesc a = loadGltf(triangleScene("anchor_t0.gltf", nodes, "[0,2,3]"));
    ASSERT_EQ(a.meshes.size(), 4u);
    EXPECT_EQ(meshOf(a, "Body").anchor, Anchor::Apparent);
    EXPECT_EQ(meshOf(a, "Part").anchor, Anchor::Apparent);
    EXPECT_EQ(meshOf(a, "Other").anchor, Anchor::T0);
    SceneDesc b = loadGltf(triangleScene("anchor_default.gltf", nodes, "[0,2,3]",
                                         R"({"terrell":{"anchor":"apparent"}})"));
    EXPECT_EQ(meshOf(b, "Other").anchor, Anchor::Apparent);
    std::string m = loadError(triangleScene(
        "anchor_bad.gltf", R"([{"name":"Body","mesh":0,"extras":{"velocity":[0.5,0,0],"anchor":"later"}}])",
        "[0]"));
    EXPECT_NE(m.find("nodes[0](Body).extras.anchor"), std::string::npos) << m;
    EXPECT_NE(m.find("\"later\""), std::string::npos) << m;
}

// A scene of triangleScene's with one perspective camera (index 0) for the nodes to use.
std::string cameraScene(const std::string& name, const std::string& nodes, const std::string& roots,
                        const std::string& sceneExtras = "{}") {
    const std::string path = triangleScene(name, nodes, roots, sceneExtras);
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    text.insert(text.rfind('}'), R"(,"cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1}}])");
    std::ofstream(path) << text;
    return path;
}

// A camera's velocity is its node's extras.velocity or its body's (physics.md 10.1). Riding a
// body, its offset from the body's pivot is a rest-frame offset: contracted by 1/γ along β at
// t = 0. "apparent" on a camera: its translation is where it is at the exposure.
TEST(Loader, CameraVelocityFromItsNodeOrTheBodyItRides) {
    const std::string nodes =
        R"([{"name":"Ship","mesh":0,"translation":[0,0,-5],"children":[1],"extras":{"velocity":[0.6,0,0]}},
            {"name":"Cockpit","camera":0,"translation":[2,1,0]},
            {"name":"Chase","camera":0,"translation":[0,2,3],"extras":{"velocity":[0,0,-0.5],"anchor":"apparent"}},
            {"name":"Still","camera":0,"translation":[1,1,1]}])";
    SceneDesc d = loadGltf(cameraScene("camera_velocity.gltf", nodes, "[0,2,3]"));
    ASSERT_EQ(d.cameras.size(), 3u);
    for (const std::string& w : d.warnings) EXPECT_EQ(w.find("camera"), std::string::npos) << w;
    const CameraDesc& cockpit = d.cameras[0];
    EXPECT_EQ(cockpit.name, "Cockpit");
    EXPECT_EQ(cockpit.velocity.x, 0.6);
    // By hand: r = (2, 1, 0) from the pivot (0, 0, −5), γ = 1.25: r∥/γ = 1.6.
    EXPECT_NEAR(cockpit.position.x, 1.6, 1e-12);
    EXPECT_NEAR(cockpit.position.y, 1.0, 1e-12);
    EXPECT_NEAR(cockpit.position.z, -5.0, 1e-12);
    EXPECT_EQ(cockpit.anchor, Anchor::T0);
    CameraDesc chase = d.cameras[1];
    EXPECT_EQ(chase.velocity.z, -0.5);
    EXPECT_EQ(chase.anchor, Anchor::Apparent);
    SceneDesc copy = d;
    resolveApparentAnchors(copy, chase, 4.0);
    EXPECT_EQ(chase.anchor, Anchor::T0);
    EXPECT_NEAR(chase.position.z, 5.0, 1e-12);        // q − β t_c = 3 + 0.5 · 4
    EXPECT_NEAR(chase.positionAt(4.0).z, 3.0, 1e-12);  // where it was authored, at the exposure
    EXPECT_FALSE(d.cameras[2].moving());
    // --camera-velocity makes the camera its own pivot.
    CameraDesc overridden = cockpit;
    setCameraVelocity(overridden, Vec3(0, 0.2, 0));
    EXPECT_EQ(overridden.position.x, 2.0);
    EXPECT_EQ(overridden.velocity.y, 0.2);

    std::string m = loadError(cameraScene(
        "camera_on_apparent_body.gltf",
        R"([{"name":"Ship","mesh":0,"children":[1],"extras":{"velocity":[0.6,0,0],"anchor":"apparent"}},
            {"name":"Cockpit","camera":0,"translation":[2,1,0]}])",
        "[0]"));
    EXPECT_NE(m.find("nodes[1](Cockpit)"), std::string::npos) << m;
    EXPECT_NE(m.find("apparent"), std::string::npos) << m;
}

// A property glTF does not define is a warning naming its JSON path and the property meant,
// not a silent loss: "roughness" for roughnessFactor, "yFov" for yfov.
TEST(Loader, UnknownGltfPropertiesAreWarningsWithTheOneMeant) {
    namespace fs = std::filesystem;
    const std::string path = triangleScene("typos.gltf", R"([{"name":"Body","mesh":0,"translate":[0,0,1]}])", "[0]");
    // Add a material with a typo by rewriting the file's JSON text.
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    text.insert(text.rfind('}'), R"(,"materials":[{"name":"Paint","pbrMetallicRoughness":{"roughness":0.3}}])");
    std::ofstream(path) << text;
    SceneDesc d = loadGltf(path);
    auto has = [&](const std::string& a, const std::string& b) {
        for (const auto& w : d.warnings)
            if (w.find(a) != std::string::npos && w.find(b) != std::string::npos) return true;
        return false;
    };
    EXPECT_TRUE(has("materials[0](Paint).pbrMetallicRoughness.roughness", "\"roughnessFactor\""));
    EXPECT_TRUE(has("nodes[0](Body).translate", "\"translation\""));
    for (const auto& w : d.warnings) EXPECT_EQ(w.find("extras"), std::string::npos) << w;
}

// Numbers are checked as the numbers written: tinygltf's Value tree cuts an integer-valued
// number to a 32-bit int, so 4294967296 (2^32) would be read as 0 — a velocity of c at rest,
// light 4294967296 as light 0 — and pass every check.
TEST(Loader, IntegerValuedNumbersAreNotTruncated) {
    std::string m = loadError(triangleScene(
        "velocity_2_32.gltf", R"([{"name":"Car","mesh":0,"extras":{"velocity":[4294967296,0,0]}}])", "[0]"));
    EXPECT_NE(m.find("nodes[0](Car).extras.velocity"), std::string::npos) << m;
    EXPECT_NE(m.find("[4294967296,0,0]"), std::string::npos) << m;
    EXPECT_NE(m.find("|beta| must be < 1"), std::string::npos) << m;

    m = loadError(triangleScene(
        "scale_minus_2_32.gltf", R"([{"name":"Car","mesh":0}])", "[0]",
        R"({"terrell":{"environment":{"rgb":[0.2,0.2,0.2],"scale":-4294967295}}})"));
    EXPECT_NE(m.find("scenes[0].extras.terrell.environment.scale"), std::string::npos) << m;
    EXPECT_NE(m.find("-4294967295"), std::string::npos) << m;
}

// triangleScene's file with `from` replaced by `to` in its JSON text (once, where it must be).
std::string rewritten(const std::string& path, const std::string& from, const std::string& to) {
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error(path + ": no " + from);
    text.replace(at, from.size(), to);
    std::ofstream(path) << text;
    return path;
}

// glTF's own integer properties are checked as the numbers written, before tinygltf casts
// them: it cuts "mesh": 4294967296 to mesh 0, drops 1.5 and 1e30 (the node has no mesh, the
// children list goes) and reads a negative count as none. Each is one line naming file, path
// (with the item's name, even when the JSON gives it last) and the value as written.
TEST(Loader, GltfIntegerPropertiesAreCheckedAsWritten) {
    auto expectError = [](const std::string& path, const std::string& where, const std::string& what) {
        EXPECT_EQ(loadError(path), path + ": " + where + ": " + what);
    };
    const std::string index = "must be an integer index from 0 to 2147483647";
    expectError(triangleScene("mesh_2_32.gltf", R"([{"mesh":4294967296,"name":"Ship"}])", "[0]"),
                "nodes[0](Ship).mesh", "4294967296: " + index);
    expectError(triangleScene("mesh_fraction.gltf", R"([{"mesh":1.5,"name":"Ship"}])", "[0]"),
                "nodes[0](Ship).mesh", "1.5: " + index);
    expectError(triangleScene("children_huge.gltf",
                              R"([{"name":"Ship","mesh":0,"children":[1,1e30]},{"name":"Hull","mesh":0}])", "[0]"),
                "nodes[0](Ship).children[1]", "1e30: " + index);
    expectError(rewritten(triangleScene("count_negative.gltf", R"([{"name":"Ship","mesh":0}])", "[0]"),
                          R"("count":3)", R"("count":-1)"),
                "accessors[0].count", "-1: must be an integer from 0 to 9007199254740991");
    // 1.0 is an integer, but not to tinygltf, which reads only what is written as one.
    expectError(triangleScene("mesh_1_0.gltf", R"([{"name":"Ship","mesh":0.0}])", "[0]"),
                "nodes[0](Ship).mesh",
                "0.0: " + index + ", written without a fraction or exponent (tinygltf reads no other)");
    expectError(triangleScene("mesh_string.gltf", R"([{"name":"Ship","mesh":"0"}])", "[0]"),
                "nodes[0](Ship).mesh", "\"0\": " + index);
    expectError(rewritten(triangleScene("attribute_huge.gltf", R"([{"name":"Ship","mesh":0}])", "[0]"),
                          R"("POSITION":0)", R"("POSITION":2147483648)"),
                "meshes[0].primitives[0].attributes.POSITION", "2147483648: " + index);
    // The largest of each still loads as far as its own checks: an index past the end is the
    // loader's "out of range", not a cast's wrap-around.
    std::string m = loadError(triangleScene("mesh_max.gltf", R"([{"name":"Ship","mesh":2147483647}])", "[0]"));
    EXPECT_NE(m.find("nodes[0](Ship).mesh: 2147483647: no such mesh"), std::string::npos) << m;
    // A malformed file is tinygltf's parse error, whatever bad number precedes the fault: one
    // in the objects read, one in text skipped (a string's escape), one after the end.
    for (const auto& [name, from, to] : std::vector<std::array<std::string, 3>>{
             {"malformed_key.gltf", R"("meshes":)", R"("meshes"::)"},
             {"malformed_escape.gltf", R"("uri":"data:)", R"("uri":"\xdata:)"},
             {"malformed_end.gltf", R"("}]})", R"("}]} x)"}}) {
        m = loadError(rewritten(triangleScene(name, R"([{"name":"Ship","mesh":4294967296}])", "[0]"), from, to));
        EXPECT_NE(m.find("invalid glTF: JSON:"), std::string::npos) << m;
        EXPECT_EQ(m.find("must be an integer"), std::string::npos) << m;
    }
}

// The warnings of an array item carry its name wherever the JSON writes it, nested ones too, in
// the order they always came (keys sorted, depth first).
TEST(Loader, UnknownPropertyWarningsNameTheItemWrittenAfterThem) {
    const std::string path = rewritten(
        triangleScene("typos_name_last.gltf", R"([{"translate":[0,0,1],"mesh":0,"Scale":[1,1,1],"name":"Body"}])", "[0]"),
        R"("buffers":)",
        R"("materials":[{"pbrMetallicRoughness":{"roughness":0.3},"name":"Paint"}],"buffers":)");
    SceneDesc d = loadGltf(path);
    std::vector<std::string> unknown;
    for (const auto& w : d.warnings)
        if (w.find("unknown glTF property") != std::string::npos) unknown.push_back(w);
    const std::vector<std::string> expected = {
        path + ": materials[0](Paint).pbrMetallicRoughness.roughness: unknown glTF property, ignored "
               "(did you mean \"roughnessFactor\"?)",
        path + ": nodes[0](Body).Scale: unknown glTF property, ignored (did you mean \"scale\"?)",
        path + ": nodes[0](Body).translate: unknown glTF property, ignored (did you mean \"translation\"?)",
    };
    EXPECT_EQ(unknown, expected);
}

// A name or key may hold a line break (JSON allows "\n" in both): the error and the warning
// that quote them are still one line each.
TEST(Loader, NamesAndKeysWithLineBreaksStillMakeOneLineMessages) {
    const std::string m = loadError(triangleScene(
        "line_break_name.gltf", R"([{"name":"Fast\nCar","mesh":0,"extras":{"velocity":[2,0,0]}}])", "[0]"));
    EXPECT_NE(m.find("Fast Car"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    const SceneDesc d = loadGltf(triangleScene(
        "line_break_key.gltf", R"([{"name":"Car","mesh":0,"extras":{"velo\ncity":[0.2,0,0]}}])", "[0]"));
    bool warned = false;
    for (const std::string& w : d.warnings) {
        EXPECT_EQ(w.find('\n'), std::string::npos) << w;
        warned = warned || w.find("velo city") != std::string::npos;
    }
    EXPECT_TRUE(warned);
}

// An authored null or empty array where a value is expected is an error naming its key, not
// a value left out (tinygltf's Value tree drops both).
TEST(Loader, NullOrEmptyExtrasValuesAreErrors) {
    std::string m = loadError(triangleScene(
        "velocity_null.gltf", R"([{"name":"Car","mesh":0,"extras":{"velocity":null}}])", "[0]"));
    EXPECT_NE(m.find("nodes[0](Car).extras.velocity: null"), std::string::npos) << m;
    m = loadError(triangleScene(
        "velocity_empty.gltf", R"([{"name":"Car","mesh":0,"extras":{"velocity":[]}}])", "[0]"));
    EXPECT_NE(m.find("nodes[0](Car).extras.velocity: []"), std::string::npos) << m;
    m = loadError(triangleScene("environment_null.gltf", R"([{"name":"Car","mesh":0}])", "[0]",
                                R"({"terrell":{"environment":null}})"));
    EXPECT_NE(m.find("scenes[0].extras.terrell.environment: null"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

// Blender's spots: blend 0 writes innerConeAngle = outerConeAngle (glTF wants inner < outer), a
// 180° spot writes outerConeAngle = π/2 rounded up to float32. Both are read as meant — a hard
// edge (with a warning), the π/2 limit — while an inner cone wider than the outer stays an error.
TEST(Loader, BlenderSpotsWithinFloatRoundingOfTheLimits) {
    auto withSpot = [&](const std::string& name, const std::string& spot) {
        const std::string path = triangleScene(
            name, R"([{"name":"Tri","mesh":0},{"name":"Lamp","extensions":{"KHR_lights_punctual":{"light":0}}}])",
            "[0,1]");
        std::ifstream in(path);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        in.close();
        text.insert(text.rfind('}'), R"(,"extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":
            {"lights":[{"type":"spot","intensity":10,"spot":)" + spot + "}]}}");
        std::ofstream(path) << text;
        return path;
    };
    SceneDesc hard = loadGltf(withSpot("spot_hard.gltf", R"({"innerConeAngle":0.3926991,"outerConeAngle":0.3926991})"));
    ASSERT_EQ(hard.lights.size(), 1u);
    EXPECT_EQ(hard.lights[0].innerConeAngle, hard.lights[0].outerConeAngle);
    EXPECT_TRUE(hasWarning(hard, "a hard-edged cone"));
    SceneDesc wide = loadGltf(withSpot("spot_wide.gltf", R"({"innerConeAngle":0,"outerConeAngle":1.57079637})"));
    EXPECT_EQ(wide.lights[0].outerConeAngle, kPi / 2);
    EXPECT_NE(loadError(withSpot("spot_bad.gltf", R"({"innerConeAngle":0.5,"outerConeAngle":0.4})")).find(
                  "innerConeAngle: 0.5: must be in [0, outerConeAngle)"),
              std::string::npos);
    EXPECT_NE(loadError(withSpot("spot_over.gltf", R"({"outerConeAngle":1.6})")).find("must be in (0, pi/2]"),
              std::string::npos);
}

// A velocity put in the material-style extras.terrell of a node is not lost without a word:
// the warning says where it goes.
TEST(Loader, VelocityUnderExtrasTerrellSaysWhereItGoes) {
    SceneDesc d = loadGltf(triangleScene(
        "velocity_misplaced.gltf", R"([{"name":"Car","mesh":0,"extras":{"terrell":{"velocity":[0.5,0,0]}}}])", "[0]"));
    EXPECT_EQ(d.meshes[0].velocity.x, 0.0);
    bool said = false;
    for (const auto& w : d.warnings)
        said = said || (w.find("nodes[0](Car).extras.terrell.velocity") != std::string::npos &&
                        w.find("extras.velocity") != std::string::npos);
    EXPECT_TRUE(said);
}

// Resolving an apparent anchor solves p0 = q − β (t_c − |q − c|) and moves the whole body,
// its parts with it; bodies anchored at t = 0 and bodies at rest stay where they are.
TEST(Loader, ApparentAnchorsMoveTheBodyToItsPivotAtTimeZero) {
    const std::string nodes =
        R"([{"name":"Body","mesh":0,"translation":[0,0,-8],"children":[1],
             "extras":{"velocity":[0.6,0,0],"anchor":"apparent"}},
            {"name":"Part","mesh":0,"translation":[1,0,0]},
            {"name":"Other","mesh":0,"translation":[0,2,-5],"extras":{"velocity":[0,0.3,0]}}])";
    SceneDesc d = loadGltf(triangleScene("anchor_resolve.gltf", nodes, "[0,2]"));
    CameraDesc camera;  // at rest at the origin
    resolveApparentAnchors(d, camera, 0.0);
    // By hand: q = (0, 0, −8), |q| = 8, t_c = 0: p0 = q + 0.6 · 8 x̂ = (4.8, 0, −8).
    const MeshDesc& body = meshOf(d, "Body");
    EXPECT_NEAR(body.pivot.x, 4.8, 1e-9);
    EXPECT_NEAR(body.pivot.z, -8, 1e-9);
    EXPECT_NEAR(body.positions[0], 4.8, 1e-5);       // the triangle's first vertex, at the node
    EXPECT_NEAR(meshOf(d, "Part").positions[0], 5.8, 1e-5);
    EXPECT_EQ(meshOf(d, "Part").pivot.x, body.pivot.x);
    EXPECT_EQ(meshOf(d, "Other").pivot.y, 2.0);
    EXPECT_EQ(body.anchor, Anchor::T0);
}

// ---------------------------------------------------------------------------------------
// Good files

class Hierarchy : public ::testing::Test {
protected:
    void SetUp() override { scene = loadGltf(dataFile("loader_hierarchy.gltf")); }
    SceneDesc scene;
};

TEST_F(Hierarchy, VelocityIsInheritedByChildrenThatSetNone) {
    ASSERT_EQ(scene.meshes.size(), 6u);
    expectVec(meshOf(scene, "Car").velocity, 0.5, 0, 0);
    expectVec(meshOf(scene, "Wheel").velocity, 0.5, 0, 0);    // inherits from Car
    expectVec(meshOf(scene, "Flag").velocity, 0, 0.3, 0);     // its own
    expectVec(meshOf(scene, "Pennant").velocity, 0, 0.3, 0);  // inherits from Flag
    expectVec(meshOf(scene, "Static").velocity, 0, 0, 0);
    // A body's pivot is the node that sets its velocity: the Wheel (at (1, 3, 3)) belongs to
    // the Car's rigid body and shares the Car's pivot event; the Flag starts a body of its own.
    expectVec(meshOf(scene, "Car").pivot, 1, 2, 3);
    expectVec(meshOf(scene, "Wheel").pivot, 1, 2, 3);
    expectVec(meshOf(scene, "Pennant").pivot, meshOf(scene, "Flag").pivot.x,
              meshOf(scene, "Flag").pivot.y, meshOf(scene, "Flag").pivot.z);
}

TEST_F(Hierarchy, VelocityOverrideSetsTheNodeAndItsInheritingChildren) {
    LoadOptions o;
    o.velocityOverrides["Flag"] = Vec3(0, 0, 0.6);
    o.velocityOverrides["Car"] = Vec3(0.2, 0, 0);
    SceneDesc s = loadGltf(dataFile("loader_hierarchy.gltf"), o);
    expectVec(meshOf(s, "Car").velocity, 0.2, 0, 0);
    expectVec(meshOf(s, "Wheel").velocity, 0.2, 0, 0);
    expectVec(meshOf(s, "Flag").velocity, 0, 0, 0.6);
    expectVec(meshOf(s, "Pennant").velocity, 0, 0, 0.6);
    expectVec(meshOf(s, "Static").velocity, 0, 0, 0);

    LoadOptions only;
    only.velocityOverrides["Car"] = Vec3(0.2, 0, 0);
    SceneDesc t = loadGltf(dataFile("loader_hierarchy.gltf"), only);
    expectVec(meshOf(t, "Wheel").velocity, 0.2, 0, 0);
    expectVec(meshOf(t, "Flag").velocity, 0, 0.3, 0);  // sets its own: keeps it
}

TEST_F(Hierarchy, WorldTransformsApplyToPositionsAndNormals) {
    const double s2 = std::sqrt(0.5);
    // Car: translation (1,2,3).
    const MeshDesc& car = meshOf(scene, "Car");
    expectVec(vertex(car.positions, 1), 2, 2, 3);
    expectVec(vertex(car.normals, 0), s2, 0, s2);
    // Wheel: Car · T(0,1,0) · Rz(90°) · S(2).
    const MeshDesc& wheel = meshOf(scene, "Wheel");
    expectVec(vertex(wheel.positions, 0), 1, 3, 3);
    expectVec(vertex(wheel.positions, 1), 1, 5, 3);
    expectVec(vertex(wheel.positions, 2), -1, 3, 3);
    expectVec(vertex(wheel.normals, 0), 0, s2, s2);
    // Static: matrix diag(2,1,1) + (0,0,-5); normals by the inverse transpose, renormalised.
    const MeshDesc& st = meshOf(scene, "Static");
    expectVec(vertex(st.positions, 1), 2, 0, -5);
    expectVec(vertex(st.normals, 2), 1 / std::sqrt(5.0), 0, 2 / std::sqrt(5.0));
    ASSERT_EQ(st.indices.size(), 3u);
    EXPECT_EQ(st.indices[1], 1u);
    // Mirrored: scale (-1,1,1) flips the winding back to counter-clockwise.
    const MeshDesc& mi = meshOf(scene, "Mirrored");
    expectVec(vertex(mi.positions, 1), -1, 0, 0);
    expectVec(vertex(mi.normals, 0), -s2, 0, s2);
    ASSERT_EQ(mi.indices.size(), 3u);
    EXPECT_EQ(mi.indices[0], 0u);
    EXPECT_EQ(mi.indices[1], 2u);
    EXPECT_EQ(mi.indices[2], 1u);
    EXPECT_EQ(car.uvs.size(), 6u);
    EXPECT_FLOAT_EQ(car.uvs[2], 1.0f);
}

TEST_F(Hierarchy, Cameras) {
    ASSERT_EQ(scene.cameras.size(), 2u);
    EXPECT_EQ(scene.defaultCamera, "Camera");
    const CameraDesc& c = scene.cameras[0];
    EXPECT_EQ(c.name, "Camera");
    EXPECT_TRUE(c.perspective);
    EXPECT_NEAR(c.yfov, 0.7, 1e-12);
    EXPECT_NEAR(c.aspectRatio, 1.5, 1e-12);
    expectVec(c.position, 0, 1, 5);
    expectVec(c.forward, 0, 0, -1);
    expectVec(c.up, 0, 1, 0);
    expectVec(c.right, 1, 0, 0);
    const CameraDesc& o = scene.cameras[1];
    EXPECT_EQ(o.name, "OrthoCam");  // unnamed node: the camera's own name
    EXPECT_FALSE(o.perspective);
    EXPECT_NEAR(o.xmag, 2, 1e-12);
    EXPECT_NEAR(o.ymag, 1, 1e-12);
    expectVec(o.forward, 0, -1, 0);
}

TEST_F(Hierarchy, Lights) {
    ASSERT_EQ(scene.lights.size(), 2u);
    const LightDesc& p = scene.lights[0];
    EXPECT_EQ(p.name, "Lamp");
    EXPECT_EQ(p.kind, LightKind::Point);
    expectVec(p.position, 0, 3, 0);
    EXPECT_NEAR(p.range, 10, 1e-12);
    if (rgbAvailable()) {
        // KHR_lights_punctual: 5 cd of white light, the rgb illuminant (1,1,1) (D65, luminance 1)
        // scaled to 5 / (683 ∫ȳ) W·sr⁻¹·nm⁻¹ of Y; 683 · ∫ȳ = 683 · 106.856917 (the 1 nm sum of the
        // CIE table, worked out apart from the code) = 72983.274 cd per unit Y.
        const double perY = 72983.274;
        EXPECT_NEAR(p.spectrum(550.0), Spectrum::rgbIlluminant(1, 1, 1)(550.0) * 5.0 / perY, 1e-9);
        EXPECT_NEAR(p.spectrum.luminance() * perY, 5.0, 5e-5);
    }
    const LightDesc& s = scene.lights[1];
    EXPECT_EQ(s.name, "Spot");
    EXPECT_EQ(s.kind, LightKind::Spot);
    expectVec(s.position, 2, 3, 0);
    expectVec(s.direction, 0, -1, 0);
    EXPECT_NEAR(s.innerConeAngle, 0.2, 1e-12);
    EXPECT_NEAR(s.outerConeAngle, 0.5, 1e-12);
    EXPECT_NEAR(s.spectrum(600.0), Spectrum::blackbody(3000)(600.0), 1e-12);  // extras replace
}

TEST_F(Hierarchy, MaterialExtrasBecomeTheRightSpectra) {
    const MaterialDesc& paint = materialOf(scene, "Paint");
    EXPECT_EQ(paint.bsdf, BsdfKind::Lambert);
    ASSERT_TRUE(paint.hasSpectralReflectance);
    EXPECT_NEAR(paint.reflectance(400.0), 0.2, 1e-12);
    EXPECT_NEAR(paint.reflectance(550.0), 0.5, 1e-12);
    EXPECT_NEAR(paint.reflectance(700.0), 0.8, 1e-12);
    EXPECT_NEAR(paint.reflectance(300.0), 0.2, 1e-12);  // reflectance holds its edge value

    const MaterialDesc& lamp = materialOf(scene, "Lamp");
    EXPECT_EQ(lamp.bsdf, BsdfKind::Gltf);
    ASSERT_TRUE(lamp.hasSpectralEmission);
    EXPECT_TRUE(lamp.isEmissive());
    EXPECT_NEAR(lamp.emission(500.0), Spectrum::blackbody(5000, 2)(500.0), 1e-12);
    EXPECT_NEAR(lamp.emission(579.5), 2.0, 0.01);  // peak of 5000 K: 2898/5000 µm

    const MaterialDesc& glass = materialOf(scene, "Glass");
    EXPECT_EQ(glass.bsdf, BsdfKind::Glass);
    EXPECT_NEAR(glass.ior(587.6), 1.5168, 2e-3);  // BK7 by default
    EXPECT_FALSE(glass.ior.isConstant());

    const MaterialDesc& mirror = materialOf(scene, "Mirror");
    EXPECT_EQ(mirror.bsdf, BsdfKind::Mirror);
    EXPECT_NEAR(mirror.reflectance(500.0), 0.9, 1e-12);
    EXPECT_NEAR(mirror.ior(500.0), 1.7, 1e-12);

    const MaterialDesc& plain = materialOf(scene, "Plain");
    EXPECT_EQ(plain.bsdf, BsdfKind::Gltf);
    EXPECT_FALSE(plain.hasSpectralReflectance);
    EXPECT_DOUBLE_EQ(plain.baseColor[0], 0.5);
    EXPECT_DOUBLE_EQ(plain.baseColor[1], 0.25);
    EXPECT_DOUBLE_EQ(plain.baseColor[2], 0.125);
    EXPECT_DOUBLE_EQ(plain.metallic, 0.3);
    EXPECT_DOUBLE_EQ(plain.roughness, 0.4);
    EXPECT_DOUBLE_EQ(plain.emissiveFactor[1], 0.5);
    EXPECT_DOUBLE_EQ(plain.emissiveStrength, 3.0);
    EXPECT_NEAR(plain.ior(500.0), 1.4, 1e-12);
    EXPECT_DOUBLE_EQ(plain.transmission, 0.5);
    EXPECT_TRUE(plain.doubleSided);
    EXPECT_TRUE(plain.isEmissive());

    EXPECT_EQ(meshOf(scene, "Car").material, 0);
}

TEST_F(Hierarchy, EnvironmentFromSceneExtras) {
    ASSERT_TRUE(scene.hasEnvironment);
    EXPECT_NEAR(scene.environment(550.0), Spectrum::blackbody(6000, 0.25)(550.0), 1e-12);
}

TEST_F(Hierarchy, UnknownKeysAreWarnings) {
    EXPECT_TRUE(hasWarning(scene, "materials[3](Mirror).extras.terrell.sparkle")) << scene.warnings.size();
    EXPECT_TRUE(hasWarning(scene, "nodes[4](Static).extras.colour"));
    EXPECT_TRUE(hasWarning(scene, "scenes[0](Scene).extras.note"));
    EXPECT_TRUE(hasWarning(scene, "scenes[0](Scene).extras.terrell.bogus"));
    for (const auto& w : scene.warnings)
        EXPECT_NE(w.find("loader_hierarchy.gltf"), std::string::npos) << w;
}

TEST(Loader, GlbIsDetectedByMagicAndMatchesTheGltf) {
    SceneDesc a = loadGltf(dataFile("loader_hierarchy.gltf"));
    SceneDesc b = loadGltf(dataFile("loader_hierarchy.glb"));
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        EXPECT_EQ(a.meshes[i].nodeName, b.meshes[i].nodeName);
        EXPECT_EQ(a.meshes[i].positions, b.meshes[i].positions);
        EXPECT_EQ(a.meshes[i].indices, b.meshes[i].indices);
    }
    // The magic bytes decide, not the extension.
    std::filesystem::create_directories(TERRELL_TEST_OUT);
    const std::string copy = std::string(TERRELL_TEST_OUT) + "/glb_named.gltf";
    std::ifstream in(dataFile("loader_hierarchy.glb"), std::ios::binary);
    std::ofstream(copy, std::ios::binary) << in.rdbuf();
    EXPECT_EQ(loadGltf(copy).meshes.size(), a.meshes.size());
}

TEST(Loader, SparseAccessorWithoutBufferView) {
    SceneDesc s = loadGltf(dataFile("loader_sparse.gltf"));
    ASSERT_EQ(s.meshes.size(), 1u);
    const MeshDesc& m = s.meshes[0];
    expectVec(vertex(m.positions, 0), 0, 0, 0);
    expectVec(vertex(m.positions, 1), 1, 0, 0);
    expectVec(vertex(m.positions, 2), 0, 1, 0);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));  // no indices: 0..n-1
    EXPECT_TRUE(m.normals.empty());
}

TEST(Loader, EmbeddedPngTexture) {
    SceneDesc s = loadGltf(dataFile("loader_texture.gltf"));
    ASSERT_EQ(s.textures.size(), 1u);
    const TextureDesc& t = s.textures[0];
    EXPECT_EQ(t.width, 2);
    EXPECT_EQ(t.height, 2);
    ASSERT_EQ(t.channels, 3);
    ASSERT_EQ(t.texels.size(), 12u);
    EXPECT_FLOAT_EQ(t.texels[0], 1.0f);   // red
    EXPECT_FLOAT_EQ(t.texels[1], 0.0f);
    EXPECT_FLOAT_EQ(t.texels[4], 1.0f);   // green
    EXPECT_FLOAT_EQ(t.texels[8], 1.0f);   // blue
    EXPECT_FALSE(t.wrapRepeatS);          // CLAMP_TO_EDGE
    EXPECT_TRUE(t.mirrorT);               // MIRRORED_REPEAT
    EXPECT_TRUE(t.nearest);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].baseColorTexture.texture, 0);
}

// KHR_texture_transform (Blender writes it for a Mapping node, and may require it): the loader
// keeps the extension's matrix T·R·S, here offset (0.5, 0), rotation π/2, scale (2, 3):
// [c·2, s·3, 0.5; −s·2, c·3, 0] with c = 0, s = 1 — worked out from the spec by hand.
TEST(Loader, TextureTransformIsTheExtensionsMatrix) {
    std::ifstream in(dataFile("loader_texture.gltf"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string ref = "\"baseColorTexture\":{\"index\":0";
    ASSERT_NE(text.find(ref), std::string::npos);
    text.insert(text.find(ref) + ref.size(),
                R"(,"extensions":{"KHR_texture_transform":{"offset":[0.5,0],"rotation":1.5707963267948966,"scale":[2,3]}})");
    text.insert(text.rfind('}'), R"(,"extensionsUsed":["KHR_texture_transform"],"extensionsRequired":["KHR_texture_transform"])");
    const std::string path = std::string(TERRELL_TEST_OUT) + "/texture_transform.gltf";
    std::ofstream(path) << text;
    SceneDesc s = loadGltf(path);
    const double* m = s.materials.at(0).baseColorTexture.uvMatrix;
    const double want[6] = {0, 3, 0.5, -2, 0, 0};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(m[k], want[k], 1e-12) << k;
    for (const auto& w : s.warnings) EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;
    // Its texCoord names a set: a fraction is an error, not set 0.
    std::string fractional = text;
    fractional.insert(fractional.find(R"("scale":[2,3])"), R"("texCoord":0.7,)");
    const std::string bad = std::string(TERRELL_TEST_OUT) + "/texture_transform_texcoord.gltf";
    std::ofstream(bad) << fractional;
    const std::string e = loadError(bad);
    EXPECT_NE(e.find("KHR_texture_transform.texCoord: 0.7: must be a whole number"), std::string::npos) << e;
}

// KHR_materials_specular as Blender writes it (specularColorFactor above 1 is allowed): read,
// no warning; a texture is a warning (the factors alone are used).
TEST(Loader, SpecularExtensionIsRead) {
    std::ifstream in(dataFile("loader_texture.gltf"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string name = "\"name\":\"Textured\"";
    ASSERT_NE(text.find(name), std::string::npos);
    text.insert(text.find(name) + name.size(),
                R"(,"extensions":{"KHR_materials_specular":{"specularFactor":0.3,"specularColorFactor":[2,1,0.5],
                   "specularTexture":{"index":0}}})");
    text.insert(text.rfind('}'), R"(,"extensionsUsed":["KHR_materials_specular"])");
    const std::string path = std::string(TERRELL_TEST_OUT) + "/specular.gltf";
    std::ofstream(path) << text;
    SceneDesc s = loadGltf(path);
    const MaterialDesc& m = s.materials.at(0);
    EXPECT_TRUE(m.hasSpecular);
    EXPECT_DOUBLE_EQ(m.specular, 0.3);
    EXPECT_DOUBLE_EQ(m.specularColor[0], 2);
    EXPECT_DOUBLE_EQ(m.specularColor[2], 0.5);
    EXPECT_TRUE(hasWarning(s, "KHR_materials_specular.specularTexture: not supported"));
    EXPECT_FALSE(hasWarning(s, "extensionsUsed"));
}

TEST(Loader, ShippedScenesLoad) {
    const std::string scenes[] = {dataFile("../../data/scenes/materials.gltf"),
                                  dataFile("furnace_lambert.gltf"),
                                  dataFile("furnace_mirror.gltf"), dataFile("cornell.gltf")};
    for (const auto& path : scenes) {
        SCOPED_TRACE(path);
        SceneDesc s = loadGltf(path);
        EXPECT_FALSE(s.meshes.empty());
        EXPECT_FALSE(s.defaultCamera.empty());
        EXPECT_TRUE(s.hasEnvironment);
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    }
    SceneDesc f = loadGltf(dataFile("furnace_lambert.gltf"));
    ASSERT_EQ(f.materials.size(), 1u);
    EXPECT_EQ(f.materials[0].bsdf, BsdfKind::Lambert);
    EXPECT_NEAR(f.materials[0].reflectance(500.0), 0.8, 1e-12);
    EXPECT_NEAR(f.environment(500.0), 1.0, 1e-12);
    EXPECT_EQ(loadGltf(dataFile("furnace_mirror.gltf")).materials[0].bsdf, BsdfKind::Mirror);
    SceneDesc c = loadGltf(dataFile("cornell.gltf"));
    EXPECT_EQ(c.lights.size(), 1u);
    int emissive = 0;
    for (const auto& m : c.materials) emissive += m.isEmissive();
    EXPECT_EQ(emissive, 1);
}

// extras.terrell.energy chooses the glTF model's form (physics.md 14): energy-conserving by
// default, "specified" for glTF's formulas as written; anything else is a one-line error naming
// file, key and value.
TEST(Loader, EnergyKeyChoosesTheGltfForm) {
    std::ifstream in(dataFile("loader_texture.gltf"));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string name = "\"name\":\"Textured\"";
    ASSERT_NE(text.find(name), std::string::npos);
    std::filesystem::create_directories(TERRELL_TEST_OUT);
    auto withEnergy = [&](const std::string& value, const std::string& file) {
        std::string t = text;
        t.insert(t.find(name) + name.size(), R"(,"extras":{"terrell":{"energy":)" + value + "}}");
        const std::string path = std::string(TERRELL_TEST_OUT) + "/" + file;
        std::ofstream(path) << t;
        return path;
    };
    EXPECT_EQ(loadGltf(dataFile("loader_texture.gltf")).materials.at(0).energy, GltfEnergy::Conserving);
    SceneDesc specified = loadGltf(withEnergy("\"specified\"", "energy_specified.gltf"));
    EXPECT_EQ(specified.materials.at(0).energy, GltfEnergy::Specified);
    EXPECT_TRUE(specified.warnings.empty()) << specified.warnings.front();
    EXPECT_EQ(loadGltf(withEnergy("\"conserving\"", "energy_conserving.gltf")).materials.at(0).energy,
              GltfEnergy::Conserving);
    for (const std::string bad : {"\"maximal\"", "1"}) {
        const std::string e = loadError(withEnergy(bad, "energy_bad.gltf"));
        EXPECT_NE(e.find("energy_bad.gltf"), std::string::npos) << e;
        EXPECT_NE(e.find("materials[0](Textured).extras.terrell.energy: " + bad), std::string::npos) << e;
        EXPECT_NE(e.find("\"conserving\" or \"specified\""), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
}

}  // namespace
}  // namespace terrell
