// A fitted face in the report schema of ARCHITECTURE.md: {"type", "params", "points", "rms",
// "max_error", "std_errors"}.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "c2c/fit/fit_result.h"

namespace c2c {

nlohmann::json vector_json(const Eigen::Vector3d& v);
nlohmann::json surface_params_json(const Surface& s);
nlohmann::json face_json(const FitResult& r);

// The surface a report face (or ground-truth face) describes: nullopt for "unknown" and for a
// "bspline" without params (ground truth may give the kind alone). A B-spline's params are
// {"degrees": [3, 3], "knots_u", "knots_v", "poles": rows along u of [x, y, z], "base": {"origin",
// "u_axis", "v_axis"}}, its poles over the knots' Greville abscissae of the base plane. Throws
// c2c::Error(kFormat) naming `where` when the params are malformed.
std::optional<Surface> surface_from_json(const nlohmann::json& face, const std::string& where);

}  // namespace c2c
