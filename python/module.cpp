// import terrell: the renderer from Python (README.md, "Python"). The bindings only: the scene
// (python/scene.h), the render with its GIL, Ctrl-C and progress handling (python/render.h), the
// image (python/image.h) and the request, parsed as `terrell render` parses its options
// (python/options.h).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "io/exr_reader.h"
#include "python/options.h"
#include "python/render.h"
#include "util/error.h"

namespace py = pybind11;
using namespace terrell;

namespace {

py::tuple tupleOf(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

const char* const kRenderDoc = R"(render(scene, *, progress=None, **options) -> Image

Renders `scene` as `terrell render` would, with the same options as keywords (None: the
default): spp, width, height, wavelengths, max_depth, light_sampling, seed, samples=(A, B),
crop=(x0, y0, x1, y1), camera, time, camera_velocity=(bx, by, bz), model, geometry, doppler,
slice_dt, epsilon, max_slices, tolerance, spectral=(start, end, step), aovs=[...] (alpha, depth, normal, object, doppler,
time), colorspace, ocio_config, exposure, view, half, threads, time_limit, max_memory.
A bad value raises terrell.InputError with the message `terrell render` prints.

progress: called as progress(fraction) from this thread, with increasing fractions in (0, 1],
the last 1 for a render that completes; an exception it raises stops the render and propagates.
The GIL is released while rendering. Ctrl-C stops the render between tiles and raises
terrell.Interrupted, a KeyboardInterrupt whose .image is the partial image.)";

}  // namespace

PYBIND11_MODULE(terrell, m) {
    m.doc() = "terrell: a spectral path tracer for scenes moving at relativistic speeds";
    m.attr("__version__") = TERRELL_VERSION;
    py::register_exception<InputError>(m, "InputError");
    py::object interrupted = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
        "terrell.Interrupted",
        "A render stopped by Ctrl-C: a KeyboardInterrupt whose .image is the partial image.",
        PyExc_KeyboardInterrupt, nullptr));
    m.attr("Interrupted") = interrupted;

    py::class_<python::Scene, std::shared_ptr<python::Scene>>(m, "Scene",
        "A glTF scene, read once; velocities can be changed between renders.")
        .def_static("load", [](const std::string& path, bool allowExternalFiles) {
                auto s = std::make_shared<python::Scene>(path, allowExternalFiles);
                for (const auto& w : s->warnings())
                    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
                return s;
            }, py::arg("path"), py::arg("allow_external_files") = false,
            "Reads and parses the scene once (InputError with the CLI's message when it cannot).")
        .def_property_readonly("path", &python::Scene::path)
        .def_property_readonly("nodes", &python::Scene::nodes,
            "The name of every node by glTF index ('' unnamed): the names set_velocity accepts, "
            "the indices of the object AOV.")
        .def_property_readonly("velocities", [](const python::Scene& s) {
                py::dict d;
                for (const auto& [name, v] : s.velocities()) d[py::str(name)] = tupleOf(v);
                return d;
            }, "The velocity (units of c) of each node with a mesh, as the next render sees it.")
        .def_property_readonly("cameras", &python::Scene::cameras)
        .def_property_readonly("warnings", &python::Scene::warnings)
        .def("set_velocity", [](python::Scene& s, const std::string& name, const py::object& beta) {
                s.setVelocity(name, python::optionText(beta, ","));
            }, py::arg("name"), py::arg("beta"),
            "Node `name` and the children that inherit from it move at beta = (bx, by, bz), "
            "|beta| < 1, as --velocity NAME=bx,by,bz; no file is read again. A camera's node "
            "(or one it rides) moves the camera through the scene, whose sky and lights stay at "
            "rest; render(camera_velocity=...) overrides it for one render.")
        .def("__repr__", [](const python::Scene& s) { return "<terrell.Scene '" + s.path() + "'>"; });

    py::class_<python::Image>(m, "Image", "One rendered frame: numpy arrays and the EXR's metadata.")
        .def_property_readonly("width", &python::Image::width)
        .def_property_readonly("height", &python::Image::height)
        .def_readonly("rgb", &python::Image::rgb, "(H, W, 3) float32 in the request's colour space")
        .def_readonly("xyz", &python::Image::xyz, "(H, W, 3) float32 CIE XYZ, absolute (Y = 1: 72,983 cd/m²)")
        .def_readonly("stderr", &python::Image::stderror,
                      "(H, W, 3) float32 standard error of each pixel's CIE XYZ, from its independent replicates "
                      "(NaN where a pixel has fewer than two samples; docs/physics.md 12)")
        .def_readonly("spectral", &python::Image::spectral, "(H, W, N) float32 W·m⁻²·sr⁻¹·nm⁻¹, or None")
        .def_readonly("wavelengths", &python::Image::wavelengths, "(N,) bin centres in nm, or None")
        .def_readonly("aov", &python::Image::aov, "the AOVs asked for, by name")
        .def_readonly("metadata", &python::Image::metadata, "the EXR's attributes")
        .def_readonly("stats", &python::Image::stats, "spp reached, times, BVHs built and reused, ...")
        .def("save", [](const python::Image& img, const std::string& path, const py::object& preview) {
                img.save(path, preview.is_none() ? std::string() : preview.cast<std::string>());
            }, py::arg("path"), py::arg("preview") = py::none(),
            "Writes the EXR (and a PNG preview) as terrell render -o PATH --preview PREVIEW does.");

    m.def("render", [interrupted](const python::Scene& scene, const py::object& progress, const py::kwargs& options) {
            return python::render(scene, progress, options, interrupted);
        }, py::arg("scene"), py::kw_only(), py::arg("progress") = py::none(), kRenderDoc);

    m.def("read_exr", [](const std::string& path) {
            ExrImage exr = readExr(path);
            py::dict channels, metadata;
            for (const ExrChannel& c : exr.channels)
                channels[py::str(c.name)] = py::array_t<float>(std::vector<py::ssize_t>{exr.height, exr.width},
                                                               c.pixels.data());
            for (const auto& [k, v] : exr.strings) metadata[py::str(k)] = v;
            for (const auto& [k, v] : exr.doubles) metadata[py::str(k)] = v;
            for (const auto& [k, v] : exr.ints) metadata[py::str(k)] = v;
            return py::make_tuple(channels, metadata);
        }, py::arg("path"),
        "An EXR's channels ({name: (H, W) float32}) and attributes, as (channels, metadata).");
}
