#include "apps/cli/study/study.h"

#include <tbb/global_control.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/job/scene_setup.h"
#include "core/doppler_rule.h"
#include "core/scene.h"
#include "core/visibility.h"
#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "io/gltf_loader.h"
#include "io/image_output.h"
#include "spectral/rgb2spec.h"
#include "util/child_process.h"
#include "util/data_path.h"

namespace terrell::cli::study {

namespace fs = std::filesystem;

const char* const kCommonHelp =
    "common options:\n"
    "  -o, --out DIR            folder for the CSV, chart and cached reference\n"
    "                           (default study-KIND-SCENE)\n"
    "  --width W, --height H    image size (default 96 wide, height from the camera's aspect)\n"
    "  --camera NAME, --time T, --velocity NAME=bx,by,bz, --max-depth N, --seed N   as for render\n"
    "  --threads N              worker threads (default: all cores)\n"
    "  --no-chart               write the CSV and the table only (no matplotlib needed)\n";

class ThreadLimit {
public:
    explicit ThreadLimit(int n)
        : control_(tbb::global_control::max_allowed_parallelism, size_t(n)) {}

private:
    tbb::global_control control_;
};

bool parseCommon(Args& a, const std::string& arg, CommonOptions& o) {
    if (arg == "-o" || arg == "--out") o.outDir = a.value(arg);
    else if (arg == "--width") o.width = parseInt(arg, a.value(arg), 1, 4096);
    else if (arg == "--height") o.height = parseInt(arg, a.value(arg), 1, 4096);
    else if (arg == "--camera") o.camera = a.value(arg);
    else if (arg == "--time") o.time = parseDouble(arg, a.value(arg));
    else if (arg == "--velocity") o.load.velocityOverrides.insert(parseVelocity(arg, a.value(arg)));
    else if (arg == "--max-depth") o.maxDepth = parseInt(arg, a.value(arg), 1, 1000);
    else if (arg == "--seed") o.seed = parseSeed(arg, a.value(arg));
    else if (arg == "--threads") o.threads = parseInt(arg, a.value(arg), 1, 1024);
    else if (arg == "--no-chart") o.chart = false;
    else if (!arg.empty() && arg[0] != '-' && o.scene.empty()) o.scene = arg;
    else return false;
    return true;
}

double RunResult::outsideShare() const {
    unsigned long long outside = 0, all = 0;
    for (const auto& s : lookups) {
        outside += s.outside;
        all += s.lookups;
    }
    return all ? double(outside) / double(all) : 0.0;
}

double RunResult::meanY() const {
    double sum = 0;
    for (size_t i = 1; i < xyz.size(); i += 3) sum += xyz[i];
    return xyz.empty() ? 0.0 : sum / double(xyz.size() / 3);
}

Study::Study(const CommonOptions& options, const std::string& kind) : o_(options), kind_(kind) {
    if (o_.scene.empty()) throw InputError("study " + kind + ": no scene given (see 'terrell help study')");
    if (o_.threads > 0) threads_ = std::make_unique<ThreadLimit>(o_.threads);
    preloadRgb2SpecTable();
    desc_ = loadGltf(o_.scene, o_.load);
    camera_ = chooseCamera(desc_, o_.camera, true);
    resolveApparentAnchors(desc_, camera_, o_.time);
    width_ = o_.width == 0 && o_.height == 0 ? 96 : o_.width;
    height_ = o_.height;
    resolveResolution(camera_, &width_, &height_);
    if (o_.outDir.empty()) o_.outDir = "study-" + kind + "-" + fs::path(o_.scene).stem().string();
    std::error_code ec;
    fs::create_directories(o_.outDir, ec);
    if (ec) throw InputError("--out: '" + o_.outDir + "': cannot create the folder: " + ec.message());
    checkWritable(path("results.csv"));
}

Study::~Study() = default;

std::string Study::path(const std::string& file) const { return (fs::path(o_.outDir) / file).string(); }

RunResult Study::render(const Scene& scene, const Run& run) const {
    return render(scene, run, camera_, width_, height_, o_.time);
}

RunResult Study::render(const Scene& scene, const Run& run, const CameraDesc& cameraDesc, int width,
                        int height, double cameraTime) const {
    requireMovingObserverSupport(run.model, cameraDesc.velocity);
    Camera camera(cameraDesc, width, height, cameraTime);
    Model model(scene, run.model, viewOf(camera));
    Film film(width, height, run.aovs, run.bins);
    RenderSettings s;
    s.spp = run.spp;
    s.wavelengths = run.wavelengths;
    s.seed = o_.seed;
    s.integrator.maxDepth = o_.maxDepth;
    resetSpectrumLookupStats();
    RunResult r;
    r.stats = terrell::render(scene, model, camera, s, film);
    r.lookups = allSpectrumLookupStats();
    ImageOutput out;
    out.strings["terrell:model"] = run.model.modelName();
    out.strings["terrell:geometry"] = model.visibility->name();
    out.strings["terrell:doppler"] = model.doppler->name();
    out.strings["terrell:sceneHash"] = desc_.contentHash;
    out.ints["terrell:spp"] = r.stats.sppCompleted;
    r.image = exrImageOf(film, colour_, out);
    r.xyz = film.xyz();
    r.error = estimateError(film);
    r.errors.reserve(size_t(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) r.errors.push_back(film.error(x, y));
    return r;
}

ExrImage Study::reference(const Scene& scene, const Run& run, const std::string& file) const {
    // Everything the reference depends on, in one string: a cached file is used only if it
    // carries the same key.
    std::string key = desc_.contentHash + " camera " + camera_.name + " t " + cell(o_.time) +
                      " size " + std::to_string(width_) + "x" + std::to_string(height_) + " spp " +
                      std::to_string(run.spp) + " wavelengths " + std::to_string(run.wavelengths) +
                      " depth " + std::to_string(o_.maxDepth) + " seed " + std::to_string(o_.seed) +
                      " spectral " + run.bins.text() + " model " + run.model.modelName() + " " +
                      name(run.model.geometry) + " " + name(run.model.doppler) + " aovs " +
                      run.aovs.names();
    for (const auto& g : scene.groups())
        key += " beta " + cell(g.boost().beta().x) + "," + cell(g.boost().beta().y) + "," +
               cell(g.boost().beta().z);
    const std::string p = path(file);
    if (fs::exists(p)) {
        try {
            ExrImage cached = readExr(p);
            if (cached.strings["terrell:studyKey"] == key) return cached;
        } catch (const InputError&) {
            // unreadable: render it again
        }
    }
    std::fprintf(stderr, "terrell study: rendering the reference (%d spp) to %s\n", run.spp, p.c_str());
    RunResult r = render(scene, run);
    r.image.strings["terrell:studyKey"] = key;
    writeExr(p, r.image);
    return r.image;
}

ImageComparison Study::score(const ExrImage& reference, const ExrImage& test) const {
    CompareOptions options;
    options.crossModel = true;
    return compareImages(reference, "reference", test, "render", colour_, options);
}

std::string cell(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

double metric(const ImageComparison& c, const std::string& name) {
    auto v = c.metric(name);
    return v ? *v : std::nan("");
}

void Study::writeCsv(const std::string& file, const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) const {
    std::string text;
    auto line = [&](const std::vector<std::string>& cells) {
        for (size_t i = 0; i < cells.size(); ++i) {
            const std::string& c = cells[i];
            bool quote = c.find_first_of(",\"\n") != std::string::npos;
            std::string q = c;
            if (quote) {
                q.clear();
                for (char ch : c) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
                q = "\"" + q + "\"";
            }
            text += (i ? "," : "") + q;
        }
        text += "\n";
    };
    line(header);
    for (const auto& r : rows) line(r);
    const std::string p = path(file), tmp = p + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out) throw InputError(p + ": cannot write the CSV");
    }
    fs::rename(tmp, p);
}

void Study::chart(const std::string& kind, const std::string& csv, const std::string& title) const {
    if (!o_.chart) return;
    // Debian's python3 is the one with matplotlib (a user's own python3 may come first on PATH).
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string script = dataPath("../apps/study_plot.py");
    std::vector<std::string> args = {python, script, kind, path(csv), path("chart"),
                                     "--cie", dataPath("cie1931_2deg_360_830_1nm.csv"),
                                     "--title", title};
    const ChildResult run = runChild(args);
    if (!run.started) throw InputError("chart: " + run.error);
    if (run.exitCode != 0)
        throw InputError("chart: " + script + " failed (exit " + std::to_string(run.exitCode) +
                         "); it needs Debian's python3-matplotlib (apt-get install -y "
                         "python3-matplotlib), or pass --no-chart; the CSV is in " + path(csv));
}

}  // namespace terrell::cli::study
