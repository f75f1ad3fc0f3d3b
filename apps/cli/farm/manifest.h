// A render split across a farm, as a folder beside its output: OUT.parts/ holds manifest.json
// (what each task renders), the parts, each task's state and log, and the scripts submitted.
// Tasks, `terrell farm status` and the merge all read the manifest; only the submitting
// command writes it, and each task writes its own state file, so nothing is written twice.
#pragma once
#include <string>
#include <vector>

namespace terrell::cli::farm {

enum class Split { Samples, Tiles, Frames };
const char* name(Split s);
Split parseSplit(const std::string& option, const std::string& value);

struct Task {
    int index = 0;
    std::vector<std::string> args;  // the task's own render arguments (--samples, --crop, --frame-range)
    std::string part;               // its part, for sample and tile splits; empty for frames
    std::string label;              // "samples 0:16", "pixels 0,0,64,12", "frames 0..11"
    int frameBegin = 0, frameEnd = 0;  // frame splits: [begin, end)
};

struct Manifest {
    std::string folder;    // absolute: OUT.parts
    std::string terrell;   // absolute path of the binary that submitted
    std::string scene, output, preview;  // absolute
    Split split = Split::Samples;
    int frames = 1;
    double checkpointSeconds = 60;
    std::vector<std::string> renderArgs;  // common to every task (no -o, --preview for parts)
    std::vector<Task> tasks;
    std::vector<std::string> jobs;  // what was submitted: "array 123", "merge 124", ...

    std::string path() const { return folder + "/manifest.json"; }
    std::string logPath(int task) const;
    std::string statePath(int task) const;
    std::string mergeLogPath() const { return folder + "/logs/merge.log"; }
    // The files a frame task writes (frame k of the output), and its previews.
    std::string frameOutput(int k) const;

    void write() const;                        // atomically
    static Manifest read(const std::string& folderOrOutput);  // InputError naming the file
};

// Task state, written by the task itself (atomically) as it starts and ends.
struct TaskState {
    std::string state = "pending";  // pending (no file), running, done, failed
    std::string host, job;
    int exitCode = 0, attempts = 0;
    double startedAt = 0, endedAt = 0;  // seconds since the epoch
};
TaskState readTaskState(const Manifest& m, int task);
void writeTaskState(const Manifest& m, int task, const TaskState& s);

}  // namespace terrell::cli::farm
