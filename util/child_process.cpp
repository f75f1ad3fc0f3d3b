#include "util/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

extern char** environ;

namespace terrell {

std::string findProgram(const std::string& name) {
    namespace fs = std::filesystem;
    if (name.empty()) return {};
    if (name.find('/') != std::string::npos)
        return access(name.c_str(), X_OK) == 0 ? name : std::string();
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
        if (access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
    }
    return {};
}

std::string selfPath() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

namespace {

// posix_spawn's file actions and the pipe, released on every path out.
struct Spawn {
    posix_spawn_file_actions_t actions;
    int pipe[2] = {-1, -1};
    Spawn() { posix_spawn_file_actions_init(&actions); }
    ~Spawn() {
        posix_spawn_file_actions_destroy(&actions);
        for (int fd : pipe)
            if (fd >= 0) close(fd);
    }
    void closeEnd(int i) {
        if (pipe[i] >= 0) close(pipe[i]);
        pipe[i] = -1;
    }
};

}  // namespace

ChildResult runChild(const std::vector<std::string>& argv, const ChildOptions& options) {
    ChildResult r;
    const std::string name = argv.empty() ? std::string() : argv[0];
    auto fail = [&](const std::string& why) {
        r.error = "cannot run '" + name + "': " + why;
        return r;
    };
    std::string program = findProgram(name);
    if (program.empty())
        return fail(name.find('/') != std::string::npos ? "not found or not executable" : "not found on PATH");
    std::error_code ec;
    program = std::filesystem::absolute(program, ec).string();  // the child may change folder first
    if (!options.workDir.empty() && !std::filesystem::is_directory(options.workDir, ec))
        return fail("no folder " + options.workDir + " to run it in");

    Spawn s;
    if (options.captureOutput) {
        if (pipe2(s.pipe, O_CLOEXEC) != 0) return fail(std::string("pipe: ") + std::strerror(errno));
        posix_spawn_file_actions_adddup2(&s.actions, s.pipe[1], 1);
        posix_spawn_file_actions_adddup2(&s.actions, s.pipe[1], 2);
    } else {
        std::fflush(stdout);  // what we printed comes before what the child prints
        std::fflush(stderr);
    }
    if (!options.workDir.empty())
        posix_spawn_file_actions_addchdir_np(&s.actions, options.workDir.c_str());
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);

    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = -1;
    // glibc's posix_spawn returns a failed chdir or exec as its own error (the child's exit
    // status would not tell one from the program's own 127).
    const int err = posix_spawn(&pid, program.c_str(), &s.actions, nullptr, args.data(), environ);
    if (err != 0) return fail(std::strerror(err));
    r.started = true;
    if (options.captureOutput) {
        s.closeEnd(1);
        char buf[4096];
        for (;;) {
            const ssize_t k = read(s.pipe[0], buf, sizeof buf);
            if (k > 0) r.output.append(buf, size_t(k));
            else if (k == 0 || errno != EINTR) break;
        }
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            r.error = "waitpid: " + std::string(std::strerror(errno));
            return r;
        }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (WIFEXITED(status)) {
        r.exitCode = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        r.signal = WTERMSIG(status);
    }
    return r;
}

}  // namespace terrell
