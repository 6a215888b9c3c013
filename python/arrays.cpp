#include "arrays.h"

#include <algorithm>
#include <cmath>

#include "c2c/core/error.h"

namespace c2c::python {

py::object vectors_view(const std::vector<Eigen::Vector3d>& v, py::handle owner) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  if (v.empty()) return py::none();
  return view(v.front().data(), v.size(), 3, owner);
}

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The N x 3 array `name`, or an error saying what it is instead.
Doubles rows_of_three(py::handle values, const std::string& name, py::ssize_t rows) {
  Doubles a;
  try {
    a = Doubles::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!a)
    throw Error(ErrorCode::kInput, name + ": expected an N x 3 array of numbers, got a " +
                                       std::string(py::str(py::type::of(values).attr("__name__"))));
  if (a.ndim() != 2 || a.shape(1) != 3 || (rows >= 0 && a.shape(0) != rows)) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d)
      shape += (d ? " x " : "") + std::to_string(a.shape(d));
    throw Error(ErrorCode::kInput, name + ": expected " +
                                       (rows >= 0 ? std::to_string(rows) : std::string("N")) +
                                       " x 3 values, got " + (shape.empty() ? "a scalar" : shape));
  }
  return a;
}

std::vector<Eigen::Vector3d> vectors(const Doubles& a, const std::string& name) {
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(a.shape(0)));
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    out[i] = {r(i, 0), r(i, 1), r(i, 2)};
    if (!out[i].allFinite())
      throw Error(ErrorCode::kInput, name + ": row " + std::to_string(i) +
                                         " is not finite (drop missing returns first)");
  }
  return out;
}

}  // namespace

PointCloud cloud_from_arrays(py::handle points, py::handle normals, py::handle colors) {
  PointCloud cloud;
  {
    const Doubles p = rows_of_three(points, "points", -1);
    if (p.shape(0) == 0) throw Error(ErrorCode::kInput, "points: the array holds no points");
    cloud.positions = vectors(p, "points");
  }
  const auto n = static_cast<py::ssize_t>(cloud.size());
  if (!normals.is_none()) cloud.normals = vectors(rows_of_three(normals, "normals", n), "normals");
  if (!colors.is_none()) {
    const Doubles c = rows_of_three(colors, "colors", n);
    const auto r = c.unchecked<2>();
    const bool floats = py::array::ensure(colors).dtype().kind() == 'f';
    const double* begin = c.data();
    const double scale =
        floats && std::all_of(begin, begin + c.size(), [](double v) { return v <= 1; }) ? 255 : 1;
    cloud.colors.resize(cloud.size());
    for (py::ssize_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const double v = r(i, k) * scale;
        if (!(v >= 0 && v <= 255))
          throw Error(ErrorCode::kInput,
                      "colors: row " + std::to_string(i) + " is outside 0 to 255");
        cloud.colors[i][k] = static_cast<std::uint8_t>(std::lround(v));
      }
  }
  return cloud;
}

py::str text(const std::string& s) {
  PyObject* o =
      PyUnicode_DecodeUTF8(s.data(), static_cast<py::ssize_t>(s.size()), "backslashreplace");
  if (!o) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace c2c::python
