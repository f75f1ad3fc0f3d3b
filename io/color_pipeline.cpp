// ColorPipeline: XYZ (CIE-XYZ-D65) -> output colour spaces and the preview display, through
// OpenColorIO 2.1 (physics.md 8). One CPU processor per destination, built on first use and
// cached; CPU processors are immutable, so applying one from several threads is safe.
#include "io/color_pipeline.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>

#include "core/data_path.h"
#include "core/error.h"

namespace OCIO = OCIO_NAMESPACE;

namespace terrell {

namespace {

// The renderer's hand-over space, by name, else by the roles that mean the same thing.
constexpr const char* kXyzSpace = "CIE-XYZ-D65";

// OCIO messages may span lines; InputError messages are one line.
std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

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
    mutable std::map<std::string, OCIO::ConstCPUProcessorRcPtr> toSpace;
    mutable OCIO::ConstCPUProcessorRcPtr toDisplay;

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(path + ": " + oneLine(what));
    }

    // Throws InputError listing the known names when `dst` is not in the config.
    void require(const std::string& dst) const;

    OCIO::ConstCPUProcessorRcPtr processorTo(const std::string& dst) const {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = toSpace.find(dst);
        if (it != toSpace.end()) return it->second;
        require(dst);
        OCIO::ConstCPUProcessorRcPtr cpu;
        try {
            cpu = config->getProcessor(xyzName.c_str(), dst.c_str())->getDefaultCPUProcessor();
        } catch (const OCIO::Exception& e) {
            fail("OCIO cannot convert " + xyzName + " to " + dst + ": " + e.what());
        }
        toSpace.emplace(dst, cpu);
        return cpu;
    }

    OCIO::ConstCPUProcessorRcPtr processorToDisplay() const {
        std::lock_guard<std::mutex> lock(mutex);
        if (toDisplay) return toDisplay;
        try {
            toDisplay = config
                            ->getProcessor(xyzName.c_str(), display.c_str(), view.c_str(),
                                           OCIO::TRANSFORM_DIR_FORWARD)
                            ->getDefaultCPUProcessor();
        } catch (const OCIO::Exception& e) {
            fail("OCIO cannot convert " + xyzName + " to display '" + display + "' view '" +
                 view + "': " + e.what());
        }
        return toDisplay;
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

void ColorPipeline::xyzTo(const std::string& dst, float* rgb, size_t pixelCount) const {
    // processorTo checks the name (once; later calls hit the cache).
    Impl::apply(impl_->processorTo(dst), rgb, pixelCount);
}

void ColorPipeline::xyzToDisplay(float* rgb, size_t pixelCount) const {
    Impl::apply(impl_->processorToDisplay(), rgb, pixelCount);
}

}  // namespace terrell
