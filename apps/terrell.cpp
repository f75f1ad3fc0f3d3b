// terrell: a spectral path tracer for scenes moving at relativistic speeds.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "apps/cli/commands.h"
#include "core/error.h"

namespace {
const char* const kUsage =
    "terrell - spectral path tracer for scenes moving at relativistic speeds\n"
    "\n"
    "usage: terrell <command> [options]\n"
    "\n"
    "commands:\n"
    "  render SCENE.gltf|.glb   render a glTF scene to EXR (and a PNG preview)\n"
    "  bench  SCENE.gltf|.glb   measure throughput against bare Embree traversal\n"
    "  compare A.exr B.exr      compare an image with a reference (metrics, --max bounds)\n"
    "  help [COMMAND]           show help for a command\n"
    "\n"
    "Run 'terrell help render' for the render options, 'terrell help compare' for compare's.\n";
}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "-h" || args[0] == "--help") {
        std::fputs(kUsage, args.empty() ? stderr : stdout);
        return args.empty() ? 2 : 0;
    }
    std::string command = args[0];
    args.erase(args.begin());
    try {
        if (command == "render") return terrell::cli::renderCommand(args);
        if (command == "bench") return terrell::cli::benchCommand(args);
        if (command == "compare") return terrell::cli::compareCommand(args);
        if (command == "help") {
            if (!args.empty() && args[0] == "render") std::fputs(terrell::cli::kRenderHelp, stdout);
            else if (!args.empty() && args[0] == "bench") std::fputs(terrell::cli::kBenchHelp, stdout);
            else if (!args.empty() && args[0] == "compare") std::fputs(terrell::cli::kCompareHelp, stdout);
            else std::fputs(kUsage, stdout);
            return 0;
        }
        std::fprintf(stderr, "terrell: error: unknown command '%s' (try 'terrell --help')\n",
                     command.c_str());
        return 2;
    } catch (const terrell::InputError& e) {
        std::fprintf(stderr, "terrell: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "terrell: internal error: %s\n", e.what());
        return 3;
    }
}
