#include "apps/cli/bench_process.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "apps/cli/bench_timing.h"

namespace terrell::cli {

std::string findProgram(const std::string& name) {
    namespace fs = std::filesystem;
    if (name.find('/') != std::string::npos)
        return access(name.c_str(), X_OK) == 0 ? name : std::string();
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
        if (access(p.c_str(), X_OK) == 0) return p.string();
    }
    return {};
}

std::string selfPath() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

ProcessRun runProcess(const std::vector<std::string>& argv, const std::string& workDir) {
    ProcessRun run;
    const std::string program = findProgram(argv.at(0));
    if (program.empty()) return run;
    int pipeFd[2];
    if (pipe(pipeFd) != 0) return run;
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(pipeFd[1], 1);
        dup2(pipeFd[1], 2);
        close(pipeFd[0]);
        close(pipeFd[1]);
        if (!workDir.empty() && chdir(workDir.c_str()) != 0) _exit(127);
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv(program.c_str(), args.data());
        _exit(127);
    }
    close(pipeFd[1]);
    if (pid < 0) {
        close(pipeFd[0]);
        return run;
    }
    run.started = true;
    char buf[4096];
    for (ssize_t k; (k = read(pipeFd[0], buf, sizeof buf)) > 0;) run.out.append(buf, size_t(k));
    close(pipeFd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    run.seconds = secondsSince(t0);
    run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

}  // namespace terrell::cli
