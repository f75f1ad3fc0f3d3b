#pragma once
#include <string>
#include <vector>

#include "apps/job/render_job.h"

namespace terrell::cli {

// Each returns the process exit code; user errors are thrown as InputError, except by
// compareCommand, which reports its own with exit status 3 (0, 1 and 2 are its results: within
// bounds, a bound exceeded, different beyond the noise).
int renderCommand(const std::vector<std::string>& args);
int benchCommand(const std::vector<std::string>& args);
int compareCommand(const std::vector<std::string>& args);
int studyCommand(const std::vector<std::string>& args);
int mergeCommand(const std::vector<std::string>& args);
int farmCommand(const std::vector<std::string>& args);

// `terrell render`'s arguments as a request, checked as the render checks them (InputError).
RenderRequest renderRequestFrom(const std::vector<std::string>& args);

extern const char* const kRenderHelp;
extern const char* const kBenchHelp;
extern const char* const kCompareHelp;
extern const char* const kStudyHelp;
extern const char* const kMergeHelp;
extern const char* const kFarmHelp;

}  // namespace terrell::cli
