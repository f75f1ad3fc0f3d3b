#include "apps/cli/farm/manifest.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "apps/job/render_job.h"
#include "io/atomic_file.h"
#include "util/error.h"

namespace terrell::cli::farm {

using Json = nlohmann::json;
namespace fs = std::filesystem;

const char* name(Split s) {
    switch (s) {
        case Split::Samples: return "samples";
        case Split::Tiles: return "tiles";
        case Split::Frames: return "frames";
    }
    return "?";
}

Split parseSplit(const std::string& option, const std::string& value) {
    if (value == "samples") return Split::Samples;
    if (value == "tiles") return Split::Tiles;
    if (value == "frames") return Split::Frames;
    throw InputError(option + ": '" + value + "': unknown split (samples, tiles, frames)");
}

std::string Manifest::logPath(int task) const {
    char name[32];
    std::snprintf(name, sizeof name, "/logs/task-%04d.log", task);
    return folder + name;
}

std::string Manifest::statePath(int task) const {
    char name[32];
    std::snprintf(name, sizeof name, "/state/task-%04d.json", task);
    return folder + name;
}

std::string Manifest::frameOutput(int k) const { return frameName(output, k, frames); }

void Manifest::write() const {
    Json j;
    j["version"] = 1;
    j["folder"] = folder;
    j["terrell"] = terrell;
    j["scene"] = scene;
    j["output"] = output;
    j["preview"] = preview;
    j["split"] = name(split);
    j["frames"] = frames;
    j["checkpointSeconds"] = checkpointSeconds;
    j["renderArgs"] = renderArgs;
    j["jobs"] = jobs;
    Json ts = Json::array();
    for (const Task& t : tasks)
        ts.push_back({{"index", t.index}, {"args", t.args}, {"part", t.part}, {"label", t.label},
                      {"frameBegin", t.frameBegin}, {"frameEnd", t.frameEnd}});
    j["tasks"] = ts;
    writeFileAtomically(path(), j.dump(2) + "\n");
}

Manifest Manifest::read(const std::string& folderOrOutput) {
    std::string folder = folderOrOutput;
    if (fs::path(folder).extension() == ".exr") folder = fs::path(folder).replace_extension(".parts").string();
    const std::string path = folder + "/manifest.json";
    std::ifstream in(path);
    if (!in) throw InputError(path + ": no farm manifest here (was the render submitted with 'terrell farm slurm'?)");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Manifest m;
    try {
        const Json j = Json::parse(text);
        if (j.at("version").get<int>() != 1) throw InputError(path + ": version: unknown manifest version");
        m.folder = j.at("folder").get<std::string>();
        m.terrell = j.at("terrell").get<std::string>();
        m.scene = j.at("scene").get<std::string>();
        m.output = j.at("output").get<std::string>();
        m.preview = j.at("preview").get<std::string>();
        m.split = parseSplit(path + ": split", j.at("split").get<std::string>());
        m.frames = j.at("frames").get<int>();
        m.checkpointSeconds = j.at("checkpointSeconds").get<double>();
        m.renderArgs = j.at("renderArgs").get<std::vector<std::string>>();
        m.jobs = j.at("jobs").get<std::vector<std::string>>();
        for (const Json& t : j.at("tasks"))
            m.tasks.push_back({t.at("index").get<int>(), t.at("args").get<std::vector<std::string>>(),
                               t.at("part").get<std::string>(), t.at("label").get<std::string>(),
                               t.at("frameBegin").get<int>(), t.at("frameEnd").get<int>()});
    } catch (const Json::exception& e) {
        throw InputError(path + ": not a terrell farm manifest: " + e.what());
    }
    return m;
}

TaskState readTaskState(const Manifest& m, int task) {
    TaskState s;
    std::ifstream in(m.statePath(task));
    if (!in) return s;
    try {
        const Json j = Json::parse(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
        s.state = j.at("state").get<std::string>();
        s.host = j.value("host", "");
        s.job = j.value("job", "");
        s.exitCode = j.value("exitCode", 0);
        s.attempts = j.value("attempts", 0);
        s.startedAt = j.value("startedAt", 0.0);
        s.endedAt = j.value("endedAt", 0.0);
    } catch (const Json::exception& e) {
        s.state = "unreadable";
    }
    return s;
}

void writeTaskState(const Manifest& m, int task, const TaskState& s) {
    Json j = {{"state", s.state},         {"host", s.host},           {"job", s.job},
              {"exitCode", s.exitCode},   {"attempts", s.attempts},   {"startedAt", s.startedAt},
              {"endedAt", s.endedAt}};
    writeFileAtomically(m.statePath(task), j.dump(2) + "\n");
}

}  // namespace terrell::cli::farm
