#pragma once
#include <string>
#include <vector>

namespace terrell::cli {

// Each returns the process exit code; user errors are thrown as InputError.
int renderCommand(const std::vector<std::string>& args);
int benchCommand(const std::vector<std::string>& args);

extern const char* const kRenderHelp;
extern const char* const kBenchHelp;

}  // namespace terrell::cli
