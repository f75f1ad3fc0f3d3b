// terrell compare: B (the test) against A (the reference), every metric of io/image_compare.h
// as a table or one JSON object, with optional bounds. Exit status as diff and cmp have it:
// 0 within every bound, 1 when a metric exceeds its bound, 2 for trouble (bad option, unreadable
// file, images that cannot be compared) — so, unlike the other commands, compare catches its
// own InputErrors instead of letting main() map them to 1.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "io/color_pipeline.h"
#include "io/exr_reader.h"
#include "io/image_compare.h"

namespace terrell::cli {

const char* const kCompareHelp =
    "usage: terrell compare A.exr B.exr [options]\n"
    "\n"
    "Compares B (the test) against A (the reference) and prints every metric. Channels are\n"
    "compared in groups: rgb (R, G, B), alpha (A), depth (Z), normal (normal.X/Y/Z), object\n"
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
    "  --json              print one JSON object (files, size, white, metrics, thresholds, pass)\n"
    "  --white Y           white luminance Y_w for CIELAB (default: the 99th percentile of A's Y,\n"
    "                      else its maximum, else 1; renders are absolute, Y = 1 is 72,983 cd/m^2)\n"
    "  --cross-model       allow different terrell:model, terrell:geometry, terrell:doppler\n"
    "  --ocio-config FILE  OpenColorIO config for RGB -> XYZ (default: $OCIO, else\n"
    "                      data/ocio/config.ocio)\n"
    "  -h, --help          this text\n"
    "\n"
    "The two files must have the same size, channels, oiio:ColorSpace and (without\n"
    "--cross-model) model metadata.\n"
    "\n"
    "examples:\n"
    "  terrell compare ref.exr new.exr --max rgb.relmse=1e-3 --max de2000.p95=1\n"
    "  terrell compare lorentz.exr paper.exr --cross-model --json\n"
    "\n"
    "Exit status: 0 when every metric is within its --max, 1 when one exceeds it (one line each on\n"
    "stderr), 2 for a bad option, an unreadable file or images that cannot be compared (one line\n"
    "on stderr).\n";

namespace {

struct CompareArgs {
    std::string reference, test, ocioConfig;
    bool json = false;
    CompareOptions options;
    std::map<std::string, double> bounds;  // --max, by metric name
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
        } else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help compare')");
        else files.push_back(arg);
    }
    if (files.size() != 2)
        throw InputError("compare: expected two files, A.exr (the reference) and B.exr (the "
                         "test), got " + std::to_string(files.size()) +
                         " (see 'terrell help compare')");
    o.reference = files[0];
    o.test = files[1];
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

void printTable(const CompareArgs& o, const ImageComparison& c) {
    std::printf("A (reference)  %s\nB (test)       %s\nsize           %d x %d\n",
                o.reference.c_str(), o.test.c_str(), c.width, c.height);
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

void printJson(const CompareArgs& o, const ImageComparison& c, bool pass) {
    std::string s = "{\"files\": {\"reference\": " + jsonString(o.reference) +
                    ", \"test\": " + jsonString(o.test) + "}";
    s += ", \"width\": " + std::to_string(c.width) + ", \"height\": " + std::to_string(c.height);
    if (c.white)
        s += ", \"colorspace\": " + jsonString(c.colorspace) + ", \"white\": {\"Y\": " +
             jsonNumber(*c.white) + ", \"rule\": " + jsonString(name(c.whiteRule)) + "}";
    else
        s += ", \"colorspace\": null, \"white\": null";
    s += ", \"metrics\": {";
    for (size_t i = 0; i < c.metrics.size(); ++i)
        s += (i ? ", " : "") + jsonString(c.metrics[i].name) + ": " + jsonNumber(c.metrics[i].value);
    s += "}, \"thresholds\": {";
    std::string exceeded;
    for (auto it = o.bounds.begin(); it != o.bounds.end(); ++it) {
        s += (it == o.bounds.begin() ? "" : ", ") + jsonString(it->first) + ": " + jsonNumber(it->second);
        if (exceeds(*c.metric(it->first), it->second))
            exceeded += (exceeded.empty() ? "" : ", ") + jsonString(it->first);
    }
    s += "}, \"exceeded\": [" + exceeded + "], \"pass\": " + (pass ? "true" : "false") + "}\n";
    std::fputs(s.c_str(), stdout);
}

}  // namespace

int compareCommand(const std::vector<std::string>& argv) {
    CompareArgs o;
    ImageComparison c;
    try {
        o = parse(argv);
        const ExrImage reference = readExr(o.reference);
        const ExrImage test = readExr(o.test);
        const ColorPipeline colour(o.ocioConfig);
        c = compareImages(reference, o.reference, test, o.test, colour, o.options);
        requireKnownMetrics(o, c);
    } catch (const InputError& e) {
        std::fprintf(stderr, "terrell: error: %s\n", e.what());
        return 2;
    }
    bool pass = true;
    for (const auto& [metric, bound] : o.bounds) {
        const double value = *c.metric(metric);
        if (!exceeds(value, bound)) continue;
        pass = false;
        std::fprintf(stderr, "terrell: compare: %s = %.6g exceeds --max %s=%.6g\n", metric.c_str(),
                     value, metric.c_str(), bound);
    }
    if (o.json) printJson(o, c, pass);
    else printTable(o, c);
    return pass ? 0 : 1;
}

}  // namespace terrell::cli
