// Scenes: the support that objects stand on (a table, a floor, a turntable) and the objects on
// it, found in a segmentation, after the seed's two-cinderblock example. The support is a large
// plane (its fragments, which objects in front of it cut apart, taken together) with most other
// points within its outline on the side it is seen from (a floor beyond a table's edge is
// neither above nor below it), seen around what stands on it and not under it: that tells
// a table from a part's own face, which looks away from the part and lies inside its footprint. The
// objects are the connected surfaces above it and inside its outline (through the adjacency graph,
// whose breaks at depth jumps separate what only looks adjacent in a range image), split further
// where two faces meet in a concave crease, as two things that touch do (after LCCP, Stein et al.
// 2014).
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/fit/surface.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/scan_stats.h"
#include "c2c/segment/segmentation.h"

namespace c2c {

struct SceneOptions {
  // The support, its fragments together, holds at least this share of the points ...
  double min_support_share = 0.15;
  // ... is seen from above: at least this share of its points' normals (out of the material)
  // turn toward what stands on it (a part's own face looks away from the part's body) ...
  double min_facing_share = 0.8;
  // ... and at most this share of its points under what stands on it (inside the footprints).
  double max_covered_share = 0.2;
  // Smallest object, in points; default max(50, 0.1% of the points).
  std::optional<std::size_t> min_object_points;
  // Smallest face: a face on several objects keeps a part of at least this many points on each
  // as a face of its own; default the segmenter's (default_min_face_points).
  std::optional<std::size_t> min_face_points;
};

struct SceneObject {
  std::vector<int> faces;       // segmentation face ids, ascending
  std::vector<PointId> points;  // ascending
};

struct Scene {
  int support = -1;                  // the support's segmentation face id
  Plane plane;                       // the support's plane, its normal toward the objects
  std::vector<SceneObject> objects;  // largest first
  std::vector<int> object_of;        // per point: object id, -1 the support, -2 neither
};

// `normals` per point, oriented out of the material. The support and the objects on it, or nullopt
// when the scan shows no support with something on it (a single part on its own; `seg` is then
// unchanged). With a scene, a face on several objects becomes a face of each (the new faces after
// the others; parts under `min_face_points` unassigned), and the support's fragments become one
// face of `seg` with one plane fitted to all their points (the faces after each merged fragment
// move down an id).
std::optional<Scene> find_scene(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Eigen::Vector3d>& normals,
                                const Neighborhoods& graph, Segmentation& seg,
                                const ScanStats& stats, const SceneOptions& options = {});

}  // namespace c2c
