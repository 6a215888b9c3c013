// General quadrics, the seed's way (section "Quadric Fitting"): SVD least squares with reduced
// basis functions (each term in turn moved to the right-hand side with coefficient 1, the winner
// chosen by the summed first-order geometric distance |Q| / |grad Q|), in the simple basis or
// Pratt's alternative (x^2 + y^2 + z^2, x^2 - y^2, y^2 - z^2); Taubin's normalised fit for
// comparison; and the seed's parameter extraction ("Determination of Surface Parameters").
// Departure from the seed: points are centred and scaled to unit rms radius before fitting, so
// the result does not depend on where the part sits or on its units.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c {

// Q(x) = x^T A x + 2 b^T x + d, with A symmetric.
struct Quadric {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  double d;
  double value(const Eigen::Vector3d& x) const { return x.dot(a * x) + 2 * b.dot(x) + d; }
  Eigen::Vector3d gradient(const Eigen::Vector3d& x) const { return 2 * (a * x + b); }
  // First-order (Sampson) distance |Q| / |grad Q|.
  double approx_distance(const Eigen::Vector3d& x) const;
};

enum class QuadricBasis { kSimple, kPratt };

std::optional<Quadric> fit_quadric_seed(std::span<const Eigen::Vector3d> points,
                                        QuadricBasis basis);
std::optional<Quadric> fit_quadric_taubin(std::span<const Eigen::Vector3d> points);

// The sphere, cylinder and cone the quadric stands for, each only when its parameters are
// reasonable (real, positive radius, an angle in range); `points` orient cone axes into the cone.
std::vector<Surface> quadric_surfaces(const Quadric& q, std::span<const Eigen::Vector3d> points);

}  // namespace c2c
