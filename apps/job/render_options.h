// The options of `terrell render` that make a RenderRequest, each read from its text by one
// parser: the command line and the Python module (which hands over its keyword arguments as the
// text a user would type) accept the same values and refuse the others with the same one-line
// InputError, naming the option as `terrell render` spells it.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "apps/job/render_job.h"

namespace terrell {

class RenderRequestBuilder {
public:
    RenderRequestBuilder();  // terrell render's defaults (64 spp)

    // Whether `option` ("--spp") is one of them and takes a value, or is a flag ("--half").
    static bool takesValue(const std::string& option);
    static bool isFlag(const std::string& option);
    void set(const std::string& option, const std::string& value);
    void flag(const std::string& option);
    void setScene(const std::string& path) { r_.scene = path; }
    const std::string& scene() const { return r_.scene; }
    int threads() const { return threads_; }  // --threads; 0: all cores

    // The request, once the options are checked against each other.
    RenderRequest finish() const;

private:
    RenderRequest r_;
    // --model sets both strategies; an explicit --geometry/--doppler overrides, in any order.
    ModelSettings model_;
    std::optional<GeometryModel> geometry_;
    std::optional<DopplerModel> doppler_;
    std::optional<double> sliceDt_, epsilon_;
    std::optional<int> maxSlices_;
    std::optional<std::pair<int, int>> samples_, frameRange_;
    int threads_ = 0;
};

// --output FILE.exr and --preview FILE.png: InputError "OPTION: 'PATH': must end in EXT".
void requireExtension(const std::string& option, const std::string& path, const char* ext);

// The OpenColorIO config of --ocio-config (empty: $OCIO, else the shipped one); its InputError
// names where the config came from ("--ocio-config: ...", "$OCIO: ...").
std::unique_ptr<ColorPipeline> openColorPipeline(const std::string& ocioConfig);

}  // namespace terrell
