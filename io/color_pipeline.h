// The only place colour leaves the spectral world: XYZ (CIE-XYZ-D65, physics.md 8) handed to
// OpenColorIO, which converts to the output space and to the display for the PNG preview (and,
// for `terrell compare`, an output space back to XYZ).
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace terrell {

class ColorPipeline {
public:
    // configPath empty: $OCIO if set and non-empty, else dataPath("ocio/config.ocio"). Throws
    // InputError naming the file (and OCIO's message) when the config cannot be read.
    // Thread-safe after construction: processors are built once per destination and cached.
    explicit ColorPipeline(const std::string& configPath = "");
    ~ColorPipeline();

    const std::string& configPath() const;
    bool hasColorspace(const std::string& name) const;
    std::vector<std::string> colorspaces() const;
    // Throws InputError "--colorspace: NAME: unknown in CONFIG (known: ...)".
    void requireColorspace(const std::string& name) const;
    // The config's own name for a colour space the EXR's float RGB may be written in: `name`
    // resolved by OCIO (any case, aliases, roles), which must be scene-linear (encoding
    // scene-linear, not data) — the EXR holds radiance, not display or log code values.
    // Throws InputError "--colorspace: ..." listing the scene-linear spaces otherwise.
    std::string sceneLinearColorspace(const std::string& name) const;
    std::vector<std::string> sceneLinearColorspaces() const;

    // In place, interleaved RGB triples: XYZ (CIE-XYZ-D65) -> colour space `dst`.
    void xyzTo(const std::string& dst, float* rgb, size_t pixelCount) const;
    // In place, interleaved RGB triples: colour space `src` -> XYZ (CIE-XYZ-D65), the inverse of
    // xyzTo (used to compare images in their CIE coordinates). Throws like requireColorspace.
    void toXyz(const std::string& src, float* rgb, size_t pixelCount) const;
    // In place: XYZ -> the config's default display through `view` (default: the display's
    // default view), display-referred, 0..1 for the PNG preview; values above 1 are the
    // caller's to clip.
    void xyzToDisplay(float* rgb, size_t pixelCount) const;
    void xyzToDisplay(const std::string& view, float* rgb, size_t pixelCount) const;
    // The views of the default display, and the config's own name of `name` (any case); throws
    // InputError "--view: ..." listing them otherwise.
    std::vector<std::string> views() const;
    std::string view(const std::string& name) const;
    const std::string& defaultView() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace terrell
