// numpy arrays in and out of the Python module: read-only views on the C++ vectors, kept alive
// by the Python object that owns them (no copy), and the arrays a user gives checked and copied
// once into a PointCloud.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "c2c/core/point_cloud.h"

namespace c2c::python {

namespace py = pybind11;

// A read-only (rows x cols) view, or (rows,) when cols is 0, of `data`, kept alive by `owner`.
template <typename T>
py::array view(const T* data, std::size_t rows, std::size_t cols, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  std::vector<py::ssize_t> strides{
      static_cast<py::ssize_t>(sizeof(T) * std::max<std::size_t>(1, cols))};
  if (cols > 0) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// N x 3 float64 view of the vectors, None when there are none.
py::object vectors_view(const std::vector<Eigen::Vector3d>& v, py::handle owner);

// A cloud from array-likes: points N x 3 (numbers, finite), and optionally normals N x 3 and
// colours N x 3: 0 to 255, or, for a float array whose values are all within 0 to 1 (Open3D's
// convention), 0 to 1. Throws c2c::Error(kInput) naming the array and the row when a shape
// or a value is wrong.
PointCloud cloud_from_arrays(py::handle points, py::handle normals, py::handle colors);

// JSON as Python objects (dict, list, str, float, int, bool, None).
py::object to_python(const nlohmann::json& j);

// Text from the library (messages quote file bytes, paths need not be UTF-8) as a Python str:
// bytes that are not UTF-8 become backslash escapes instead of an exception.
py::str text(const std::string& s);

}  // namespace c2c::python
