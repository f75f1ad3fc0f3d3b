// Running the terrell binary (TERRELL_CLI) as a user would, for the CLI tests: a child process
// with stdout and stderr captured, its exit status or signal, and a time limit.
#pragma once
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace terrell::test {

struct RunResult {
    int exitCode = -1;  // -1 when killed by a signal
    int signal = 0;
    bool timedOut = false;
    std::string out, err;
};

inline std::string describe(const std::vector<std::string>& args) {
    std::string s = "terrell";
    for (const auto& a : args) s += " " + (a.find(' ') == std::string::npos ? a : "'" + a + "'");
    return s;
}

// fork/exec with stdout and stderr captured, in TERRELL_TEST_OUT/cli, without $OCIO (so the shipped config is
// the default); killed after timeoutSeconds.
// With interruptAfterMs >= 0, `interruptSignal` is sent that long after the start. `setEnv`
// ("NAME=value" each) replaces or adds variables.
inline RunResult runCli(const std::vector<std::string>& args, int timeoutSeconds = 30,
                        int interruptAfterMs = -1, int interruptSignal = SIGINT,
                        const std::vector<std::string>& setEnv = {}) {
    for (const auto& s : setEnv)
        if (s.find('=') == std::string::npos) {
            RunResult bad;
            bad.err = "runCli: setEnv entry '" + s + "' is not NAME=value";
            return bad;
        }
    std::vector<std::string> env;
    auto replaced = [&](const char* e) {
        for (const auto& s : setEnv)
            if (std::strncmp(e, s.c_str(), s.find('=') + 1) == 0) return true;
        return false;
    };
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "OCIO=", 5) != 0 && !replaced(*e)) env.emplace_back(*e);
    env.insert(env.end(), setEnv.begin(), setEnv.end());
    const std::string cli = TERRELL_CLI, workDir = std::string(TERRELL_TEST_OUT) + "/cli";
    std::filesystem::create_directories(workDir);
    std::vector<char*> argv{const_cast<char*>(cli.c_str())}, envp;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);

    RunResult r;
    int outPipe[2], errPipe[2];
    if (pipe(outPipe) != 0 || pipe(errPipe) != 0) {
        r.err = std::string("pipe: ") + std::strerror(errno);
        return r;
    }
    pid_t pid = fork();
    if (pid == 0) {
        dup2(outPipe[1], 1);
        dup2(errPipe[1], 2);
        close(outPipe[0]), close(outPipe[1]), close(errPipe[0]), close(errPipe[1]);
        if (chdir(workDir.c_str()) != 0) _exit(126);
        execve(argv[0], argv.data(), envp.data());
        _exit(127);
    }
    close(outPipe[1]);
    close(errPipe[1]);
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeoutSeconds);
    pollfd fds[2] = {{outPipe[0], POLLIN, 0}, {errPipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&r.out, &r.err};
    int open = 2;
    const auto started = std::chrono::steady_clock::now();
    bool interrupted = false;
    while (open > 0) {
        if (interruptAfterMs >= 0 && !interrupted &&
            std::chrono::steady_clock::now() - started > std::chrono::milliseconds(interruptAfterMs)) {
            kill(pid, interruptSignal);
            interrupted = true;
        }
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                        deadline - std::chrono::steady_clock::now()).count();
        if (left <= 0) {
            r.timedOut = true;
            kill(pid, SIGKILL);
            break;
        }
        int wait = interruptAfterMs >= 0 && !interrupted ? std::min<long>(left, 50) : int(left);
        if (poll(fds, 2, wait) < 0 && errno != EINTR) break;
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            char buf[4096];
            ssize_t n = read(fds[i].fd, buf, sizeof buf);
            if (n > 0) {
                sinks[i]->append(buf, size_t(n));
            } else {
                close(fds[i].fd);
                fds[i].fd = -1;
                --open;
            }
        }
    }
    for (auto& f : fds)
        if (f.fd >= 0) close(f.fd);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    return r;
}

}  // namespace terrell::test
