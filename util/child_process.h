// The one way terrell runs another program: `terrell bench` (terrell itself for whole-process
// timings, Embree's tutorial path tracer), the study's chart (Debian's python3) and the farm
// (sbatch, squeue, scancel). An argument vector, never a shell: no quoting, and an argument is
// never read as shell syntax.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace terrell {

struct ChildOptions {
    bool captureOutput = false;  // standard output and standard error, together, into `output`;
                                 // false: the child writes to ours
    std::string workDir;         // empty: the current directory

    static ChildOptions captured(std::string workDir = "") { return {true, std::move(workDir)}; }
};

struct ChildResult {
    bool started = false;  // false: the program could not be run, `error` says why
    std::string error;     // e.g. "cannot run 'sbatch': not found on PATH"
    int exitCode = -1;     // the exit status; -1 when killed by a signal (then `signal`)
    int signal = 0;
    double seconds = 0;    // wall time from the start to the exit
    std::string output;    // with captureOutput
};

// Runs argv[0] (looked up on PATH unless it holds a '/') with the arguments argv, and waits for
// it. A program not found, not executable or a workDir that cannot be entered is `started` false
// with the reason in `error`, never a child's exit status.
ChildResult runChild(const std::vector<std::string>& argv, const ChildOptions& options = {});

// argv[0] found on PATH (or as given, when it holds a '/'); empty when not there.
std::string findProgram(const std::string& name);

// The executable of this process (for running terrell itself).
std::string selfPath();

}  // namespace terrell
