// The surfaces model search compares, and the pose-invariant facts about them: kind and size
// (radii, half-angle), a direction (plane normal, axis), an anchor (plane, axis line, centre or
// apex), angles and anchor distances between two surfaces; surfaces moved by a rigid pose.
// The seed's "Searching Previously Defined Models" with surfaces in place of its vertices.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c::retrieve {

struct Feature {
  Surface surface;
  double weight = 0;       // model: area; scan: number of points
  std::vector<int> faces;  // model: CAD face ids on this surface; scan: segmentation face ids
  double area = 0;         // model: area; scan: the area its points span on a plane (0: unknown)
};

// Plane normal (outward), cylinder, cone or torus axis; none for a sphere.
std::optional<Eigen::Vector3d> direction(const Surface& s);
// Whether the direction's sense means something: plane normals (outward) and cone axes (apex
// into the cone) do; cylinder and torus axes do not.
bool direction_signed(const Surface& s);

// Angle in degrees between two surfaces' directions, taken acute when either has no sense;
// nullopt when either has no direction.
std::optional<double> angle_between(const Surface& a, const Surface& b);

// Distance between the surfaces' anchors (plane, axis line of a cylinder, centre of a sphere or
// torus, apex of a cone): point-point, point-line, point-plane, line-line (parallel or skew),
// line-plane and plane-plane (0 when they meet).
double anchor_distance(const Surface& a, const Surface& b);

// Same kind and the same radii (within `length_tol`) and half-angle (within `angle_tol_deg`).
bool same_size(const Surface& a, const Surface& b, double length_tol, double angle_tol_deg);

// The surface moved by `pose`.
Surface transformed(const Surface& s, const Eigen::Isometry3d& pose);

}  // namespace c2c::retrieve
