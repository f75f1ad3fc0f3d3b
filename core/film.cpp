#include "core/film.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "util/error.h"

namespace terrell {

AovSet AovSet::parse(const std::string& list) {
    AovSet a;
    std::stringstream ss(list);
    std::string name;
    while (std::getline(ss, name, ',')) {
        if (name.empty()) continue;
        if (name == "alpha") a.alpha = true;
        else if (name == "depth") a.depth = true;
        else if (name == "normal") a.normal = true;
        else if (name == "object") a.object = true;
        else if (name == "doppler") a.doppler = true;
        else if (name == "time") a.time = true;
        else if (name == "stderr") a.stderror = true;
        else
            throw InputError("--aov: '" + name +
                             "': unknown AOV (known: alpha, depth, normal, object, doppler, time, stderr)");
    }
    return a;
}

std::string AovSet::names() const {
    std::string s;
    auto add = [&](bool on, const char* n) {
        if (on) s += (s.empty() ? "" : ",") + std::string(n);
    };
    add(alpha, "alpha");
    add(depth, "depth");
    add(normal, "normal");
    add(object, "object");
    add(doppler, "doppler");
    add(time, "time");
    add(stderror, "stderr");
    return s;
}

SpectralBins SpectralBins::parse(const std::string& option, const std::string& value) {
    SpectralBins b;
    char extra;
    auto bad = [&](const std::string& why) {
        return InputError(option + ": '" + value + "': " + why);
    };
    if (std::sscanf(value.c_str(), "%lf:%lf:%lf%c", &b.start, &b.end, &b.step, &extra) != 3)
        throw bad("expected START:END:STEP in nm, e.g. 400:700:10");
    if (!(b.start >= kLambdaMin && b.end <= kLambdaMax && b.start <= b.end))
        throw bad("START and END must lie in the sampled range 360..830 nm, START <= END");
    if (!(b.step > 0)) throw bad("STEP must be > 0");
    if (b.count() > 2048) throw bad("more than 2048 bins");
    return b;
}

int SpectralBins::count() const {
    if (!(step > 0)) return 0;
    return int(std::floor((end - start) / step + 1e-9)) + 1;
}

double SpectralBins::lo(int k) const { return std::max(kLambdaMin, centre(k) - 0.5 * step); }
double SpectralBins::hi(int k) const { return std::min(kLambdaMax, centre(k) + 0.5 * step); }

int SpectralBins::binOf(double lambda) const {
    int n = count();
    if (n == 0) return -1;
    int k = int(std::floor((lambda - start) / step + 0.5));
    if (k < 0 || k >= n || lambda < lo(k) || lambda >= hi(k)) return -1;
    return k;
}

std::string SpectralBins::text() const {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%g:%g:%g", start, end, step);
    return buf;
}

PixelBounds PixelBounds::parse(const std::string& option, const std::string& value) {
    PixelBounds b;
    char extra;
    if (std::sscanf(value.c_str(), "%d,%d,%d,%d%c", &b.x0, &b.y0, &b.x1, &b.y1, &extra) != 4 || b.x0 < 0 ||
        b.y0 < 0 || b.empty())
        throw InputError(option + ": '" + value +
                         "': expected X0,Y0,X1,Y1, pixels [X0, X1) x [Y0, Y1) with 0 <= X0 < X1, 0 <= Y0 < Y1");
    return b;
}

std::string PixelBounds::text() const {
    return std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) + "," + std::to_string(y1);
}

Film::Film(int imageWidth, int imageHeight, AovSet aovs, SpectralBins bins, PixelBounds bounds)
    : imageWidth_(imageWidth),
      imageHeight_(imageHeight),
      bounds_(bounds.empty() ? PixelBounds{0, 0, imageWidth, imageHeight} : bounds),
      width_(bounds_.width()),
      height_(bounds_.height()),
      aovs_(aovs),
      bins_(bins),
      pixels_(size_t(width_) * height_),
      spectral_(size_t(width_) * height_ * size_t(bins.count()) * kReplicates, 0.0) {}

unsigned Film::maxSamples() const {
    unsigned m = 0;
    for (const Pixel& p : pixels_) m = std::max(m, p.samples);
    return m;
}

unsigned Film::minSamples() const {
    unsigned m = pixels_.empty() ? 0 : pixels_[0].samples;
    for (const Pixel& p : pixels_) m = std::min(m, p.samples);
    return m;
}

std::vector<float> Film::sampleCounts() const {
    return channel([](const Pixel& p) { return double(p.samples); });
}
std::vector<float> Film::hitCounts() const {
    return channel([](const Pixel& p) { return double(p.hits); });
}

void Film::restore(const State& st) {
    const size_t n = pixels_.size();
    const int nb = bins_.count();
    auto at = [](const std::vector<float>& v, size_t i) { return v.empty() ? 0.0 : double(v[i]); };
    for (size_t i = 0; i < n; ++i) {
        Pixel& p = pixels_[i];
        p.samples = unsigned(std::lround(st.samples[i]));
        p.hits = unsigned(std::lround(st.hits[i]));
        p.X = double(st.xyz[3 * i]) * p.samples;
        p.Y = double(st.xyz[3 * i + 1]) * p.samples;
        p.Z = double(st.xyz[3 * i + 2]) * p.samples;
        p.depth = at(st.depth, i) * p.hits;
        p.doppler = at(st.doppler, i) * p.hits;
        p.time = at(st.time, i) * p.hits;
        p.normal = Vec3(at(st.normalX, i), at(st.normalY, i), at(st.normalZ, i)) * double(p.hits);
        p.object = st.object.empty() ? -1 : int(std::lround(st.object[i]));
        // A pixel holds the samples [first, first + n): its replicates' counts follow.
        for (int r = 0; r < kReplicates; ++r) {
            const unsigned nr = replicateCount(r, st.firstSample, int(p.samples));
            p.replicateSamples[r] = nr;
            for (int c = 0; c < 3; ++c) p.replicate[r][c] = double(st.replicateXyz[r][3 * i + c]) * nr;
            for (int k = 0; k < nb; ++k)
                spectral_[(i * nb + k) * kReplicates + r] =
                    double(st.replicateSpectral[r][k][i]) * nr * (bins_.hi(k) - bins_.lo(k));
        }
    }
}

void Film::accumulate(const Film& later) {
    const PixelBounds& b = later.bounds_;
    const int nb = bins_.count();
    for (int y = 0; y < later.height_; ++y)
        for (int x = 0; x < later.width_; ++x) {
            const size_t j = size_t(y) * later.width_ + x;
            const size_t i = size_t(b.y0 - bounds_.y0 + y) * width_ + (b.x0 - bounds_.x0 + x);
            Pixel& p = pixels_[i];
            const Pixel& q = later.pixels_[j];
            if (p.hits == 0) p.object = q.object;  // the first hit's node, as addSample keeps it
            p.X += q.X;
            p.Y += q.Y;
            p.Z += q.Z;
            p.samples += q.samples;
            p.hits += q.hits;
            p.depth += q.depth;
            p.doppler += q.doppler;
            p.time += q.time;
            p.normal += q.normal;
            for (int r = 0; r < kReplicates; ++r) {
                for (int c = 0; c < 3; ++c) p.replicate[r][c] += q.replicate[r][c];
                p.replicateSamples[r] += q.replicateSamples[r];
            }
            for (int k = 0; k < nb * kReplicates; ++k)
                spectral_[i * nb * kReplicates + k] += later.spectral_[j * nb * kReplicates + k];
        }
}

void Film::addSpectrum(int x, int y, int sampleIndex, const SampledSpectrum& L, const SampledWavelengths& lambda) {
    const int n = bins_.count();
    if (n == 0) return;
    double* sums = &spectral_[(size_t(y) * width_ + x) * size_t(n) * kReplicates + size_t(replicateOf(sampleIndex))];
    for (int i = 0; i < lambda.size(); ++i) {
        if (lambda.pdf(i) <= 0) continue;
        int k = bins_.binOf(lambda[i]);
        if (k >= 0) sums[size_t(k) * kReplicates] += L[i] / (lambda.pdf(i) * lambda.size());
    }
}

double Film::spectralSum(size_t pixel, int bin) const {
    const double* sums = &spectral_[(pixel * bins_.count() + size_t(bin)) * kReplicates];
    double sum = 0;
    for (int r = 0; r < kReplicates; ++r) sum += sums[r];
    return sum;
}

std::vector<float> Film::spectral(int bin) const {
    const double width = bins_.hi(bin) - bins_.lo(bin);
    std::vector<float> out(pixels_.size());
    for (size_t i = 0; i < pixels_.size(); ++i) {
        unsigned samples = pixels_[i].samples;
        out[i] = samples ? float(spectralSum(i, bin) / (samples * width)) : 0.0f;
    }
    return out;
}

namespace {

// The estimated covariance of the mean of replicates with `counts` samples and `sums` (of dim
// components each), docs/physics.md 12; returns R', the replicates that hold samples.
template <int dim>
int meanCovariance(const double (*sums)[dim], const unsigned* counts, double* mean, double (*cov)[dim]) {
    int used = 0;
    double n = 0;
    for (int c = 0; c < dim; ++c) mean[c] = 0;
    for (int r = 0; r < kReplicates; ++r) {
        if (counts[r] == 0) continue;
        ++used;
        n += counts[r];
        for (int c = 0; c < dim; ++c) mean[c] += sums[r][c];
    }
    for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b) cov[a][b] = 0;
    if (used == 0) return 0;
    for (int c = 0; c < dim; ++c) mean[c] /= n;
    if (used < 2) return used;
    for (int r = 0; r < kReplicates; ++r) {
        if (counts[r] == 0) continue;
        const double w = (counts[r] / n) * (counts[r] / n);
        double d[dim];
        for (int c = 0; c < dim; ++c) d[c] = sums[r][c] / counts[r] - mean[c];
        for (int a = 0; a < dim; ++a)
            for (int b = 0; b < dim; ++b) cov[a][b] += w * d[a] * d[b];
    }
    // E[Σ (n_r/n)² (m_r − m)²] = σ² (n² − Σ n_r²) / n³ for Var(m_r) = σ²/n_r: the factor makes
    // the estimate unbiased for σ²/n (R'/(R' − 1) for equal counts).
    double squares = 0;
    for (int r = 0; r < kReplicates; ++r) squares += double(counts[r]) * counts[r];
    const double scale = n * n / (n * n - squares);
    for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b) cov[a][b] *= scale;
    return used;
}

}  // namespace

Film::PixelError Film::error(int x, int y) const {
    const Pixel& p = pixels_[size_t(y) * width_ + x];
    double mean[3], cov[3][3];
    PixelError e;
    e.replicates = meanCovariance<3>(p.replicate, p.replicateSamples, mean, cov);
    e.mean = XYZ{mean[0], mean[1], mean[2]};
    const double packed[6] = {cov[0][0], cov[1][1], cov[2][2], cov[0][1], cov[0][2], cov[1][2]};
    std::copy(packed, packed + 6, e.covariance);
    for (int r = 0; r < kReplicates; ++r) {
        const unsigned n = p.replicateSamples[r];
        e.replicateSamples[r] = n;
        if (n) e.replicateMean[r] = XYZ{p.replicate[r][0] / n, p.replicate[r][1] / n, p.replicate[r][2] / n};
    }
    return e;
}

std::vector<float> Film::standardError(int axis) const {
    std::vector<float> out(pixels_.size());
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const PixelError e = error(x, y);
            out[size_t(y) * width_ + x] = e.replicates < 2 ? std::numeric_limits<float>::quiet_NaN()
                                                           : float(std::sqrt(e.covariance[axis]));
        }
    return out;
}

double Film::spectralStandardError(size_t pixel, int bin) const {
    double sums[kReplicates][1];
    const double* s = &spectral_[(pixel * bins_.count() + size_t(bin)) * kReplicates];
    for (int r = 0; r < kReplicates; ++r) sums[r][0] = s[r];
    double mean[1], var[1][1];
    if (meanCovariance<1>(sums, pixels_[pixel].replicateSamples, mean, var) < 2)
        return std::numeric_limits<double>::quiet_NaN();
    return std::sqrt(var[0][0]) / (bins_.hi(bin) - bins_.lo(bin));
}

std::vector<float> Film::spectralStandardError(int bin) const {
    std::vector<float> out(pixels_.size());
    for (size_t i = 0; i < pixels_.size(); ++i) out[i] = float(spectralStandardError(i, bin));
    return out;
}

std::vector<float> Film::replicateXyz(int r) const {
    std::vector<float> out(pixels_.size() * 3);
    for (size_t i = 0; i < pixels_.size(); ++i) {
        const Pixel& p = pixels_[i];
        const double w = p.replicateSamples[r] ? 1.0 / p.replicateSamples[r] : 0.0;
        for (int c = 0; c < 3; ++c) out[3 * i + c] = float(p.replicate[r][c] * w);
    }
    return out;
}

std::vector<float> Film::replicateSpectral(int r, int bin) const {
    const double width = bins_.hi(bin) - bins_.lo(bin);
    std::vector<float> out(pixels_.size());
    for (size_t i = 0; i < pixels_.size(); ++i) {
        const unsigned n = pixels_[i].replicateSamples[r];
        out[i] = n ? float(spectral_[(i * bins_.count() + size_t(bin)) * kReplicates + size_t(r)] / (n * width)) : 0.0f;
    }
    return out;
}

void Film::addSample(int x, int y, int sampleIndex, const XYZ& xyz, const FirstHit& first) {
    Pixel& p = pixels_[size_t(y) * width_ + x];
    p.X += xyz.x;
    p.Y += xyz.y;
    p.Z += xyz.z;
    const int r = replicateOf(sampleIndex);
    p.replicate[r][0] += xyz.x;
    p.replicate[r][1] += xyz.y;
    p.replicate[r][2] += xyz.z;
    ++p.replicateSamples[r];
    if (first.hit) {
        if (p.hits == 0) p.object = first.object;  // the first sample's node: deterministic
        ++p.hits;
        p.depth += first.depth;
        p.doppler += first.doppler;
        p.time += first.time;
        p.normal += first.normal;
    }
    ++p.samples;
}

template <class F>
std::vector<float> Film::channel(F f) const {
    std::vector<float> out(pixels_.size());
    for (size_t i = 0; i < pixels_.size(); ++i) out[i] = float(f(pixels_[i]));
    return out;
}

std::vector<float> Film::xyz() const {
    std::vector<float> out(pixels_.size() * 3);
    for (size_t i = 0; i < pixels_.size(); ++i) {
        const Pixel& p = pixels_[i];
        double w = p.samples ? 1.0 / p.samples : 0.0;
        out[3 * i] = float(p.X * w);
        out[3 * i + 1] = float(p.Y * w);
        out[3 * i + 2] = float(p.Z * w);
    }
    return out;
}

std::vector<float> Film::alpha() const {
    return channel([](const Pixel& p) { return p.samples ? double(p.hits) / p.samples : 0.0; });
}
// Averages over the samples that hit something; 0 where nothing was hit (no Inf written).
std::vector<float> Film::depth() const {
    return channel([](const Pixel& p) { return p.hits ? p.depth / p.hits : 0.0; });
}
std::vector<float> Film::doppler() const {
    return channel([](const Pixel& p) { return p.hits ? p.doppler / p.hits : 0.0; });
}
std::vector<float> Film::time() const {
    return channel([](const Pixel& p) { return p.hits ? p.time / p.hits : 0.0; });
}
// The mean of the hits' unit normals, as pbrt-v4's and Mitsuba 3's normal AOVs: shorter than 1
// where a pixel straddles an edge, and exactly mergeable across sample ranges.
std::vector<float> Film::normal(int axis) const {
    return channel([axis](const Pixel& p) { return p.hits ? p.normal[axis] / p.hits : 0.0; });
}
std::vector<float> Film::object() const {
    return channel([](const Pixel& p) { return double(p.object); });
}

}  // namespace terrell
