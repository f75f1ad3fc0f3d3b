#pragma once
#include <cstdlib>
#include <string>

namespace terrell {

// Shipped data (CIE tables, OCIO config, scenes) lives in the source tree's data/; the
// rgb2spec coefficient table is generated into the build tree. $TERRELL_DATA_DIR overrides
// the former so an installed or relocated binary can still find its tables.
inline std::string dataPath(const std::string& relative) {
    const char* env = std::getenv("TERRELL_DATA_DIR");
    std::string dir = env && *env ? env : TERRELL_DATA_DIR;
    return dir + "/" + relative;
}

inline std::string generatedDataPath(const std::string& relative) {
    const char* env = std::getenv("TERRELL_GENERATED_DIR");
    std::string dir = env && *env ? env : TERRELL_GENERATED_DIR;
    return dir + "/" + relative;
}

}  // namespace terrell
