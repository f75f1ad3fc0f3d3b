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
    CmfTables() : cmf(loadUniformCsv("cie1931_2deg_360_830_1nm.csv", 3)) {
        for (double v : cmf.columns[1]) yIntegral += v;  // 1 nm sum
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

XYZ toXYZ(const SampledSpectrum& radiance, const SampledWavelengths& lambdas) {
    const CmfTables& tables = cmfTables();
    const UniformTable& t = tables.cmf;
    XYZ r;
    const int n = lambdas.size();
    for (int k = 0; k < n; ++k) {
        const double pdf = lambdas.pdf(k);
        if (pdf == 0.0) continue;
        int i;
        double f;
        if (!locate(t, lambdas[k], i, f)) continue;
        const double w = radiance[k] / pdf;
        r.x += w * interp(t.columns[0], i, f);
        r.y += w * interp(t.columns[1], i, f);
        r.z += w * interp(t.columns[2], i, f);
    }
    if (n > 0) {
        const double norm = 1.0 / (n * tables.yIntegral);
        r.x *= norm;
        r.y *= norm;
        r.z *= norm;
    }
    return r;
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
