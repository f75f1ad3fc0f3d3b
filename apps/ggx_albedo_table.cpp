// ggx_albedo_table: the single GGX lobe's albedo table of the energy-conserving glTF model
// (physics.md 14.2), computed by quadrature when terrell is built and written as C++ that
// core/bsdf/energy_compensation.cpp includes, so that no render pays the tenth of a second the
// quadrature takes.
//
//   usage: ggx_albedo_table OUTPUT.inc
//
// Every double is written in hexadecimal (%a), so the compiled table has the quadrature's bits.
#include <cstdio>
#include <string>

#include "core/bsdf/ggx_albedo_quadrature.h"

using namespace terrell;

namespace {

void writeArray(std::FILE* f, const char* name, const std::vector<GgxAlbedo>& values) {
    std::fprintf(f, "constexpr GgxAlbedo %s[%zu] = {\n", name, values.size());
    for (const GgxAlbedo& v : values) std::fprintf(f, "    {%a, %a},\n", v.a, v.b);
    std::fprintf(f, "};\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUTPUT.inc\n", argv[0]);
        return 2;
    }
    const std::string output = argv[1], partial = output + ".partial";
    const GgxAlbedoNodes table = ggxAlbedoByQuadrature();
    std::FILE* f = std::fopen(partial.c_str(), "w");
    if (!f) {
        std::perror(partial.c_str());
        return 1;
    }
    std::fprintf(f, "// Written by ggx_albedo_table (apps/ggx_albedo_table.cpp) at build time: do not edit.\n");
    writeArray(f, "kGgxAlbedoNodes", table.nodes);
    writeArray(f, "kGgxAlbedoAverages", table.averages);
    // Renamed into place only when whole, so that a failed run leaves no half table to compile.
    if (std::fclose(f) != 0 || std::rename(partial.c_str(), output.c_str()) != 0) {
        std::perror(output.c_str());
        return 1;
    }
    return 0;
}
