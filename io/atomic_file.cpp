#include "io/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>

#include "util/error.h"

namespace terrell {

SplitPath splitPath(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return {".", path};
    return {slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1)};
}

std::string targetProblem(const std::string& path) {
    if (path.empty()) return "empty file name";
    const SplitPath sp = splitPath(path);
    if (sp.name.empty() || sp.name == "." || sp.name == "..") return "not a file name";
    struct stat st {};
    if (::stat(sp.dir.c_str(), &st) != 0)
        return "folder " + sp.dir + " " +
               (errno == ENOENT ? std::string("does not exist") : std::strerror(errno));
    if (!S_ISDIR(st.st_mode)) return sp.dir + " is not a folder";
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return "is a folder";
    return "";
}

std::string temporaryPathFor(const std::string& path) {
    const SplitPath sp = splitPath(path);
    std::random_device rd;
    const unsigned long long r = (static_cast<unsigned long long>(rd()) << 32) ^ rd();
    std::ostringstream s;
    s << (sp.dir == "/" ? "" : sp.dir) << "/." << sp.name << ".tmp-" << ::getpid() << "-"
      << std::hex << r;
    return s.str();
}

std::string renameIntoPlace(const std::string& tmp, const std::string& path) {
    if (std::rename(tmp.c_str(), path.c_str()) == 0) return "";
    const std::string reason = std::string("cannot rename into place: ") + std::strerror(errno);
    std::remove(tmp.c_str());
    return reason;
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
    if (std::string problem = targetProblem(path); !problem.empty()) throw InputError(path + ": " + problem);
    const std::string tmp = temporaryPathFor(path);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw InputError(path + ": " + std::strerror(errno));
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed) {
        std::remove(tmp.c_str());
        throw InputError(path + ": cannot write: " + std::strerror(errno));
    }
    if (std::string reason = renameIntoPlace(tmp, path); !reason.empty()) throw InputError(path + ": " + reason);
}

}  // namespace terrell
