#include "c2c/fit/surface_json.h"

#include <Eigen/Geometry>
#include <limits>
#include <numbers>

#include "c2c/core/error.h"
#include "c2c/fit/bspline.h"

namespace c2c {

nlohmann::json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

namespace {

Eigen::Vector3d vector_from(const nlohmann::json& a, const std::string& key) {
  if (!a.is_array() || a.size() != 3) throw std::runtime_error(key + " is not [x, y, z]");
  const Eigen::Vector3d x(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  if (!x.allFinite()) throw std::runtime_error(key + " is not finite");
  return x;
}

BSpline::Knots knots_from(const nlohmann::json& a, const std::string& key, std::size_t poles) {
  const auto k = a.get<std::vector<double>>();
  const std::size_t order = BSpline::kDegree + 1;
  if (k.size() != poles + order) throw std::runtime_error(key + " does not match the poles");
  for (std::size_t i = 1; i < k.size(); ++i)
    if (!(k[i] >= k[i - 1])) throw std::runtime_error(key + " is not ascending");
  for (std::size_t i = 1; i < order; ++i)
    if (k[i] != k[0] || k[k.size() - 1 - i] != k.back())
      throw std::runtime_error(key + " is not clamped");
  // Clamped exactly: each end repeated kDegree + 1 times, no inner knot more than kDegree.
  if (!(k[order] > k[0]) || !(k[k.size() - 1 - order] < k.back()))
    throw std::runtime_error(key + " repeats an end knot more than " + std::to_string(order) +
                             " times");
  for (std::size_t i = order, run = 1; i + order < k.size(); ++i) {
    run = k[i] == k[i - 1] ? run + 1 : 1;
    if (run > order - 1)
      throw std::runtime_error(key + " repeats an inner knot more than " +
                               std::to_string(order - 1) + " times");
  }
  return Eigen::Map<const BSpline::Knots>(k.data(), static_cast<Eigen::Index>(k.size()));
}

// The poles must sit over the knots' Greville abscissae of the base plane: a height field.
BSpline bspline_from_json(const nlohmann::json& p) {
  const auto& degrees = p.at("degrees");
  if (degrees != nlohmann::json{BSpline::kDegree, BSpline::kDegree})
    throw std::runtime_error("degrees other than [3, 3]");
  const nlohmann::json& base = p.at("base");
  BSpline s{vector_from(base.at("origin"), "origin"),
            vector_from(base.at("u_axis"), "u_axis"),
            vector_from(base.at("v_axis"), "v_axis"),
            {},
            {},
            {}};
  if (std::abs(s.u_axis.norm() - 1) > 1e-6 || std::abs(s.v_axis.norm() - 1) > 1e-6 ||
      std::abs(s.u_axis.dot(s.v_axis)) > 1e-6)
    throw std::runtime_error("u_axis and v_axis are not orthonormal");
  const nlohmann::json& poles = p.at("poles");
  if (!poles.is_array() || poles.empty() || !poles[0].is_array() || poles[0].empty())
    throw std::runtime_error("poles is not a grid");
  const std::size_t nu = poles.size(), nv = poles[0].size();
  s.knots_u = knots_from(p.at("knots_u"), "knots_u", nu);
  s.knots_v = knots_from(p.at("knots_v"), "knots_v", nv);
  const BSpline::Knots a = greville(s.knots_u), b = greville(s.knots_v);
  const double size = (s.knots_u(s.knots_u.size() - 1) - s.knots_u(0)) +
                      (s.knots_v(s.knots_v.size() - 1) - s.knots_v(0));
  const Eigen::Vector3d n = s.u_axis.cross(s.v_axis);
  s.heights.resize(static_cast<Eigen::Index>(nu), static_cast<Eigen::Index>(nv));
  for (std::size_t i = 0; i < nu; ++i) {
    if (!poles[i].is_array() || poles[i].size() != nv)
      throw std::runtime_error("poles is not a grid");
    for (std::size_t j = 0; j < nv; ++j) {
      const Eigen::Vector3d w = vector_from(poles[i][j], "pole") - s.origin;
      const int ii = static_cast<int>(i), jj = static_cast<int>(j);
      if (std::abs(w.dot(s.u_axis) - a(ii)) > 1e-6 * size ||
          std::abs(w.dot(s.v_axis) - b(jj)) > 1e-6 * size)
        throw std::runtime_error("the poles are not a height field over the base plane");
      s.heights(ii, jj) = w.dot(n);
    }
  }
  return s;
}

}  // namespace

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
        } else if constexpr (std::is_same_v<T, Torus>) {
          return {{"center", vector_json(x.center)},
                  {"axis_dir", vector_json(x.axis_dir)},
                  {"major_radius", x.major_radius},
                  {"minor_radius", x.minor_radius}};
        } else {
          nlohmann::json poles = nlohmann::json::array();
          for (int i = 0; i < x.heights.rows(); ++i) {
            nlohmann::json row = nlohmann::json::array();
            for (int j = 0; j < x.heights.cols(); ++j) row.push_back(vector_json(pole(x, i, j)));
            poles.push_back(std::move(row));
          }
          return {{"degrees", {BSpline::kDegree, BSpline::kDegree}},
                  {"knots_u", std::vector<double>(x.knots_u.begin(), x.knots_u.end())},
                  {"knots_v", std::vector<double>(x.knots_v.begin(), x.knots_v.end())},
                  {"poles", std::move(poles)},
                  {"base",
                   {{"origin", vector_json(x.origin)},
                    {"u_axis", vector_json(x.u_axis)},
                    {"v_axis", vector_json(x.v_axis)}}}};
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
    if (type == "unknown") return std::nullopt;
    if (type == "bspline") {
      // Ground truth may give the kind alone.
      if (!face.contains("params") || !face["params"].contains("base")) return std::nullopt;
      return bspline_from_json(face["params"]);
    }
    const nlohmann::json& p = face.at("params");
    auto v = [&p](const char* key) { return vector_from(p.at(key), key); };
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
