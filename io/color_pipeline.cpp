// ColorPipeline: XYZ (CIE-XYZ-D65) -> output colour spaces and the preview display, and back
// from a colour space to XYZ for comparing images, through OpenColorIO 2.1 (physics.md 8). One
// CPU processor per pair of spaces, built on first use and cached; CPU processors are
// immutable, so applying one from several threads is safe.
#include "io/color_pipeline.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include "io/one_line.h"
#include "util/data_path.h"
#include "util/error.h"

namespace OCIO = OCIO_NAMESPACE;

namespace terrell {

namespace {

// The renderer's hand-over space, by name, else by the roles that mean the same thing.
constexpr const char* kXyzSpace = "CIE-XYZ-D65";

std::string resolveConfigPath(const std::string& explicitPath) {
    if (!explicitPath.empty()) return explicitPath;
    const char* env = std::getenv("OCIO");
    if (env && *env) return env;
    return dataPath("ocio/config.ocio");
}

}  // namespace

struct ColorPipeline::Impl {
    std::string path;
    OCIO::ConstConfigRcPtr config;
    std::string xyzName;  // colour space the renderer's XYZ is tagged with in this config
    std::string display, view;

    mutable std::mutex mutex;
    mutable std::map<std::pair<std::string, std::string>, OCIO::ConstCPUProcessorRcPtr> processors;
    mutable std::map<std::string, OCIO::ConstCPUProcessorRcPtr> toDisplay;  // per view

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(path + ": " + oneLine(what));
    }

    // Throws InputError listing the known names when `name` is not in the config.
    void require(const std::string& name) const;

    // Between two colour spaces of the config (one of them the XYZ space), cached per pair.
    OCIO::ConstCPUProcessorRcPtr processor(const std::string& src, const std::string& dst) const {
        std::lock_guard<std::mutex> lock(mutex);
        const std::pair<std::string, std::string> key(src, dst);
        auto it = processors.find(key);
        if (it != processors.end()) return it->second;
        require(src);
        require(dst);
        OCIO::ConstCPUProcessorRcPtr cpu;
        try {
            cpu = config->getProcessor(src.c_str(), dst.c_str())->getDefaultCPUProcessor();
        } catch (const OCIO::Exception& e) {
            fail("OCIO cannot convert " + src + " to " + dst + ": " + e.what());
        }
        processors.emplace(key, cpu);
        return cpu;
    }

    OCIO::ConstCPUProcessorRcPtr processorToDisplay(const std::string& v) const {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = toDisplay.find(v);
        if (it != toDisplay.end()) return it->second;
        OCIO::ConstCPUProcessorRcPtr cpu;
        try {
            cpu = config
                      ->getProcessor(xyzName.c_str(), display.c_str(), v.c_str(),
                                     OCIO::TRANSFORM_DIR_FORWARD)
                      ->getDefaultCPUProcessor();
        } catch (const OCIO::Exception& e) {
            fail("OCIO cannot convert " + xyzName + " to display '" + display + "' view '" + v +
                 "': " + e.what());
        }
        toDisplay.emplace(v, cpu);
        return cpu;
    }

    static void apply(const OCIO::ConstCPUProcessorRcPtr& cpu, float* rgb, size_t pixelCount) {
        if (pixelCount == 0 || cpu->isNoOp()) return;
        // The buffer as rows of up to 2^20 pixels, so every width fits a `long`.
        constexpr size_t kChunk = size_t(1) << 20;
        for (size_t start = 0; start < pixelCount; start += kChunk) {
            const size_t n = std::min(kChunk, pixelCount - start);
            OCIO::PackedImageDesc desc(rgb + 3 * start, static_cast<long>(n), 1L, 3L);
            cpu->apply(desc);
        }
    }
};

ColorPipeline::ColorPipeline(const std::string& configPath) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = resolveConfigPath(configPath);
    try {
        m.config = OCIO::Config::CreateFromFile(m.path.c_str());
        m.config->validate();
    } catch (const OCIO::Exception& e) {
        m.fail(std::string("cannot load OpenColorIO config: ") + e.what());
    }

    for (const char* candidate : {kXyzSpace, OCIO::ROLE_INTERCHANGE_DISPLAY, "XYZ"}) {
        if (OCIO::ConstColorSpaceRcPtr cs = m.config->getColorSpace(candidate)) {
            m.xyzName = cs->getName();
            break;
        }
    }
    if (m.xyzName.empty())
        m.fail(std::string("OpenColorIO config has no colour space '") + kXyzSpace +
               "' (nor a '" + OCIO::ROLE_INTERCHANGE_DISPLAY + "' role) for the renderer's XYZ");

    const char* display = m.config->getDefaultDisplay();
    if (!display || !*display) m.fail("OpenColorIO config has no display for the preview");
    m.display = display;
    const char* view = m.config->getDefaultView(display);
    if (!view || !*view) m.fail("OpenColorIO config has no view for display '" + m.display + "'");
    m.view = view;
}

ColorPipeline::~ColorPipeline() = default;

const std::string& ColorPipeline::configPath() const { return impl_->path; }

bool ColorPipeline::hasColorspace(const std::string& name) const {
    // Names, aliases and roles all resolve.
    return !name.empty() && impl_->config->getColorSpace(name.c_str()) != nullptr;
}

std::vector<std::string> ColorPipeline::colorspaces() const {
    std::vector<std::string> names;
    const OCIO::Config& c = *impl_->config;
    const int n = c.getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ACTIVE);
    names.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
        names.emplace_back(
            c.getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ACTIVE, i));
    return names;
}

void ColorPipeline::Impl::require(const std::string& name) const {
    if (!name.empty() && config->getColorSpace(name.c_str())) return;
    std::ostringstream msg;
    msg << "--colorspace: " << name << ": unknown in " << path << " (known: ";
    const OCIO::SearchReferenceSpaceType all = OCIO::SEARCH_REFERENCE_SPACE_ALL;
    const int n = config->getNumColorSpaces(all, OCIO::COLORSPACE_ACTIVE);
    for (int i = 0; i < n; ++i)
        msg << (i ? ", " : "") << config->getColorSpaceNameByIndex(all, OCIO::COLORSPACE_ACTIVE, i);
    msg << ")";
    throw InputError(msg.str());
}

void ColorPipeline::requireColorspace(const std::string& name) const { impl_->require(name); }

std::vector<std::string> ColorPipeline::sceneLinearColorspaces() const {
    std::vector<std::string> names;
    for (const std::string& n : colorspaces()) {
        OCIO::ConstColorSpaceRcPtr cs = impl_->config->getColorSpace(n.c_str());
        if (cs && !cs->isData() && std::string(cs->getEncoding()) == "scene-linear") names.push_back(n);
    }
    return names;
}

std::string ColorPipeline::sceneLinearColorspace(const std::string& name) const {
    OCIO::ConstColorSpaceRcPtr cs = name.empty() ? nullptr : impl_->config->getColorSpace(name.c_str());
    std::string known;
    for (const std::string& n : sceneLinearColorspaces()) known += (known.empty() ? "" : ", ") + n;
    if (!cs)
        throw InputError("--colorspace: '" + name + "': unknown in " + impl_->path +
                         " (scene-linear spaces: " + known + ")");
    if (cs->isData() || std::string(cs->getEncoding()) != "scene-linear")
        throw InputError("--colorspace: '" + name + "': " + cs->getName() + " is not scene-linear (" +
                         (cs->isData() ? std::string("data") : std::string(cs->getEncoding())) +
                         "); the EXR holds linear radiance (scene-linear spaces: " + known + ")");
    return cs->getName();
}

void ColorPipeline::xyzTo(const std::string& dst, float* rgb, size_t pixelCount) const {
    // processor() checks the name (once; later calls hit the cache).
    Impl::apply(impl_->processor(impl_->xyzName, dst), rgb, pixelCount);
}

void ColorPipeline::toXyz(const std::string& src, float* rgb, size_t pixelCount) const {
    Impl::apply(impl_->processor(src, impl_->xyzName), rgb, pixelCount);
}

void ColorPipeline::xyzToDisplay(float* rgb, size_t pixelCount) const {
    xyzToDisplay(impl_->view, rgb, pixelCount);
}

void ColorPipeline::xyzToDisplay(const std::string& view, float* rgb, size_t pixelCount) const {
    Impl::apply(impl_->processorToDisplay(view), rgb, pixelCount);
}

std::vector<std::string> ColorPipeline::views() const {
    std::vector<std::string> names;
    const char* d = impl_->display.c_str();
    for (int i = 0; i < impl_->config->getNumViews(d); ++i) names.emplace_back(impl_->config->getView(d, i));
    return names;
}

std::string ColorPipeline::view(const std::string& name) const {
    auto lower = [](std::string s) {
        for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
        return s;
    };
    std::string known;
    for (const std::string& v : views()) {
        if (lower(v) == lower(name)) return v;
        known += (known.empty() ? "" : ", ") + v;
    }
    throw InputError("--view: '" + name + "': no such view of display '" + impl_->display + "' in " +
                     impl_->path + " (views: " + known + ")");
}

const std::string& ColorPipeline::defaultView() const { return impl_->view; }

}  // namespace terrell
