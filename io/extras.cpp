#include "io/extras.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <vector>

#include "io/environment_image.h"
#include "util/error.h"

namespace terrell {

namespace {
}  // namespace

double ExtrasParser::number(const JsonValue& v, const std::string& path, double lo, double hi,
                            bool loOpen) const {
    if (!v.isNumber()) d_.fail(path, toJson(v) + ": must be a number");
    double x = v.asNumber();
    if (!std::isfinite(x)) d_.fail(path, fmtNum(x) + ": must be finite");
    if (x < lo || (loOpen && x == lo) || x > hi) {
        std::string range = std::string(loOpen ? "> " : ">= ") + fmtNum(lo);
        if (std::isfinite(hi)) range += " and <= " + fmtNum(hi);
        d_.fail(path, fmtNum(x) + ": must be " + range);
    }
    return x;
}

Spectrum ExtrasParser::spectrum(const JsonValue& v, const std::string& path, SpectrumRole role) {
    const std::string& file = d_.file();
    Spectrum s;
    try {
        s = spectrumKind(v, path, role);
    } catch (const InputError& e) {
        // Ours already name the file; the spectral library's do not.
        if (std::string(e.what()).compare(0, file.size() + 2, file + ": ") == 0) throw;
        d_.fail(path, toJson(v) + ": " + e.what());
    } catch (const std::exception& e) {
        d_.fail(path, toJson(v) + ": " + e.what());
    }
    s.setName(path);
    return s;
}

Spectrum ExtrasParser::spectrumKind(const JsonValue& v, const std::string& path,
                                    SpectrumRole role) {
    const bool ior = role == SpectrumRole::Unitless;
    if (v.isNumber()) {
        double x = number(v, path, 0.0, std::numeric_limits<double>::infinity(), ior);
        if (role == SpectrumRole::Reflectance && x > 1) {
            d_.warn(path, fmtNum(x) + ": reflectance above 1 clamped to 1");
            x = 1;
        }
        return Spectrum::constant(x);
    }
    if (v.isString() && ior) {
        std::string n = v.asString();
        for (char& ch : n) ch = char(std::toupper(static_cast<unsigned char>(ch)));
        if (n == "BK7" || n == "N-BK7") return Spectrum::sellmeierBK7();
        d_.fail(path, toJson(v) + ": unknown glass (\"BK7\" or a spectrum value)");
    }
    if (!v.isObject())
        d_.fail(path, toJson(v) + ": a spectrum is a number or an object with one of "
                                  "blackbody, rgb, cie, table, file");

    static const char* kinds[] = {"blackbody", "rgb", "cie", "table", "file"};
    std::string kind;
    for (const auto& kv : v.asObject()) {
        bool known = kv.first == "scale";
        for (const char* k : kinds)
            if (kv.first == k) {
                if (!kind.empty())
                    d_.fail(path, toJson(v) + ": both \"" + kind + "\" and \"" + k + "\" given");
                kind = k;
                known = true;
            }
        if (!known) d_.warn(path + "." + kv.first, "unknown key, ignored");
    }
    if (kind.empty())
        d_.fail(path, toJson(v) + ": needs one of blackbody, rgb, cie, table, file");

    double scale = 1.0;
    if (v.has("scale"))
        scale = number(v["scale"], path + ".scale", 0.0, std::numeric_limits<double>::infinity());
    const JsonValue& x = v[kind];
    const std::string kp = path + "." + kind;
    Spectrum s;
    if (kind == "blackbody") {
        double t = number(x, kp, 0.0, std::numeric_limits<double>::infinity(), true);
        if (ior) d_.fail(kp, fmtNum(t) + ": a blackbody is not an index of refraction");
        return Spectrum::blackbody(t, scale);
    } else if (kind == "rgb") {
        if (!x.isArray() || x.size() != 3) d_.fail(kp, toJson(x) + ": must be [r, g, b]");
        double c[3];
        for (size_t i = 0; i < 3; ++i) {
            const JsonValue& ci = x[i];
            if (!ci.isNumber() || !std::isfinite(ci.asNumber()) || ci.asNumber() < 0)
                d_.fail(kp, toJson(x) + ": r, g, b must be finite numbers >= 0");
            c[i] = ci.asNumber();
        }
        if (ior) d_.fail(kp, toJson(x) + ": rgb is not an index of refraction");
        if (role == SpectrumRole::Reflectance) {
            if (c[0] > 1 || c[1] > 1 || c[2] > 1)
                d_.warn(kp, toJson(x) + ": reflectance above 1 clamped to 1");
            s = Spectrum::rgbReflectance(c[0], c[1], c[2]);
        } else {
            s = (c[0] > 0 || c[1] > 0 || c[2] > 0) ? Spectrum::rgbIlluminant(c[0], c[1], c[2])
                                                  : Spectrum();
        }
    } else if (kind == "cie") {
        if (!x.isString()) d_.fail(kp, toJson(x) + ": must be the name of a CIE illuminant");
        try {
            s = Spectrum::cieIlluminant(x.asString());
        } catch (const std::exception& e) {
            d_.fail(kp, toJson(x) + ": " + e.what());
        }
    } else if (kind == "table") {
        if (!x.isArray() || x.size() < 2)
            d_.fail(kp, toJson(x) + ": must be [[nm, value], ...] with at least two rows");
        std::vector<double> nm, val;
        for (size_t i = 0; i < x.size(); ++i) {
            const JsonValue& row = x[i];
            const std::string rp = kp + "[" + std::to_string(i) + "]";
            if (!row.isArray() || row.size() != 2 || !row[0].isNumber() || !row[1].isNumber())
                d_.fail(rp, toJson(row) + ": must be [nm, value]");
            double l = row[0].asNumber(), y = row[1].asNumber();
            if (!std::isfinite(l) || l <= 0)
                d_.fail(rp, toJson(row) + ": nm must be finite and > 0");
            if (!nm.empty() && l <= nm.back())
                d_.fail(rp, toJson(row) + ": wavelengths must be strictly ascending");
            if (!std::isfinite(y) || (y < 0 && !ior) || (ior && y <= 0))
                d_.fail(rp, toJson(row) + (ior ? ": value must be finite and > 0"
                                               : ": value must be finite and >= 0"));
            nm.push_back(l);
            val.push_back(y);
        }
        s = Spectrum::table(std::move(nm), std::move(val), role, path);
    } else {  // file
        const std::string* bytes = nullptr;
        std::string full = dataFile(x, kp, &bytes);
        try {
            std::istringstream text(*bytes);
            s = Spectrum::fromCsv(text, full, role, path);
        } catch (const std::exception& e) {
            d_.fail(kp, toJson(x) + ": " + e.what());
        }
    }
    if (scale != 1.0) s = s.scaled(scale);
    // A reflectance above 1 creates energy: held to 1 whatever its form (rgb channels already
    // are), as for a number.
    if (role == SpectrumRole::Reflectance && s.maxValue() > 1 + 1e-12) {
        d_.warn(path, toJson(v) + ": reflectance above 1 (up to " + fmtNum(s.maxValue()) +
                          ") clamped to 1");
        s = s.clampedTo(1.0);
    }
    return s;
}

std::string ExtrasParser::dataFile(const JsonValue& x, const std::string& kp,
                                   const std::string** bytes, uintmax_t maxBytes) {
    if (!x.isString()) d_.fail(kp, toJson(x) + ": must be a file name");
    std::string full = folder_.resolve(x.asString(), kp, d_);
    std::error_code ec;
    if (std::filesystem::file_size(full, ec) > maxBytes && !ec)
        d_.fail(kp, toJson(x) + ": file too large (more than " +
                        (maxBytes >= uintmax_t(1) << 30 ? std::to_string(maxBytes >> 30) + " GiB"
                                                        : std::to_string(maxBytes >> 20) + " MiB") + ")");
    // Keyed by the file itself, not by how it was named: "a.csv", "./a.csv" and a link to it
    // are one file, read and hashed once.
    std::string key = std::filesystem::weakly_canonical(full, ec).string();
    if (ec) key = full;  // cannot be resolved: then it cannot be opened either, below
    auto known = read_.find(key);
    if (known == read_.end()) {
        std::ifstream in(full, std::ios::binary);
        if (!in) d_.fail(kp, toJson(x) + ": cannot open the file");
        std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (!in.good() && !in.eof()) d_.fail(kp, toJson(x) + ": cannot read the file");
        if (content_) content_->add(all.data(), all.size());
        known = read_.emplace(key, std::move(all)).first;
    }
    if (bytes) *bytes = &known->second;
    return full;
}

EnvironmentMapDesc ExtrasParser::environmentMap(const JsonValue& v, const std::string& path) {
    EnvironmentMapDesc m;
    m.name = path;
    for (const auto& kv : v.asObject())
        if (kv.first != "image" && kv.first != "scale" && kv.first != "rotation")
            d_.warn(path + "." + kv.first, "unknown key, ignored");
    if (v.has("scale"))
        m.scale = number(v["scale"], path + ".scale", 0.0, std::numeric_limits<double>::infinity());
    if (v.has("rotation"))
        m.rotationDegrees = number(v["rotation"], path + ".rotation",
                                   -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::infinity());
    const std::string kp = path + ".image";
    const std::string* bytes = nullptr;
    const std::string full = dataFile(v["image"], kp, &bytes);
    RgbImage image;
    try {
        image = decodeEnvironmentImage(*bytes, full);
    } catch (const std::exception& e) {
        d_.fail(kp, toJson(v["image"]) + ": " + e.what());
    }
    m.width = image.width;
    m.height = image.height;
    m.rgb = std::make_shared<const std::vector<float>>(std::move(image.rgb));
    return m;
}

Vec3 ExtrasParser::velocity(const JsonValue& v, const std::string& path) const {
    const std::string shown = toJson(v);
    if (!v.isArray() || v.size() != 3)
        d_.fail(path, shown + ": must be [bx, by, bz] (three numbers, units of c)");
    Vec3 b;
    for (int i = 0; i < 3; ++i) {
        const JsonValue& c = v[size_t(i)];
        if (!c.isNumber()) d_.fail(path, shown + ": components must be numbers");
        b[i] = c.asNumber();
        if (!std::isfinite(b[i])) d_.fail(path, shown + ": components must be finite");
    }
    if (!(dot(b, b) < 1.0)) d_.fail(path, shown + ": |beta| must be < 1");
    return b;
}

}  // namespace terrell
