// io/extras: the extras values through their format-agnostic interface (JsonValue in, Spectrum,
// number or velocity out), as a Python module or a Blender add-on would call it — each spectrum
// form, scale, the one-line errors naming the JSON path, |beta| >= 1 refused. Expected values
// come from the definitions in docs/scene-format.md 4 and spectral/spectrum.h, not the code.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "io/content_hash.h"
#include "io/extras.h"
#include "util/error.h"

namespace terrell {
namespace {

JsonValue num(double x) { return JsonValue(x); }
JsonValue str(const char* s) { return JsonValue(s); }
JsonValue arr(std::initializer_list<JsonValue> a) { return JsonValue(JsonValue::Array(a)); }
JsonValue obj(std::initializer_list<std::pair<const std::string, JsonValue>> o) {
    return JsonValue(JsonValue::Object(o));
}

// A folder of its own under the test output, holding the spectrum files of the `file` tests.
std::string dataFolder() {
    const std::string dir = std::string(TERRELL_TEST_OUT) + "/extras";
    std::filesystem::create_directories(dir);
    return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = dataFolder() + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// The messages name "scene.gltf"; files are looked for in dataFolder().
class Extras : public ::testing::Test {
protected:
    std::vector<std::string> warnings;
    ContentHash content;
    ExtrasParser parser{Diagnostics("scene.gltf", &warnings),
                        SceneFolder{dataFolder(), false}, &content};

    // The InputError message of `f`, or "(no error)".
    static std::string errorOf(const std::function<void()>& f) {
        try {
            f();
        } catch (const InputError& e) {
            return e.what();
        }
        return "(no error)";
    }
    std::string spectrumError(const JsonValue& v, SpectrumRole role = SpectrumRole::Reflectance) {
        return errorOf([&] { parser.spectrum(v, "P", role); });
    }
};

// ---------------------------------------------------------------------------------------
// Spectrum forms

TEST_F(Extras, NumberIsAConstantSpectrumNamedByItsPath) {
    Spectrum s = parser.spectrum(num(0.25), "materials[0](Paint).extras.terrell.reflectance",
                                 SpectrumRole::Reflectance);
    EXPECT_DOUBLE_EQ(s(400.0), 0.25);
    EXPECT_DOUBLE_EQ(s(700.0), 0.25);
    EXPECT_EQ(s.stats().name, "materials[0](Paint).extras.terrell.reflectance");
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Extras, BlackbodyIsOneAtItsPeakAndFollowsPlanck) {
    // λ_peak = b / T with b = 2.8977719e6 nm·K; at 2 λ_peak, Planck's law gives
    // (1/2)^5 (e^x − 1) / (e^(x/2) − 1) with x = c₂ / b = 1.438776877503933e7 / 2.8977719e6.
    const double T = 5000, peak = 2.8977719e6 / T, x = 1.438776877503933e7 / 2.8977719e6;
    Spectrum s = parser.spectrum(obj({{"blackbody", num(T)}}), "P", SpectrumRole::Emission);
    EXPECT_NEAR(s(peak), 1.0, 1e-12);
    EXPECT_NEAR(s(2 * peak), std::expm1(x) / std::expm1(x / 2) / 32, 1e-12);
}

TEST_F(Extras, ScaleMultipliesTheSpectrum) {
    const double peak = 2.8977719e6 / 5000;
    Spectrum b = parser.spectrum(obj({{"blackbody", num(5000)}, {"scale", num(2)}}), "P",
                                 SpectrumRole::Emission);
    EXPECT_NEAR(b(peak), 2.0, 1e-12);
    Spectrum t = parser.spectrum(
        obj({{"table", arr({arr({num(400), num(0.2)}), arr({num(700), num(0.8)})})},
             {"scale", num(0.5)}}),
        "P", SpectrumRole::Reflectance);
    EXPECT_NEAR(t(550.0), 0.25, 1e-12);  // 0.5 × (0.2 + 0.6 × 150/300)
    Spectrum zero = parser.spectrum(obj({{"cie", str("D65")}, {"scale", num(0)}}), "P",
                                    SpectrumRole::Emission);
    EXPECT_EQ(zero(560.0), 0.0);
}

TEST_F(Extras, GreyRgbReflectanceIsConstantAndAboveOneIsClampedWithAWarning) {
    // The sigmoid of a grey is exactly constant (spectral/spectrum.h).
    Spectrum s = parser.spectrum(obj({{"rgb", arr({num(0.5), num(0.5), num(0.5)})}}), "P",
                                 SpectrumRole::Reflectance);
    EXPECT_DOUBLE_EQ(s(450.0), 0.5);
    EXPECT_DOUBLE_EQ(s(650.0), 0.5);
    EXPECT_TRUE(warnings.empty());

    Spectrum c = parser.spectrum(obj({{"rgb", arr({num(2), num(2), num(2)})}}), "P",
                                 SpectrumRole::Reflectance);
    EXPECT_DOUBLE_EQ(c(550.0), 1.0);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "scene.gltf: P.rgb: [2,2,2]: reflectance above 1 clamped to 1");
}

TEST_F(Extras, RgbEmissionIsAnIlluminantOfItsLuminance) {
    try {
        Spectrum::rgbReflectance(0.5, 0.25, 0.125)(550.0);
    } catch (const std::exception&) {
        GTEST_SKIP() << "rgb2spec table not built";
    }
    // rgb (1,1,1) is D65 with luminance 1, and luminance is linear in the rgb scale.
    Spectrum white = parser.spectrum(obj({{"rgb", arr({num(1), num(1), num(1)})}}), "P",
                                     SpectrumRole::Emission);
    EXPECT_NEAR(white.luminance(), 1.0, 1e-3);
    Spectrum grey = parser.spectrum(obj({{"rgb", arr({num(3), num(3), num(3)})}}), "P",
                                    SpectrumRole::Emission);
    EXPECT_NEAR(grey.luminance(), 3.0, 3e-3);
    Spectrum black = parser.spectrum(obj({{"rgb", arr({num(0), num(0), num(0)})}}), "P",
                                     SpectrumRole::Emission);
    EXPECT_TRUE(black.isBlack());
}

TEST_F(Extras, CieD65IsOneAt560nmWhateverTheCase) {
    EXPECT_NEAR(parser.spectrum(obj({{"cie", str("D65")}}), "P", SpectrumRole::Emission)(560.0),
                1.0, 1e-12);
    EXPECT_NEAR(parser.spectrum(obj({{"cie", str("d65")}}), "P", SpectrumRole::Emission)(560.0),
                1.0, 1e-12);
}

TEST_F(Extras, TableInterpolatesAndItsRoleDecidesOutsideTheData) {
    const JsonValue rows = arr({arr({num(400), num(0.2)}), arr({num(700), num(0.8)})});
    Spectrum r = parser.spectrum(obj({{"table", rows}}), "P", SpectrumRole::Reflectance);
    EXPECT_NEAR(r(550.0), 0.5, 1e-12);
    EXPECT_NEAR(r(800.0), 0.8, 1e-12);  // a reflectance holds its edge value
    Spectrum e = parser.spectrum(obj({{"table", rows}}), "P", SpectrumRole::Emission);
    EXPECT_NEAR(e(550.0), 0.5, 1e-12);
    EXPECT_EQ(e(800.0), 0.0);  // an emission is zero outside its data
}

TEST_F(Extras, FileIsReadFromTheFolderAndHashed) {
    const std::string csv = "nm,value\n# a comment\n400,0.1\n\n700,0.9\n";
    writeFile("extras_spectrum.csv", csv);
    Spectrum s = parser.spectrum(obj({{"file", str("extras_spectrum.csv")}}), "P",
                                 SpectrumRole::Reflectance);
    EXPECT_NEAR(s(550.0), 0.5, 1e-12);  // 0.1 + 0.8 × 150/300
    ContentHash expected;
    expected.add(csv.data(), csv.size());
    EXPECT_EQ(content.hex(), expected.hex());
}

// Materials that name the same file share one reading of it: a file changed between two of
// them is not seen changed (the first reading holds), and the content hash counts it once.
TEST_F(Extras, FileNamedTwiceIsReadOnce) {
    const std::string first = "nm,value\n400,0.2\n700,0.2\n";
    writeFile("extras_shared.csv", first);
    const JsonValue v = obj({{"file", str("extras_shared.csv")}});
    Spectrum a = parser.spectrum(v, "A", SpectrumRole::Reflectance);
    writeFile("extras_shared.csv", "nm,value\n400,0.7\n700,0.7\n");
    Spectrum b = parser.spectrum(v, "B", SpectrumRole::Emission);
    // The same file by another name is still the file read.
    Spectrum c = parser.spectrum(obj({{"file", str("./extras_shared.csv")}}), "C", SpectrumRole::Emission);
    EXPECT_NEAR(a(550.0), 0.2, 1e-12);
    EXPECT_NEAR(b(550.0), 0.2, 1e-12);
    EXPECT_NEAR(c(550.0), 0.2, 1e-12);
    ContentHash expected;
    expected.add(first.data(), first.size());
    EXPECT_EQ(content.hex(), expected.hex());
}

TEST_F(Extras, IndexOfRefraction) {
    EXPECT_DOUBLE_EQ(parser.spectrum(num(1.7), "P", SpectrumRole::Unitless)(550.0), 1.7);
    // Schott N-BK7 at the helium d line, 587.56 nm: n_d = 1.5168.
    EXPECT_NEAR(parser.spectrum(str("n-bk7"), "P", SpectrumRole::Unitless)(587.56), 1.5168, 5e-5);
    EXPECT_EQ(errorOf([&] { parser.spectrum(num(0), "P", SpectrumRole::Unitless); }),
              "scene.gltf: P: 0: must be > 0");
    EXPECT_EQ(errorOf([&] {
                  parser.spectrum(obj({{"blackbody", num(5000)}}), "P", SpectrumRole::Unitless);
              }),
              "scene.gltf: P.blackbody: 5000: a blackbody is not an index of refraction");
    EXPECT_EQ(errorOf([&] { parser.spectrum(str("flint"), "P", SpectrumRole::Unitless); }),
              "scene.gltf: P: \"flint\": unknown glass (\"BK7\" or a spectrum value)");
}

// ---------------------------------------------------------------------------------------
// Errors and warnings: one line, "FILE: JSON.path: value: reason"

TEST_F(Extras, BadValueNamesItsJsonPath) {
    EXPECT_EQ(errorOf([&] {
                  parser.spectrum(obj({{"rgb", arr({num(0.5), num(-0.2), num(0.1)})}}),
                                  "materials[0](Paint).extras.terrell.reflectance",
                                  SpectrumRole::Reflectance);
              }),
              "scene.gltf: materials[0](Paint).extras.terrell.reflectance.rgb: [0.5,-0.2,0.1]: "
              "r, g, b must be finite numbers >= 0");
    EXPECT_EQ(spectrumError(obj({{"blackbody", num(-100)}}), SpectrumRole::Emission),
              "scene.gltf: P.blackbody: -100: must be > 0");
    EXPECT_EQ(spectrumError(obj({{"rgb", arr({num(0.5), num(0.2)})}})),
              "scene.gltf: P.rgb: [0.5,0.2]: must be [r, g, b]");
    EXPECT_EQ(spectrumError(obj({{"table", arr({arr({num(500), num(0.1)}),
                                                arr({num(400), num(0.2)})})}})),
              "scene.gltf: P.table[1]: [400,0.2]: wavelengths must be strictly ascending");
    EXPECT_EQ(spectrumError(obj({{"blackbody", num(5000)}, {"scale", num(-1)}})),
              "scene.gltf: P.scale: -1: must be >= 0");
    EXPECT_EQ(spectrumError(num(-1)), "scene.gltf: P: -1: must be >= 0");
    EXPECT_EQ(spectrumError(JsonValue(true)),
              "scene.gltf: P: true: a spectrum is a number or an object with one of blackbody, "
              "rgb, cie, table, file");
    EXPECT_EQ(spectrumError(obj({{"scale", num(2)}})),
              "scene.gltf: P: {\"scale\":2}: needs one of blackbody, rgb, cie, table, file");
    // Members are visited in key order, so "blackbody" is named before "rgb".
    EXPECT_EQ(spectrumError(obj({{"rgb", arr({num(1), num(1), num(1)})},
                                 {"blackbody", num(5000)}})),
              "scene.gltf: P: {\"blackbody\":5000,\"rgb\":[1,1,1]}: both \"blackbody\" and "
              "\"rgb\" given");
}

TEST_F(Extras, SpectralLibraryErrorsGainTheFileAndPath) {
    // spectral/ does not know the file: its message is prefixed with FILE: PATH: value.
    EXPECT_EQ(spectrumError(obj({{"cie", str("A")}}), SpectrumRole::Emission),
              "scene.gltf: P.cie: \"A\": unknown CIE illuminant 'A' (shipped: D65)");
    writeFile("extras_bad.csv", "nm,value\n400,abc\n");
    const std::string e = spectrumError(obj({{"file", str("extras_bad.csv")}}));
    EXPECT_EQ(e.rfind("scene.gltf: P.file: \"extras_bad.csv\": ", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST_F(Extras, FilesOutsideTheFolderAreRefused) {
    EXPECT_EQ(spectrumError(obj({{"file", str("../secret.csv")}})),
              "scene.gltf: P.file: \"../secret.csv\": refusing a file outside the scene's folder "
              "(absolute path, '..' or a network URI); pass --allow-external-files to permit it");
    EXPECT_EQ(spectrumError(obj({{"file", str("")}})), "scene.gltf: P.file: \"\": empty file name");
    const std::string missing = spectrumError(obj({{"file", str("extras_missing.csv")}}));
    EXPECT_EQ(missing, "scene.gltf: P.file: \"extras_missing.csv\": file not found (looked for " +
                           dataFolder() + "/extras_missing.csv)");
}

TEST_F(Extras, UnknownKeysAreWarningsNamingTheirPath) {
    parser.spectrum(obj({{"blackbody", num(5000)}, {"bogus", num(1)}}), "P",
                    SpectrumRole::Emission);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "scene.gltf: P.bogus: unknown key, ignored");
}

TEST_F(Extras, NumberBounds) {
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(parser.number(num(0.5), "P", 0, 1), 0.5);
    EXPECT_EQ(parser.number(num(0), "P", 0, 1), 0.0);
    EXPECT_EQ(errorOf([&] { parser.number(num(0), "P", 0, inf, true); }),
              "scene.gltf: P: 0: must be > 0");
    EXPECT_EQ(errorOf([&] { parser.number(num(2), "P", 0, 1); }),
              "scene.gltf: P: 2: must be >= 0 and <= 1");
    EXPECT_EQ(errorOf([&] { parser.number(str("2"), "P", 0, 1); }),
              "scene.gltf: P: \"2\": must be a number");
    // JSON has no NaN, but a Python float can be one.
    EXPECT_EQ(errorOf([&] { parser.number(num(std::nan("")), "P", 0, 1); }),
              "scene.gltf: P: nan: must be finite");
}

// ---------------------------------------------------------------------------------------
// Velocities

TEST_F(Extras, VelocityBelowLightSpeedIsAccepted) {
    Vec3 b = parser.velocity(arr({num(0.5), num(-0.25), num(0)}), "P");
    EXPECT_EQ(b.x, 0.5);
    EXPECT_EQ(b.y, -0.25);
    EXPECT_EQ(b.z, 0.0);
    b = parser.velocity(arr({num(0.99999), num(0), num(0)}), "P");
    EXPECT_EQ(b.x, 0.99999);
}

TEST_F(Extras, VelocityAtOrAboveLightSpeedIsRefused) {
    // |β|² = 1 exactly, and 3 × 0.36 = 1.08.
    EXPECT_EQ(errorOf([&] {
                  parser.velocity(arr({num(1), num(0), num(0)}), "nodes[0](Car).extras.velocity");
              }),
              "scene.gltf: nodes[0](Car).extras.velocity: [1,0,0]: |beta| must be < 1");
    EXPECT_EQ(errorOf([&] { parser.velocity(arr({num(0.6), num(0.6), num(0.6)}), "P"); }),
              "scene.gltf: P: [0.6,0.6,0.6]: |beta| must be < 1");
}

TEST_F(Extras, VelocityMustBeThreeFiniteNumbers) {
    EXPECT_EQ(errorOf([&] { parser.velocity(arr({num(0.1), num(0.2)}), "P"); }),
              "scene.gltf: P: [0.1,0.2]: must be [bx, by, bz] (three numbers, units of c)");
    EXPECT_EQ(errorOf([&] { parser.velocity(arr({str("NaN"), num(0), num(0)}), "P"); }),
              "scene.gltf: P: [\"NaN\",0,0]: components must be numbers");
    EXPECT_EQ(errorOf([&] {
                  parser.velocity(arr({num(std::numeric_limits<double>::infinity()), num(0),
                                       num(0)}),
                                  "P");
              }),
              "scene.gltf: P: [inf,0,0]: components must be finite");
    EXPECT_EQ(errorOf([&] { parser.velocity(str("fast"), "P"); }),
              "scene.gltf: P: \"fast\": must be [bx, by, bz] (three numbers, units of c)");
}

}  // namespace
}  // namespace terrell

namespace terrell {
namespace {

// A reflectance above 1 would create energy: every form of it is held to 1 with a warning
// naming the path, as an rgb reflectance above 1 always was; an emission is not.
TEST_F(Extras, ReflectancesAboveOneAreClampedWithAWarning) {
    Spectrum two = parser.spectrum(num(2.0), "materials[0].extras.terrell.reflectance",
                                   SpectrumRole::Reflectance);
    EXPECT_EQ(two(500.0), 1.0);
    Spectrum table = parser.spectrum(
        obj({{"table", arr({arr({num(400), num(0.5)}), arr({num(700), num(1.5)})})}}),
        "materials[1].extras.terrell.reflectance", SpectrumRole::Reflectance);
    EXPECT_NEAR(table(400.0), 0.5, 1e-12);
    EXPECT_EQ(table(700.0), 1.0);
    EXPECT_NEAR(table(500.0), 0.5 + (1.5 - 0.5) / 3, 1e-12);  // interpolated, below 1: untouched
    Spectrum scaled = parser.spectrum(obj({{"rgb", arr({num(0.5), num(0.5), num(0.5)})}, {"scale", num(3)}}),
                                      "materials[2].extras.terrell.reflectance", SpectrumRole::Reflectance);
    EXPECT_EQ(scaled(550.0), 1.0);
    ASSERT_EQ(warnings.size(), 3u);
    EXPECT_NE(warnings[0].find("materials[0].extras.terrell.reflectance"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("clamped to 1"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[1].find("up to 1.5"), std::string::npos) << warnings[1];
    Spectrum emission = parser.spectrum(num(2.0), "materials[3].extras.terrell.emission",
                                        SpectrumRole::Emission);
    EXPECT_EQ(emission(500.0), 2.0);
    EXPECT_EQ(warnings.size(), 3u);
}

}  // namespace
}  // namespace terrell
