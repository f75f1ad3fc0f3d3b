// terrell.render's keyword arguments as `terrell render` options: each value is handed to the
// command line's parser (apps/job/render_options.h) as the text a user would type — a number as
// Python prints it, a tuple joined the way the option writes it — so Python accepts the same
// values and refuses the others with the CLI's own one-line message.
#pragma once
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "apps/job/render_options.h"

namespace terrell::python {

struct KeywordOption {
    const char* keyword;    // spp
    const char* option;     // --spp
    const char* separator;  // how a tuple or list is joined ("" for a single value)
};

// Every keyword terrell.render takes besides the scene and the progress callback, in the order
// its values are checked.
const std::vector<KeywordOption>& renderKeywords();

// The option's text of a keyword's value: str() of a number or string, the items of a tuple or
// list joined by `separator`.
std::string optionText(const pybind11::handle& value, const char* separator);

// The builder with every keyword in `kwargs` that is not None applied.
RenderRequestBuilder requestFrom(const std::string& scene, const pybind11::dict& kwargs);

}  // namespace terrell::python
