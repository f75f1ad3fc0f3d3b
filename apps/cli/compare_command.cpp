// terrell compare: B (the test) against A (the reference), every metric of io/image_compare.h
// as a table or one JSON object, with optional bounds, and with --statistical whether the two
// agree within their own error bars (io/statistical_compare.h). Exit status: 0 within every
// bound (and, with --statistical, agreeing), 1 when a metric exceeds its bound (diff's and
// cmp's "different"), 2 when the statistical test finds them different beyond their noise (as
// issue 22 asks; the worse wins, 2 over 1), 3 for trouble (bad option, unreadable file, images
// that cannot be compared) — so, unlike the other commands, compare catches its own InputErrors
// instead of letting main() map them to 1.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "io/color_pipeline.h"
#include "io/exr_reader.h"
#include "io/image_compare.h"
#include "io/statistical_compare.h"

namespace terrell::cli {

const char* const kCompareHelp =
    "usage: terrell compare A.exr B.exr [options]\n"
    "\n"
    "Compares B (the test) against A (the reference) and prints every metric, or with\n"
    "--statistical whether B agrees with A within the error bars both renders carry. Channels\n"
    "are compared in groups: rgb (R, G, B), alpha (A), depth (Z), normal (normal.X/Y/Z), object\n"
    "(object.id), doppler (doppler.D), time (time.T), spectral (S0.<nm>nm, the JCGT 2021 spectral\n"
    "layout) and any other channel by its prefix before the first '.'.\n"
    "\n"
    "metrics (over the n values of a group, all its pixels and channels):\n"
    "  GROUP.rmse       sqrt(sum (a - b)^2 / n)\n"
    "  GROUP.relmse     sum (a - b)^2 / (a^2 + 0.01) / n   (relative MSE, A the reference)\n"
    "  de2000.mean      CIEDE2000 per pixel (RGB -> XYZ by OpenColorIO, / Y_w, -> CIELAB D65,\n"
    "  de2000.p95         Little CMS): its mean and 95th percentile\n"
    "  spectral.relerr  ||A - B|| / ||A|| over all spectral channels (when both have them)\n"
    "\n"
    "options:\n"
    "  --max METRIC=VALUE  fail when METRIC exceeds VALUE (repeatable), e.g. --max de2000.p95=1\n"
    "  --json              print one JSON object (files, size, white, metrics, thresholds, pass;\n"
    "                      with --statistical its summary as \"statistical\")\n"
    "  --white Y           white luminance Y_w for CIELAB (default: the 99th percentile of A's Y,\n"
    "                      else its maximum, else 1; renders are absolute, Y = 1 is 72,983 cd/m^2)\n"
    "  --cross-model       allow different terrell:model, terrell:geometry, terrell:doppler\n"
    "  --ocio-config FILE  OpenColorIO config for RGB -> XYZ (default: $OCIO, else\n"
    "                      data/ocio/config.ocio)\n"
    "  --statistical       test whether A and B agree within their noise, from the standard\n"
    "                      errors of each pixel's XYZ both files carry (stderr.X/Y/Z,\n"
    "                      terrell:spp, terrell:replicates): Welch's t-test of each region's mean\n"
    "                      X, Y and Z, Sidak's correction over all the tests; they differ when\n"
    "                      that family p-value is below --alpha. Also prints the share of pixels\n"
    "                      whose worst channel differs by more than --sigma standard errors.\n"
    "                      Without --max only this runs; with it both do.\n"
    "  --region N          regions of N x N pixels (default 8; those at the edges smaller)\n"
    "  --alpha P           significance for the whole image, 0 < P < 1 (default 0.01)\n"
    "  --sigma K           the per-pixel share counts differences beyond K standard errors\n"
    "                      (default 3)\n"
    "  -h, --help          this text\n"
    "\n"
    "The two files must have the same size, channels, oiio:ColorSpace and (without\n"
    "--cross-model) model metadata.\n"
    "\n"
    "examples:\n"
    "  terrell compare ref.exr new.exr --max rgb.relmse=1e-3 --max de2000.p95=1\n"
    "  terrell compare lorentz.exr paper.exr --cross-model --json\n"
    "  terrell compare seed1.exr seed2.exr --statistical\n"
    "\n"
    "Exit status: 0 when every metric is within its --max and (with --statistical) A and B agree\n"
    "within their noise, 1 when a metric exceeds its --max (one line each on stderr), 2 when\n"
    "--statistical finds that they differ (one line on stderr; 2 also when a --max is exceeded\n"
    "too), 3 for a bad option, an unreadable file or images that cannot be compared (one line on\n"
    "stderr).\n";

namespace {

// The exit statuses of the header, worst last.
constexpr int kWithinBounds = 0, kBoundExceeded = 1, kDiffer = 2, kTrouble = 3;

struct CompareArgs {
    std::string reference, test, ocioConfig;
    bool json = false;
    CompareOptions options;
    std::map<std::string, double> bounds;  // --max, by metric name
    bool statistical = false;
    StatisticalOptions statisticalOptions;
    std::string statisticalOnly;  // the first of --region, --alpha, --sigma given
};

CompareArgs parse(const std::vector<std::string>& argv) {
    CompareArgs o;
    std::vector<std::string> files;
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (arg == "-h" || arg == "--help") {
            std::fputs(kCompareHelp, stdout);
            std::exit(0);
        } else if (arg == "--json") o.json = true;
        else if (arg == "--cross-model") o.options.crossModel = true;
        else if (arg == "--ocio-config") o.ocioConfig = a.value(arg);
        else if (arg == "--white") {
            const std::string v = a.value(arg);
            o.options.white = parseDouble(arg, v);
            if (!(*o.options.white > 0)) throw InputError(arg + ": '" + v + "': must be > 0");
        } else if (arg == "--max") {
            const std::string v = a.value(arg);
            const size_t eq = v.rfind('=');
            if (eq == std::string::npos || eq == 0)
                throw InputError(arg + ": '" + v + "': expected METRIC=VALUE");
            try {
                o.bounds[v.substr(0, eq)] = parseDouble(arg, v.substr(eq + 1));
            } catch (const InputError&) {
                throw InputError(arg + ": '" + v + "': '" + v.substr(eq + 1) +
                                 "' is not a finite number");
            }
        } else if (arg == "--statistical") o.statistical = true;
        else if (arg == "--region") {
            o.statisticalOptions.region =
                parseInt(arg, a.value(arg), 1, std::numeric_limits<int>::max());
            if (o.statisticalOnly.empty()) o.statisticalOnly = arg;
        } else if (arg == "--alpha") {
            const std::string v = a.value(arg);
            o.statisticalOptions.alpha = parseDouble(arg, v);
            if (!(o.statisticalOptions.alpha > 0 && o.statisticalOptions.alpha < 1))
                throw InputError(arg + ": '" + v + "': must be between 0 and 1");
            if (o.statisticalOnly.empty()) o.statisticalOnly = arg;
        } else if (arg == "--sigma") {
            const std::string v = a.value(arg);
            o.statisticalOptions.sigma = parseDouble(arg, v);
            if (!(o.statisticalOptions.sigma > 0))
                throw InputError(arg + ": '" + v + "': must be > 0");
            if (o.statisticalOnly.empty()) o.statisticalOnly = arg;
        } else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help compare')");
        else files.push_back(arg);
    }
    if (files.size() != 2)
        throw InputError("compare: expected two files, A.exr (the reference) and B.exr (the "
                         "test), got " + std::to_string(files.size()) +
                         " (see 'terrell help compare')");
    if (!o.statistical && !o.statisticalOnly.empty())
        throw InputError(o.statisticalOnly + ": only with --statistical");
    o.reference = files[0];
    o.test = files[1];
    o.statisticalOptions.crossModel = o.options.crossModel;
    return o;
}

// Every --max names a metric these two files have.
void requireKnownMetrics(const CompareArgs& o, const ImageComparison& c) {
    for (const auto& [metric, bound] : o.bounds) {
        if (c.metric(metric)) continue;
        std::string known;
        for (const Metric& m : c.metrics) known += (known.empty() ? "" : ", ") + m.name;
        throw InputError("--max: '" + metric + "': no such metric for " + o.reference + " and " +
                         o.test + " (known: " + known + ")");
    }
}

// Not within its bound: above it, or not a number at all.
bool exceeds(double value, double bound) { return !(value <= bound); }

std::string whiteNote(WhiteRule rule) {
    switch (rule) {
        case WhiteRule::Given: return "(--white)";
        case WhiteRule::Percentile99: return "(99th percentile of A's Y)";
        case WhiteRule::Maximum: return "(maximum of A's Y; its 99th percentile is not positive)";
        case WhiteRule::Black: return "(A is black)";
    }
    return "";
}

void printFiles(const CompareArgs& o, int width, int height) {
    std::printf("A (reference)  %s\nB (test)       %s\nsize           %d x %d\n",
                o.reference.c_str(), o.test.c_str(), width, height);
}

void printTable(const CompareArgs& o, const ImageComparison& c) {
    printFiles(o, c.width, c.height);
    if (c.white)
        std::printf("colour space   %s\nwhite Y_w      %.6g %s\n", c.colorspace.c_str(), *c.white,
                    whiteNote(c.whiteRule).c_str());
    int width = 6;
    for (const Metric& m : c.metrics) width = std::max(width, int(m.name.size()));
    if (o.bounds.empty()) std::printf("\n%-*s  value\n", width, "metric");
    else std::printf("\n%-*s  %-12s  max\n", width, "metric", "value");
    for (const Metric& m : c.metrics) {
        auto bound = o.bounds.find(m.name);
        if (bound == o.bounds.end())
            std::printf("%-*s  %.6g\n", width, m.name.c_str(), m.value);
        else
            std::printf("%-*s  %-12.6g  %-12.6g  %s\n", width, m.name.c_str(), m.value,
                        bound->second, exceeds(m.value, bound->second) ? "FAIL" : "ok");
    }
}

const char kChannels[] = "XYZ";

// "x 8..15, y 16..23": the pixels of a region, inclusive.
std::string regionText(const RegionTest& t) {
    return "x " + std::to_string(t.x0) + ".." + std::to_string(t.x0 + t.width - 1) + ", y " +
           std::to_string(t.y0) + ".." + std::to_string(t.y0 + t.height - 1);
}

std::string percent(double share) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g %%", 100 * share);
    return buf;
}

// The one stderr line of a pair that differs beyond its noise.
std::string differLine(const StatisticalComparison& s) {
    char buf[256];
    if (s.nonFinitePixels > 0) {
        std::snprintf(buf, sizeof buf, "%zu pixels have a NaN or infinite mean", s.nonFinitePixels);
        return buf;
    }
    const RegionTest& t = *s.smallest();
    std::snprintf(buf, sizeof buf,
                  "family p = %.3g < --alpha %g (smallest p %.3g: %c of the region %s, t = %.3g)",
                  s.pFamily, s.options.alpha, s.pMin, kChannels[t.channel], regionText(t).c_str(),
                  t.t);
    return buf;
}

void printStatistical(const StatisticalComparison& s) {
    const StatisticalOptions& o = s.options;
    std::printf("\nstatistical    Welch's t per region and channel (X, Y, Z), Sidak over the "
                "tests\n");
    std::printf("regions        %zu of %d x %d pixels\n", s.regions, o.region, o.region);
    std::printf("pixels         %zu with a standard error in both, %zu skipped (without one), "
                "%zu not finite\n",
                s.estimatedPixels(), s.skippedPixels, s.nonFinitePixels);
    std::printf("nu per pixel   A %g, B %g\n", s.dofA, s.dofB);
    std::printf("tests          %zu (%zu skipped: no variance and equal means)\n", s.tests.size(),
                s.skippedTests);
    if (const RegionTest* t = s.smallest())
        std::printf("smallest p     %.3g (%c of the region %s: A %.6g, B %.6g, t = %.3g, nu = "
                    "%.3g)\n",
                    t->p, kChannels[t->channel], regionText(*t).c_str(), t->meanA, t->meanB, t->t,
                    t->dof);
    else
        std::printf("smallest p     none (no test)\n");
    std::printf("family p       %.3g (Sidak: 1 - (1 - p_min)^%zu)\n", s.pFamily, s.tests.size());
    std::printf("beyond         %s of the pixels differ by more than %g standard errors in X, Y "
                "or Z\n               (if they agree: %s for normal errors, %s for Student's t "
                "at each pixel's nu)\n",
                percent(s.shareBeyond).c_str(), o.sigma, percent(s.normalShare).c_str(),
                percent(s.studentShare).c_str());
    if (s.halfRgb)
        std::printf("note           R, G, B stored as half: their rounding (up to 1/2048) is not "
                    "in the error bars\n");
    if (s.differ)
        std::printf("verdict        DIFFER beyond their noise: %s\n", differLine(s).c_str());
    else
        std::printf("verdict        agree within their noise (family p %.3g >= alpha %g)\n",
                    s.pFamily, o.alpha);
}

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (unsigned char ch : s) {
        if (ch == '"' || ch == '\\') {
            out += '\\';
            out += char(ch);
        } else if (ch < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", ch);
            out += esc;
        } else {
            out += char(ch);
        }
    }
    return out + "\"";
}

// Shortest round-trip form, locale-free; JSON has no NaN or infinity: null.
std::string jsonNumber(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string jsonStatistical(const StatisticalComparison& s) {
    const StatisticalOptions& o = s.options;
    std::string j = "{\"region\": " + std::to_string(o.region) + ", \"alpha\": " +
                    jsonNumber(o.alpha) + ", \"sigma\": " + jsonNumber(o.sigma);
    j += ", \"dof\": {\"reference\": " + jsonNumber(s.dofA) + ", \"test\": " + jsonNumber(s.dofB) +
         "}";
    j += ", \"pixels\": {\"estimated\": " + std::to_string(s.estimatedPixels()) +
         ", \"skipped\": " + std::to_string(s.skippedPixels) +
         ", \"non_finite\": " + std::to_string(s.nonFinitePixels) + "}";
    j += ", \"regions\": " + std::to_string(s.regions) + ", \"tests\": " +
         std::to_string(s.tests.size()) + ", \"skipped_tests\": " + std::to_string(s.skippedTests);
    j += ", \"p_min\": " + jsonNumber(s.pMin) + ", \"smallest\": ";
    if (const RegionTest* t = s.smallest())
        j += "{\"x0\": " + std::to_string(t->x0) + ", \"y0\": " + std::to_string(t->y0) +
             ", \"width\": " + std::to_string(t->width) + ", \"height\": " +
             std::to_string(t->height) + ", \"channel\": " +
             jsonString(std::string(1, kChannels[t->channel])) + ", \"pixels\": " +
             std::to_string(t->pixels) + ", \"mean\": {\"reference\": " + jsonNumber(t->meanA) +
             ", \"test\": " + jsonNumber(t->meanB) + "}, \"variance\": {\"reference\": " +
             jsonNumber(t->varianceA) + ", \"test\": " + jsonNumber(t->varianceB) +
             "}, \"t\": " + jsonNumber(t->t) + ", \"dof\": " + jsonNumber(t->dof) +
             ", \"p\": " + jsonNumber(t->p) + "}";
    else
        j += "null";
    j += ", \"p_family\": " + jsonNumber(s.pFamily);
    j += ", \"beyond\": {\"sigma\": " + jsonNumber(o.sigma) + ", \"pixels\": " +
         std::to_string(s.pixelsBeyond) + ", \"share\": " + jsonNumber(s.shareBeyond) +
         ", \"normal\": " + jsonNumber(s.normalShare) + ", \"student\": " +
         jsonNumber(s.studentShare) + "}";
    j += ", \"half_rgb\": " + std::string(s.halfRgb ? "true" : "false") +
         ", \"differ\": " + (s.differ ? "true" : "false") + "}";
    return j;
}

// One object: the files and size; the metrics when they ran; the statistical summary when it
// ran; pass (the exit status is 0).
void printJson(const CompareArgs& o, const std::optional<ImageComparison>& c,
               const std::optional<StatisticalComparison>& st, bool pass) {
    std::string s = "{\"files\": {\"reference\": " + jsonString(o.reference) +
                    ", \"test\": " + jsonString(o.test) + "}";
    const int width = c ? c->width : st->width, height = c ? c->height : st->height;
    s += ", \"width\": " + std::to_string(width) + ", \"height\": " + std::to_string(height);
    if (c && c->white)
        s += ", \"colorspace\": " + jsonString(c->colorspace) + ", \"white\": {\"Y\": " +
             jsonNumber(*c->white) + ", \"rule\": " + jsonString(name(c->whiteRule)) + "}";
    else if (c)
        s += ", \"colorspace\": null, \"white\": null";
    else
        s += ", \"colorspace\": " + jsonString(st->colorspace);
    if (c) {
        s += ", \"metrics\": {";
        for (size_t i = 0; i < c->metrics.size(); ++i)
            s += (i ? ", " : "") + jsonString(c->metrics[i].name) + ": " +
                 jsonNumber(c->metrics[i].value);
        s += "}, \"thresholds\": {";
        std::string exceeded;
        for (auto it = o.bounds.begin(); it != o.bounds.end(); ++it) {
            s += (it == o.bounds.begin() ? "" : ", ") + jsonString(it->first) + ": " +
                 jsonNumber(it->second);
            if (exceeds(*c->metric(it->first), it->second))
                exceeded += (exceeded.empty() ? "" : ", ") + jsonString(it->first);
        }
        s += "}, \"exceeded\": [" + exceeded + "]";
    }
    if (st) s += ", \"statistical\": " + jsonStatistical(*st);
    s += ", \"pass\": " + std::string(pass ? "true" : "false") + "}\n";
    std::fputs(s.c_str(), stdout);
}

}  // namespace

int compareCommand(const std::vector<std::string>& argv) {
    CompareArgs o;
    std::optional<ImageComparison> c;
    std::optional<StatisticalComparison> st;
    try {
        o = parse(argv);
        const ExrImage reference = readExr(o.reference);
        const ExrImage test = readExr(o.test);
        const ColorPipeline colour(o.ocioConfig);
        // --statistical alone is the statistical test alone; with --max, both.
        if (!o.statistical || !o.bounds.empty()) {
            c = compareImages(reference, o.reference, test, o.test, colour, o.options);
            requireKnownMetrics(o, *c);
        }
        if (o.statistical)
            st = compareStatistically(reference, o.reference, test, o.test, colour,
                                      o.statisticalOptions);
    } catch (const InputError& e) {
        std::fprintf(stderr, "terrell: error: %s\n", e.what());
        return kTrouble;
    }
    int status = kWithinBounds;
    for (const auto& [metric, bound] : o.bounds) {
        const double value = *c->metric(metric);
        if (!exceeds(value, bound)) continue;
        status = kBoundExceeded;
        std::fprintf(stderr, "terrell: compare: %s = %.6g exceeds --max %s=%.6g\n", metric.c_str(),
                     value, metric.c_str(), bound);
    }
    if (st && st->differ) {
        status = kDiffer;
        std::fprintf(stderr, "terrell: compare: %s differs from %s beyond their noise: %s\n",
                     o.test.c_str(), o.reference.c_str(), differLine(*st).c_str());
    }
    if (o.json) {
        printJson(o, c, st, status == kWithinBounds);
    } else {
        if (c) printTable(o, *c);
        else {
            printFiles(o, st->width, st->height);
            std::printf("colour space   %s\n", st->colorspace.c_str());
        }
        if (st) printStatistical(*st);
    }
    return status;
}

}  // namespace terrell::cli
