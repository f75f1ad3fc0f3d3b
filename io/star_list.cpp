#include "io/star_list.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/messages.h"
#include "util/csv.h"
#include "util/error.h"

namespace terrell {

namespace {

// The columns a star list may have; any other is ignored (names, catalogue numbers).
enum Column { Ra, Dec, X, Y, Z, Vmag, Irradiance, Temperature, kColumns };
const char* const kNames[kColumns] = {"ra_deg", "dec_deg", "x", "y", "z",
                                      "vmag", "irradiance", "temperature_k"};
struct Range {
    double lo, hi;
    bool loOpen;
};
const Range kRanges[kColumns] = {{0, 360, false},   {-90, 90, false},  {-1e30, 1e30, false},
                                 {-1e30, 1e30, false}, {-1e30, 1e30, false}, {-30, 30, false},
                                 {0, 1e6, true},    {500, 1e6, false}};

std::vector<StarDesc> parseStarCsv(const std::string& bytes, const std::string& file, double scale) {
    const std::string where = "star list '" + file + "'";
    auto fail = [&](const std::string& what) -> void { throw InputError(where + " " + what); };
    std::vector<StarDesc> stars;
    int column[kColumns];
    for (int& c : column) c = -1;
    size_t headerFields = 0;
    bool haveHeader = false;
    std::istringstream in(bytes);
    csv::Reader reader(in);
    for (csv::Row row; reader.next(row);) {
        const std::string& line = row.text;
        const std::string at = "line " + std::to_string(row.line);
        const std::vector<std::string>& cells = row.cells;
        if (!haveHeader) {
            for (size_t i = 0; i < cells.size(); ++i)
                for (int k = 0; k < kColumns; ++k)
                    if (cells[i] == kNames[k]) {
                        if (column[k] >= 0) fail(at + ": header: column '" + cells[i] + "' given twice");
                        column[k] = int(i);
                    }
            const bool radec = column[Ra] >= 0 && column[Dec] >= 0;
            const bool xyz = column[X] >= 0 && column[Y] >= 0 && column[Z] >= 0;
            const bool bright = (column[Vmag] >= 0) != (column[Irradiance] >= 0);
            if (radec == xyz || (!radec && (column[Ra] >= 0 || column[Dec] >= 0)) || !bright ||
                column[Temperature] < 0)
                fail(at + ": header '" + line +
                     "': needs the columns ra_deg,dec_deg or x,y,z (one of the two), vmag or "
                     "irradiance (one of the two), and temperature_k");
            headerFields = cells.size();
            haveHeader = true;
            continue;
        }
        if (cells.size() != headerFields)
            fail(at + ": " + std::to_string(cells.size()) + " fields, the header has " +
                 std::to_string(headerFields) + ": '" + line + "'");
        if (long(stars.size()) >= kMaxStars)
            fail(at + ": more than " + std::to_string(kMaxStars) + " stars");
        double v[kColumns] = {};
        for (int k = 0; k < kColumns; ++k) {
            if (column[k] < 0) continue;
            const std::string& cell = cells[size_t(column[k])];
            const std::string what = at + " column " + std::to_string(column[k] + 1) + " (" + kNames[k] +
                                     "): '" + cell + "': ";
            double x = 0;
            if (!csv::number(cell, x)) fail(what + "not a number");
            if (!std::isfinite(x)) fail(what + "must be finite");
            const Range& r = kRanges[k];
            if (x > r.hi || x < r.lo || (r.loOpen && x == r.lo))
                fail(what + "must be in " + (r.loOpen ? "(" : "[") + fmtNum(r.lo) + ", " + fmtNum(r.hi) + "]");
            v[k] = x;
        }
        StarDesc s;
        if (column[Ra] >= 0) {
            s.direction = equatorialDirection(v[Ra], v[Dec]);
        } else {
            const Vec3 d(v[X], v[Y], v[Z]);
            const double len = length(d);
            if (!(len > 0) || !std::isfinite(len))
                fail(at + ": direction (x, y, z) = " + vecJson(d) + ": must have a finite, non-zero length");
            s.direction = d / len;
        }
        s.irradianceV = scale * (column[Vmag] >= 0 ? kVegaIrradianceV * std::pow(10.0, -0.4 * v[Vmag])
                                                   : v[Irradiance]);
        s.temperature = v[Temperature];
        stars.push_back(s);
    }
    if (!haveHeader || stars.empty()) fail("has no stars (a header line, then one star a line)");
    return stars;
}

std::string readBytes(const std::string& file) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (ec) throw InputError("cannot open star list '" + file + "'");
    if (size > uintmax_t(kMaxStarListBytes))
        throw InputError("star list '" + file + "': " + std::to_string(size) + " bytes, more than the " +
                         std::to_string(kMaxStarListBytes >> 20) + " MiB a star list may have");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError("cannot open star list '" + file + "'");
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError("error reading star list '" + file + "'");
    return bytes;
}

}  // namespace

Vec3 equatorialDirection(double raDegrees, double decDegrees) {
    const double a = raDegrees * (kPi / 180.0), d = decDegrees * (kPi / 180.0);
    return {std::cos(d) * std::cos(a), std::sin(d), -std::cos(d) * std::sin(a)};
}

std::vector<StarDesc> readStarList(const std::string& file, double scale) {
    return parseStarCsv(readBytes(file), file, scale);
}

std::vector<StarDesc> parseStars(const JsonValue& v, const std::string& path, ExtrasParser& extras) {
    const Diagnostics& d = extras.diagnostics();
    if (!v.isObject() || !v.has("file"))
        d.fail(path, toJson(v) + ": must be {\"file\": \"stars.csv\", \"scale\": s}");
    for (const auto& kv : v.asObject())
        if (kv.first != "file" && kv.first != "scale") d.warn(path + "." + kv.first, "unknown key, ignored");
    const JsonValue& name = v["file"];
    const std::string fp = path + ".file";
    const double scale = v.has("scale") ? extras.number(v["scale"], path + ".scale", 0.0,
                                                        std::numeric_limits<double>::max())
                                        : 1.0;
    const std::string* bytes = nullptr;
    const std::string full = extras.dataFile(name, fp, &bytes, uintmax_t(kMaxStarListBytes));
    try {
        return parseStarCsv(*bytes, full, scale);
    } catch (const InputError& e) {
        d.fail(fp, toJson(name) + ": " + e.what());
    }
}

}  // namespace terrell
