// terrell study speed-accuracy: every way of rendering the scene (geometry exact / snapshot at
// several δ and ε / contracted / galilean, Doppler exact / paper / none, samples per pixel,
// wavelengths per path) timed and scored against the exact model's converged render. Answers
// with numbers whether the exact light cone dominates snapshot fusion at every budget, and how
// many wavelengths per path a colour-shift study needs for ΔE2000 < 1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "apps/cli/study/study.h"
#include "core/scene.h"
#include "core/visibility.h"

namespace terrell::cli::study {

namespace {

std::vector<double> parseList(const std::string& option, const std::string& value, double lo,
                              double hi) {
    std::vector<double> out;
    std::stringstream ss(value);
    std::string part;
    while (std::getline(ss, part, ',')) {
        double v = parseDouble(option, part);
        if (!(v >= lo && v <= hi))
            throw InputError(option + ": '" + part + "': must be in [" + cell(lo) + ", " + cell(hi) + "]");
        out.push_back(v);
    }
    if (out.empty()) throw InputError(option + ": '" + value + "': expected a comma-separated list");
    return out;
}

struct Series {
    std::string name;
    ModelSettings model;
    int wavelengths;
    std::vector<int> spp;
};

struct Point {
    const Series* series;
    int spp;
    double seconds, deMean, deP95, spectral, relmse, holes, smear;  // holes, smear: shares of pixels
    double deEstimated;  // the render's own estimate of deMean (io/error_estimate.h)
    bool pareto = false;
};

ModelSettings with(GeometryModel g, DopplerModel d, double sliceDt = 0, double epsilon = -1) {
    ModelSettings m;
    m.geometry = g;
    m.doppler = d;
    m.sliceDt = sliceDt;
    m.epsilon = epsilon;
    return m;
}

}  // namespace

int speedAccuracy(const std::vector<std::string>& argv) {
    CommonOptions o;
    std::vector<int> spps = {1, 2, 4, 8, 16, 32, 64, 128, 256};
    std::vector<int> lambdas = {1, 2, 4, 8};
    std::vector<double> slices = {4, 1, 0.25};
    int referenceSpp = 4096;
    SpectralBins bins = SpectralBins::parse("--spectral", "400:700:20");
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (parseCommon(a, arg, o)) continue;
        if (arg == "--spp") {
            spps.clear();
            for (double v : parseList(arg, a.value(arg), 1, 1 << 16)) spps.push_back(int(v));
        } else if (arg == "--wavelengths") {
            lambdas.clear();
            for (double v : parseList(arg, a.value(arg), 1, kMaxWavelengths)) lambdas.push_back(int(v));
        } else if (arg == "--slice-factors") {
            slices = parseList(arg, a.value(arg), 1e-3, 1e3);
        } else if (arg == "--reference-spp") {
            referenceSpp = parseInt(arg, a.value(arg), 1, 1 << 20);
        } else if (arg == "--spectral") {
            bins = SpectralBins::parse(arg, a.value(arg));
        } else {
            throw InputError(arg + ": unknown option (see 'terrell help study')");
        }
    }
    std::sort(spps.begin(), spps.end());
    Study study(o, "speed-accuracy");
    Scene scene(study.desc());
    if (!scene.hasMotion())
        std::fprintf(stderr, "terrell study: note: nothing in %s moves; every model renders it alike\n",
                     o.scene.c_str());

    Run refRun;
    refRun.spp = referenceSpp;
    refRun.bins = bins;
    ExrImage reference = study.reference(scene, refRun, "reference.exr");

    // The paper's default δ for this scene and view, for the snapshot series' δ = f·δ0.
    const Camera camera(study.camera(), study.width(), study.height(), o.time);
    const double delta0 =
        Model(scene, ModelSettings::named("sfarti2009"), viewOf(camera)).visibility->snapshots()->sliceDt;
    std::vector<int> coarse;  // the budgets of the ablation series: every other power of four
    for (int s : spps)
        if ((s & (s - 1)) == 0 && (int(std::log2(s)) % 2 == 0 || s == spps.back())) coarse.push_back(s);
    if (coarse.empty()) coarse = spps;

    std::vector<Series> series;
    series.push_back({"exact", ModelSettings{}, 4, spps});
    for (int l : lambdas)
        if (l != 4)
            series.push_back({"exact, " + std::to_string(l) + " wavelength" + (l == 1 ? "" : "s"),
                              ModelSettings{}, l, spps});
    char label[96];
    for (double f : slices) {
        std::snprintf(label, sizeof label, "snapshot δ=%.3g ε=δ/2", f * delta0);
        series.push_back({label, with(GeometryModel::Snapshot, DopplerModel::Exact, f * delta0), 4, coarse});
    }
    std::snprintf(label, sizeof label, "snapshot δ=%.3g ε=δ/8", delta0);
    series.push_back({label, with(GeometryModel::Snapshot, DopplerModel::Exact, delta0, delta0 / 8), 4, coarse});
    std::snprintf(label, sizeof label, "snapshot δ=%.3g ε=2δ", delta0);
    series.push_back({label, with(GeometryModel::Snapshot, DopplerModel::Exact, delta0, 2 * delta0), 4, coarse});
    series.push_back({"contracted", with(GeometryModel::Contracted, DopplerModel::Exact), 4, coarse});
    series.push_back({"galilean", with(GeometryModel::Galilean, DopplerModel::Exact), 4, coarse});
    series.push_back({"paper Doppler", with(GeometryModel::Exact, DopplerModel::Paper), 4, coarse});
    series.push_back({"no Doppler", with(GeometryModel::Exact, DopplerModel::None), 4, coarse});
    series.push_back({"sfarti2009", ModelSettings::named("sfarti2009"), 4, coarse});

    std::vector<Point> points;
    const double pixels = double(study.width()) * study.height();
    for (const Series& s : series)
        for (int spp : s.spp) {
            Run run;
            run.model = s.model;
            run.spp = spp;
            run.wavelengths = s.wavelengths;
            run.bins = bins;
            RunResult r = study.render(scene, run);
            ImageComparison c = study.score(reference, r.image);
            points.push_back({&s, spp, r.stats.seconds, metric(c, "de2000.mean"),
                              metric(c, "de2000.p95"), metric(c, "spectral.relerr"),
                              metric(c, "rgb.relmse"), r.stats.lostPixels / pixels,
                              r.stats.smearedPixels / pixels,
                              r.error.valid() ? r.error.deltaE2000 : std::nan("")});
        }

    // The Pareto front of (seconds, ΔE mean): no other point is both faster and better.
    for (Point& p : points) {
        p.pareto = std::isfinite(p.deMean);
        for (const Point& q : points)
            if (&q != &p && q.seconds <= p.seconds && q.deMean < p.deMean) p.pareto = false;
    }

    std::vector<std::vector<std::string>> rows;
    for (const Point& p : points) {
        const ModelSettings& m = p.series->model;
        bool snap = m.geometry == GeometryModel::Snapshot;
        double sliceDt = snap ? (m.sliceDt > 0 ? m.sliceDt : delta0) : std::nan("");
        double eps = snap ? (m.epsilon >= 0 ? m.epsilon : sliceDt / 2) : std::nan("");
        rows.push_back({p.series->name, name(m.geometry), name(m.doppler), cell(sliceDt), cell(eps),
                        std::to_string(p.spp), std::to_string(p.series->wavelengths), cell(p.seconds),
                        cell(p.deMean), cell(p.deP95), cell(p.spectral), cell(p.relmse),
                        cell(p.holes), cell(p.smear), p.pareto ? "1" : "0", cell(p.deEstimated)});
    }
    study.writeCsv("results.csv",
                   {"series", "geometry", "doppler", "slice_dt", "epsilon", "spp", "wavelengths",
                    "seconds", "de2000_mean", "de2000_p95", "spectral_relerr", "rgb_relmse",
                    "holes", "smear", "pareto", "de2000_estimated"},
                   rows);

    std::printf("speed against accuracy: %s, %d x %d, against the exact model at %d spp\n\n",
                o.scene.c_str(), study.width(), study.height(), referenceSpp);
    std::printf("  %-26s %5s %3s %9s %9s %9s %9s %9s %7s %7s\n", "series", "spp", "λ", "seconds",
                "ΔE mean", "estimated", "ΔE p95", "spectral", "holes%", "smear%");
    for (const Point& p : points)
        std::printf("  %-26s %5d %3d %9.4f %9.3f %9.3f %9.3f %9.4f %7.2f %7.2f%s\n", p.series->name.c_str(),
                    p.spp, p.series->wavelengths, p.seconds, p.deMean, p.deEstimated, p.deP95, p.spectral,
                    100 * p.holes, 100 * p.smear, p.pareto ? "  *" : "");
    std::printf("  (estimated: the render's own estimate of its ΔE mean, docs/physics.md 12; it measures\n"
                "   noise, so a model's bias shows as ΔE mean above it)\n");
    std::printf("  (* on the Pareto front of time against ΔE mean)\n\n");

    // Does the exact light cone dominate snapshot fusion? A snapshot render is dominated when an
    // exact render (4 wavelengths) took at most as long and is at least as accurate.
    int snapshotPoints = 0, dominated = 0;
    std::string exceptions;
    for (const Point& p : points) {
        if (p.series->model.geometry != GeometryModel::Snapshot) continue;
        ++snapshotPoints;
        bool beaten = false;
        for (const Point& e : points)
            if (e.series == &series[0] && e.seconds <= p.seconds && e.deMean <= p.deMean) beaten = true;
        if (beaten) ++dominated;
        else {
            char buf[160];
            std::snprintf(buf, sizeof buf, "\n    %s at %d spp: %.4f s, ΔE %.3f", p.series->name.c_str(),
                          p.spp, p.seconds, p.deMean);
            exceptions += buf;
        }
    }
    std::printf("exact light cone against snapshot fusion: %d of %d snapshot renders are beaten by an "
                "exact render that is as fast or faster and at least as accurate%s%s\n",
                dominated, snapshotPoints, exceptions.empty() ? "." : "; not beaten:", exceptions.c_str());
    // Wavelengths per path for ΔE2000 < 1: the fastest exact render of each count that reaches it.
    std::printf("fastest exact render with mean ΔE2000 < 1, by wavelengths per path:");
    for (const Series& s : series) {
        if (s.model.geometry != GeometryModel::Exact || s.model.doppler != DopplerModel::Exact) continue;
        const Point* best = nullptr;
        for (const Point& p : points)
            if (p.series == &s && p.deMean < 1 && (!best || p.seconds < best->seconds)) best = &p;
        if (best) std::printf("\n  %2d wavelengths: %d spp, %.4f s (ΔE %.3f)", s.wavelengths, best->spp,
                              best->seconds, best->deMean);
        else std::printf("\n  %2d wavelengths: not reached up to %d spp", s.wavelengths, spps.back());
    }
    std::printf("\n\nwrote %s\n", study.path("results.csv").c_str());
    std::fflush(stdout);
    study.chart("speed-accuracy", "results.csv", o.scene);
    if (o.chart) std::printf("wrote %s and %s\n", study.path("chart.png").c_str(), study.path("chart.svg").c_str());
    return 0;
}

}  // namespace terrell::cli::study
