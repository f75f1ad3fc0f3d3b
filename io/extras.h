// The values terrell reads from glTF `extras` (docs/scene-format.md 3-5): spectra, bounded
// numbers and velocities, parsed from a JsonValue and checked, every error one InputError line
// "FILE: JSON.path: value: reason" naming the JSON path. Nothing here knows glTF or tinygltf:
// the loader converts its JSON once (io/gltf/json.h), and a Python module or a Blender add-on
// that builds a JsonValue gets exactly the checks and messages `terrell render` gives.
#pragma once
#include <map>
#include <string>
#include <utility>

#include "core/scene_desc.h"
#include "core/vecmath.h"
#include "io/content_hash.h"
#include "io/json_value.h"
#include "io/messages.h"
#include "io/scene_folder.h"
#include "spectral/spectrum.h"

namespace terrell {

class ExtrasParser {
public:
    // `diagnostics` names the file in messages and takes the unknown-key warnings; {"file": ...}
    // spectra are looked up in `folder` under its rule, and the bytes of each file read are
    // added to `content` (when not null), so they count in the scene's content hash.
    ExtrasParser(Diagnostics diagnostics, SceneFolder folder, ContentHash* content = nullptr)
        : d_(std::move(diagnostics)), folder_(std::move(folder)), content_(content) {}

    const Diagnostics& diagnostics() const { return d_; }

    // The data file the string `name` (at `path`) names, in the scene's folder under its rule:
    // its full path, and its bytes added to the content hash and pointed to by *bytes when
    // given (kept as long as the parser). A file of more than maxBytes is an error at `path`.
    // Each file is read once per parser, however many values name it: the scene is one reading
    // of its files, and its hash counts each once.
    std::string dataFile(const JsonValue& name, const std::string& path,
                         const std::string** bytes = nullptr, uintmax_t maxBytes = kMaxDataFileBytes);
    static constexpr uintmax_t kMaxDataFileBytes = uintmax_t(2) << 30;  // as for the scene file

    // A finite number with lo <= x <= hi, or lo < x when loOpen.
    double number(const JsonValue& v, const std::string& path, double lo, double hi,
                  bool loOpen = false) const;

    // One spectrum value: a number >= 0, {"blackbody": kelvin}, {"rgb": [r, g, b]} (linear
    // Rec.709), {"cie": "D65"}, {"table": [[nm, value], ...]} or {"file": "name.csv"}, the
    // objects with an optional "scale" >= 0 (other keys are warnings). The role sets the rules:
    // a Reflectance rgb is clamped to 1 (with a warning), an Emission rgb is an illuminant; a
    // Unitless value (an index of refraction) must be > 0, may be "BK7", and is no blackbody
    // or rgb. `path` names the value in messages and becomes the spectrum's name (the
    // out-of-range lookup report).
    Spectrum spectrum(const JsonValue& v, const std::string& path, SpectrumRole role);

    // The sky map {"image": "name.exr|.hdr|.png", "scale": s >= 0, "rotation": degrees}
    // (scene-format.md 3): the image read from the scene's folder and decoded
    // (io/environment_image.h). isEnvironmentMap: the value has that form (an object with
    // "image"); any other environment value is a spectrum.
    static bool isEnvironmentMap(const JsonValue& v) { return v.isObject() && v.has("image"); }
    EnvironmentMapDesc environmentMap(const JsonValue& v, const std::string& path);

    // A velocity [bx, by, bz]: three finite numbers, units of c, |beta| < 1.
    Vec3 velocity(const JsonValue& v, const std::string& path) const;

private:
    Spectrum spectrumKind(const JsonValue& v, const std::string& path, SpectrumRole role);
    Diagnostics d_;
    SceneFolder folder_;
    ContentHash* content_;
    std::map<std::string, std::string> read_;  // the bytes of each file read, by full path
};

}  // namespace terrell
