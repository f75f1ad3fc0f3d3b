// terrell study KIND: dispatch and help.
#include <cstdio>

#include "apps/cli/commands.h"
#include "apps/cli/study/study.h"

namespace terrell::cli {

const char* const kStudyHelp =
    "usage: terrell study speed-accuracy SCENE [options]\n"
    "       terrell study stability SCENE [options]\n"
    "       terrell study sweep SCENE --node NAME --beta A:B:N [options]\n"
    "\n"
    "Each study renders the scene many times in one process, writes results.csv and a chart\n"
    "(chart.png, chart.svg, drawn by apps/study_plot.py with Debian's python3-matplotlib) into\n"
    "its folder, and prints a table. Renders are scored with the metrics of 'terrell compare'.\n"
    "\n"
    "speed-accuracy: geometry exact / snapshot at several slice spacings and windows /\n"
    "  contracted / galilean, Doppler exact / paper / none, samples per pixel and wavelengths\n"
    "  per path, each timed and scored (CIEDE2000, spectral error) against the exact model's\n"
    "  converged render, cached as reference.exr. Error against seconds, log-log, with the Pareto\n"
    "  front; says whether the exact light cone beats snapshot fusion at every budget and how many\n"
    "  wavelengths reach a mean CIEDE2000 below 1 first.\n"
    "  --spp LIST               samples per pixel of the exact series (default 1,2,...,256;\n"
    "                           the other series use every other power of four of it)\n"
    "  --wavelengths LIST       wavelengths per path of the exact series (default 1,2,4,8)\n"
    "  --slice-factors LIST     snapshot spacings as multiples of the default delta (default 4,1,0.25)\n"
    "  --reference-spp N        samples per pixel of the reference (default 4096)\n"
    "  --spectral START:END:STEP  spectral bins scored (default 400:700:20)\n"
    "\n"
    "stability: where methods fail: the moving bodies at |beta| 0 .. 0.9999 (kept where they are\n"
    "  seen), snapshot windows epsilon/delta 1/16 .. 4, the scene moved 10 m .. 1e7 m from the\n"
    "  origin, a moving mirror at grazing incidence and a tabulated emitter shifted far outside\n"
    "  its data (built-in probes). Per point: non-finite samples, holes and smear, lookups outside\n"
    "  the data, energy against the limit that must hold, CIEDE2000, time.\n"
    "  --spp N                  samples per pixel (default 16)\n"
    "\n"
    "sweep: the colour of one body as its speed changes, on the CIE 1931 xy diagram with the\n"
    "  spectral and Planckian loci, and a contact sheet of the frames; also where the body is\n"
    "  seen (centroid_x, centroid_y: the centroid of its pixels). --node naming the camera's\n"
    "  node flies the camera instead through the scene as authored (lorentz only: sfarti2009\n"
    "  is skipped): the mean colour and Doppler factor of the whole image, and where the body\n"
    "  brightest at the first speed is seen.\n"
    "  --node NAME              the body: NAME and the children that inherit its velocity; or\n"
    "                           the camera's node\n"
    "  --beta A:B:N             speeds A to B (|A|, |B| < 1) in N steps\n"
    "  --direction x,y,z        direction of motion (default: the node's own, else +x; the\n"
    "                           camera: its forward)\n"
    "  --model lorentz|sfarti2009|both   (default both)\n"
    "  --anchor apparent|t0     keep the body where the camera sees it (default) or keep its\n"
    "                           pivot at t = 0 (it then moves through the frame); the camera:\n"
    "                           keep it where it is at the exposure (default) or at t = 0\n"
    "  --region X0,Y0,X1,Y1     measure these pixels instead of the body's own (the image)\n"
    "  --spp N                  samples per pixel (default 64)\n"
    "\n";

int studyCommand(const std::vector<std::string>& args) {
    if (args.empty() || args[0] == "-h" || args[0] == "--help") {
        std::fputs(kStudyHelp, args.empty() ? stderr : stdout);
        std::fputs(study::kCommonHelp, args.empty() ? stderr : stdout);
        return args.empty() ? 1 : 0;
    }
    std::vector<std::string> rest(args.begin() + 1, args.end());
    for (const auto& a : rest)
        if (a == "-h" || a == "--help") {
            std::fputs(kStudyHelp, stdout);
            std::fputs(study::kCommonHelp, stdout);
            return 0;
        }
    if (args[0] == "speed-accuracy") return study::speedAccuracy(rest);
    if (args[0] == "stability") return study::stability(rest);
    if (args[0] == "sweep") return study::sweep(rest);
    throw InputError("study: '" + args[0] + "': unknown study (known: speed-accuracy, stability, sweep)");
}

}  // namespace terrell::cli
