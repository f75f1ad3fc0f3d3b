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
#include "spectral/rgb_sampled.h"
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

    // The float form for sample() (physics.md, "Precision"): segment i as (v_i, v_{i+1} − v_i),
    // so that a lookup is one pair of loads per wavelength; the position on a uniform grid
    // (λ − first)/step, the segment and its fraction for four wavelengths at once. Non-uniform
    // tables search each wavelength in double.
    std::vector<float> segments;  // 2 (n − 1) floats
    float firstF = 0, lastF = 0, stepF = 1, frontValue = 0, backValue = 0;
    float lastNode = 0, lastSegment = 0;

    void prepareFloat() {
        const std::size_t n = nm.size();
        segments.clear();
        for (std::size_t i = 0; i + 1 < n; ++i) {
            segments.push_back(float(v[i]));
            segments.push_back(float(v[i + 1] - v[i]));
        }
        firstF = float(nm.front());
        lastF = float(nm.back());
        stepF = n >= 2 ? float((nm.back() - nm.front()) / double(n - 1)) : 1.0f;
        frontValue = float(v.front());
        backValue = float(v.back());
        lastNode = float(n - 1);
        lastSegment = n >= 2 ? float(n - 2) : 0.0f;
    }

    // The mask of the wavelengths inside the data (NaN is outside), as eval's `outside` negated.
    Float4 inside4(Float4 lambda) const {
        return (lambda >= Float4::broadcast(firstF)) & (lambda <= Float4::broadcast(lastF));
    }
    // Values at the four wavelengths of `lambda`; outside the data the edge's (or 0 for
    // emission), as eval's.
    Float4 eval4(Float4 lambda) const {
        const Float4 inside = inside4(lambda);
        Float4 value;
        if (nm.size() == 1) {
            value = Float4::broadcast(frontValue);
        } else if (uniform) {
            const Float4 x =
                min(max((lambda - Float4::broadcast(firstF)) / Float4::broadcast(stepF),
                        Float4::zero()),
                    Float4::broadcast(lastNode));  // NaN: 0
            const Float4 i =
                min(simd::toFloat(simd::truncateToInt(x)), Float4::broadcast(lastSegment));
            alignas(16) std::int32_t k[4];
            simd::store(simd::truncateToInt(i), k);
            const float* s = segments.data();
            const Float4 a = Float4::set(s[2 * k[0]], s[2 * k[1]], s[2 * k[2]], s[2 * k[3]]);
            const Float4 d =
                Float4::set(s[2 * k[0] + 1], s[2 * k[1] + 1], s[2 * k[2] + 1], s[2 * k[3] + 1]);
            value = a + (x - i) * d;
        } else {
            alignas(16) float l[4], r[4];
            lambda.store(l);
            for (int j = 0; j < 4; ++j) {
                bool o;
                r[j] = float(eval(double(l[j]), o));
            }
            value = Float4::load(r);
        }
        if (zeroOutside) return value & inside;
        const Float4 edge = select(lambda < Float4::broadcast(firstF),
                                   Float4::broadcast(frontValue), Float4::broadcast(backValue));
        return select(inside, value, edge);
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
    t->prepareFloat();
    return t;
}

// ---- blackbody -----------------------------------------------------------------------------

constexpr double kSecondRadiation = 1.438776877503933e7;  // c₂ = h c / k_B (SI 2019 exact), nm·K
constexpr double kWien = 2.8977719e6;               // b, nm·K: λ_peak = b / T
constexpr double kXPeak = kSecondRadiation / kWien;  // c₂ / (λ_peak T) ≈ 4.965114

struct PeakConstants {
    double expm1 = std::expm1(kXPeak), logExpm1 = std::log(std::expm1(kXPeak));
    float bbConstant = float(std::expm1(kXPeak) / std::pow(kXPeak, 5));  // K of the float form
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

// The float form for sample(), four wavelengths at once: with x = c₂/(λT) and λ_peak/λ = x/x_p,
// K x⁵/(e^x − 1), K = (e^{x_p} − 1)/x_p⁵. x = x_h + x_l comes from a division in double
// (c2OverT = c₂/T): in e^x its rounding would be multiplied by x (8e-7 relative at x = 15), so
// e^x − 1 is E(x_h) + (E(x_h) + 1) x_l and x⁵ is x_h⁴ (x_h + 5 x_l): within 4e-7 of the double
// form wherever the value is a normal float (tests/test_spectral_float.cpp). e^x overflows
// float beyond x = 88, so there the value is K x⁵/(e^{88} − 1) · e^{88 − x_h} (1 − x_l), as
// exact down to float's smallest normal, 1.2e-38, near x = 107 (subnormal beyond, 0 past
// x ≈ 125).
// 0 for λ <= 0, NaN and x = 0 (λ T infinite), as the double form.
inline Float4 blackbodyNormalised4(Float4 lambda, double c2OverT, float k) {
    Float4 xh, xl;
    simd::divideInDouble(c2OverT, lambda, &xh, &xl);
    const Float4 valid = (lambda > Float4::zero()) & (xh > Float4::zero());
    const Float4 limit = Float4::broadcast(88.0f), one = Float4::broadcast(1.0f);
    const Float4 xt = min(xh, Float4::broadcast(200.0f));  // beyond, x⁵ e^{−x} is 0 in float
    const Float4 xc = min(xt, limit);
    const Float4 lo = xl & (xh <= Float4::broadcast(200.0f));  // xl is NaN where x_h is infinite
    const Float4 inRange = xh <= limit;
    const Float4 e = simd::expm1(xc);
    const Float4 em1 = e + (e + one) * (lo & inRange);
    const Float4 x2 = xt * xt;
    const Float4 v = Float4::broadcast(k) * (x2 * x2) * (xt + Float4::broadcast(5.0f) * lo) / em1;
    return (v * simd::exp(xc - xt) * (one - andNot(inRange, lo))) & valid;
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

inline Float4 sellmeierBk7(Float4 lambdaNm) {
    const Float4 l =
        min(max(lambdaNm, Float4::broadcast(float(kBk7Min))), Float4::broadcast(float(kBk7Max))) *
        Float4::broadcast(1e-3f);  // μm; NaN: 300 nm
    const Float4 l2 = l * l;
    auto term = [&](float b, float c) {
        return Float4::broadcast(b) * l2 / (l2 - Float4::broadcast(c));
    };
    return sqrt(Float4::broadcast(1.0f) + term(1.03961212f, 0.00600069867f) +
                term(0.231792344f, 0.0200179144f) + term(1.01046945f, 103.560653f));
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
const D65Normalised& d65Normalised();
}  // namespace

namespace detail {
Float4 d65UnitLuminance4(Float4 lambda) { return d65Normalised().table->eval4(lambda); }
}  // namespace detail

namespace {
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
    // The float forms sample() evaluates (physics.md, "Precision"), set with the above.
    SigmoidFloat coeffsF;  // Sigmoid, Illuminant: centred(coeffs)
    double c2OverT = 0;    // Blackbody: c₂ / T
    void setCoefficients(const SigmoidCoefficients& c) {
        coeffs = c;
        coeffsF = centred(c);
    }
    std::shared_ptr<const TableData> table;  // Table; Illuminant: D65 normalised to Y = 1

    // How many of the wavelengths are outside the data (counted kinds; 0 for the others), in
    // float, four at a time, as eval would report them.
    unsigned outsideCount(const SampledWavelengths& l) const {
        static constexpr unsigned char kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
        const int n = l.size();
        unsigned outside = 0;
        auto add = [&](Float4 inside, int b) {
            outside += kBits[signMask(andNot(inside, simd::lanesBelow(n, b)))];
        };
        switch (kind) {
        case SpectrumKind::Illuminant:
        case SpectrumKind::Table:
            detail::forUsedBlocks(n, [&](int b) { add(table->inside4(l.lambdaBlock(b)), b); });
            break;
        case SpectrumKind::Sellmeier:
            detail::forUsedBlocks(n, [&](int b) {
                const Float4 x = l.lambdaBlock(b);
                add((x >= Float4::broadcast(float(kBk7Min))) &
                        (x <= Float4::broadcast(float(kBk7Max))),
                    b);
            });
            break;
        default: break;
        }
        return outside;
    }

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
    impl->c2OverT = kSecondRadiation / kelvin;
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
    impl->setCoefficients(rgbToSigmoid(r, g, b));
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
    impl->setCoefficients(rgbToSigmoid(r / (2 * m), g / (2 * m), b / (2 * m)));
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
    return fromCsv(in, path, role, std::move(name));
}

Spectrum Spectrum::fromCsv(std::istream& in, const std::string& path, SpectrumRole role,
                           std::string name) {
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

// In float, four wavelengths at a time (physics.md, "Precision: where float and where double"):
// one switch on the kind, then one Float4 kernel per block of wavelengths; scale and ceiling
// converted to float once (min(ceiling, v) keeps a NaN v, as std::min(v, ceiling) did). Lookups
// are counted as operator() counts them, one per wavelength. Every case returns its blocks as
// built: no copy of the result.
SampledSpectrum Spectrum::sample(const SampledWavelengths& lambdas) const {
    const int n = lambdas.size();
    if (!impl_) return SampledSpectrum(n, 0.0);
    const Impl& im = *impl_;
    if (im.counted) im.count(static_cast<unsigned long long>(n), im.outsideCount(lambdas));
    const Float4 ceiling = Float4::broadcast(float(ceiling_));  // +inf: none
    auto blocks = [&](auto kernel) {
        return SampledSpectrum::generateBlocks(
            n, [&](int b) { return min(ceiling, kernel(lambdas.lambdaBlock(b))); });
    };
    switch (im.kind) {
    case SpectrumKind::Constant: {
        const Float4 v = Float4::broadcast(float(im.value * scale_));
        return blocks([&](Float4) { return v; });
    }
    case SpectrumKind::Blackbody: {
        const Float4 s = Float4::broadcast(float(scale_));
        const double c2OverT = im.c2OverT;
        const float k = peak().bbConstant;
        return blocks([&](Float4 l) { return s * blackbodyNormalised4(l, c2OverT, k); });
    }
    case SpectrumKind::Sigmoid: {
        const Float4 s = Float4::broadcast(float(scale_));
        return blocks([&](Float4 l) { return s * evalSigmoidPolynomial(im.coeffsF, l); });
    }
    case SpectrumKind::Illuminant: {
        const Float4 s = Float4::broadcast(float(scale_ * im.illuminantScale));
        const TableData& t = *im.table;
        return blocks(
            [&](Float4 l) { return s * evalSigmoidPolynomial(im.coeffsF, l) * t.eval4(l); });
    }
    case SpectrumKind::Table: {
        const Float4 s = Float4::broadcast(float(scale_));
        const TableData& t = *im.table;
        return blocks([&](Float4 l) { return s * t.eval4(l); });
    }
    case SpectrumKind::Sellmeier: {
        const Float4 s = Float4::broadcast(float(scale_));
        return blocks([&](Float4 l) { return s * sellmeierBk7(l); });
    }
    }
    return SampledSpectrum(n, 0.0);
}

void Spectrum::countLookups(const SampledWavelengths& lambdas) const {
    if (!impl_ || !impl_->counted) return;
    impl_->count(static_cast<unsigned long long>(lambdas.size()), impl_->outsideCount(lambdas));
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
