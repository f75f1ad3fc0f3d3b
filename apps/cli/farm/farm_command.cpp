// terrell farm: a render split into tasks on a Slurm cluster, merged by a job that depends on
// them, followed and repaired from its manifest (apps/cli/farm/manifest.h).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "apps/cli/commands.h"
#include "apps/cli/farm/manifest.h"
#include "apps/cli/farm/slurm.h"
#include "apps/cli/options.h"
#include "apps/job/scene_setup.h"
#include "io/atomic_file.h"
#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "io/film_state.h"
#include "io/gltf_loader.h"
#include "util/error.h"

namespace terrell::cli {

const char* const kFarmHelp =
    "usage: terrell farm slurm SCENE.gltf [render options] -o OUT.exr --tasks N [farm options]\n"
    "       terrell farm status OUT.exr      what each task has done\n"
    "       terrell farm retry OUT.exr       re-submit the tasks that did not finish, and the merge\n"
    "\n"
    "Splits a render into N Slurm array tasks — by sample range (the default), by tile (bands of\n"
    "rows) or, for a motion picture, by frame range — and submits the merge as a job that runs\n"
    "after all of them (--dependency=afterok). The parts, each task's log and state, the scripts\n"
    "and a manifest (manifest.json: tasks, ranges, jobs) go to OUT.parts/ beside OUT.exr; the\n"
    "merged image is OUT.exr (frames: OUT.0000.exr ...). The merge equals the render one process\n"
    "makes with the same options (see 'terrell help merge').\n"
    "\n"
    "Nothing is lost when a task dies: each writes its part with its film state every\n"
    "--checkpoint seconds and when Slurm stops it (SIGTERM: scancel, scontrol requeue, a time\n"
    "limit); a task run again (scontrol requeue JOB_INDEX, or 'terrell farm retry') resumes its\n"
    "part, and a task whose part is complete does nothing.\n"
    "\n"
    "farm options:\n"
    "  --tasks N                number of array tasks (required)\n"
    "  --split samples|tiles|frames   how to split (default: frames with --frames, else samples)\n"
    "  --checkpoint SECONDS     how often tasks save their part (default 60)\n"
    "  --partition P, --time T, --account A, --cpus-per-task C, --mem M\n"
    "                           the sbatch options of both jobs (tasks render on C threads)\n"
    "  --sbatch-arg ARG         any other sbatch option, e.g. --sbatch-arg=--qos=low (repeatable)\n"
    "  --dry-run                print both scripts and the tasks; write and submit nothing\n"
    "\n"
    "Render options are those of 'terrell render', except --samples, --crop, --frame-range,\n"
    "--resume and --checkpoint, which the farm sets per task. --preview is made by the merge\n"
    "(frames: by each task).\n"
    "\n"
    "example:\n"
    "  terrell farm slurm car.gltf --spp 4096 --width 3840 -o out/car.exr --tasks 64 --time 2:00:00\n"
    "  terrell farm status out/car.exr\n";

namespace {

namespace fs = std::filesystem;
using namespace farm;

double now() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string absolute(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

// Render options the farm sets itself, per task.
bool farmOwned(const std::string& arg) {
    return arg == "--samples" || arg == "--crop" || arg == "--frame-range" || arg == "--resume" ||
           arg == "--checkpoint";
}

// Splits [0, n) into `parts` contiguous ranges as equal as integers allow.
std::vector<std::pair<int, int>> evenRanges(int n, int parts) {
    std::vector<std::pair<int, int>> r;
    for (int i = 0; i < parts; ++i) r.push_back({int((long long)n * i / parts), int((long long)n * (i + 1) / parts)});
    return r;
}

// The part of a sample or tile task: complete (its whole range), partial (resumable), absent.
enum class PartState { Absent, Partial, Complete };
PartState partState(const std::string& path) {
    if (!fs::exists(path)) return PartState::Absent;
    const ExrImage h = readExrHeader(path);
    auto samples = h.strings.find("terrell:samples");
    auto spp = h.ints.find("terrell:spp");
    int a = 0, b = 0;
    if (samples == h.strings.end() || spp == h.ints.end() || std::sscanf(samples->second.c_str(), "%d:%d", &a, &b) != 2)
        throw InputError(path + ": not a terrell image (no terrell:samples / terrell:spp)");
    if (spp->second >= b - a) return PartState::Complete;
    return hasFilmState(h) ? PartState::Partial : PartState::Absent;
}

int submit(const std::vector<std::string>& argv) {
    std::vector<std::string> renderArgs;
    SlurmOptions slurm;
    slurm.workingDir = fs::current_path().string();
    int tasks = 0;
    std::optional<Split> split;
    double checkpoint = 60;
    bool dryRun = false;
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (arg == "-h" || arg == "--help") {
            std::fputs(kFarmHelp, stdout);
            return 0;
        } else if (arg == "--tasks") tasks = parseInt(arg, a.value(arg), 1, 100000);
        else if (arg == "--split") split = parseSplit(arg, a.value(arg));
        else if (arg == "--checkpoint") {
            checkpoint = parseDouble(arg, a.value(arg));
            if (!(checkpoint > 0)) throw InputError(arg + ": must be > 0 seconds");
        } else if (arg == "--partition" || arg == "--time" || arg == "--account" || arg == "--mem")
            slurm.directives.push_back(arg + "=" + a.value(arg));
        else if (arg == "--cpus-per-task")
            slurm.directives.push_back(arg + "=" + std::to_string(parseInt(arg, a.value(arg), 1, 4096)));
        else if (arg == "--sbatch-arg") slurm.directives.push_back(a.value(arg));
        else if (arg.rfind("--sbatch-arg=", 0) == 0) slurm.directives.push_back(arg.substr(13));
        else if (arg == "--dry-run") dryRun = true;
        else if (farmOwned(arg)) throw InputError(arg + ": set by the farm for each task; not a farm option");
        else renderArgs.push_back(arg);
    }
    if (tasks == 0) throw InputError("farm slurm: --tasks N is required (see 'terrell help farm')");
    const RenderRequest r = renderRequestFrom(renderArgs);  // every render option checked now
    const Split how = split ? *split : r.frames > 1 ? Split::Frames : Split::Samples;

    Manifest m;
    m.output = absolute(r.output);
    m.folder = fs::path(m.output).replace_extension(".parts").string();
    m.terrell = fs::read_symlink("/proc/self/exe").string();
    m.scene = absolute(r.scene);
    m.preview = r.preview.empty() ? "" : absolute(r.preview);
    m.split = how;
    m.frames = r.frames;
    m.checkpointSeconds = checkpoint;
    // Task arguments: the user's, with the scene and output made absolute and, for parts, no
    // preview (the merge makes it).
    for (size_t i = 0; i < renderArgs.size(); ++i) {
        const std::string& arg = renderArgs[i];
        if ((arg == "-o" || arg == "--output") && i + 1 < renderArgs.size()) {
            ++i;
        } else if (arg == "--preview" && i + 1 < renderArgs.size()) {
            if (how == Split::Frames) m.renderArgs.insert(m.renderArgs.end(), {"--preview", m.preview});
            ++i;
        } else {
            m.renderArgs.push_back(arg == r.scene ? m.scene : arg);
        }
    }
    if (how == Split::Frames) m.renderArgs.insert(m.renderArgs.end(), {"-o", m.output});

    auto plan = [&](int n, int count, const char* what) {
        if (tasks > count)
            throw InputError("--tasks " + std::to_string(tasks) + ": more tasks than " + what + " (" +
                             std::to_string(count) + ")");
        return evenRanges(n, tasks);
    };
    if (how == Split::Samples) {
        for (auto [lo, hi] : plan(r.settings.spp, r.settings.spp, "samples per pixel (--spp)")) {
            Task t{int(m.tasks.size()), {"--samples", std::to_string(lo) + ":" + std::to_string(hi)}, "", "", 0, 0};
            t.label = "samples " + std::to_string(lo) + ":" + std::to_string(hi);
            m.tasks.push_back(t);
        }
    } else if (how == Split::Tiles) {
        // The image size needs the camera: read the scene (no BVH) as the render will.
        SceneDesc desc = loadGltf(r.scene, r.load);
        CameraDesc camera = chooseCamera(desc, r.camera, true);
        int w = r.width, h = r.height;
        resolveResolution(camera, &w, &h);
        for (auto [lo, hi] : plan(h, h, "rows")) {
            const std::string crop = "0," + std::to_string(lo) + "," + std::to_string(w) + "," + std::to_string(hi);
            m.tasks.push_back({int(m.tasks.size()), {"--crop", crop}, "", "pixels " + crop, 0, 0});
        }
    } else {
        if (r.frames < 2) throw InputError("--split frames: needs a motion picture (--frames N --frame-dt DT)");
        for (auto [lo, hi] : plan(r.frames, r.frames, "frames (--frames)"))
            m.tasks.push_back({int(m.tasks.size()), {}, "", "frames " + std::to_string(lo) + ".." + std::to_string(hi - 1),
                               lo, hi});
    }
    char part[32];
    for (Task& t : m.tasks)
        if (how != Split::Frames) {
            std::snprintf(part, sizeof part, "/parts/part-%04d.exr", t.index);
            t.part = m.folder + part;
        }

    const std::string taskFile = m.folder + "/task.sbatch", finishFile = m.folder + "/merge.sbatch";
    if (dryRun) {
        std::printf("# %s (job array, %zu tasks)\n%s\n", taskFile.c_str(), m.tasks.size(), taskScript(m, slurm).c_str());
        std::printf("# %s (submitted with --dependency=afterok:<array job>)\n%s\n", finishFile.c_str(),
                    finishScript(m, slurm).c_str());
        std::printf("# tasks: terrell render %s ...\n", m.scene.c_str());
        for (const Task& t : m.tasks)
            std::printf("#   %4d  %s%s%s\n", t.index, t.label.c_str(), t.part.empty() ? "" : " -> ", t.part.c_str());
        return 0;
    }
    if (fs::exists(m.path()))
        throw InputError(m.folder + ": a render was already submitted here (terrell farm status " + m.output +
                         "; terrell farm retry " + m.output + "); remove the folder to start again");
    for (const char* sub : {"", "/logs", "/state", "/parts"}) fs::create_directories(m.folder + sub);
    checkWritable(m.output);
    writeFileAtomically(taskFile, taskScript(m, slurm));
    writeFileAtomically(finishFile, finishScript(m, slurm));
    m.write();  // before submitting: a task that starts at once finds it
    const std::string array = sbatch(taskFile, {});
    m.jobs.push_back("array " + array);
    m.write();
    const std::string merge = sbatch(finishFile, {"--dependency=afterok:" + array});
    m.jobs.push_back("merge " + merge);
    m.write();
    std::fprintf(stderr,
                 "terrell: submitted %zu tasks (%s) as job array %s, and %s as job %s after them\n"
                 "  folder  %s (manifest.json, logs/, parts/)\n"
                 "  follow  terrell farm status %s\n",
                 m.tasks.size(), name(how), array.c_str(), how == Split::Frames ? "the check" : "the merge",
                 merge.c_str(), m.folder.c_str(), m.output.c_str());
    return 0;
}

// One array task: render its range, resuming its part if an earlier attempt left one.
int runTask(const std::vector<std::string>& argv) {
    if (argv.size() != 2) throw InputError("farm task: expected FOLDER INDEX");
    const Manifest m = Manifest::read(argv[0]);
    const int index = parseInt("farm task INDEX", argv[1], 0, int(m.tasks.size()) - 1);
    const Task& task = m.tasks[size_t(index)];
    TaskState st = readTaskState(m, index);
    st.state = "running";
    st.attempts += 1;
    char host[256] = "";
    gethostname(host, sizeof host - 1);
    st.host = host;
    // Slurm's name for an array task is ARRAYJOB_INDEX (what squeue and scontrol take).
    const char *job = std::getenv("SLURM_JOB_ID"), *array = std::getenv("SLURM_ARRAY_JOB_ID"),
               *arrayTask = std::getenv("SLURM_ARRAY_TASK_ID");
    st.job = array && arrayTask ? std::string(array) + "_" + arrayTask : job ? job : "";
    st.startedAt = now();
    st.endedAt = 0;
    writeTaskState(m, index, st);
    std::fprintf(stderr, "terrell: farm task %d (%s), attempt %d, on %s, job %s\n", index, task.label.c_str(),
                 st.attempts, host, st.job.c_str());

    std::vector<std::string> common = m.renderArgs;
    if (const char* cpus = std::getenv("SLURM_CPUS_PER_TASK")) common.insert(common.end(), {"--threads", cpus});
    common.insert(common.end(), {"--progress", "log", "--checkpoint", std::to_string(m.checkpointSeconds)});
    int status = 0;
    try {
        auto renderWith = [&](std::vector<std::string> args, const std::string& file) {
            switch (partState(file)) {
                case PartState::Complete:
                    std::fprintf(stderr, "terrell: %s is complete; nothing to do\n", file.c_str());
                    return 0;
                case PartState::Partial:
                    std::fprintf(stderr, "terrell: resuming %s\n", file.c_str());
                    args.insert(args.end(), {"--resume", file});
                    break;
                case PartState::Absent: break;
            }
            return renderCommand(args);
        };
        if (m.split == Split::Frames) {
            for (int k = task.frameBegin; k < task.frameEnd && status == 0; ++k) {
                std::vector<std::string> args = common;
                args.insert(args.end(), {"--frame-range", std::to_string(k) + ":" + std::to_string(k + 1)});
                status = renderWith(args, m.frameOutput(k));
            }
        } else {
            std::vector<std::string> args = common;
            args.insert(args.end(), task.args.begin(), task.args.end());
            args.insert(args.end(), {"-o", task.part});
            status = renderWith(args, task.part);
        }
    } catch (const InputError& e) {
        std::fprintf(stderr, "terrell: error: %s\n", e.what());
        status = 1;
    }
    st.state = status == 0 ? "done" : status == 130 ? "stopped" : "failed";
    st.exitCode = status;
    st.endedAt = now();
    writeTaskState(m, index, st);
    std::fprintf(stderr, "terrell: farm task %d %s (exit %d)\n", index, st.state.c_str(), status);
    return status;
}

// After every task: the merge, or for a motion picture the check that every frame is whole.
int finish(const std::vector<std::string>& argv) {
    if (argv.size() != 1) throw InputError("farm finish: expected FOLDER");
    const Manifest m = Manifest::read(argv[0]);
    if (m.split == Split::Frames) {
        int missing = 0;
        for (int k = 0; k < m.frames; ++k)
            if (partState(m.frameOutput(k)) != PartState::Complete) {
                std::fprintf(stderr, "terrell: error: %s: missing or incomplete\n", m.frameOutput(k).c_str());
                ++missing;
            }
        if (missing) return 1;
        std::fprintf(stderr, "terrell: all %d frames of %s are complete\n", m.frames, m.output.c_str());
        return 0;
    }
    std::vector<std::string> args = {m.output};
    for (const Task& t : m.tasks) args.push_back(t.part);
    if (!m.preview.empty()) args.insert(args.end(), {"--preview", m.preview});
    return mergeCommand(args);
}

int status(const std::vector<std::string>& argv) {
    if (argv.size() != 1) throw InputError("farm status: expected OUT.exr or its .parts folder");
    const Manifest m = Manifest::read(argv[0]);
    std::vector<std::string> jobIds;
    for (const std::string& j : m.jobs) jobIds.push_back(j.substr(j.find(' ') + 1));
    const auto queue = squeueStates(jobIds);
    std::string arrays;
    for (const std::string& j : m.jobs)
        if (j.rfind("array ", 0) == 0) arrays = j.substr(6);  // the latest array
    std::printf("%s: %zu tasks by %s, jobs:", m.output.c_str(), m.tasks.size(), name(m.split));
    for (const std::string& j : m.jobs) std::printf(" %s%s", j.c_str(), &j == &m.jobs.back() ? "" : ",");
    std::printf("\n  task  %-28s %-9s %-8s %-12s %s\n", "range", "state", "attempts", "host", "log");
    int done = 0;
    for (const Task& t : m.tasks) {
        TaskState st = readTaskState(m, t.index);
        std::string state = st.state;
        for (const std::string& j : jobIds)
            if (auto q = queue.find(j + "_" + std::to_string(t.index)); q != queue.end()) {
                state = q->second == "PENDING" ? "queued" : q->second == "RUNNING" ? "running" : state;
            }
        if (st.state == "done") ++done;
        std::printf("  %4d  %-28s %-9s %-8d %-12s %s\n", t.index, t.label.c_str(), state.c_str(), st.attempts,
                    st.host.c_str(), m.logPath(t.index).c_str());
    }
    const bool merged = m.split == Split::Frames ? done == int(m.tasks.size()) : fs::exists(m.output);
    std::printf("  %d of %zu tasks done; %s %s\n", done, m.tasks.size(), m.output.c_str(),
                merged ? (m.split == Split::Frames ? "frames complete" : "merged") : "not yet merged");
    if (done < int(m.tasks.size()) && !arrays.empty() && queue.empty())
        std::printf("  nothing queued: 'terrell farm retry %s' re-submits the unfinished tasks\n", m.output.c_str());
    return 0;
}

// Re-submits what did not finish: the tasks not done (a new array over their indices) and the
// merge after them; a merge still waiting on the old array, which can no longer succeed, is
// cancelled.
int retry(const std::vector<std::string>& argv) {
    if (argv.size() != 1) throw InputError("farm retry: expected OUT.exr or its .parts folder");
    Manifest m = Manifest::read(argv[0]);
    std::string list;
    for (const Task& t : m.tasks)
        if (readTaskState(m, t.index).state != "done") list += (list.empty() ? "" : ",") + std::to_string(t.index);
    for (const std::string& j : m.jobs)
        if (j.rfind("merge ", 0) == 0) scancel(j.substr(6));
    std::vector<std::string> mergeOptions;
    if (!list.empty()) {
        const std::string array = sbatch(m.folder + "/task.sbatch", {"--array=" + list});
        m.jobs.push_back("array " + array);
        mergeOptions.push_back("--dependency=afterok:" + array);
        std::fprintf(stderr, "terrell: re-submitted tasks %s as job array %s\n", list.c_str(), array.c_str());
    }
    const std::string merge = sbatch(m.folder + "/merge.sbatch", mergeOptions);
    m.jobs.push_back("merge " + merge);
    m.write();
    std::fprintf(stderr, "terrell: the merge is job %s\n", merge.c_str());
    return 0;
}

}  // namespace

int farmCommand(const std::vector<std::string>& argv) {
    if (argv.empty() || argv[0] == "-h" || argv[0] == "--help") {
        std::fputs(kFarmHelp, stdout);
        return argv.empty() ? 1 : 0;
    }
    const std::vector<std::string> rest(argv.begin() + 1, argv.end());
    if (argv[0] == "slurm") return submit(rest);
    if (argv[0] == "status") return status(rest);
    if (argv[0] == "retry") return retry(rest);
    if (argv[0] == "task") return runTask(rest);      // run by the array job
    if (argv[0] == "finish") return finish(rest);     // run by the merge job
    throw InputError("farm: '" + argv[0] + "': unknown farm command (slurm, status, retry)");
}

}  // namespace terrell::cli
