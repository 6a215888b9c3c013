// Normal estimation (PCA of each neighbourhood) and consistent orientation, by minimum spanning
// tree propagation (Hoppe et al. 1992, "Surface reconstruction from unorganized points") or
// toward a viewpoint (the scanner origin of a range scan).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/neigh/free_space.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/scan_stats.h"

namespace c2c {

class KnnIndex;

// One unit normal per point: the eigenvector of the smallest eigenvalue of the covariance of the
// point and its neighbours in `graph`. Orientation is arbitrary (see orient_*). Also returns, per
// point, the surface variation lambda0 / (lambda0 + lambda1 + lambda2) when `variation` is given.
std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              const Neighborhoods& graph,
                                              std::vector<float>* variation = nullptr,
                                              const ProgressFn& progress = {});

// The same from the k nearest neighbours of each point, queried on the fly: no graph of them is
// stored (k = 64 on a 1M-point scan would take 256 MB). With `graph`, the same queries also give
// the kNN graph of graph_options.k (at most k) neighbours, as knn_graph() would build it: one
// pass over the k-d tree instead of two.
std::vector<Eigen::Vector3d> estimate_normals(const std::vector<Eigen::Vector3d>& points,
                                              const KnnIndex& index, int k,
                                              const ProgressFn& progress = {},
                                              Neighborhoods* graph = nullptr,
                                              const KnnGraphOptions& graph_options = {});

// Flips normals so that neighbours agree, propagating along a minimum spanning tree of the graph
// weighted by 1 - |n_i . n_j|. With `fixed` (one flag a point), the flagged points keep their
// sense and the others reached from them take it, and each connected component without a fixed
// point keeps the sense of its highest point; without, each component starts from its point of
// largest z, whose normal is made to point to +z (outward for a part resting on a table seen
// from above).
void orient_normals_mst(const std::vector<Eigen::Vector3d>& points, const Neighborhoods& graph,
                        std::vector<Eigen::Vector3d>& normals, const ProgressFn& progress = {},
                        const std::vector<char>* fixed = nullptr);

// orient_normals_mst, then all normals flipped where that makes them point out of the material:
// to the side from which rays through `free` leave the scan (the side a scanner saw the surfaces
// from), or where the rays do not tell (a sheet), away from the centroid.
void orient_normals_outward(const std::vector<Eigen::Vector3d>& points, const Neighborhoods& graph,
                            const FreeSpace& free, std::vector<Eigen::Vector3d>& normals,
                            const ProgressFn& progress = {});

// Flips each normal to face `viewpoint`.
void orient_normals_toward(const std::vector<Eigen::Vector3d>& points,
                           const Eigen::Vector3d& viewpoint, std::vector<Eigen::Vector3d>& normals);

// Neighbours a PCA normal should use on this scan: 12, or as many as reach four noise sigmas
// (pi (4 sigma / spacing)^2) when the noise is large against the spacing, at most 64.
int normal_neighbours(const ScanStats& stats);

struct ScanNormalOptions {
  bool reestimate = false;                   // ignore normals the file carries
  std::optional<Eigen::Vector3d> viewpoint;  // orient toward it (default: the scanner, if known)
};

// The normals a pipeline should use: the file's own (normalised) when it has valid ones, else
// PCA normals over `graph`, oriented toward the viewpoint, or toward the scanner origin for an
// organised range scan, or by orient_normals_outward for anything else.
std::vector<Eigen::Vector3d> scan_normals(const PointCloud& cloud, const Neighborhoods& graph,
                                          const ScanNormalOptions& options = {},
                                          const ProgressFn& progress = {});

}  // namespace c2c
