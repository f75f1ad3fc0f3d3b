#include "io/film_state.h"

#include <cstdio>
#include <type_traits>

#include "io/spectral_channels.h"
#include "util/error.h"

namespace terrell {

namespace {

const std::vector<float>* findChannel(const ExrImage& image, const std::string& name) {
    const ExrChannel* c = image.channel(name);
    return c ? &c->pixels : nullptr;
}

template <class Map>
std::string mapMismatch(const Map& a, const Map& b, const std::string& an, const std::string& bn) {
    auto show = [](const auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>) return v;
        else return std::to_string(v);
    };
    for (const auto& [key, value] : a) {
        if (isPerPartAttribute(key)) continue;
        auto it = b.find(key);
        if (it == b.end()) return key + ": '" + show(value) + "' in " + an + ", absent in " + bn;
        if (!(it->second == value))
            return key + ": '" + show(value) + "' in " + an + ", '" + show(it->second) + "' in " + bn;
    }
    for (const auto& [key, value] : b)
        if (!isPerPartAttribute(key) && !a.count(key))
            return key + ": absent in " + an + ", '" + show(value) + "' in " + bn;
    return "";
}

}  // namespace

void addFilmState(const Film& film, ExrImage& image) {
    const std::vector<float> xyz = film.xyz();
    const size_t n = size_t(film.width()) * film.height();
    for (int c = 0; c < 3; ++c) {
        ExrChannel ch{kStateChannels[c], std::vector<float>(n)};
        for (size_t i = 0; i < n; ++i) ch.pixels[i] = xyz[3 * i + c];
        image.channels.push_back(std::move(ch));
    }
    image.channels.push_back({kStateChannels[3], film.sampleCounts()});
    image.channels.push_back({kStateChannels[4], film.hitCounts()});
    for (int r = 0; r < kReplicates; ++r) {
        const std::vector<float> rep = film.replicateXyz(r);
        for (int c = 0; c < 3; ++c) {
            ExrChannel ch{replicateChannelName(r, "XYZ"[c]), std::vector<float>(n)};
            for (size_t i = 0; i < n; ++i) ch.pixels[i] = rep[3 * i + c];
            image.channels.push_back(std::move(ch));
        }
        for (int k = 0; k < film.bins().count(); ++k)
            image.channels.push_back({replicateSpectralChannelName(r, film.bins().centre(k)), film.replicateSpectral(r, k)});
    }
}

std::string replicateChannelName(int replicate, char axis) {
    return "terrell.r" + std::to_string(replicate) + "." + std::string(1, axis);
}

std::string replicateSpectralChannelName(int replicate, double lambda) {
    return "terrell.r" + std::to_string(replicate) + "." + spectralChannelName(lambda);
}

bool hasFilmState(const ExrImage& image) {
    for (const char* name : kStateChannels)
        if (!findChannel(image, name)) return false;
    return true;
}

Film filmFromExr(const ExrImage& image, const std::string& path) {
    auto need = [&](const std::string& name, const std::string& why) -> const std::vector<float>& {
        const std::vector<float>* c = findChannel(image, name);
        if (!c) throw InputError(path + ": no channel '" + name + "' (" + why + ")");
        return *c;
    };
    for (const char* name : kStateChannels)
        need(name, "only parts and renders cut short carry their film state; this one is complete or not terrell's");
    auto meta = [&](const char* key) {
        auto it = image.strings.find(key);
        return it == image.strings.end() ? std::string() : it->second;
    };
    const AovSet aovs = AovSet::parse(meta("terrell:aovs"));
    const std::string spectral = meta("terrell:spectral");
    const SpectralBins bins = spectral.empty() ? SpectralBins{} : SpectralBins::parse("terrell:spectral", spectral);
    const int imageWidth = image.displayWidth > 0 ? image.displayWidth : image.width;
    const int imageHeight = image.displayWidth > 0 ? image.displayHeight : image.height;
    Film film(imageWidth, imageHeight, aovs, bins,
              PixelBounds{image.x0, image.y0, image.x0 + image.width, image.y0 + image.height});

    Film::State st;
    const size_t n = size_t(image.width) * image.height;
    st.xyz.resize(3 * n);
    for (int c = 0; c < 3; ++c) {
        const std::vector<float>& v = need(kStateChannels[c], "film state");
        for (size_t i = 0; i < n; ++i) st.xyz[3 * i + c] = v[i];
    }
    st.samples = need(kStateChannels[3], "film state");
    st.hits = need(kStateChannels[4], "film state");
    const std::string aovWhy = "terrell:aovs says the part has it";
    if (aovs.depth) st.depth = need("Z", aovWhy);
    if (aovs.normal) {
        st.normalX = need("normal.X", aovWhy);
        st.normalY = need("normal.Y", aovWhy);
        st.normalZ = need("normal.Z", aovWhy);
    }
    if (aovs.object) st.object = need("object.id", aovWhy);
    if (aovs.doppler) st.doppler = need("doppler.D", aovWhy);
    if (aovs.time) st.time = need("time.T", aovWhy);
    // Each pixel holds samples [A, A + n) of the part's range A:B, which places them in their
    // replicates (core/replicates.h).
    const std::string range = meta("terrell:samples");
    int rangeEnd = 0;
    char extra;
    if (range.empty() || std::sscanf(range.c_str(), "%d:%d%c", &st.firstSample, &rangeEnd, &extra) != 2 ||
        st.firstSample < 0)
        throw InputError(path + ": terrell:samples: '" + range + "': expected the part's sample range A:B");
    st.replicateXyz.resize(kReplicates);
    st.replicateSpectral.resize(kReplicates);
    for (int r = 0; r < kReplicates; ++r) {
        st.replicateXyz[r].resize(3 * n);
        for (int c = 0; c < 3; ++c) {
            const std::vector<float>& v = need(replicateChannelName(r, "XYZ"[c]), "film state");
            for (size_t i = 0; i < n; ++i) st.replicateXyz[r][3 * i + c] = v[i];
        }
        for (int k = 0; k < bins.count(); ++k)
            st.replicateSpectral[r].push_back(need(replicateSpectralChannelName(r, bins.centre(k)), "film state"));
    }
    film.restore(st);
    return film;
}

bool isPerPartAttribute(const std::string& key) {
    static const char* const perPart[] = {
        "terrell:samples",          "terrell:crop",           "terrell:spp",
        "terrell:renderSeconds",    "terrell:nonFiniteSamples", "terrell:interrupted",
        "terrell:timeLimited",      "terrell:lostPixelShare", "terrell:smearedPixelShare",
        "terrell:previewExposure",  "terrell:previewExposureAuto", "terrell:previewView",
        "terrell:scene",            "terrell:parts",          "terrell:estimatedDeltaE",
        "terrell:estimatedRelativeRmsY", "terrell:estimatedPixelShare"};
    for (const char* k : perPart)
        if (key == k) return true;
    return key.rfind("terrell:outsideData:", 0) == 0;
}

std::string partMismatch(const ExrImage& a, const ExrImage& b, const std::string& an, const std::string& bn) {
    const int aw = a.displayWidth > 0 ? a.displayWidth : a.width, ah = a.displayWidth > 0 ? a.displayHeight : a.height;
    const int bw = b.displayWidth > 0 ? b.displayWidth : b.width, bh = b.displayWidth > 0 ? b.displayHeight : b.height;
    if (aw != bw || ah != bh)
        return "image size: " + std::to_string(aw) + " x " + std::to_string(ah) + " in " + an + ", " +
               std::to_string(bw) + " x " + std::to_string(bh) + " in " + bn;
    if (a.halfFloat != b.halfFloat)
        return std::string("half-float RGB: ") + (a.halfFloat ? "yes" : "no") + " in " + an + ", " +
               (b.halfFloat ? "yes" : "no") + " in " + bn;
    std::string m = mapMismatch(a.strings, b.strings, an, bn);
    if (m.empty()) m = mapMismatch(a.ints, b.ints, an, bn);
    if (m.empty()) m = mapMismatch(a.doubles, b.doubles, an, bn);
    return m;
}

}  // namespace terrell
