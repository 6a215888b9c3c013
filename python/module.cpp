// The Python module `cloud2cad`: read a scan, convert it into a CAD model, fit one surface, and
// search a library of CAD models, with numpy arrays in and out. The work is the library's (the
// same as the command line's); the GIL is released while it runs.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/global_control.h>

#include <memory>
#include <optional>

#include "arrays.h"
#include "c2c/core/error.h"
#include "c2c/core/palette.h"
#include "c2c/io/read_scan.h"
#include "c2c/pipeline/fit_points.h"
#include "c2c/retrieve/model_index.h"
#include "conversion.h"

namespace c2c::python {

namespace {

// The Python exceptions, one per c2c::ErrorCode, each also a subclass of the built-in exception
// Python code would catch for it.
struct Exceptions {
  py::object base, not_found, io, format, input, usage, exists, internal;
};
Exceptions* exceptions = nullptr;  // created once with the module, never destroyed (like Python's)

py::object make_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  PyObject* type = PyErr_NewExceptionWithDoc((std::string("cloud2cad.") + name).c_str(), doc,
                                             bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  py::object t = py::reinterpret_steal<py::object>(type);
  m.attr(name) = t;
  return t;
}

void add_exceptions(py::module_& m) {
  auto* e = new Exceptions;
  e->base = make_exception(m, "Error",
                           "Any failure cloud2cad reports; .code names its category as the "
                           "command line's exit status does (format, input, usage, ...).",
                           py::make_tuple(py::handle(PyExc_Exception)));
  auto sub = [&](const char* name, const char* doc, PyObject* builtin) {
    return make_exception(m, name, doc, py::make_tuple(e->base, py::handle(builtin)));
  };
  e->not_found = sub("FileNotFound", "An input file does not exist.", PyExc_FileNotFoundError);
  e->io = sub("IoError", "Reading or writing an existing path failed.", PyExc_OSError);
  e->format = sub("MalformedFile", "A file's content is malformed or of an unsupported format.",
                  PyExc_ValueError);
  e->input = sub("UnusableInput",
                 "Well-formed input the algorithm cannot use (too few points, no surface, ...).",
                 PyExc_ValueError);
  e->usage = sub("UsageError", "An option's value is wrong.", PyExc_ValueError);
  e->exists = sub("OutputExists",
                  "An output would replace an existing file (pass overwrite=True) or an input.",
                  PyExc_FileExistsError);
  e->internal = sub("InternalError", "A library failed where it should not.", PyExc_RuntimeError);
  exceptions = e;
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& err) {
      const Exceptions& x = *exceptions;
      const std::pair<const py::object*, const char*> kinds[] = {{&x.not_found, "file_not_found"},
                                                                 {&x.io, "io"},
                                                                 {&x.format, "format"},
                                                                 {&x.input, "input"},
                                                                 {&x.usage, "usage"},
                                                                 {&x.exists, "exists"},
                                                                 {&x.internal, "internal"}};
      const auto at = static_cast<std::size_t>(err.code()) - 1;
      const auto& [type, code] = kinds[std::min(at, std::size(kinds) - 1)];
      py::object exc = (*type)(text(err.what()));
      exc.attr("code") = code;
      PyErr_SetObject(type->ptr(), exc.ptr());
    }
  });
}

std::shared_ptr<const Scan> scan_of(py::handle data, py::handle normals = py::none(),
                                    py::handle colors = py::none()) {
  if (py::isinstance<Scan>(data)) {
    if (!normals.is_none() || !colors.is_none())
      throw Error(ErrorCode::kUsage, "normals and colors go with an array, not with a Scan");
    return data.cast<std::shared_ptr<Scan>>();
  }
  auto s = std::make_shared<Scan>();
  s->cloud = cloud_from_arrays(data, normals, colors);
  return s;
}

// Worker threads for one call (0: all cores).
std::optional<tbb::global_control> thread_limit(int threads) {
  if (threads < 0) throw Error(ErrorCode::kUsage, "threads must be 0 (all cores) or more");
  if (threads == 0) return std::nullopt;
  return std::make_optional<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 static_cast<std::size_t>(threads));
}

std::shared_ptr<Scan> read(const std::filesystem::path& path, bool skip_bad_lines,
                           std::optional<std::pair<int, int>> grid) {
  io::ReadOptions options;
  options.skip_bad_lines = skip_bad_lines;
  if (grid) {
    if (grid->first <= 0 || grid->second <= 0)
      throw Error(ErrorCode::kUsage, "grid expects (width, height), both positive");
    options.grid = io::GridSize{grid->first, grid->second};
  }
  auto s = std::make_shared<Scan>();
  io::ReadReport report;
  {
    py::gil_scoped_release release;
    s->cloud = io::read_scan(path, options, &report);
  }
  s->path = path;
  s->format = report.format;
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& w : report.warnings) warn(text(path.string() + ": " + w));
  if (report.skipped_lines > report.warnings.size())
    warn(text(path.string() + ": " + std::to_string(report.skipped_lines) +
              " lines skipped in all"));
  return s;
}

std::shared_ptr<Conversion> convert(py::handle data, py::handle normals, py::handle colors,
                                    const std::string& unit, bool reestimate_normals,
                                    bool use_color, bool snap, bool solid, bool scene,
                                    bool keep_support, double time_limit, std::size_t coarse_points,
                                    int threads, py::object progress) {
  auto c = std::make_shared<Conversion>();
  c->scan = scan_of(data, normals, colors);
  if (time_limit < 0) throw Error(ErrorCode::kUsage, "time_limit must be 0 (none) or more");
  ConvertOptions opt;
  opt.segment.time_limit_s = time_limit;
  opt.segment.coarse_points = coarse_points;
  opt.reestimate_normals = reestimate_normals;
  opt.segment.use_color = use_color;
  opt.snap = snap;
  opt.solid = solid;
  opt.scene = scene;
  opt.keep_support = keep_support;
  c->unit = unit.empty() ? io::infer_unit(c->scan->format, c->scan->cloud)
                         : io::LengthUnit{unit, "given"};
  Progress watch(std::move(progress));
  nlohmann::json report;
  {
    const auto limit = thread_limit(threads);
    py::gil_scoped_release release;
    c->result = convert_scan(c->scan->cloud, opt, watch.fn());
    report = report::report_json(conversion_report(c->result));  // checks the solid: long
  }
  watch.rethrow();
  c->report = to_python(report);
  return c;
}

py::object fit(py::handle data, const std::string& kind, const std::string& method, bool robust) {
  const std::shared_ptr<const Scan> s = scan_of(data);
  const FitPointsOptions options{kind, method, robust};
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    j = fit_json(fit_points(s->cloud, options, s->path.empty() ? "points" : s->path.string()),
                 options);
  }
  return to_python(j);
}

py::dict index(const std::filesystem::path& folder, const std::filesystem::path& library,
               py::object progress) {
  Progress watch(std::move(progress));
  retrieve::ModelIndex index;
  retrieve::IndexUpdate u;
  {
    py::gil_scoped_release release;
    u = retrieve::index_folder(index, folder, library, watch.fn());
  }
  watch.rethrow();
  py::dict d;
  d["models"] = index.models.size();
  d["added"] = u.added;
  d["updated"] = u.updated;
  d["unchanged"] = u.unchanged;
  d["removed"] = u.removed;
  d["failed"] = u.failed;
  py::list unreadable;
  for (const auto& m : index.models)
    if (!m.error.empty()) unreadable.append(py::make_tuple(text(m.path), text(m.error)));
  d["unreadable"] = unreadable;
  return d;
}

py::object search(py::handle data, const std::filesystem::path& library, int k,
                  py::object progress) {
  if (k <= 0) throw Error(ErrorCode::kUsage, "k must be 1 or more");
  const std::shared_ptr<const Scan> s =
      py::isinstance<py::str>(data) ||
              py::isinstance(data, py::module_::import("os").attr("PathLike"))
          ? read(data.cast<std::filesystem::path>(), false, std::nullopt)
          : scan_of(data);
  Progress watch(std::move(progress));
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    const retrieve::ModelIndex models = retrieve::load_index(library);
    const retrieve::Query q = scan_query(s->cloud, watch.fn());
    retrieve::SearchOptions opt;
    opt.k = k;
    j = retrieve::search_json(retrieve::search(models, q, opt));
    j["scan_surfaces"] = q.features.size();
  }
  watch.rethrow();
  return to_python(j);
}

}  // namespace

PYBIND11_MODULE(cloud2cad, m) {
  m.doc() = R"(cloud2cad: range scans of manufactured objects into CAD solid models.

    scan = cloud2cad.read("part.ply")           # or cloud2cad.Scan(points_array)
    result = cloud2cad.convert(scan)            # faces, relations, a closed solid
    result.labels, result.faces, result.solid
    result.write("part.step"); result.write("report.json")

fit(points) fits one surface; index(folder, library) and search(scan, library) find the CAD
model a scan shows. Errors are cloud2cad.Error subclasses (MalformedFile, UnusableInput, ...).)";
  m.attr("__version__") = "0.1.0";
  add_exceptions(m);
  bind_objects(m);

  m.def(
      "kind_colour",
      [](const std::string& kind) {
        const Colour c = kind_colour(kind);
        return py::make_tuple(c[0], c[1], c[2]);
      },
      py::arg("kind"),
      R"(The (red, green, blue) in 0..1 that cloud2cad shows faces of a kind in (plane, cylinder,
sphere, cone, torus, bspline; anything else: unknown), as in its STEP files and reports.)");

  m.def("read", &read, py::arg("path"), py::kw_only(), py::arg("skip_bad_lines") = false,
        py::arg("grid") = py::none(),
        R"(Read a scan: PLY, PCD, XYZ/PTS/CSV/TXT, LAS, OFF, OBJ or STL, detected by content.

skip_bad_lines: in text scans, skip lines that do not parse (each one warned about) instead of
    failing.
grid: (width, height) to treat the points as a row-major range grid (missing returns NaN or
    0 0 0).
Raises FileNotFound, MalformedFile (naming the file, the place and the problem), UnusableInput.)");

  m.def("convert", &convert, py::arg("data"), py::kw_only(), py::arg("normals") = py::none(),
        py::arg("colors") = py::none(), py::arg("unit") = "", py::arg("reestimate_normals") = false,
        py::arg("use_color") = false, py::arg("snap") = true, py::arg("solid") = true,
        py::arg("scene") = true, py::arg("keep_support") = false, py::arg("time_limit") = 0.0,
        py::arg("coarse_points") = SegmentOptions{}.coarse_points, py::arg("threads") = 0,
        py::arg("progress") = py::none(),
        R"(Convert a scan into a CAD model; returns a Conversion.

data: a Scan, or an N x 3 array of points (then normals= and colors= may give N x 3 arrays).
unit: the coordinates' length unit for STEP/IGES (MM, M, INCH, ...); default: PCD and LAS
    files and scans under 10 units across in M, others in MM.
reestimate_normals: ignore normals the scan carries.
use_color: let colour edges stop region growth (scans with colours).
snap: snap near-relations (parallel, coaxial, ...) to exact ones.
solid: try a closed solid (else trimmed faces only).
scene: look for a support (a table) with objects on it and convert each object on its own;
    False: the scan is one part.
keep_support: a scene's model holds the support as a face too.
time_limit: seconds for segmentation; snapping and the solid get what is left (0: none).
coarse_points: scans of over twice this many points are segmented on an even subsample of this
    many, the labels then settled on every point (0: segment every point).
threads: worker threads (0: all cores).
progress: called as progress(stage, fraction) while it works; an exception it raises is raised
    again when the conversion ends.
The same options give the same result as `cloud2cad convert`.)");

  m.def("fit", &fit, py::arg("data"), py::kw_only(), py::arg("kind") = "auto",
        py::arg("method") = "geometric", py::arg("robust") = false,
        R"(Fit one surface to all the points (a Scan or an N x 3 array); returns report.json's face
schema (type, params, rms, max_error, ...) with the noise and every candidate kind's rms, score
and veto.

kind: auto (the simplest surface that explains the points), plane, sphere, cylinder, cone, torus.
method: geometric, seed-svd (the Sandia report's reduced-basis SVD), seed-svd-simple, taubin.
robust: Huber loss at twice the scan noise (outliers among the points).
Raises UnusableInput when the points support no such surface.)");

  m.def("index", &index, py::arg("folder"), py::arg("library"), py::kw_only(),
        py::arg("progress") = py::none(),
        R"(Index every STEP/IGES/BREP model under folder into the library file (created, or
brought up to date: only changed models are read again). Returns counts: models, added, updated,
unchanged, removed, failed, and unreadable [(path, why)].

progress: called as progress(stage, fraction) while it works.)");

  m.def("search", &search, py::arg("data"), py::arg("library"), py::kw_only(), py::arg("k") = 5,
        py::arg("progress") = py::none(),
        R"(Find the indexed CAD model a scan shows (a Scan, an N x 3 array, or a scan file's path).
Returns {results: [{path, score, coverage, model_coverage, rms, pose (model to scan, 4 x 4 rows),
faces, ambiguous, ambiguity, alternatives}], models, candidates, scan_surfaces}, best first.

k: how many models to list.
progress: called as progress(stage, fraction) while the scan is segmented.)");
}

}  // namespace c2c::python
