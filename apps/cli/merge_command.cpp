// terrell merge: the parts of a split render (sample ranges, tiles) -> the image one process
// would have rendered.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "apps/job/merge.h"
#include "io/color_pipeline.h"
#include "io/exposure.h"
#include "io/exr_writer.h"
#include "util/error.h"

namespace terrell::cli {

const char* const kMergeHelp =
    "usage: terrell merge OUT.exr PART.exr... [options]\n"
    "\n"
    "Combines the parts of one render — sample ranges (render --samples A:B) and tiles (render\n"
    "--crop X0,Y0,X1,Y1), in any mix — into the image a single process renders with the same\n"
    "options: per pixel, the sums of the parts add (the merge equals it up to float summation\n"
    "order). RGB, spectral channels and AOVs merge alike: AOVs averaged over the samples that hit\n"
    "(depth, normal, doppler, time, alpha) are averaged over all parts' hits, object.id is the\n"
    "first hit's (from the lowest sample range that hit). Metadata: terrell:samples is the whole\n"
    "range, terrell:parts the number of parts; seconds, non-finite samples and out-of-data lookups\n"
    "are summed.\n"
    "\n"
    "Refused, with one line naming the part and the field, exit 1, nothing written: a file that\n"
    "is not a part (no film state), parts of different renders (scene content, model, switches,\n"
    "seed, size, spp, colour space, AOVs, camera time, ... — every attribute but the part's own),\n"
    "an incomplete part (interrupted: finish it with --resume), overlapping or missing sample\n"
    "ranges, overlapping or missing tiles.\n"
    "\n"
    "options:\n"
    "  --preview FILE.png       also write the preview (through the parts' OCIO config)\n"
    "  --exposure EV|auto       preview exposure (default auto, as terrell render)\n"
    "  --view NAME              preview view (default the display's)\n"
    "  --ocio-config FILE       the OCIO config (default: the parts' terrell:ocioConfig, else $OCIO,\n"
    "                           else data/ocio/config.ocio)\n"
    "  -q, --quiet              no summary\n"
    "\n"
    "example:\n"
    "  terrell render s.gltf --spp 64 --samples 0:32 -o a.exr\n"
    "  terrell render s.gltf --spp 64 --samples 32:64 -o b.exr\n"
    "  terrell merge s.exr a.exr b.exr        (= terrell render s.gltf --spp 64 -o s.exr)\n";

int mergeCommand(const std::vector<std::string>& argv) {
    std::string output, preview, view, ocioConfig;
    std::optional<double> exposure;  // the preview's; none: automatic, as terrell render
    std::vector<std::string> parts;
    bool quiet = false;
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (arg == "-h" || arg == "--help") {
            std::fputs(kMergeHelp, stdout);
            return 0;
        } else if (arg == "--preview") preview = a.value(arg);
        else if (arg == "--exposure") exposure = parseExposure(arg, a.value(arg));
        else if (arg == "--view") view = a.value(arg);
        else if (arg == "--ocio-config") ocioConfig = a.value(arg);
        else if (arg == "-q" || arg == "--quiet") quiet = true;
        else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help merge')");
        else if (output.empty()) output = arg;
        else parts.push_back(arg);
    }
    if (output.empty() || parts.empty())
        throw InputError("merge: expected OUT.exr and at least one PART.exr (see 'terrell help merge')");
    if (std::filesystem::path(output).extension() != ".exr")
        throw InputError("merge: '" + output + "': the output must end in .exr");
    for (const std::string& p : parts)
        if (std::filesystem::exists(output) && std::filesystem::exists(p) &&
            std::filesystem::equivalent(output, p))
            throw InputError("merge: '" + output + "': is also a part; write the merge elsewhere");
    checkWritable(output);
    if (!preview.empty()) checkWritable(preview);

    MergedImage merged = mergeParts(parts);
    ImageOutput& out = merged.output;
    if (ocioConfig.empty()) {
        auto it = out.strings.find("terrell:ocioConfig");
        const char* env = std::getenv("OCIO");
        if (it != out.strings.end() && std::filesystem::exists(it->second) && !(env && *env)) ocioConfig = it->second;
    }
    ColorPipeline colour(ocioConfig);
    out.exrPath = output;
    out.pngPath = preview;
    out.previewView = view.empty() ? colour.defaultView() : colour.view(view);
    out.previewExposure = previewExposure(exposure, merged.film.xyz());
    out.doubles["terrell:previewExposure"] = out.previewExposure;
    out.ints["terrell:previewExposureAuto"] = exposure ? 0 : 1;
    out.strings["terrell:previewView"] = out.previewView;
    writeImages(merged.film, colour, out);
    if (!quiet)
        std::fprintf(stderr, "terrell: merged %d part%s (%d tile%s, samples %s) into %s%s%s\n", merged.parts,
                     merged.parts == 1 ? "" : "s", merged.tiles, merged.tiles == 1 ? "" : "s",
                     out.strings["terrell:samples"].c_str(), output.c_str(), preview.empty() ? "" : ", ",
                     preview.c_str());
    return 0;
}

}  // namespace terrell::cli
