#include "apps/cli/farm/slurm.h"

#include <sstream>

#include "util/child_process.h"
#include "util/error.h"

namespace terrell::cli::farm {

namespace {

// Single quotes for the batch scripts' bash: 'it'\''s'.
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct Output {
    bool started = false;  // false: the program is not installed (not on PATH)
    int status = -1;
    std::string text;
};

// Runs a Slurm command (no shell), stdout and stderr together.
Output run(const std::vector<std::string>& argv) {
    const ChildResult c = runChild(argv, ChildOptions::captured());
    Output o;
    o.started = c.started;
    o.status = c.exitCode;
    o.text = c.output;
    while (!o.text.empty() && (o.text.back() == '\n' || o.text.back() == '\r')) o.text.pop_back();
    return o;
}

std::string header(const Manifest& m, const SlurmOptions& o, const std::string& jobName, const std::string& log) {
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# Written by terrell farm slurm for " << m.output << " (manifest: " << m.path() << ").\n"
      << "#SBATCH --job-name=" << jobName << "\n"
      << "#SBATCH --chdir=" << o.workingDir << "\n"
      << "#SBATCH --output=" << log << "\n"
      << "#SBATCH --open-mode=append\n";
    for (const std::string& d : o.directives) s << "#SBATCH " << d << "\n";
    return s.str();
}

std::string jobName(const Manifest& m) {
    std::string n = m.output.substr(m.output.find_last_of('/') + 1);
    return "terrell-" + n.substr(0, n.rfind('.'));
}

}  // namespace

std::string taskScript(const Manifest& m, const SlurmOptions& o) {
    std::ostringstream s;
    s << header(m, o, jobName(m), m.folder + "/logs/task-%4a.log")
      << "#SBATCH --array=0-" << m.tasks.size() - 1 << "\n"
      << "#SBATCH --requeue\n"
      << "exec " << quoted(m.terrell) << " farm task " << quoted(m.folder) << " \"$SLURM_ARRAY_TASK_ID\"\n";
    return s.str();
}

std::string finishScript(const Manifest& m, const SlurmOptions& o) {
    std::ostringstream s;
    s << header(m, o, jobName(m) + "-merge", m.mergeLogPath())
      << "exec " << quoted(m.terrell) << " farm finish " << quoted(m.folder) << "\n";
    return s.str();
}

std::string sbatch(const std::string& script, const std::vector<std::string>& options) {
    std::vector<std::string> argv = {"sbatch", "--parsable"};
    argv.insert(argv.end(), options.begin(), options.end());
    argv.push_back(script);
    Output out = run(argv);
    if (!out.started) throw InputError("sbatch: not found: is Slurm installed on this machine?");
    // --parsable prints "JOBID" or "JOBID;CLUSTER".
    const std::string id = out.text.substr(0, out.text.find(';'));
    if (out.status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
        std::string line = out.text.substr(0, out.text.find('\n'));
        throw InputError("sbatch " + script + ": " + (line.empty() ? "failed" : line));
    }
    return id;
}

std::map<std::string, std::string> squeueStates(const std::vector<std::string>& jobIds) {
    std::map<std::string, std::string> states;
    // One job at a time: squeue refuses the whole list when one id has left its memory.
    for (const std::string& job : jobIds) {
        // --array lists each array task on its own line ("123_4").
        Output out = run({"squeue", "--noheader", "--array", "--format=%i %T", "--jobs=" + job});
        if (out.status != 0) continue;
        std::istringstream lines(out.text);
        std::string id, state;
        while (lines >> id >> state) states[id] = state;
    }
    return states;
}

void scancel(const std::string& jobId) { run({"scancel", jobId}); }

}  // namespace terrell::cli::farm
