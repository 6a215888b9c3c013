#include "c2c/report/surface_json.h"

namespace c2c::report {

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
          return {{"axis_point", vector_json(x.axis_point)}, {"axis_dir", vector_json(x.axis_dir)}, {"radius", x.radius}};
        } else if constexpr (std::is_same_v<T, Cone>) {
          return {{"apex", vector_json(x.apex)}, {"axis_dir", vector_json(x.axis_dir)}, {"half_angle", x.half_angle}};
        } else {
          return {{"center", vector_json(x.center)}, {"axis_dir", vector_json(x.axis_dir)},
                  {"major_radius", x.major_radius}, {"minor_radius", x.minor_radius}};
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

}  // namespace c2c::report
