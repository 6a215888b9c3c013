// Relation snapping: designed parts have exact angles, shared axes, equal radii and tangent
// blends, and CAD edges need them exact. Near-relations between fitted faces are detected with
// thresholds in degrees and in multiples of the noise, then honoured exactly by one joint
// constrained least-squares re-fit of all faces (GlobFit-style: Gauss-Newton on the points'
// orthogonal distances with the relations as equality constraints, solved through the KKT
// system). A relation that would push a face's points out of tolerance is dropped and the fit
// repeated, so every kept relation costs at most a small, reported growth of the residual.
#pragma once
#include <Eigen/Core>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c {

enum class RelationKind {
  kParallel,
  kPerpendicular,
  kCoplanar,
  kCoaxial,
  kConcentric,
  kEqualRadius,
  kTangent,
  kIntersectingAxes,  // two non-parallel axes (cylinders, cones, tori) through one point: a tee, a
                      // cross bore
};
std::string relation_name(RelationKind k);  // "parallel", "perpendicular", ..., "intersecting_axes"

struct Relation {
  RelationKind kind;
  int a = -1, b = -1;  // face indices
};

struct SnapFace {
  Surface surface;  // analytic: B-spline faces take part in no relation (Error(kInternal))
  std::span<const Eigen::Vector3d> points;
};

struct SnapOptions {
  double noise = 0;      // scan noise (sigma); required
  double angle_deg = 3;  // parallel / perpendicular / tangent-direction threshold
  // Coplanar, coaxial, concentric, equal radius, tangent: in noise units
  double distance_sigmas = 4;
  // A face's rms may grow to sqrt(rms^2 + (growth_sigmas noise)^2) at most.
  double growth_sigmas = 0.5;
  std::size_t max_points_per_face = 800;  // the fit uses an even subsample
  // Face pairs that touch: tangency is only sought there
  std::vector<std::pair<int, int>> adjacent;
  // Past this many seconds of re-fitting, no relation is snapped and the fits stay as they were.
  double time_limit_s = 20;
};

struct SnapResult {
  std::vector<Surface> surfaces;              // snapped, in input order
  std::vector<Relation> relations;            // kept
  std::vector<Relation> dropped;              // detected but not honoured
  std::vector<double> rms_before, rms_after;  // per face, on the subsample
};

SnapResult snap_relations(const std::vector<SnapFace>& faces, const SnapOptions& options);

}  // namespace c2c
