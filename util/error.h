#pragma once
#include <stdexcept>
#include <string>

namespace terrell {

// A user error: bad scene, option or file. The message is one line that names the file,
// the key (JSON path or option) and the value; the CLI prints it and exits non-zero.
struct InputError : std::runtime_error {
    explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace terrell
