#include "python/render.h"

#include <tbb/global_control.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "python/options.h"

namespace py = pybind11;

namespace terrell::python {

namespace {

// One pipeline per config for the life of the process: reading an OCIO config and building its
// processors costs more than a small render.
std::shared_ptr<const ColorPipeline> pipelineFor(const std::string& ocioConfig) {
    static std::mutex mutex;
    static std::map<std::string, std::shared_ptr<const ColorPipeline>> pipelines;
    const char* env = std::getenv("OCIO");
    const std::string key = ocioConfig + '\n' + (env ? env : "");
    std::lock_guard<std::mutex> lock(mutex);
    auto it = pipelines.find(key);
    if (it != pipelines.end()) return it->second;
    std::shared_ptr<const ColorPipeline> p = openColorPipeline(ocioConfig);
    pipelines[key] = p;
    return p;
}

// What the render thread and the waiting thread share.
struct Progress {
    std::mutex mutex;
    std::condition_variable wake;
    bool done = false;
    double fraction = 0;
    std::atomic<bool> cancel{false};
};

}  // namespace

Image render(const Scene& scene, const py::object& progress, const py::dict& options,
             const py::handle& interrupted) {
    for (const auto& kv : options) {
        const std::string key = py::str(kv.first);
        bool known = false;
        for (const KeywordOption& k : renderKeywords()) known = known || key == k.keyword;
        if (!known) throw py::type_error("render() got an unexpected keyword argument '" + key + "'");
    }
    const RenderRequestBuilder builder = requestFrom(scene.path(), options);
    RenderRequest request = builder.finish();
    request.load = scene.loadOptions();
    const std::shared_ptr<const ColorPipeline> colour = pipelineFor(request.ocioConfig);
    SceneDesc desc = scene.desc();
    std::unique_ptr<tbb::global_control> threads;
    if (builder.threads() > 0)
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                        size_t(builder.threads()));

    Progress shared;
    std::optional<RenderJob> job;
    std::optional<RenderJob::Frame> frame;
    std::exception_ptr failure;
    std::thread worker([&] {
        try {
            job.emplace(std::move(request), std::move(desc), *colour, scene.bvhPool());
            auto report = [&](double f) {
                std::lock_guard<std::mutex> lock(shared.mutex);
                shared.fraction = f;
                shared.wake.notify_all();
            };
            frame.emplace(job->render(job->frameBegin(), report, &shared.cancel));
        } catch (...) {
            failure = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.done = true;
        shared.wake.notify_all();
    });

    // Python's error, from a signal handler or the progress callback, once the render has stopped.
    std::optional<py::error_already_set> error;
    double reported = 0;
    auto callProgress = [&](double f) {
        if (progress.is_none() || f <= reported || error) return;
        reported = f;
        try {
            progress(f);
        } catch (py::error_already_set& e) {
            error.emplace(std::move(e));
            shared.cancel = true;
        }
    };
    {
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> lock(shared.mutex);
        while (!shared.done) {
            shared.wake.wait_for(lock, std::chrono::milliseconds(50));
            const double f = shared.fraction;
            lock.unlock();
            {
                py::gil_scoped_acquire gil;
                if (!error && PyErr_CheckSignals() != 0) {
                    error.emplace();
                    shared.cancel = true;
                }
                callProgress(f);
            }
            lock.lock();
        }
    }
    worker.join();
    threads.reset();
    if (error && !error->matches(PyExc_KeyboardInterrupt)) throw std::move(*error);
    if (failure && !error) std::rethrow_exception(failure);
    if (!frame) throw std::move(*error);  // interrupted before the job was ready
    callProgress(shared.fraction);  // the last report, 1 for a render that completed
    if (error && !error->matches(PyExc_KeyboardInterrupt)) throw std::move(*error);
    Image image(*job, std::move(*frame), colour);
    if (error) {
        py::object exc = py::reinterpret_borrow<py::object>(interrupted)(
            "render interrupted after " + std::to_string(image.stats["spp"].cast<int>()) +
            " spp: the partial image is the exception's .image");
        exc.attr("image") = py::cast(std::move(image));
        PyErr_SetObject(interrupted.ptr(), exc.ptr());
        throw py::error_already_set();
    }
    return image;
}

}  // namespace terrell::python
