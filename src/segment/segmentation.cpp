// Segmentation by surface fitting: the whole scan, or a subsample of a large one whose labels are
// carried to every point (the stages are in the segmenter's files).
#include "c2c/segment/segmentation.h"

#include "segmenter.h"

namespace c2c {

using segment_detail::derive_tolerances;
using segment_detail::Segmenter;
using segment_detail::Tolerances;

Segmentation segment_by_fitting(const PointCloud& cloud, const Neighborhoods& graph,
                                const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
                                const SegmentOptions& options, const ProgressFn& progress) {
  const std::size_t n = cloud.size();
  const double degree = graph.size() ? double(graph.ids.size()) / double(graph.size()) : 12.0;
  const Tolerances fine = derive_tolerances(n, stats.spacing, degree, stats, options);
  if (!options.coarse_points || n <= 2 * options.coarse_points)
    return Segmenter(cloud, graph, normals, fine, options).run(progress);
  // The subsample is segmented with the scan's own distance, angle and noise, with its sizes
  // (seed patches, the smallest face, border rings) in its own points.
  const CoarseGraph coarse =
      coarsen(graph, (n + options.coarse_points - 1) / options.coarse_points);
  const std::size_t m = coarse.points.size();
  PointCloud sub;
  std::vector<Eigen::Vector3d> sub_normals;
  sub.positions.reserve(m);
  sub_normals.reserve(m);
  for (PointId i : coarse.points) {
    sub.positions.push_back(cloud.positions[i]);
    sub_normals.push_back(normals[i]);
    if (cloud.has_colors()) sub.colors.push_back(cloud.colors[i]);
  }
  SegmentOptions sub_options = options;
  if (options.min_face_points)
    sub_options.min_face_points = std::max<std::size_t>(10, *options.min_face_points * m / n);
  const double sub_degree = m ? double(coarse.graph.ids.size()) / double(m) : 12.0;
  Tolerances t = derive_tolerances(m, stats.spacing * std::sqrt(double(n) / double(m)), sub_degree,
                                   stats, sub_options);
  t.eps = fine.eps;
  t.cos_max = fine.cos_max;
  t.noise = fine.noise;
  const Segmentation s = Segmenter(sub, coarse.graph, sub_normals, t, sub_options).run(progress);
  return Segmenter(cloud, graph, normals, fine, options).refine_from(s, coarse.cell);
}

}  // namespace c2c
