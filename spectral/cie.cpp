// CIE 1931 2° matching functions and D65 (cie.h), loaded once from data/ (thread-safe
// function-local statics). Both tables are on a uniform 1 nm grid, so a lookup is O(1).
#include "spectral/cie.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "util/csv.h"
#include "util/data_path.h"
#include "util/error.h"

namespace terrell {
namespace cie {
namespace {

// Columns of a CSV with a header line, on a uniform wavelength grid starting at `first`.
struct UniformTable {
    double first = 0, last = 0;
    std::vector<std::vector<double>> columns;  // columns[c][i], i = λ − first (1 nm step)
    int size() const { return columns.empty() ? 0 : int(columns[0].size()); }
};

UniformTable loadUniformCsv(const std::string& file, int valueColumns) {
    const std::string path = dataPath(file);
    std::ifstream in(path);
    if (!in) throw InputError("cannot open CIE table '" + path + "' (set TERRELL_DATA_DIR?)");
    UniformTable t;
    t.columns.assign(valueColumns, {});
    bool firstRow = true, sawData = false;
    csv::Reader reader(in);
    for (csv::Row row; reader.next(row); firstRow = false) {
        auto at = [&] { return "CIE table '" + path + "' line " + std::to_string(row.line); };
        std::vector<double> fields;
        for (const std::string& cell : row.cells) {
            double v = 0;
            if (!csv::number(cell, v) || !std::isfinite(v)) break;
            fields.push_back(v);
        }
        if (fields.size() != row.cells.size()) {
            if (firstRow) continue;  // header line
            throw InputError(at() + ": not a number in '" + row.text + "'");
        }
        if (int(fields.size()) != valueColumns + 1)
            throw InputError(at() + ": expected " + std::to_string(valueColumns + 1) + " columns");
        const double lambda = fields[0];
        if (!sawData) {
            t.first = lambda;
        } else if (std::abs(lambda - (t.first + t.size())) > 1e-6) {
            throw InputError(at() + ": wavelengths must be on a 1 nm grid");
        }
        sawData = true;
        for (int c = 0; c < valueColumns; ++c) t.columns[c].push_back(fields[c + 1]);
    }
    if (in.bad()) throw InputError("error reading CIE table '" + path + "'");
    if (t.size() < 2) throw InputError("CIE table '" + path + "' has no data");
    t.last = t.first + (t.size() - 1);
    return t;
}

struct CmfTables {
    UniformTable cmf;
    double yIntegral = 0;
    // The same table in float for toXYZ, (x̄, ȳ, z̄, 0) per nm: one aligned block per node, so
    // that one wavelength's three matching functions are interpolated as one Float4.
    struct alignas(16) Node {
        float v[4];
    };
    std::vector<Node> nodes;
    float first = 0;
    int lastSegment = 0;                   // the index of the last node but one
    float norm[kMaxWavelengths + 1] = {};  // 1/(n ∫ȳ) for n wavelengths
    CmfTables() : cmf(loadUniformCsv("cie1931_2deg_360_830_1nm.csv", 3)) {
        for (double v : cmf.columns[1]) yIntegral += v;  // 1 nm sum
        nodes.resize(std::size_t(cmf.size()));
        for (int i = 0; i < cmf.size(); ++i)
            nodes[std::size_t(i)] = {{float(cmf.columns[0][std::size_t(i)]),
                                      float(cmf.columns[1][std::size_t(i)]),
                                      float(cmf.columns[2][std::size_t(i)]), 0.0f}};
        first = float(cmf.first);
        lastSegment = cmf.size() - 2;
        for (int n = 1; n <= kMaxWavelengths; ++n) norm[n] = float(1.0 / (n * yIntegral));
    }
};

const CmfTables& cmfTables() {
    static const CmfTables t;
    return t;
}

const UniformTable& d65Table() {
    static const UniformTable t = loadUniformCsv("cie_illuminant_d65_300_830_1nm.csv", 1);
    return t;
}

// Linear interpolation position in a uniform 1 nm table; false outside it.
inline bool locate(const UniformTable& t, double lambda, int& i, double& f) {
    if (!(lambda >= t.first && lambda <= t.last)) return false;
    const double x = lambda - t.first;
    i = std::min(int(x), t.size() - 2);
    f = x - i;
    return true;
}

inline double interp(const std::vector<double>& v, int i, double f) {
    return v[i] + f * (v[i + 1] - v[i]);
}

inline double cmfColumn(int c, double lambda) {
    const UniformTable& t = cmfTables().cmf;
    int i;
    double f;
    if (!locate(t, lambda, i, f)) return 0.0;
    return interp(t.columns[c], i, f);
}

}  // namespace

double xBar(double lambda) { return cmfColumn(0, lambda); }
double yBar(double lambda) { return cmfColumn(1, lambda); }
double zBar(double lambda) { return cmfColumn(2, lambda); }
double yIntegral() { return cmfTables().yIntegral; }

// In float, four wavelengths at a time for the positions and weights, then one Float4 (x̄, ȳ, z̄)
// per wavelength; the n terms are summed in float (relative 1e-7 for n <= 16, far below the
// Monte Carlo noise; the film sums the samples in double, core/film.cpp).
XYZ toXYZ(const SampledSpectrum& radiance, const SampledWavelengths& lambdas) {
    const CmfTables& tables = cmfTables();
    const int n = lambdas.size();
    if (n <= 0) return {};
    const CmfTables::Node* nodes = tables.nodes.data();
    const Float4 first = Float4::broadcast(tables.first), zero = Float4::zero();
    const Float4 lastNode = Float4::broadcast(float(tables.lastSegment + 1));
    const Float4 lastSegment = Float4::broadcast(float(tables.lastSegment));
    const Float4 lastLambda = Float4::broadcast(float(tables.cmf.last));
    Float4 sum = zero;
    detail::forUsedBlocks(n, [&](int b) {
        const Float4 l = lambdas.lambdaBlock(b), pdf = lambdas.pdfBlock(b);
        // Skipped (weight 0): zero pdf, outside the table, past n. NaN λ is outside.
        const Float4 use =
            (pdf != zero) & (l >= first) & (l <= lastLambda) & simd::lanesBelow(n, b);
        const Float4 w = (radiance.block(b) / pdf) & use;
        // x in [0, last node]: NaN gives 0 (max returns its second operand).
        const Float4 x = min(max(l - first, zero), lastNode);
        const Float4 i = min(simd::toFloat(simd::truncateToInt(x)), lastSegment);
        const Float4 f = x - i;
        alignas(16) float fl[4], wl[4];
        alignas(16) std::int32_t il[4];
        f.store(fl);
        w.store(wl);
        simd::store(simd::truncateToInt(i), il);
        for (int j = 0; j < 4; ++j) {
            const Float4 a = Float4::load(nodes[il[j]].v), c = Float4::load(nodes[il[j] + 1].v);
            sum += Float4::broadcast(wl[j]) * (a + Float4::broadcast(fl[j]) * (c - a));
        }
    });
    sum *= Float4::broadcast(tables.norm[std::min(n, kMaxWavelengths)]);
    alignas(16) float s[4];
    sum.store(s);
    return {s[0], s[1], s[2]};
}

double d65(double lambda) {
    const UniformTable& t = d65Table();
    int i;
    double f;
    if (!locate(t, lambda, i, f)) return 0.0;
    return interp(t.columns[0], i, f);
}

}  // namespace cie
}  // namespace terrell
