// Running another program from `terrell bench` (terrell itself for whole-process timings,
// Embree's tutorial path tracer), with its wall time and its standard output.
#pragma once
#include <string>
#include <vector>

namespace terrell::cli {

struct ProcessRun {
    bool started = false;  // false: the program could not be run (not found)
    int exitCode = -1;     // -1: killed by a signal
    double seconds = 0;    // wall time from fork to exit
    std::string out;       // standard output and standard error, together
};

// argv[0] is looked up on PATH; `workDir` empty: the current directory.
ProcessRun runProcess(const std::vector<std::string>& argv, const std::string& workDir = "");

// The terrell binary that is running (for whole-process runs of `terrell render`).
std::string selfPath();

// argv[0] found on PATH (or as given, when it holds a '/'); empty when not there.
std::string findProgram(const std::string& name);

}  // namespace terrell::cli
