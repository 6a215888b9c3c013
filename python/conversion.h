// The Python module's objects: a Scan (a cloud read from a file or given as arrays) and a
// Conversion (convert()'s result, which writes the same files as `cloud2cad convert`).
#pragma once

#include <pybind11/pybind11.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/io/length_unit.h"
#include "c2c/pipeline/convert.h"

namespace c2c::python {

namespace py = pybind11;

struct Scan {
  PointCloud cloud;
  std::filesystem::path path;  // empty for arrays
  std::string format;          // ReadReport::format; empty for arrays
};

struct Conversion {
  std::shared_ptr<const Scan> scan;
  ConvertResult result;
  io::LengthUnit unit;
  py::object report;  // report.json's content, without the rescan hints and files of write()

  // Writes the files, each one's kind chosen by its extension: .step/.stp, .iges/.igs, .brep,
  // .stl (the model), .json (report.json), .html (the HTML report), .ply (the points with face id
  // and residual) or .txt (the labels); at most one of each kind. Refuses to replace an existing
  // file unless `overwrite`, and the scan file always.
  void write(const std::vector<std::filesystem::path>& paths, bool overwrite) const;
};

// Calls `callback(stage, fraction)` from any thread, holding the GIL; an exception it raises
// stops the calls and is raised again by rethrow() once the work is done.
class Progress {
 public:
  explicit Progress(py::object callback);
  ProgressFn fn();
  void rethrow() const;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

void bind_objects(py::module_& m);

}  // namespace c2c::python
