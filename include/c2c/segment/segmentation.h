// Segmentation by surface fitting, after the seed's "Surface-Fitting Based Segmentation" (and Besl
// & Jain 1988): seed patches in smooth neighbourhoods are fitted with every kind (the simplest that
// explains them wins), grown through the adjacency graph while points stay within a distance and a
// normal-angle tolerance of the surface, refitted as they grow (the kind may change: a patch first
// taken for a plane becomes the cylinder it is), then regions on one surface are merged and
// boundary points go to the face that explains them best. Every point keeps its face and residual.
// The tolerances come from ScanStats::noise, a local estimate; where the faces then show clearly
// more noise than it (their residuals' median, read as a Gaussian cut off at the tolerance; the
// point-weighted median over faces, when faces hold half the points or more), the errors are shared
// by neighbouring points, as a depth camera's are, and the scan is segmented again with the noise
// the faces showed (Segmentation::noise): up to three more segmentations, while each shows less
// excess than the one before (a pass that runs out of time is not kept). Where the passes ran,
// twice their noise is tried next, and kept while its faces still show it (within 1.1
// times) and are fewer, up to three doublings (each judged first on an even subsample of 15,000
// points, when there are over twice as many and coarse_points is not 0): an error correlated over
// whole faces (a warp, dents) otherwise leaves fragments that each follow it within the passes'
// noise. An explicit SegmentOptions::tolerance is kept as it is.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/fit/fit_result.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/scan_stats.h"

namespace c2c {

struct SegmentFace {
  std::optional<Surface> surface;  // nullopt: no engineering surface explains the region
  std::vector<PointId> points;
  double rms = 0;
  double max_error = 0;
  // Which rule gave the surface its kind, as the kinds were last settled on the face's points
  // (on the coarse route, the subsample's): the lowest score, a veto on a kind that scored
  // lower, a plane explaining the points about as well, a bend within the systematic error, or
  // the old kind kept. Empty for unknown regions.
  std::string kind_rule;
};

struct Segmentation {
  std::vector<SegmentFace> faces;
  std::vector<int> labels;        // per point: face index, -1 unassigned
  std::vector<double> residuals;  // per point: signed distance to its face (0 when unassigned)
  // The noise sigma the faces were judged against: ScanStats::noise, or more where the faces
  // showed more (errors that neighbouring points share, see segment_by_fitting); after a kept
  // doubling, the error the scan has at the scale of its faces, which the faces show within 1.1
  // times. Snapping, the solid's tolerances and the rescan hints take it.
  double noise = 0;
  std::string noise_rule;  // how `noise` was found, for the report
};

struct SegmentOptions {
  // Distance tolerance; default max(3 noise, 0.2 spacing) from ScanStats.
  std::optional<double> tolerance;
  double max_angle_deg = 25;  // normal deviation allowed while growing
  // Points each PCA normal was estimated over, which sets how far the noise tilts the normals
  // (and so the angle tolerance, at least 3 times that tilt); default the graph's neighbours.
  std::optional<int> normal_neighbours;
  // Points in a seed patch; default max(30, pi (5 noise / spacing)^2): wide against the noise.
  std::optional<int> seed_size;
  // Smallest face kept; default default_min_face_points (max(30, 0.05% of the points)): a 4-mm
  // chamfer's corner triangle on a 50-mm block holds 0.16% of a scan of the whole part.
  std::optional<std::size_t> min_face_points;
  double time_limit_s = 0;  // 0: none; past it, remaining points stay unassigned
  // Scans of more than twice this many points are segmented on an even subsample of about this
  // many (every k-th point, each standing for its cell of the adjacency graph), the labels then
  // carried to every point and the faces' boundaries settled at full resolution (0: never).
  // The fits use at most a few thousand points of a face either way.
  std::size_t coarse_points = 60000;
  // Colour cue (scans with colours only): no region grows across neighbours whose colours differ
  // by more than color_edge (Euclidean, 0-255 per channel), and faces of clearly different mean
  // colour are not merged or dissolved into each other (a label painted on a plane stays a face).
  bool use_color = false;
  double color_edge = 40;
};

// A face's rms and largest absolute residual, from the per-point `residuals` of its points.
void set_face_errors(SegmentFace& face, const std::vector<double>& residuals);

// SegmentOptions::min_face_points' default for a scan of n points.
std::size_t default_min_face_points(std::size_t n);

Segmentation segment_by_fitting(const PointCloud& cloud, const Neighborhoods& graph,
                                const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
                                const SegmentOptions& options = {},
                                const ProgressFn& progress = {});

}  // namespace c2c
