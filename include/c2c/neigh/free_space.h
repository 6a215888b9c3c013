// Where a scan leaves space open: an occupancy grid of its points, and rays marched through it.
// A scanner sees a surface from the open side, so a ray from a surface point along its outward
// normal leaves the scan without meeting other points, where one along the inward normal often
// meets the part's far side or the table under it. This decides the sense of normals that were
// only propagated (no scanner position known).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <unordered_set>
#include <vector>

#include "c2c/core/point_cloud.h"

namespace c2c {

// The share of one face's rays that must tell its sense: most of a part's face's rays cross the
// part or the table under it, where a table's rays are open both ways and a few meet stray points
// above it (mixed pixels at the objects' outlines).
inline constexpr double kFaceSenseShare = 0.2;

class FreeSpace {
 public:
  // Cells of `cell` (two point spacings is right: rays pass no gap between samples of a
  // surface). An empty grid (no points, or a box of more than 2^20 cells a side) reports nothing.
  FreeSpace(const std::vector<Eigen::Vector3d>& points, double cell);

  // Whether a ray from p along the unit direction d, starting three cells off p, leaves the
  // points' box without crossing a surface: a run of at most four occupied cells along it (a
  // longer run is a surface the ray runs along, which it passes).
  bool escapes(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const;

  // Which way the normals of `ids` (consistent with each other) point, by the rays along them and
  // against them from an even sample of `samples` to twice as many of the points: +1 when more
  // point to the open side (their ray escapes and the opposite one does not) than away from it,
  // three to one, by at least ten rays and the share `min_decided` of them; -1 for the opposite; 0
  // when the rays do not tell (a sheet, open on both sides, or one where stray points block a few).
  int sense(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
            std::span<const PointId> ids, double min_decided, std::size_t samples = 1000) const;

 private:
  std::uint64_t key(const Eigen::Vector3d& p) const;
  double cell_ = 0;
  Eigen::Vector3d lo_, hi_;
  std::unordered_set<std::uint64_t> occupied_;
};

}  // namespace c2c
