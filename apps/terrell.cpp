// terrell: a spectral path tracer for scenes moving at relativistic speeds.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "apps/cli/commands.h"
#include "apps/cli/study/study.h"
#include "util/error.h"

namespace {
const char* const kUsage =
    "terrell - spectral path tracer for scenes moving at relativistic speeds\n"
    "\n"
    "usage: terrell <command> [options]\n"
    "\n"
    "commands:\n"
    "  render SCENE.gltf|.glb   render a glTF scene to EXR (and a PNG preview)\n"
    "  merge OUT.exr PARTS...   combine the parts of a split render (sample ranges, tiles)\n"
    "  farm slurm SCENE ...     split a render across a Slurm cluster; farm status, farm retry\n"
    "  compare A.exr B.exr      compare an image with a reference (metrics, --max bounds)\n"
    "  study KIND SCENE         speed-accuracy, stability or sweep studies with CSV and charts\n"
    "  bench  SCENE.gltf|.glb   measure throughput against bare Embree traversal\n"
    "  help [COMMAND]           show help for a command\n"
    "  --version                print the version\n"
    "\n"
    "Run 'terrell help COMMAND' for a command's options.\n";

struct Command {
    const char* name;
    int (*run)(const std::vector<std::string>&);
    const char* const* help;
};
const Command kCommands[] = {
    {"render", terrell::cli::renderCommand, &terrell::cli::kRenderHelp},
    {"merge", terrell::cli::mergeCommand, &terrell::cli::kMergeHelp},
    {"farm", terrell::cli::farmCommand, &terrell::cli::kFarmHelp},
    {"compare", terrell::cli::compareCommand, &terrell::cli::kCompareHelp},
    {"study", terrell::cli::studyCommand, &terrell::cli::kStudyHelp},
    {"bench", terrell::cli::benchCommand, &terrell::cli::kBenchHelp},
};

const Command* find(const std::string& name) {
    for (const Command& c : kCommands)
        if (name == c.name) return &c;
    return nullptr;
}

std::string known() {
    std::string s;
    for (const Command& c : kCommands) s += (s.empty() ? "" : ", ") + std::string(c.name);
    return s;
}
}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "-h" || args[0] == "--help") {
        std::fputs(kUsage, args.empty() ? stderr : stdout);
        return args.empty() ? 1 : 0;
    }
    if (args[0] == "--version") {
        std::printf("terrell %s\n", TERRELL_VERSION);
        return 0;
    }
    std::string command = args[0];
    args.erase(args.begin());
    try {
        if (command == "help") {
            if (args.empty()) {
                std::fputs(kUsage, stdout);
                return 0;
            }
            const Command* c = find(args[0]);
            if (!c) throw terrell::InputError("help: '" + args[0] + "': no such command (commands: " + known() + ")");
            std::fputs(*c->help, stdout);
            if (c->run == terrell::cli::studyCommand) std::fputs(terrell::cli::study::kCommonHelp, stdout);
            return 0;
        }
        const Command* c = find(command);
        if (!c) throw terrell::InputError("'" + command + "': unknown command (commands: " + known() + "; see 'terrell --help')");
        return c->run(args);
    } catch (const terrell::InputError& e) {
        std::fprintf(stderr, "terrell: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "terrell: internal error: %s\n", e.what());
        return 3;
    }
}
