// terrell.render: one render of a terrell.Scene, as `terrell render` would make it, with the
// interpreter free while it runs.
//
// The render runs on a thread of its own without the GIL; the calling thread waits on a
// condition variable and wakes at least every 50 ms, or when the renderer reports progress, to
// take the GIL, run Python's signal handlers (PyErr_CheckSignals: Ctrl-C) and call the progress
// callback. A KeyboardInterrupt, or an exception from the callback, sets the renderer's cancel
// flag, which stops it between tiles; once it has stopped, a KeyboardInterrupt is raised as
// terrell.Interrupted (a KeyboardInterrupt) carrying the partial image, whose metadata says
// terrell:interrupted = 1, and any other exception is raised as it was.
#pragma once
#include <pybind11/pybind11.h>

#include "python/image.h"
#include "python/scene.h"

namespace terrell::python {

// `interrupted` is terrell.Interrupted, the exception type raised on Ctrl-C.
Image render(const Scene& scene, const pybind11::object& progress, const pybind11::dict& options,
             const pybind11::handle& interrupted);

}  // namespace terrell::python
