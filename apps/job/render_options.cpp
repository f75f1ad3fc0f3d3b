#include "apps/job/render_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "apps/job/option_values.h"

namespace terrell {

namespace {

// "A:B" with 0 <= A < B; InputError naming the option otherwise.
std::pair<int, int> parseRange(const std::string& option, const std::string& value, const char* what) {
    int lo, hi;
    char extra;
    if (std::sscanf(value.c_str(), "%d:%d%c", &lo, &hi, &extra) != 2 || lo < 0 || hi <= lo)
        throw InputError(option + ": '" + value + "': expected A:B, the " + what + " [A, B) with 0 <= A < B");
    return {lo, hi};
}

const std::set<std::string> kValueOptions = {
    "-o", "--output", "--preview", "--colorspace", "--ocio-config", "--aov", "--spectral", "--exposure",
    "--view", "--width", "--height", "--spp", "--samples", "--crop", "--resume", "--checkpoint",
    "--wavelengths", "--max-depth", "--seed", "--threads", "--camera", "--time", "--frames",
    "--frame-range", "--model", "--geometry", "--doppler", "--slice-dt", "--epsilon", "--max-slices",
    "--frame-dt", "--tolerance", "--light-sampling", "--velocity", "--camera-velocity", "--time-limit",
    "--max-memory", "--target-error"};
const std::set<std::string> kFlags = {"--half", "--allow-external-files"};

}  // namespace

void requireExtension(const std::string& option, const std::string& path, const char* ext) {
    if (std::filesystem::path(path).extension().string() != ext)
        throw InputError(option + ": '" + path + "': must end in " + ext);
}

std::unique_ptr<ColorPipeline> openColorPipeline(const std::string& ocioConfig) {
    const char* env = std::getenv("OCIO");
    const std::string source = !ocioConfig.empty() ? "--ocio-config" : env && *env ? "$OCIO" : "OpenColorIO config";
    try {
        return std::make_unique<ColorPipeline>(ocioConfig);
    } catch (const InputError& e) {
        throw InputError(source + ": " + e.what());
    }
}

RenderRequestBuilder::RenderRequestBuilder() { r_.settings.spp = 64; }

bool RenderRequestBuilder::takesValue(const std::string& option) { return kValueOptions.count(option) > 0; }

bool RenderRequestBuilder::isFlag(const std::string& option) { return kFlags.count(option) > 0; }

void RenderRequestBuilder::flag(const std::string& arg) {
    if (arg == "--half") r_.half = true;
    else if (arg == "--allow-external-files") r_.load.allowExternalFiles = true;
    else throw InputError(arg + ": unknown option (see 'terrell help render')");
}

void RenderRequestBuilder::set(const std::string& arg, const std::string& v) {
    RenderRequest& r = r_;
    if (arg == "-o" || arg == "--output") {
        requireExtension("--output", v, ".exr");
        r.output = v;
    } else if (arg == "--preview") {
        requireExtension(arg, v, ".png");
        r.preview = v;
    } else if (arg == "--colorspace") r.colorspace = v;
    else if (arg == "--ocio-config") r.ocioConfig = v;
    else if (arg == "--aov") r.aovs = AovSet::parse(v);
    else if (arg == "--spectral") r.spectral = SpectralBins::parse(arg, v);
    else if (arg == "--exposure") r.exposure = parseExposure(arg, v);
    else if (arg == "--view") r.view = v;
    else if (arg == "--width") r.width = parseInt(arg, v, 1, 16384);
    else if (arg == "--height") r.height = parseInt(arg, v, 1, 16384);
    else if (arg == "--spp") r.settings.spp = parseInt(arg, v, 1, 1 << 20);
    else if (arg == "--samples") samples_ = parseRange(arg, v, "sample indices");
    else if (arg == "--crop") r.crop = PixelBounds::parse(arg, v);
    else if (arg == "--resume") r.resume = v;
    else if (arg == "--checkpoint") {
        r.checkpointSeconds = parseDouble(arg, v);
        if (!(r.checkpointSeconds > 0)) throw InputError(arg + ": must be > 0 seconds");
    } else if (arg == "--wavelengths") r.settings.wavelengths = parseInt(arg, v, 1, kMaxWavelengths);
    else if (arg == "--max-depth") r.settings.integrator.maxDepth = parseInt(arg, v, 1, 1000);
    else if (arg == "--light-sampling") r.settings.integrator.lightSampling = LightSampling::named(arg, v);
    else if (arg == "--seed") r.settings.seed = parseSeed(arg, v);
    else if (arg == "--threads") threads_ = parseInt(arg, v, 1, 1024);
    else if (arg == "--camera") r.camera = v;
    else if (arg == "--time") r.time = parseDouble(arg, v);
    else if (arg == "--frames") r.frames = parseInt(arg, v, 1, 100000);
    else if (arg == "--frame-range") frameRange_ = parseRange(arg, v, "frames");
    else if (arg == "--model") model_ = ModelSettings::named(v);
    else if (arg == "--geometry") geometry_ = parseGeometryModel(arg, v);
    else if (arg == "--doppler") doppler_ = parseDopplerModel(arg, v);
    else if (arg == "--slice-dt") {
        sliceDt_ = parseDouble(arg, v);
        if (!(*sliceDt_ > 0)) throw InputError(arg + ": '" + std::to_string(*sliceDt_) + "': must be > 0");
    } else if (arg == "--epsilon") {
        epsilon_ = parseDouble(arg, v);
        if (!(*epsilon_ >= 0)) throw InputError(arg + ": '" + std::to_string(*epsilon_) + "': must be >= 0");
    } else if (arg == "--max-slices") maxSlices_ = parseInt(arg, v, 1, 1 << 20);
    else if (arg == "--frame-dt") r.frameDt = parseDouble(arg, v);
    else if (arg == "--tolerance") {
        r.tolerance = parseDouble(arg, v);
        if (!(r.tolerance >= 0 && r.tolerance < 1))
            throw InputError(arg + ": '" + std::to_string(r.tolerance) + "': must be in [0, 1)");
    } else if (arg == "--velocity") r.load.velocityOverrides.insert(parseVelocity(arg, v));
    else if (arg == "--camera-velocity") r.cameraVelocity = parseBeta(arg, v);
    else if (arg == "--time-limit") {
        r.settings.timeLimit = parseDouble(arg, v);
        if (!(r.settings.timeLimit > 0))
            throw InputError(arg + ": '" + std::to_string(r.settings.timeLimit) + "': must be > 0 seconds");
    } else if (arg == "--target-error") {
        r.targetError = parseDouble(arg, v);
        if (!(r.targetError > 0 && std::isfinite(r.targetError)))
            throw InputError(arg + ": '" + v + "': must be a finite mean CIEDE2000 > 0");
    } else if (arg == "--max-memory") r.maxMemory = size_t(parseInt(arg, v, 1, 1 << 24)) << 20;
    else throw InputError(arg + ": unknown option (see 'terrell help render')");
}

RenderRequest RenderRequestBuilder::finish() const {
    RenderRequest r = r_;
    ModelSettings model = model_;
    if (geometry_) model.geometry = *geometry_;
    if (doppler_) model.doppler = *doppler_;
    if (sliceDt_) model.sliceDt = *sliceDt_;
    if (epsilon_) model.epsilon = *epsilon_;
    if (maxSlices_) model.maxSlices = *maxSlices_;
    if ((sliceDt_ || epsilon_ || maxSlices_) && model.geometry != GeometryModel::Snapshot)
        throw InputError(std::string(sliceDt_ ? "--slice-dt" : epsilon_ ? "--epsilon" : "--max-slices") +
                         ": only meaningful with --geometry snapshot (or --model sfarti2009)");
    r.model = model;
    if (samples_) {
        r.settings.firstSample = samples_->first;
        r.settings.sampleCount = samples_->second - samples_->first;
    }
    if (frameRange_) {
        r.frameBegin = frameRange_->first;
        r.frameEnd = frameRange_->second;
    }
    if (r.frames > 1 && r.frameDt == 0)
        throw InputError("--frames " + std::to_string(r.frames) +
                         ": needs --frame-dt (the camera time between frames); without it every "
                         "frame is the same image");
    if (r.frames == 1 && r.frameDt != 0)
        throw InputError("--frame-dt: only meaningful with --frames N (N > 1)");
    r.validate();
    return r;
}

}  // namespace terrell
