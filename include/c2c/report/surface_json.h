// A fitted face in the report schema of ARCHITECTURE.md: {"type", "params", "points", "rms",
// "max_error", "std_errors"}.
#pragma once

#include <nlohmann/json.hpp>

#include "c2c/fit/fit_result.h"

namespace c2c::report {

nlohmann::json vector_json(const Eigen::Vector3d& v);
nlohmann::json surface_params_json(const Surface& s);
nlohmann::json face_json(const FitResult& r);

}  // namespace c2c::report
