#include "python/options.h"

namespace py = pybind11;

namespace terrell::python {

const std::vector<KeywordOption>& renderKeywords() {
    static const std::vector<KeywordOption> keywords = {
        {"spp", "--spp", ""},
        {"width", "--width", ""},
        {"height", "--height", ""},
        {"wavelengths", "--wavelengths", ""},
        {"max_depth", "--max-depth", ""},
        {"light_sampling", "--light-sampling", ""},
        {"seed", "--seed", ""},
        {"samples", "--samples", ":"},
        {"crop", "--crop", ","},
        {"camera", "--camera", ""},
        {"time", "--time", ""},
        {"camera_velocity", "--camera-velocity", ","},
        {"model", "--model", ""},
        {"geometry", "--geometry", ""},
        {"doppler", "--doppler", ""},
        {"slice_dt", "--slice-dt", ""},
        {"epsilon", "--epsilon", ""},
        {"max_slices", "--max-slices", ""},
        {"tolerance", "--tolerance", ""},
        {"spectral", "--spectral", ":"},
        {"aovs", "--aov", ","},
        {"colorspace", "--colorspace", ""},
        {"ocio_config", "--ocio-config", ""},
        {"exposure", "--exposure", ""},
        {"view", "--view", ""},
        {"half", "--half", ""},
        {"threads", "--threads", ""},
        {"time_limit", "--time-limit", ""},
        {"target_error", "--target-error", ""},
        {"max_memory", "--max-memory", ""},
    };
    return keywords;
}

std::string optionText(const py::handle& value, const char* separator) {
    if (*separator && (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value))) {
        std::string text;
        for (const py::handle& item : value) text += (text.empty() ? "" : separator) + py::str(item).cast<std::string>();
        return text;
    }
    return py::str(value);
}

RenderRequestBuilder requestFrom(const std::string& scene, const py::dict& kwargs) {
    RenderRequestBuilder b;
    b.setScene(scene);
    for (const KeywordOption& k : renderKeywords()) {
        if (!kwargs.contains(k.keyword)) continue;
        py::object value = kwargs[k.keyword];
        if (value.is_none()) continue;
        if (RenderRequestBuilder::isFlag(k.option)) {
            if (py::bool_(value)) b.flag(k.option);
        } else {
            b.set(k.option, optionText(value, k.separator));
        }
    }
    return b;
}

}  // namespace terrell::python
