// The CGAL peer of bench/segmentation_bench.cpp (its header says what the peer gets): Efficient
// RANSAC (Schnabel et al. 2007) on normals it estimates itself or is given, with one setting of
// its parameters, and the grid the benchmark sweeps them over.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "c2c/eval/segmentation_metrics.h"

namespace c2c::bench {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Point, normal, and index in the scan (MST orientation reorders the points).
using Pwn = std::tuple<Kernel::Point_3, Kernel::Vector_3, std::size_t>;
using PointMap = CGAL::Nth_of_tuple_property_map<0, Pwn>;
using NormalMap = CGAL::Nth_of_tuple_property_map<1, Pwn>;
using Traits =
    CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, std::vector<Pwn>, PointMap, NormalMap>;
using Ransac = CGAL::Shape_detection::Efficient_RANSAC<Traits>;
namespace sd = CGAL::Shape_detection;
using V = Eigen::Vector3d;

inline V vec(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
inline V vec(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

inline std::optional<c2c::Surface> to_surface(const sd::Shape_base<Traits>* s) {
  if (auto* p = dynamic_cast<const sd::Plane<Traits>*>(s)) {
    const V n = vec(p->plane_normal()).normalized();
    return c2c::Plane{-p->d() * n, n};
  }
  if (auto* c = dynamic_cast<const sd::Cylinder<Traits>*>(s))
    return c2c::Cylinder{vec(c->axis().point()), vec(c->axis().to_vector()).normalized(),
                         c->radius()};
  if (auto* c = dynamic_cast<const sd::Sphere<Traits>*>(s))
    return c2c::Sphere{vec(c->center()), c->radius()};
  if (auto* c = dynamic_cast<const sd::Cone<Traits>*>(s))
    return c2c::Cone{vec(c->apex()), vec(c->axis()).normalized(), c->angle()};
  if (auto* c = dynamic_cast<const sd::Torus<Traits>*>(s))
    return c2c::Torus{vec(c->center()), vec(c->axis()).normalized(), c->major_radius(),
                      c->minor_radius()};
  return std::nullopt;
}

enum class PeerNormals { kPca, kJetMst };

inline const char* normals_name(PeerNormals n) {
  return n == PeerNormals::kPca ? "PCA normals, no orientation" : "jet normals, MST orientation";
}

// The noise scale epsilon is a multiple of, as a fraction of the diagonal (see
// segmentation_bench.cpp's header).
inline double sigma_prime(double noise) { return std::max(noise, 0.001); }

// One setting of the peer; lengths as fractions of the scan's bbox diagonal.
struct PeerSetting {
  int k = 18;  // neighbours of each normal (and of the MST orientation)
  double sigmas = 3;
  double epsilon = 0.006;
  double cluster_epsilon = 0.015;
  double normal_threshold = 0.85;

  std::string describe(std::optional<PeerNormals> normals) const {
    std::ostringstream s;
    s << std::setprecision(3);
    if (normals) s << normals_name(*normals) << ", k " << k << "; ";
    s << "epsilon " << sigmas << " sigma' = " << epsilon << " d, cluster_epsilon "
      << cluster_epsilon << " d, normal_threshold " << normal_threshold;
    return s.str();
  }
};

inline PeerSetting default_setting(double noise) {
  return {.k = 18, .sigmas = 3, .epsilon = 3 * sigma_prime(noise)};
}

// The sweep's grid, k outermost (the normals are estimated once per k).
inline std::vector<PeerSetting> sweep_grid(double noise) {
  std::vector<PeerSetting> grid;
  for (int k : {12, 24})
    for (double m : {2.0, 3.0, 4.5})
      for (double cluster : {0.01, 0.02})
        for (double threshold : {0.8, 0.9})
          grid.push_back({k, m, m * sigma_prime(noise), cluster, threshold});
  return grid;
}

struct Timed {
  c2c::eval::Labelled labels;
  double normals_s = 0, orient_s = 0, detect_s = 0;
  std::vector<V> normals;  // cloud2cad's, oriented
  double total() const { return normals_s + orient_s + detect_s; }
};

inline double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The peer's input: positions, and the `given` normals or zero ones to estimate.
inline std::vector<Pwn> peer_points(const std::vector<V>& positions, const std::vector<V>* given) {
  std::vector<Pwn> pts(positions.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const V g = given ? (*given)[i] : V::Zero();
    pts[i] = {Kernel::Point_3(positions[i].x(), positions[i].y(), positions[i].z()),
              Kernel::Vector_3(g.x(), g.y(), g.z()), i};
  }
  return pts;
}

inline const auto kPeerParams = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());

inline void estimate_peer_normals(std::vector<Pwn>& pts, PeerNormals kind, int k, Timed& out) {
  auto t0 = std::chrono::steady_clock::now();
  if (kind == PeerNormals::kPca) {
    CGAL::pca_estimate_normals<CGAL::Parallel_if_available_tag>(pts, k, kPeerParams);
    out.normals_s = since(t0);
    return;
  }
  CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(pts, k, kPeerParams);
  out.normals_s = since(t0);
  t0 = std::chrono::steady_clock::now();
  CGAL::mst_orient_normals(pts, k, kPeerParams);
  out.orient_s = since(t0);
}

// Efficient RANSAC on points with normals; its random draws seeded with `seed`.
inline void detect(std::vector<Pwn>& pts, double diagonal, const PeerSetting& s, bool tori,
                   unsigned seed, Timed& out) {
  const auto t0 = std::chrono::steady_clock::now();
  CGAL::get_default_random() = CGAL::Random(seed);
  Ransac ransac;
  ransac.set_input(pts);
  ransac.add_shape_factory<sd::Plane<Traits>>();
  ransac.add_shape_factory<sd::Sphere<Traits>>();
  ransac.add_shape_factory<sd::Cylinder<Traits>>();
  ransac.add_shape_factory<sd::Cone<Traits>>();
  if (tori) ransac.add_shape_factory<sd::Torus<Traits>>();
  Ransac::Parameters p;
  p.probability = 0.05;
  p.min_points = std::max<std::size_t>(10, pts.size() / 200);
  p.epsilon = s.epsilon * diagonal;
  p.cluster_epsilon = s.cluster_epsilon * diagonal;
  p.normal_threshold = s.normal_threshold;
  ransac.detect(p);
  out.detect_s = since(t0);
  out.labels.labels.assign(pts.size(), -1);
  out.labels.surfaces.clear();
  int id = 0;
  for (const auto& shape : ransac.shapes()) {
    for (std::size_t k : shape->indices_of_assigned_points())
      out.labels.labels[std::get<2>(pts[k])] = id;
    out.labels.surfaces[id] = to_surface(shape.get());
    ++id;
  }
}

// CGAL's pipeline: its normals, then Efficient RANSAC; or, with `given` normals, Efficient RANSAC
// alone on them.
inline Timed run_cgal(const std::vector<V>& positions, double diagonal, const PeerSetting& s,
                      bool tori, PeerNormals normals, unsigned seed,
                      const std::vector<V>* given = nullptr) {
  Timed out;
  std::vector<Pwn> pts = peer_points(positions, given);
  if (!given) estimate_peer_normals(pts, normals, s.k, out);
  detect(pts, diagonal, s, tori, seed, out);
  return out;
}

}  // namespace c2c::bench
