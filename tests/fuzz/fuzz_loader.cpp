// libFuzzer target for the scene loader (io/gltf_loader): every input must either load or end
// in one terrell::InputError. Any other exception, a crash, a hang or a sanitizer report is a
// finding. Built by tests/fuzz/CMakeLists.txt (TERRELL_FUZZ=ON, Clang); run by tests/fuzz/run.sh.
//
// loadGltf takes a path, so each input is written to a file in a per-process temp directory,
// named .glb when it starts with the GLB magic "glTF" and .gltf otherwise.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "io/gltf_loader.h"
#include "util/error.h"

namespace {

struct TempDir {
    std::string path;
    TempDir() {
        const char* base = std::getenv("TMPDIR");
        std::string pattern = std::string(base && *base ? base : "/tmp") + "/terrell-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) {
            std::perror("fuzz_loader: mkdtemp");
            std::abort();
        }
        path = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

const std::string& tempDir() {
    static TempDir dir;  // removed at normal exit; libFuzzer's crash exits leave it in /tmp
    return dir.path;
}

bool writeFile(const std::string& path, const uint8_t* data, size_t size) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = tempDir() + "/input" + (glb ? ".glb" : ".gltf");
    if (!writeFile(path, data, size)) {
        std::perror("fuzz_loader: writing the input");
        std::abort();
    }
    try {
        terrell::SceneDesc scene = terrell::loadGltf(path, terrell::LoadOptions{});
        (void)scene;
    } catch (const terrell::InputError&) {
        // The expected outcome for a malformed scene.
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz_loader: loadGltf threw a non-InputError: %s\n", e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "fuzz_loader: loadGltf threw a non-std::exception\n");
        std::abort();
    }
    std::remove(path.c_str());
    return 0;
}
