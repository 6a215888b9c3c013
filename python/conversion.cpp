#include "conversion.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "c2c/core/error.h"
#include "c2c/export/write_shape.h"
#include "c2c/io/atomic_file.h"
#include "c2c/pipeline/outputs.h"

namespace c2c::python {

void Conversion::write(const std::vector<std::filesystem::path>& paths, bool overwrite) const {
  if (paths.empty()) throw Error(ErrorCode::kUsage, "write() needs at least one path");
  ConversionFiles files;
  for (const std::filesystem::path& path : paths) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::filesystem::path* slot = &files.model;
    const std::string name = path.filename().string();
    if (name.size() > 12 && name.compare(name.size() - 12, 12, ".objects.txt") == 0)
      slot = &files.object_labels;
    else if (ext == ".json")
      slot = &files.report;
    else if (ext == ".html")
      slot = &files.html;
    else if (ext == ".ply")
      slot = &files.segments_ply;
    else if (ext == ".txt")
      slot = &files.labels;
    else
      cad_format_from_extension(path);  // kUsage for an extension that names nothing we write
    if (!slot->empty())
      throw Error(ErrorCode::kUsage, slot->string() + " and " + path.string() +
                                         ": two files of one kind (one per kind in one write)");
    *slot = path;
  }
  std::vector<std::filesystem::path> inputs;
  if (!scan->path.empty()) inputs.push_back(scan->path);
  io::check_outputs(paths, inputs, overwrite, "overwrite=True");
  py::gil_scoped_release release;
  write_conversion(scan->cloud, result, unit, scan->path, files);
}

struct Progress::State {
  py::object callback;
  std::unique_ptr<py::error_already_set> error;
};

Progress::Progress(py::object callback) : state_(std::make_shared<State>()) {
  if (!callback.is_none() && !PyCallable_Check(callback.ptr()))
    throw Error(ErrorCode::kUsage, "progress must be a callable progress(stage, fraction) or None");
  state_->callback = std::move(callback);
}

ProgressFn Progress::fn() {
  if (state_->callback.is_none()) return {};
  return [state = state_](std::string_view stage, double fraction) {
    py::gil_scoped_acquire gil;
    if (state->error) return;
    try {
      state->callback(std::string(stage), fraction);
    } catch (py::error_already_set& e) {
      state->error = std::make_unique<py::error_already_set>(std::move(e));
    }
  };
}

void Progress::rethrow() const {
  if (state_->error) throw *state_->error;
}

namespace {

py::object scan_grid(const Scan& s, py::handle owner) {
  if (!s.cloud.grid) return py::none();
  const GridShape& g = *s.cloud.grid;
  py::dict d;
  d["width"] = g.width;
  d["height"] = g.height;
  d["pixel"] = view(g.pixel.data(), g.pixel.size(), 0, owner);
  return d;
}

std::string scan_repr(const Scan& s) {
  std::string r = "<cloud2cad.Scan " + std::to_string(s.cloud.size()) + " points";
  if (!s.path.empty()) r += " from " + s.path.string();
  if (s.cloud.has_normals()) r += ", normals";
  if (s.cloud.has_colors()) r += ", colours";
  if (s.cloud.grid)
    r += ", grid " + std::to_string(s.cloud.grid->width) + " x " +
         std::to_string(s.cloud.grid->height);
  if (s.cloud.is_mesh()) r += ", " + std::to_string(s.cloud.triangles.size()) + " triangles";
  return r + ">";
}

std::string conversion_repr(const Conversion& c) {
  const ConvertResult& r = c.result;
  return "<cloud2cad.Conversion " + std::to_string(r.segmentation.faces.size()) + " faces, " +
         std::to_string(r.relations.size()) + " relations, " +
         (c.report["solid"]["closed"].cast<bool>() ? "closed solid" : "open faces") + ">";
}

void bind_scan(py::module_& m) {
  py::class_<Scan, std::shared_ptr<Scan>>(
      m, "Scan", R"(A scan: points in file order, with what the file carried.

Scan(points, normals=None, colors=None) makes one from arrays: points N x 3 numbers,
normals N x 3, colors N x 3 in 0..255. cloud2cad.read(path) makes one from a file.
The arrays it gives are read-only views on its own memory (no copy).)")
      .def(py::init([](py::handle points, py::handle normals, py::handle colors) {
             auto s = std::make_shared<Scan>();
             s->cloud = cloud_from_arrays(points, normals, colors);
             return s;
           }),
           py::arg("points"), py::kw_only(), py::arg("normals") = py::none(),
           py::arg("colors") = py::none())
      .def("__len__", [](const Scan& s) { return s.cloud.size(); })
      .def("__repr__", &scan_repr)
      .def_property_readonly(
          "points",
          [](py::object self) { return vectors_view(self.cast<Scan&>().cloud.positions, self); },
          "N x 3 float64 positions")
      .def_property_readonly(
          "normals",
          [](py::object self) { return vectors_view(self.cast<Scan&>().cloud.normals, self); },
          "N x 3 float64 normals the file carried, or None")
      .def_property_readonly(
          "colors",
          [](py::object self) -> py::object {
            const auto& c = self.cast<Scan&>().cloud.colors;
            if (c.empty()) return py::none();
            return view(c.front().data(), c.size(), 3, self);
          },
          "N x 3 uint8 colours, or None")
      .def_property_readonly(
          "intensities",
          [](py::object self) -> py::object {
            const auto& v = self.cast<Scan&>().cloud.intensities;
            if (v.empty()) return py::none();
            return view(v.data(), v.size(), 0, self);
          },
          "N float32 intensities, or None")
      .def_property_readonly(
          "attributes",
          [](py::object self) {
            py::dict d;
            for (const auto& [name, v] : self.cast<Scan&>().cloud.attributes)
              d[text(name)] = view(v.data(), v.size(), 0, self);
            return d;
          },
          "Other per-point values by name (float64 arrays): a PLY's extra properties, LAS "
          "classification, return_number, number_of_returns, gps_time, ...")
      .def_property_readonly(
          "grid", [](py::object self) { return scan_grid(self.cast<Scan&>(), self); },
          "For an organised scan (range image): {width, height, pixel}, pixel = row * width + "
          "col of each point; None otherwise")
      .def_property_readonly(
          "triangles",
          [](py::object self) -> py::object {
            const auto& t = self.cast<Scan&>().cloud.triangles;
            if (t.empty()) return py::none();
            return view(t.front().data(), t.size(), 3, self);
          },
          "M x 3 int32 point indices of a scan mesh's triangles, or None")
      .def_property_readonly(
          "path", [](const Scan& s) { return s.path.empty() ? py::none() : py::cast(s.path); },
          "The file it was read from, or None")
      .def_property_readonly(
          "format",
          [](const Scan& s) { return s.format.empty() ? py::none() : py::cast(s.format); },
          "The file's format (ply, pcd, xyz, las, off, obj, stl), or None");
}

void bind_conversion(py::module_& m) {
  py::class_<Conversion, std::shared_ptr<Conversion>>(m, "Conversion",
                                                      R"(What convert() made of a scan.

labels, residuals and normals are read-only arrays (views, no copy); faces, relations, edges,
solid and timings are report.json's fields as Python objects; write(path) writes the model or a
report as `cloud2cad convert` does.)")
      .def("__repr__", &conversion_repr)
      .def_property_readonly(
          "labels",
          [](py::object self) {
            const auto& l = self.cast<Conversion&>().result.segmentation.labels;
            return view(l.data(), l.size(), 0, self);
          },
          "N int32: the face id of each point, -1 unassigned (unknown regions are faces too)")
      .def_property_readonly(
          "residuals",
          [](py::object self) {
            const auto& r = self.cast<Conversion&>().result.segmentation.residuals;
            return view(r.data(), r.size(), 0, self);
          },
          "N float64: each point's signed distance to its face's surface (0 unassigned)")
      .def_property_readonly(
          "normals",
          [](py::object self) {
            return vectors_view(self.cast<Conversion&>().result.normals, self);
          },
          "N x 3 float64: the normals used, oriented out of the material where known")
      .def_property_readonly(
          "faces", [](const Conversion& c) { return c.report["faces"]; },
          "Per face id: {id, type, params, points, rms, max_error, area, inferred, ...}, "
          "report.json's schema")
      .def_property_readonly(
          "relations", [](const Conversion& c) { return c.report["relations"]; },
          "The relations snapped: {kind, a, b, rms_change}")
      .def_property_readonly(
          "edges", [](const Conversion& c) { return c.report["edges"]; },
          "The model's edges: {a, b, kind (exact, tangent, approximate), length}")
      .def_property_readonly(
          "solid", [](const Conversion& c) { return c.report["solid"]; },
          "{closed, valid, solids, volume, area, centroid, principal_moments, repair, note, "
          "dropped_bodies, read_back}")
      .def_property_readonly(
          "timings", [](const Conversion& c) { return c.report["timings"]; }, "Seconds per stage")
      .def_property_readonly(
          "model_faces", [](const Conversion& c) { return c.report["model_faces"]; },
          "The face id of each face of the model, in the model's face order (as in the STEP "
          "or BREP file written)")
      .def_property_readonly(
          "report", [](const Conversion& c) { return c.report; },
          "All of report.json's content but the rescan hints and file paths (write('x.json') "
          "writes those too)")
      .def_property_readonly(
          "support",
          [](const Conversion& c) -> py::object {
            if (c.report.contains("support")) return c.report["support"];
            return py::none();
          },
          "A scene's support: {face, plane: {point, normal (toward the objects)}}, or None")
      .def_property_readonly(
          "objects",
          [](const Conversion& c) {
            return c.report.contains("objects") ? py::object(c.report["objects"]) : py::list();
          },
          "A scene's objects: {id, faces, points, bbox, solid: {closed, valid, volume, area, "
          "inferred_faces, note, dropped_bodies}}; empty for one part")
      .def_property_readonly(
          "object_labels",
          [](py::object self) {
            const ConvertResult& r = self.cast<Conversion&>().result;
            if (!r.scene) {
              py::array_t<std::int32_t> zeros(r.segmentation.labels.size());
              std::fill_n(zeros.mutable_data(), zeros.size(), 0);
              return py::array(std::move(zeros));
            }
            const std::vector<int>& l = r.scene->object_of;
            return view(l.data(), l.size(), 0, self);
          },
          "N int32: the object of each point (0, 1, ...), -1 on the support, -2 neither; all 0 "
          "for one part")
      .def_property_readonly(
          "unit", [](const Conversion& c) { return c.unit.name; },
          "The length unit written into STEP and IGES headers")
      .def(
          "write",
          [](const Conversion& c, const py::args& paths, bool overwrite) {
            std::vector<std::filesystem::path> out;
            for (py::handle p : paths) out.push_back(p.cast<std::filesystem::path>());
            c.write(out, overwrite);
          },
          py::kw_only(), py::arg("overwrite") = false,
          R"(write(*paths, overwrite=False): write files, each chosen by its extension:
.step/.stp, .iges/.igs, .brep, .stl: the model (the closed solid, or the open faces);
.json: report.json; .html: the HTML report; .ply: the points with face id and residual;
.txt: the labels, one per point; .objects.txt: the objects' labels, one per point (per pixel of
a range image). Name the model and the labels in the same call as the report
so that the report records them (as `cloud2cad convert` does; `cloud2cad search R.json` needs
them). overwrite: replace existing files (the scan itself never). Each file is written whole or
not at all.)");
}

}  // namespace

void bind_objects(py::module_& m) {
  bind_scan(m);
  bind_conversion(m);
}

}  // namespace c2c::python
