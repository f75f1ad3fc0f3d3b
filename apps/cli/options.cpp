#include "apps/cli/options.h"

namespace terrell::cli {

std::string Args::value(const std::string& name) {
    if (done()) throw InputError(name + ": missing value");
    return next();
}

}  // namespace terrell::cli
