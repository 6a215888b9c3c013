// PointCloud: scan points in input order with optional normals, colours, intensities, extra
// per-point attributes, the scanner's organised grid (when the scan has one) and triangles (scan
// meshes).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace c2c {

using PointId = std::int32_t;
using Rgb = std::array<std::uint8_t, 3>;
using Triangle = std::array<PointId, 3>;

// A scanner's row/column structure. Missing returns are not points: each point records its pixel
// (row * width + col), so neighbours in the grid can be found and the image rebuilt.
struct GridShape {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> pixel;  // one per point, all distinct
};

struct PointCloud {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> normals;                   // empty or one per point
  std::vector<Rgb> colors;                                // empty or one per point
  std::vector<float> intensities;                         // empty or one per point
  std::map<std::string, std::vector<double>> attributes;  // e.g. "label"; each one per point
  std::optional<GridShape> grid;
  std::vector<Triangle> triangles;               // scan mesh faces, empty for a bare cloud
  std::optional<Eigen::Vector3d> sensor_origin;  // where the scanner stood, when the file says

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_colors() const { return !colors.empty(); }
  bool has_intensities() const { return !intensities.empty(); }
  bool is_mesh() const { return !triangles.empty(); }
  // Where the scanner stood: the sensor origin the file gives, else the origin of an organised
  // grid (a range image is in its camera's frame); none for an unorganised cloud without one.
  std::optional<Eigen::Vector3d> scanner_position() const;

  // Checks that every optional per-point array has size() entries and every triangle and grid
  // pixel is in range; throws c2c::Error(kInternal) naming what is inconsistent.
  void check_consistent() const;
};

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return max - min; }
  double diagonal() const { return extent().norm(); }
};

BoundingBox bounding_box(std::span<const Eigen::Vector3d> points);

// The point ids in Z-order (Morton order of the points quantised over their bounding box): points
// near each other in space come near each other in the order. Deterministic (ties by id).
std::vector<PointId> spatial_order(const std::vector<Eigen::Vector3d>& points);

// The cloud with its points in `order`: point k of the result is point order[k] of `cloud`,
// with everything that belongs to it (normals, colours, intensities, attributes, grid pixel);
// triangles are renumbered. `order` must be a permutation of the point ids.
PointCloud permuted(const PointCloud& cloud, std::span<const PointId> order);

}  // namespace c2c
