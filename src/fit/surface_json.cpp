#include "c2c/fit/surface_json.h"

#include <limits>
#include <numbers>

#include "c2c/core/error.h"

namespace c2c {

nlohmann::json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json surface_params_json(const Surface& s) {
  return std::visit(
      [](const auto& x) -> nlohmann::json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Plane>) {
          return {{"point", vector_json(x.point)}, {"normal", vector_json(x.normal)}};
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return {{"center", vector_json(x.center)}, {"radius", x.radius}};
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return {{"axis_point", vector_json(x.axis_point)},
                  {"axis_dir", vector_json(x.axis_dir)},
                  {"radius", x.radius}};
        } else if constexpr (std::is_same_v<T, Cone>) {
          return {{"apex", vector_json(x.apex)},
                  {"axis_dir", vector_json(x.axis_dir)},
                  {"half_angle", x.half_angle}};
        } else {
          return {{"center", vector_json(x.center)},
                  {"axis_dir", vector_json(x.axis_dir)},
                  {"major_radius", x.major_radius},
                  {"minor_radius", x.minor_radius}};
        }
      },
      s);
}

nlohmann::json face_json(const FitResult& r) {
  nlohmann::json errors = nlohmann::json::object();
  for (const auto& [name, v] : r.std_errors) errors[name] = v;
  return {{"type", kind_name(kind_of(r.surface))},
          {"params", surface_params_json(r.surface)},
          {"points", r.residuals.size()},
          {"rms", r.rms},
          {"max_error", r.max_error},
          {"std_errors", errors}};
}

std::optional<Surface> surface_from_json(const nlohmann::json& face, const std::string& where) {
  try {
    if (!face.is_object()) throw std::runtime_error("not an object");
    const std::string type = face.at("type").get<std::string>();
    if (type == "bspline" || type == "unknown") return std::nullopt;
    const nlohmann::json& p = face.at("params");
    auto v = [&p](const char* key) {
      const auto& a = p.at(key);
      if (!a.is_array() || a.size() != 3)
        throw std::runtime_error(std::string(key) + " is not [x, y, z]");
      const Eigen::Vector3d x(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
      if (!x.allFinite()) throw std::runtime_error(std::string(key) + " is not finite");
      return x;
    };
    auto dir = [&v](const char* key) {
      const Eigen::Vector3d d = v(key);
      if (!(d.norm() > 0)) throw std::runtime_error(std::string(key) + " is the zero vector");
      return Eigen::Vector3d(d.normalized());
    };
    auto d = [&p](const char* key, double above, double below) {
      const double x = p.at(key).get<double>();
      if (!(x > above && x < below))
        throw std::runtime_error(std::string(key) + " " + std::to_string(x) + " is not in (" +
                                 std::to_string(above) + ", " + std::to_string(below) + ")");
      return x;
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if (type == "plane") return Plane{v("point"), dir("normal")};
    if (type == "sphere") return Sphere{v("center"), d("radius", 0, kInf)};
    if (type == "cylinder") return Cylinder{v("axis_point"), dir("axis_dir"), d("radius", 0, kInf)};
    if (type == "cone")
      return Cone{v("apex"), dir("axis_dir"), d("half_angle", 0, std::numbers::pi / 2)};
    if (type == "torus")
      return Torus{v("center"), dir("axis_dir"), d("major_radius", 0, kInf),
                   d("minor_radius", 0, kInf)};
    throw std::runtime_error("unknown type '" + type + "'");
  } catch (const std::exception& e) {
    throw Error(ErrorCode::kFormat, where + ": bad face: " + e.what());
  }
}

}  // namespace c2c
