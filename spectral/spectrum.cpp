// Spectrum kinds (spectrum.h). One shared, immutable Impl per distinct spectrum; sample()
// switches once on the kind and loops over the wavelengths: no virtual call, no lock. Table
// lookups are counted per thread (see "counters and registry").
#include "spectral/spectrum.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <cstdint>
#include <mutex>
#include <stdexcept>

#include "spectral/cie.h"
#include "spectral/rgb2spec.h"
#include "util/csv.h"
#include "util/data_path.h"
#include "util/error.h"

namespace terrell {
namespace {

// ---- piecewise-linear table data --------------------------------------------------------

struct TableData {
    std::vector<double> nm, v;
    bool uniform = false;  // equally spaced nodes: O(1) lookup
    double invStep = 0;
    bool zeroOutside = false;  // emission
    double maxValue = 0, minValue = 0;

    // Value at λ; `outside` set when λ is outside [nm.front(), nm.back()].
    double eval(double lambda, bool& outside) const {
        const std::size_t n = nm.size();
        if (!(lambda >= nm.front() && lambda <= nm.back())) {  // NaN counts as outside
            outside = true;
            if (zeroOutside) return 0.0;
            return lambda < nm.front() ? v.front() : v.back();
        }
        outside = false;
        if (n == 1) return v[0];
        std::size_t i;
        if (uniform) {
            i = std::min(std::size_t((lambda - nm.front()) * invStep), n - 2);
            // Guard the rounding of the index at node boundaries.
            if (lambda < nm[i] && i > 0) --i;
            else if (lambda > nm[i + 1] && i + 2 < n) ++i;
        } else {
            i = std::size_t(std::upper_bound(nm.begin(), nm.end(), lambda) - nm.begin());
            i = std::min(std::max<std::size_t>(i, 1), n - 1) - 1;
        }
        const double f = (lambda - nm[i]) / (nm[i + 1] - nm[i]);
        return v[i] + f * (v[i + 1] - v[i]);
    }
};

std::shared_ptr<const TableData> makeTable(std::vector<double> nm, std::vector<double> values,
                                           bool zeroOutside, const std::string& what) {
    if (nm.size() != values.size())
        throw InputError(what + ": " + std::to_string(nm.size()) + " wavelengths but " +
                         std::to_string(values.size()) + " values");
    if (nm.empty()) throw InputError(what + ": empty table");
    for (std::size_t i = 0; i < nm.size(); ++i) {
        if (!std::isfinite(nm[i]) || !(nm[i] > 0))
            throw InputError(what + ": wavelength " + std::to_string(nm[i]) + " nm is not > 0");
        if (!std::isfinite(values[i]))
            throw InputError(what + ": value at " + std::to_string(nm[i]) + " nm is not finite");
        if (i > 0 && !(nm[i] > nm[i - 1]))
            throw InputError(what + ": wavelengths must be strictly ascending (" +
                             std::to_string(nm[i - 1]) + " then " + std::to_string(nm[i]) + " nm)");
    }
    auto t = std::make_shared<TableData>();
    t->zeroOutside = zeroOutside;
    t->maxValue = *std::max_element(values.begin(), values.end());
    t->minValue = *std::min_element(values.begin(), values.end());
    if (zeroOutside) {
        t->maxValue = std::max(t->maxValue, 0.0);
        t->minValue = std::min(t->minValue, 0.0);
    }
    if (nm.size() >= 2) {
        const double step = (nm.back() - nm.front()) / double(nm.size() - 1);
        bool uniform = true;
        for (std::size_t i = 0; i < nm.size() && uniform; ++i)
            uniform = std::abs(nm[i] - (nm.front() + step * double(i))) <= 1e-9 * step;
        t->uniform = uniform;
        t->invStep = 1.0 / step;
    }
    t->nm = std::move(nm);
    t->v = std::move(values);
    return t;
}

// ---- blackbody -----------------------------------------------------------------------------

constexpr double kSecondRadiation = 1.438776877503933e7;  // c₂ = h c / k_B (SI 2019 exact), nm·K
constexpr double kWien = 2.8977719e6;               // b, nm·K: λ_peak = b / T
constexpr double kXPeak = kSecondRadiation / kWien;  // c₂ / (λ_peak T) ≈ 4.965114

struct PeakConstants {
    double expm1 = std::expm1(kXPeak), logExpm1 = std::log(std::expm1(kXPeak));
};
const PeakConstants& peak() {
    static const PeakConstants p;
    return p;
}

// B(λ, T) / B(λ_peak, T) = (λ_peak/λ)⁵ (e^{x_p} − 1)/(e^{c₂/(λT)} − 1): a function of λT alone.
inline double blackbodyNormalised(double lambda, double kelvin, const PeakConstants& p) {
    if (!(lambda > 0) || !(kelvin > 0)) return 0.0;
    const double u = lambda * kelvin;
    if (!(u < std::numeric_limits<double>::infinity())) return 0.0;
    const double x = kSecondRadiation / u;
    const double r = kWien / u;  // λ_peak / λ
    if (x > 600.0)               // e^x would overflow: work in logs (the result underflows to 0)
        return std::exp(5.0 * std::log(r) + p.logExpm1 - x - std::log1p(-std::exp(-x)));
    const double r2 = r * r;
    return r2 * r2 * r * (p.expm1 / std::expm1(x));
}

// ---- BK7 -----------------------------------------------------------------------------------

constexpr double kBk7Min = 300.0, kBk7Max = 2500.0;
inline double sellmeierBk7(double lambdaNm) {
    const double nm = lambdaNm > kBk7Max ? kBk7Max : lambdaNm >= kBk7Min ? lambdaNm : kBk7Min;
    const double l = nm * 1e-3;  // μm
    const double l2 = l * l;
    const double n2 = 1.0 + 1.03961212 * l2 / (l2 - 0.00600069867) +
                      0.231792344 * l2 / (l2 - 0.0200179144) + 1.01046945 * l2 / (l2 - 103.560653);
    return std::sqrt(n2);
}

// Supremum over λ > 0 of the sigmoid polynomial.
double sigmoidSup(const SigmoidCoefficients& c) {
    if (c.c0 > 0 || (c.c0 == 0 && c.c1 > 0)) return 1.0;  // x → +∞ as λ → ∞
    if (c.c0 == 0) return sigmoid(c.c2);                   // non-increasing from λ = 0
    const double vertex = -c.c1 / (2 * c.c0);              // c0 < 0: maximum of x
    return vertex > 0 ? evalSigmoidPolynomial(c, vertex) : sigmoid(c.c2);
}

// CIE D65 on its data range, normalised to luminance 1 (physics.md 8) for rgbIlluminant.
struct D65Normalised {
    std::shared_ptr<const TableData> table;
};
const D65Normalised& d65Normalised() {
    static const D65Normalised d = [] {
        std::vector<double> nm, v;
        for (int l = 300; l <= 830; ++l) {
            nm.push_back(l);
            v.push_back(cie::d65(l));
        }
        double y = 0;
        for (int l = int(kLambdaMin); l <= int(kLambdaMax); ++l) y += cie::d65(l) * cie::yBar(l);
        const double k = cie::yIntegral() / y;
        for (double& x : v) x *= k;
        return D65Normalised{makeTable(std::move(nm), std::move(v), true, "CIE D65")};
    }();
    return d;
}

// ---- counters and registry -----------------------------------------------------------------
//
// Every counting spectrum (its Impl, shared by its copies) owns a small integer id. Each thread
// counts its own lookups in its own block of (lookups, outside) pairs indexed by that id, with
// plain relaxed loads and stores: no atomic read-modify-write and no cache line shared between
// threads on the render's hot path. stats() sums the blocks of every thread, plus what threads
// that have exited left behind; reset zeroes them all. Both are exact when no render is running
// (between renders and frames, which is when they are called).

struct CountPair {
    std::atomic<unsigned long long> lookups{0}, outside{0};
};
constexpr std::size_t kCountChunk = 256;     // ids per chunk of a thread's block
constexpr std::size_t kMaxCountChunks = 4096;  // at most ~1M counting spectra alive at once

struct ThreadCounts {
    std::atomic<CountPair*> chunks[kMaxCountChunks] = {};
    ~ThreadCounts();
    CountPair& at(std::uint32_t id) {
        CountPair* c = chunks[id / kCountChunk].load(std::memory_order_acquire);
        if (!c) c = grow(id / kCountChunk);
        return c[id % kCountChunk];
    }
    CountPair* peek(std::uint32_t id) const {
        CountPair* c = chunks[id / kCountChunk].load(std::memory_order_acquire);
        return c ? &c[id % kCountChunk] : nullptr;
    }
    CountPair* grow(std::size_t chunk);
};

struct LookupCounters;

struct Registry {
    std::mutex mutex;
    std::vector<LookupCounters*> byId;   // null where the id is free
    std::vector<std::uint32_t> freeIds;
    std::vector<ThreadCounts*> threads;  // every thread that has counted and not exited
};
// Never destroyed: spectra with static storage and exiting threads may outlive any static.
Registry& registry() {
    static Registry* r = new Registry;
    return *r;
}

CountPair* ThreadCounts::grow(std::size_t chunk) {
    if (chunk >= kMaxCountChunks) throw std::length_error("too many counting spectra alive");
    CountPair* c = new CountPair[kCountChunk];
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);  // readers walk chunks under this lock
    chunks[chunk].store(c, std::memory_order_release);
    return c;
}

// The calling thread's block, made on its first count; handed back (its counts folded into the
// spectra) when the thread exits.
struct ThreadSlot {
    ThreadCounts* counts = nullptr;
    ~ThreadSlot() { delete counts; }
};
thread_local ThreadSlot tlsCounts;

ThreadCounts* newThreadCounts() {
    auto* t = new ThreadCounts;
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.threads.push_back(t);
    return t;
}

inline ThreadCounts& threadCounts() {
    ThreadSlot& s = tlsCounts;
    if (!s.counts) s.counts = newThreadCounts();
    return *s.counts;
}

inline void addCount(std::atomic<unsigned long long>& c, unsigned long long n) {
    c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

struct LookupCounters {
    alignas(64) mutable std::mutex nameMutex;
    mutable std::string name;  // guarded by nameMutex
    bool counted = false;
    static constexpr std::uint32_t kUnregistered = ~std::uint32_t(0);
    std::uint32_t id = kUnregistered;  // set by registerCounters (counted spectra only)
    // Counts of threads that have exited, guarded by the registry's mutex.
    mutable unsigned long long retiredLookups = 0, retiredOutside = 0;

    LookupCounters() = default;
    LookupCounters(const LookupCounters&) = delete;
    LookupCounters& operator=(const LookupCounters&) = delete;
    ~LookupCounters();

    void count(unsigned long long lookups, unsigned long long outside) const {
        CountPair& c = threadCounts().at(id);
        addCount(c.lookups, lookups);
        if (outside) addCount(c.outside, outside);
    }

    // Caller holds the registry's mutex.
    void sumLocked(const Registry& r, unsigned long long& lookups, unsigned long long& outside) const {
        lookups = retiredLookups;
        outside = retiredOutside;
        for (const ThreadCounts* t : r.threads)
            if (const CountPair* c = t->peek(id)) {
                lookups += c->lookups.load(std::memory_order_relaxed);
                outside += c->outside.load(std::memory_order_relaxed);
            }
    }
    void resetLocked(const Registry& r) const {
        retiredLookups = retiredOutside = 0;
        for (const ThreadCounts* t : r.threads)
            if (CountPair* c = t->peek(id)) {
                c->lookups.store(0, std::memory_order_relaxed);
                c->outside.store(0, std::memory_order_relaxed);
            }
    }

    SpectrumLookupStats stats() const {
        SpectrumLookupStats s;
        {
            std::lock_guard<std::mutex> lock(nameMutex);
            s.name = name;
        }
        if (counted && id != kUnregistered) {
            Registry& r = registry();
            std::lock_guard<std::mutex> lock(r.mutex);
            sumLocked(r, s.lookups, s.outside);
        }
        return s;
    }
};

ThreadCounts::~ThreadCounts() {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (std::size_t id = 0; id < r.byId.size(); ++id)
        if (LookupCounters* lc = r.byId[id])
            if (const CountPair* c = peek(std::uint32_t(id))) {
                lc->retiredLookups += c->lookups.load(std::memory_order_relaxed);
                lc->retiredOutside += c->outside.load(std::memory_order_relaxed);
            }
    r.threads.erase(std::remove(r.threads.begin(), r.threads.end(), this), r.threads.end());
    for (auto& chunk : chunks) delete[] chunk.load(std::memory_order_relaxed);
}

LookupCounters::~LookupCounters() {
    if (id == kUnregistered) return;
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    resetLocked(r);  // the id's next owner starts from zero
    r.byId[id] = nullptr;
    r.freeIds.push_back(id);
}

void registerCounters(const std::shared_ptr<LookupCounters>& c) {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    if (!r.freeIds.empty()) {
        c->id = r.freeIds.back();
        r.freeIds.pop_back();
        r.byId[c->id] = c.get();
    } else {
        c->id = std::uint32_t(r.byId.size());
        r.byId.push_back(c.get());
    }
}

enum class SpectrumKind { Constant, Blackbody, Sigmoid, Illuminant, Table, Sellmeier };

}  // namespace

// ---- Impl ------------------------------------------------------------------------------------

struct Spectrum::Impl : LookupCounters {
    SpectrumKind kind = SpectrumKind::Constant;
    SpectrumRole role = SpectrumRole::Unitless;
    double value = 0;             // Constant
    double kelvin = 0;            // Blackbody
    SigmoidCoefficients coeffs;   // Sigmoid, Illuminant
    double illuminantScale = 0;   // Illuminant: 2m
    std::shared_ptr<const TableData> table;  // Table; Illuminant: D65 normalised to Y = 1

    // Value at λ without counting; `out` reports a lookup outside the data range.
    double eval(double lambda, bool& out) const {
        out = false;
        switch (kind) {
        case SpectrumKind::Constant: return value;
        case SpectrumKind::Blackbody: return blackbodyNormalised(lambda, kelvin, peak());
        case SpectrumKind::Sigmoid: return evalSigmoidPolynomial(coeffs, lambda);
        case SpectrumKind::Illuminant:
            return illuminantScale * evalSigmoidPolynomial(coeffs, lambda) * table->eval(lambda, out);
        case SpectrumKind::Table: return table->eval(lambda, out);
        case SpectrumKind::Sellmeier:
            out = !(lambda >= kBk7Min && lambda <= kBk7Max);
            return sellmeierBk7(lambda);
        }
        return 0.0;
    }
};

namespace {
// Called as newImpl<Impl>(...) from Spectrum's members, where the private Impl is accessible.
template <class ImplT>
std::shared_ptr<ImplT> newImpl(SpectrumKind kind, std::string name, bool counted) {
    auto impl = std::make_shared<ImplT>();
    impl->kind = kind;
    impl->name = std::move(name);
    impl->counted = counted;
    return impl;
}
}  // namespace

Spectrum::Spectrum() = default;

Spectrum Spectrum::constant(double value) {
    auto impl = newImpl<Impl>(SpectrumKind::Constant, "", false);
    impl->value = value;
    Spectrum s;
    s.impl_ = std::move(impl);
    return s;
}

Spectrum Spectrum::blackbody(double kelvin, double scale) {
    if (!(kelvin > 0) || !std::isfinite(kelvin)) return constant(0.0).scaled(scale);
    char name[64];
    std::snprintf(name, sizeof name, "blackbody %g K", kelvin);
    auto impl = newImpl<Impl>(SpectrumKind::Blackbody, name, false);
    impl->kelvin = kelvin;
    impl->role = SpectrumRole::Emission;
    Spectrum s;
    s.impl_ = std::move(impl);
    s.scale_ = scale;
    return s;
}

Spectrum Spectrum::rgbReflectance(double r, double g, double b) {
    auto clamp01 = [](double x) { return std::isnan(x) ? 0.0 : std::min(std::max(x, 0.0), 1.0); };
    r = clamp01(r);
    g = clamp01(g);
    b = clamp01(b);
    if (r == g && g == b) return constant(r);  // the sigmoid of a grey is exactly constant
    auto impl = newImpl<Impl>(SpectrumKind::Sigmoid, "", false);
    impl->coeffs = rgbToSigmoid(r, g, b);
    impl->role = SpectrumRole::Reflectance;
    Spectrum s;
    s.impl_ = std::move(impl);
    return s;
}

Spectrum Spectrum::rgbIlluminant(double r, double g, double b) {
    auto pos = [](double x) { return std::isnan(x) ? 0.0 : std::max(x, 0.0); };
    r = pos(r);
    g = pos(g);
    b = pos(b);
    const double m = std::max(r, std::max(g, b));
    if (!(m > 0)) return constant(0.0);
    if (!std::isfinite(m)) throw InputError("rgb emission (" + std::to_string(r) + ", " +
                                            std::to_string(g) + ", " + std::to_string(b) +
                                            ") is not finite");
    auto impl = newImpl<Impl>(SpectrumKind::Illuminant, "rgb illuminant", true);
    impl->illuminantScale = 2 * m;
    impl->coeffs = rgbToSigmoid(r / (2 * m), g / (2 * m), b / (2 * m));
    impl->table = d65Normalised().table;
    impl->role = SpectrumRole::Emission;
    registerCounters(impl);
    Spectrum s;
    s.impl_ = std::move(impl);
    return s;
}

Spectrum Spectrum::cieIlluminant(const std::string& name) {
    std::string upper;
    for (char c : name) upper += char(std::toupper(static_cast<unsigned char>(c)));
    if (upper != "D65")
        throw InputError("unknown CIE illuminant '" + name + "' (shipped: D65)");
    std::vector<double> nm, v;
    for (int l = 300; l <= 830; ++l) {
        nm.push_back(l);
        v.push_back(cie::d65(l));
    }
    const double at560 = cie::d65(560.0);
    if (!(at560 > 0)) throw InputError("CIE D65 table has no positive value at 560 nm");
    for (double& x : v) x /= at560;
    return table(std::move(nm), std::move(v), SpectrumRole::Emission, "CIE D65");
}

Spectrum Spectrum::table(std::vector<double> nm, std::vector<double> values, SpectrumRole role,
                         std::string name) {
    auto data = makeTable(std::move(nm), std::move(values), role == SpectrumRole::Emission,
                          "spectrum table" + (name.empty() ? std::string() : " '" + name + "'"));
    auto impl = newImpl<Impl>(SpectrumKind::Table, std::move(name), true);
    impl->table = std::move(data);
    impl->role = role;
    registerCounters(impl);
    Spectrum s;
    s.impl_ = std::move(impl);
    return s;
}

Spectrum Spectrum::fromCsv(const std::string& path, SpectrumRole role, std::string name) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot open spectrum file '" + path + "'");
    std::vector<double> nm, values;
    bool firstRow = true;
    csv::Reader reader(in);
    for (csv::Row row; reader.next(row); firstRow = false) {
        double l = 0, v = 0;
        const bool ok = row.cells.size() == 2 && csv::number(row.cells[0], l) && std::isfinite(l) &&
                        csv::number(row.cells[1], v) && std::isfinite(v);
        auto at = [&] { return "spectrum file '" + path + "' line " + std::to_string(row.line); };
        if (!ok) {
            if (firstRow) continue;  // header line
            throw InputError(at() + ": expected 'nm,value', got '" + row.text + "'");
        }
        if (!(l > 0)) throw InputError(at() + ": wavelength " + row.cells[0] + " nm is not > 0");
        if (!nm.empty() && !(l > nm.back())) throw InputError(at() + ": wavelengths must be strictly ascending");
        nm.push_back(l);
        values.push_back(v);
    }
    if (in.bad()) throw InputError("error reading spectrum file '" + path + "'");
    if (nm.empty()) throw InputError("spectrum file '" + path + "' has no 'nm,value' rows");
    if (name.empty()) name = path;
    return table(std::move(nm), std::move(values), role, std::move(name));
}

Spectrum Spectrum::sellmeierBK7() {
    auto impl = newImpl<Impl>(SpectrumKind::Sellmeier, "BK7 (Sellmeier)", true);
    impl->role = SpectrumRole::Unitless;
    registerCounters(impl);
    Spectrum s;
    s.impl_ = std::move(impl);
    return s;
}

Spectrum Spectrum::scaled(double s) const {
    Spectrum r = *this;
    r.scale_ *= s;
    if (std::isfinite(r.ceiling_)) r.ceiling_ *= s;
    return r;
}

Spectrum Spectrum::clampedTo(double ceiling) const {
    Spectrum r = *this;
    r.ceiling_ = std::min(r.ceiling_, ceiling);
    return r;
}

double Spectrum::operator()(double lambda) const {
    if (!impl_) return 0.0;
    bool outside = false;
    const double v = impl_->eval(lambda, outside);
    if (impl_->counted) impl_->count(1, outside ? 1 : 0);
    return std::min(v * scale_, ceiling_);
}

SampledSpectrum Spectrum::sample(const SampledWavelengths& lambdas) const {
    const int n = lambdas.size();
    SampledSpectrum out(n, 0.0);
    if (!impl_) return out;
    const Impl& im = *impl_;
    const double s = scale_;
    int outside = 0;
    switch (im.kind) {
    case SpectrumKind::Constant:
        for (int i = 0; i < n; ++i) out[i] = im.value * s;
        break;
    case SpectrumKind::Blackbody: {
        const PeakConstants& p = peak();
        for (int i = 0; i < n; ++i) out[i] = s * blackbodyNormalised(lambdas[i], im.kelvin, p);
        break;
    }
    case SpectrumKind::Sigmoid:
        for (int i = 0; i < n; ++i) out[i] = s * evalSigmoidPolynomial(im.coeffs, lambdas[i]);
        break;
    case SpectrumKind::Illuminant:
        for (int i = 0; i < n; ++i) {
            bool o;
            const double d = im.table->eval(lambdas[i], o);
            outside += o;
            out[i] = s * im.illuminantScale * evalSigmoidPolynomial(im.coeffs, lambdas[i]) * d;
        }
        break;
    case SpectrumKind::Table:
        for (int i = 0; i < n; ++i) {
            bool o;
            out[i] = s * im.table->eval(lambdas[i], o);
            outside += o;
        }
        break;
    case SpectrumKind::Sellmeier:
        for (int i = 0; i < n; ++i) {
            outside += !(lambdas[i] >= kBk7Min && lambdas[i] <= kBk7Max);
            out[i] = s * sellmeierBk7(lambdas[i]);
        }
        break;
    }
    if (im.counted) im.count(static_cast<unsigned long long>(n), static_cast<unsigned long long>(outside));
    if (ceiling_ < std::numeric_limits<double>::infinity())
        for (int i = 0; i < n; ++i) out[i] = std::min(out[i], ceiling_);
    return out;
}

void Spectrum::countLookups(const SampledWavelengths& lambdas) const {
    if (!impl_ || !impl_->counted) return;
    unsigned long long outside = 0;
    for (int i = 0; i < lambdas.size(); ++i) {
        bool o;
        impl_->eval(lambdas[i], o);
        outside += o;
    }
    impl_->count(static_cast<unsigned long long>(lambdas.size()), outside);
}

bool Spectrum::isConstant() const {
    if (!impl_ || scale_ == 0) return true;
    switch (impl_->kind) {
    case SpectrumKind::Constant: return true;
    case SpectrumKind::Sigmoid: return impl_->coeffs.c0 == 0 && impl_->coeffs.c1 == 0;
    case SpectrumKind::Table:
        if (impl_->table->maxValue != impl_->table->minValue) return false;
        return !impl_->table->zeroOutside || impl_->table->maxValue == 0;
    default: return false;
    }
}

bool Spectrum::isBlack() const {
    if (!impl_ || scale_ == 0) return true;
    switch (impl_->kind) {
    case SpectrumKind::Constant: return impl_->value == 0;
    case SpectrumKind::Table: return impl_->table->maxValue == 0 && impl_->table->minValue == 0;
    case SpectrumKind::Illuminant: return impl_->illuminantScale == 0;
    default: return false;
    }
}

double Spectrum::maxValue() const {
    if (!impl_) return 0.0;
    const Impl& im = *impl_;
    double hi = 0, lo = 0;  // supremum and infimum of the unscaled spectrum
    switch (im.kind) {
    case SpectrumKind::Constant: hi = lo = im.value; break;
    case SpectrumKind::Blackbody: hi = 1.0; lo = 0.0; break;
    case SpectrumKind::Sigmoid: hi = sigmoidSup(im.coeffs); lo = 0.0; break;
    case SpectrumKind::Illuminant:
        hi = im.illuminantScale * sigmoidSup(im.coeffs) * im.table->maxValue;
        lo = 0.0;
        break;
    case SpectrumKind::Table: hi = im.table->maxValue; lo = im.table->minValue; break;
    case SpectrumKind::Sellmeier: hi = sellmeierBk7(kBk7Min); lo = sellmeierBk7(kBk7Max); break;
    }
    return std::min(scale_ >= 0 ? scale_ * hi : scale_ * lo, ceiling_);
}

double Spectrum::luminance(double shift) const {
    if (!impl_) return 0.0;
    double sum = 0;
    for (int l = int(kLambdaMin); l <= int(kLambdaMax); ++l) {
        bool outside;
        double v = impl_->eval(shift * l, outside);
        sum += (std::isfinite(ceiling_) ? std::min(v * scale_, ceiling_) / scale_ : v) * cie::yBar(l);
    }
    return scale_ * sum / cie::yIntegral();
}

SpectrumLookupStats Spectrum::stats() const {
    if (!impl_) return {};
    SpectrumLookupStats s = impl_->stats();
    if (!impl_->counted) s.lookups = s.outside = 0;
    return s;
}

void Spectrum::setName(std::string name) {
    if (!impl_) *this = constant(0.0);
    std::lock_guard<std::mutex> lock(impl_->nameMutex);
    impl_->name = std::move(name);
}

std::vector<SpectrumLookupStats> allSpectrumLookupStats() {
    std::vector<SpectrumLookupStats> out;
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const LookupCounters* c : r.byId) {
        if (!c) continue;
        SpectrumLookupStats s;
        c->sumLocked(r, s.lookups, s.outside);
        if (s.lookups == 0) continue;
        {
            std::lock_guard<std::mutex> nameLock(c->nameMutex);
            s.name = c->name;
        }
        out.push_back(std::move(s));
    }
    return out;
}

void resetSpectrumLookupStats() {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const LookupCounters* c : r.byId)
        if (c) c->resetLocked(r);
}

}  // namespace terrell
