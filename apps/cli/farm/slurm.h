// What terrell asks of Slurm: two batch scripts (the array of tasks and the merge that depends on
// it), sbatch to submit them, squeue and scancel to follow and tidy up. Nothing of Slurm is
// linked: the commands are run as a user would run them.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "apps/cli/farm/manifest.h"

namespace terrell::cli::farm {

// #SBATCH options of the user's choosing (--partition, --time, --account, --cpus-per-task,
// --mem, and any --sbatch-arg), applied to both scripts.
struct SlurmOptions {
    std::vector<std::string> directives;  // e.g. "--partition=short"
    std::string workingDir;               // absolute: relative paths in the render options hold
};

// The job array: task i runs `terrell farm task FOLDER i` (exec'd, so Slurm's signals reach
// the render: SIGTERM on requeue or cancel writes the part so far, which the next attempt
// resumes). Per-task logs are appended, so a requeued task's log keeps every attempt.
std::string taskScript(const Manifest& m, const SlurmOptions& o);
// The merge (sample and tile splits) or the check that every frame is there (frame splits).
std::string finishScript(const Manifest& m, const SlurmOptions& o);

// Submits `script` (a file) with extra command-line options; returns the job id. InputError
// with sbatch's own message when it fails or is not installed.
std::string sbatch(const std::string& script, const std::vector<std::string>& options);
// Job or array-task id ("123", "123_4") -> Slurm's state ("PENDING", "RUNNING", ...), for
// the jobs still known to squeue; empty when squeue is missing.
std::map<std::string, std::string> squeueStates(const std::vector<std::string>& jobIds);
void scancel(const std::string& jobId);

}  // namespace terrell::cli::farm
