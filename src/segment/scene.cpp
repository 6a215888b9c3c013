#include "c2c/segment/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>

#include "c2c/core/convex_hull.h"
#include "c2c/core/union_find.h"
#include "c2c/fit/fit_primitives.h"

namespace c2c {

namespace {

constexpr double kFragmentDeg = 5;  // a fragment's normal within this of the support's
// Two faces meet in a concave crease where over kConcaveShare of the graph edges between them (at
// least kCreaseEdges) see the normals turn toward each other by over kConcave (the change of the
// unit normal per unit step along the edge: 0.1 is a crease of about 6 degrees). On the mOSD
// Kinect scenes, two objects that touch give shares of 0.84 to 0.89; the creases within an object
// (a box's edges, a cup's rim, a can's lid) up to 0.54 over 100 edges or more.
constexpr double kConcave = 0.1;
constexpr double kConcaveShare = 2.0 / 3;
constexpr std::size_t kCreaseEdges = 3;
// Points are joined into one object through graph edges of at most this many point spacings, or
// within one fitted face (pieces_above).
constexpr double kReachSpacings = 6;
// Across a concave crease, one thing rests on the other (a boss on a plate) when at least this
// share of its footprint lies inside the other's.
constexpr double kRestsShare = 0.7;

// A support candidate: a plane face with its fragments, and how the other points lie about it.
struct Candidate {
  std::vector<int> faces;  // ascending
  Plane plane;
  double tolerance = 0;
  std::vector<double> height;  // per point, along plane.normal
  Eigen::Vector3d u, v;        // the plane's frame: flat() gives a point's place in it
  std::vector<Eigen::Vector2d> sample, outline;  // a subsample of its points, their convex hull
  // Of the other points whose footprint lies within its outline (to the tolerance): how many are
  // above it and below it.
  std::size_t points = 0, above = 0, below = 0;
  // Share of its points whose normal (out of the material) turns up, toward what is above it.
  double facing_up = 0;

  Eigen::Vector2d flat(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - plane.point;
    return {d.dot(u), d.dot(v)};
  }
};

double median_abs_distance(const Plane& plane, const std::vector<Eigen::Vector3d>& points,
                           const std::vector<PointId>& ids) {
  std::vector<double> d;
  const std::size_t step = std::max<std::size_t>(1, ids.size() / 2000);
  for (std::size_t k = 0; k < ids.size(); k += step)
    d.push_back(std::abs(plane.normal.dot(points[ids[k]] - plane.point)));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// Face f with the plane faces that continue it (parallel, and on it within the tolerance), one
// plane fitted to them all, and every point's height over it (the side most points are on up).
std::optional<Candidate> candidate(int f, const std::vector<Eigen::Vector3d>& points,
                                   const std::vector<Eigen::Vector3d>& normals,
                                   const Segmentation& seg, const ScanStats& stats) {
  const Plane& seed = std::get<Plane>(*seg.faces[f].surface);
  Candidate c;
  c.tolerance = std::max({4 * seg.faces[f].rms, 3 * seg.noise, 2 * stats.spacing});
  const double cos_near = std::cos(kFragmentDeg * std::numbers::pi / 180);
  std::vector<Eigen::Vector3d> on;
  for (std::size_t g = 0; g < seg.faces.size(); ++g) {
    const SegmentFace& face = seg.faces[g];
    const Plane* p = face.surface ? std::get_if<Plane>(&*face.surface) : nullptr;
    if (!p || face.points.empty() || std::abs(p->normal.dot(seed.normal)) < cos_near) continue;
    if (static_cast<int>(g) != f && median_abs_distance(seed, points, face.points) > c.tolerance)
      continue;
    c.faces.push_back(static_cast<int>(g));
    for (PointId i : face.points) on.push_back(points[i]);
  }
  const std::optional<FitResult> fit = fit_plane(on);
  if (!fit) return std::nullopt;
  c.plane = std::get<Plane>(fit->surface);
  c.points = on.size();
  orthonormal_frame(c.plane.normal, c.u, c.v);
  const std::size_t step = std::max<std::size_t>(1, on.size() / 5000);
  for (std::size_t k = 0; k < on.size(); k += step) c.sample.push_back(c.flat(on[k]));
  c.outline = convex_hull(c.sample);
  std::vector<char> member(seg.faces.size(), 0);
  for (int g : c.faces) member[g] = 1;
  c.height.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    c.height[i] = c.plane.normal.dot(points[i] - c.plane.point);
    if ((seg.labels[i] >= 0 && member[seg.labels[i]]) || std::abs(c.height[i]) <= c.tolerance ||
        !inside_hull(c.outline, c.flat(points[i]), -c.tolerance))
      continue;
    ++(c.height[i] > 0 ? c.above : c.below);
  }
  if (c.below > c.above) {
    c.plane.normal = -c.plane.normal;
    for (double& h : c.height) h = -h;
    std::swap(c.above, c.below);
  }
  std::size_t up = 0, all = 0;
  for (int g : c.faces)
    for (PointId i : seg.faces[g].points) {
      up += normals[i].dot(c.plane.normal) > 0;
      ++all;
    }
  c.facing_up = all > 0 ? double(up) / double(all) : 0;
  return c;
}

// What stands above the support: the connected pieces of the points over it (not on it) through
// the graph, as each point's piece root (-1 for points not above it). An edge joins only when it
// is at most `reach` long, or within one fitted face: a sparse stray point (a mixed pixel in
// mid-air between two objects, its nearest neighbours on both; a face of no kind made of such
// points) joins nothing.
std::vector<int> pieces_above(const Candidate& c, const std::vector<Eigen::Vector3d>& points,
                              const Neighborhoods& graph, const Segmentation& seg, double reach) {
  const std::size_t n = c.height.size();
  std::vector<char> member(seg.faces.size(), 0);
  for (int g : c.faces) member[g] = 1;
  auto above = [&](std::size_t i) {
    return (seg.labels[i] < 0 || !member[seg.labels[i]]) && c.height[i] > c.tolerance;
  };
  auto fitted = [&](std::size_t i) {
    return seg.labels[i] >= 0 && seg.faces[seg.labels[i]].surface.has_value();
  };
  UnionFind pieces(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!above(i)) continue;
    for (PointId j : graph.of(i))
      if (above(j) && ((fitted(i) && seg.labels[j] == seg.labels[i]) ||
                       (points[j] - points[i]).squaredNorm() <= reach * reach))
        pieces.join(static_cast<int>(i), j);
  }
  std::vector<int> out(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (above(i)) out[i] = pieces.find(static_cast<int>(i));
  return out;
}

// What stands on the support: the pieces whose footprint (their points in its plane) lies
// mostly inside its outline (the convex hull of its points); the others (a wall behind a table,
// the floor below it, what lies beyond it) leave `piece`. Returns the share of the support's
// points under what stands on it, inside the footprint's hull of a piece of at least `min_piece`
// points by more than the tolerance: a table is seen around the things on it, never under them,
// where a part's own face lies inside the part's footprint (its bottom under its top, its top
// within the outline of its sides).
double standing_on(const Candidate& c, const std::vector<Eigen::Vector3d>& points,
                   std::vector<int>& piece, std::size_t min_piece) {
  std::map<int, std::vector<Eigen::Vector2d>> footprint;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (piece[i] >= 0) footprint[piece[i]].push_back(c.flat(points[i]));
  std::vector<std::vector<Eigen::Vector2d>> hulls;
  std::vector<char> off(points.size(), 0);
  for (auto& [root, at] : footprint) {
    const auto inside = std::count_if(
        at.begin(), at.end(), [&](const Eigen::Vector2d& q) { return inside_hull(c.outline, q); });
    if (2 * static_cast<std::size_t>(inside) < at.size())
      off[root] = 1;
    else if (at.size() >= min_piece)
      hulls.push_back(convex_hull(std::move(at)));
  }
  for (int& p : piece)
    if (p >= 0 && off[p]) p = -1;
  std::size_t under = 0;
  for (const Eigen::Vector2d& q : c.sample)
    under += std::any_of(hulls.begin(), hulls.end(),
                         [&](const auto& h) { return inside_hull(h, q, c.tolerance); });
  return c.sample.empty() ? 1 : double(under) / double(c.sample.size());
}

// The support's fragments made one face (where the first of them was), fitted with its plane;
// returns each old face id's new one.
std::vector<int> merge_support(Segmentation& seg, const Candidate& c,
                               const std::vector<Eigen::Vector3d>& points) {
  auto in_support = [&c](std::size_t g) {
    return std::binary_search(c.faces.begin(), c.faces.end(), static_cast<int>(g));
  };
  SegmentFace support;
  support.surface = c.plane;
  std::size_t largest = 0;
  for (int g : c.faces)
    if (seg.faces[g].points.size() > largest)
      largest = seg.faces[g].points.size(), support.kind_rule = seg.faces[g].kind_rule;
  std::vector<int> id(seg.faces.size(), -1);
  std::vector<SegmentFace> faces;
  for (std::size_t g = 0; g < seg.faces.size(); ++g) {
    if (in_support(g) && static_cast<int>(g) != c.faces.front()) continue;
    id[g] = static_cast<int>(faces.size());
    faces.push_back(in_support(g) ? SegmentFace{} : std::move(seg.faces[g]));
  }
  const int s = id[c.faces.front()];
  for (int g : c.faces) id[g] = s;
  for (std::size_t i = 0; i < seg.labels.size(); ++i) {
    if (seg.labels[i] < 0) continue;
    seg.labels[i] = id[seg.labels[i]];
    if (seg.labels[i] != s) continue;
    support.points.push_back(static_cast<PointId>(i));
    seg.residuals[i] = c.plane.normal.dot(points[i] - c.plane.point);
  }
  set_face_errors(support, seg.residuals);
  faces[s] = std::move(support);
  seg.faces = std::move(faces);
  return id;
}

// The support: the largest plane face (with its fragments) that passes SceneOptions' tests, and
// the pieces above it (pieces_above); nullopt when none does.
std::optional<std::pair<Candidate, std::vector<int>>> choose_support(
    const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
    const Neighborhoods& graph, const Segmentation& seg, const ScanStats& stats,
    const SceneOptions& opt, std::size_t min_object) {
  const std::size_t n = points.size();
  // Plane faces large enough to be (a fragment of) the support, largest first.
  std::vector<int> planes;
  for (std::size_t f = 0; f < seg.faces.size(); ++f)
    if (seg.faces[f].surface && std::holds_alternative<Plane>(*seg.faces[f].surface) &&
        seg.faces[f].points.size() >= n / 20)
      planes.push_back(static_cast<int>(f));
  std::stable_sort(planes.begin(), planes.end(), [&](int a, int b) {
    return seg.faces[a].points.size() > seg.faces[b].points.size();
  });
  for (int f : planes) {
    std::optional<Candidate> c = candidate(f, points, normals, seg, stats);
    if (!c || double(c->points) < opt.min_support_share * double(n) || c->above < min_object ||
        c->facing_up < opt.min_facing_share)
      continue;
    std::vector<int> pieces = pieces_above(*c, points, graph, seg, kReachSpacings * stats.spacing);
    if (standing_on(*c, points, pieces, min_object) <= opt.max_covered_share)
      return std::make_pair(std::move(*c), std::move(pieces));
  }
  return std::nullopt;
}

// Each face off the support goes to the piece most of its points above the support are in (-1:
// none of them is).
std::vector<int> piece_of_faces(const Segmentation& seg, const std::vector<int>& pieces,
                                const std::vector<char>& in_support) {
  std::vector<int> out(seg.faces.size(), -1);
  for (std::size_t f = 0; f < seg.faces.size(); ++f) {
    if (in_support[f]) continue;
    std::vector<int> roots;
    for (PointId i : seg.faces[f].points)
      if (pieces[i] >= 0) roots.push_back(pieces[i]);
    std::sort(roots.begin(), roots.end());
    std::size_t best = 0;
    for (std::size_t a = 0; a < roots.size();) {
      std::size_t b = a;
      while (b < roots.size() && roots[b] == roots[a]) ++b;
      if (b - a > best) best = b - a, out[f] = roots[a];
      a = b;
    }
  }
  return out;
}

// A face whose points lie in several pieces (the sides of two parts in a row that one plane
// passes through) becomes one face a piece where the piece is an object without it (at least
// `min_object` points of other faces or of none): its largest part keeps the face, every other
// such part of at least `min_face` points is a face of its own on the same surface, and smaller
// ones leave it (`near` then gives them the nearest face of their piece). Left whole, the face
// went to one piece with all its points: an L-bracket beside a block as wide lost both its end
// faces to the block, and its plates, then joined only at their concave crease, came apart. A
// part that is all its piece holds (a face seen on both sides of something in front of it) stays.
void split_across_pieces(Segmentation& seg, const std::vector<int>& pieces,
                         const std::vector<char>& in_support, std::size_t min_object,
                         std::size_t min_face) {
  std::map<int, std::size_t> piece_size;
  for (int p : pieces)
    if (p >= 0) ++piece_size[p];
  const std::size_t nf = seg.faces.size();
  for (std::size_t f = 0; f < nf; ++f) {
    if (in_support[f]) continue;
    std::map<int, std::vector<PointId>> parts;  // by piece root, ascending: deterministic
    for (PointId i : seg.faces[f].points)
      if (pieces[i] >= 0) parts[pieces[i]].push_back(i);
    if (parts.size() < 2) continue;
    const int keeps =
        std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) {
          return a.second.size() < b.second.size();
        })->first;
    bool split = false;
    for (auto& [piece, ids] : parts) {
      if (piece == keeps || piece_size[piece] < min_object + ids.size()) continue;
      split = true;
      if (ids.size() < min_face) {
        for (PointId i : ids) seg.labels[i] = -1, seg.residuals[i] = 0;
        continue;
      }
      SegmentFace part = seg.faces[f];
      part.points = std::move(ids);
      for (PointId i : part.points) seg.labels[i] = static_cast<int>(seg.faces.size());
      if (part.surface) set_face_errors(part, seg.residuals);  // unknown: no residuals
      seg.faces.push_back(std::move(part));
    }
    if (!split) continue;
    std::vector<PointId>& own = seg.faces[f].points;
    std::erase_if(own, [&](PointId i) { return seg.labels[i] != static_cast<int>(f); });
    if (seg.faces[f].surface) set_face_errors(seg.faces[f], seg.residuals);
  }
}

// How the faces of the pieces meet: `near` gives each point above the support its face, or the
// nearest face point's through the graph (-1: none); per pair of faces of one piece (by `near`),
// the graph edges between them, and how many of those turn concave.
struct Creases {
  std::vector<int> near;
  std::map<std::pair<int, int>, std::pair<std::size_t, std::size_t>> edges;  // all, concave
};

Creases find_creases(const std::vector<Eigen::Vector3d>& points,
                     const std::vector<Eigen::Vector3d>& normals, const Neighborhoods& graph,
                     const Segmentation& seg, const std::vector<int>& pieces,
                     const std::vector<int>& piece_of_face) {
  const std::size_t n = points.size();
  Creases out{std::vector<int>(n, -1), {}};
  std::vector<int>& near = out.near;
  std::vector<PointId> queue;
  for (std::size_t i = 0; i < n; ++i) {
    const int l = seg.labels[i];
    if (l >= 0 && piece_of_face[l] >= 0) {
      near[i] = l;
      queue.push_back(static_cast<PointId>(i));
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head)
    for (PointId j : graph.of(queue[head]))
      if (near[j] < 0 && seg.labels[j] < 0 && pieces[j] >= 0) {
        near[j] = near[queue[head]];
        queue.push_back(j);
      }
  // The normal at point i of face f: its surface's, turned as the point's.
  auto normal_at = [&](int f, PointId i) {
    const std::optional<Surface>& surface = seg.faces[f].surface;
    if (seg.labels[i] < 0 || !surface) return normals[i];
    const Eigen::Vector3d m = surface_normal(*surface, points[i]);
    return m.dot(normals[i]) >= 0 ? m : Eigen::Vector3d(-m);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int a = near[i];
    if (a < 0) continue;
    const Eigen::Vector3d ni = normal_at(a, static_cast<PointId>(i));
    for (PointId j : graph.of(i)) {
      const int b = near[j];
      if (b <= a || piece_of_face[b] != piece_of_face[a]) continue;
      const Eigen::Vector3d d = points[i] - points[j];
      if (!(d.norm() > 0)) continue;
      auto& [edges, concave] = out.edges[{a, b}];
      ++edges;
      concave += d.dot(ni - normal_at(b, j)) < -kConcave * d.norm();
    }
  }
  return out;
}

// A face's footprint: a subsample of its points, each in the support's plane and its height.
struct Footprint {
  std::vector<Eigen::Vector2d> at;
  std::vector<double> height;
};

// Whether one of two groups of faces rests on the other: its footprint mostly inside the
// other's there where it rests (the convex hull of the other's points within a tolerance band of
// its foot, its lowest twentieth): a boss on the plate's top face around it, the upper step of a
// shaft on the lower step's shoulder. A thing standing behind another that hides its foot is
// not inside the other's outline at that height.
bool rests(const std::vector<Footprint>& flat, UnionFind& groups, int x, int y, double band) {
  Footprint group[2];
  for (std::size_t f = 0; f < flat.size(); ++f) {
    const int g = groups.find(int(f));
    if (g != x && g != y) continue;
    Footprint& to = group[g == y];
    to.at.insert(to.at.end(), flat[f].at.begin(), flat[f].at.end());
    to.height.insert(to.height.end(), flat[f].height.begin(), flat[f].height.end());
  }
  for (int k = 0; k < 2; ++k) {
    const Footprint &upper = group[k], &lower = group[1 - k];
    if (upper.at.empty()) continue;
    std::vector<double> h = upper.height;
    std::nth_element(h.begin(), h.begin() + h.size() / 20, h.end());
    const double foot = h[h.size() / 20];
    std::vector<Eigen::Vector2d> there;
    for (std::size_t i = 0; i < lower.at.size(); ++i)
      if (std::abs(lower.height[i] - foot) <= band) there.push_back(lower.at[i]);
    const std::vector<Eigen::Vector2d> hull = convex_hull(std::move(there));
    const auto inside =
        std::count_if(upper.at.begin(), upper.at.end(),
                      [&](const Eigen::Vector2d& q) { return inside_hull(hull, q); });
    if (double(inside) >= kRestsShare * double(upper.at.size())) return true;
  }
  return false;
}

// The faces of the pieces grouped into objects: joined where they meet in a convex or smooth
// crease; a concave one is where two things touch (after LCCP, Stein et al. 2014), unless one
// rests on the other (a boss on a plate, the upper step of a shaft, the bottom of a blind hole,
// and so also a box stacked on another). A group too small to be an object joins the one it
// shares the most boundary with.
UnionFind group_faces(const Creases& cr, const std::vector<Eigen::Vector3d>& points,
                      const Candidate& c, const Segmentation& seg,
                      const std::vector<int>& piece_of_face, std::size_t min_object) {
  const std::size_t nf = seg.faces.size();
  UnionFind groups(nf);
  std::vector<std::pair<int, int>> concave;
  for (const auto& [ab, e] : cr.edges) {
    if (e.first < kCreaseEdges) continue;
    if (double(e.second) <= kConcaveShare * double(e.first))
      groups.join(ab.first, ab.second);
    else
      concave.push_back(ab);
  }
  std::vector<Footprint> flat(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (piece_of_face[f] < 0) continue;
    const std::vector<PointId>& ids = seg.faces[f].points;
    const std::size_t step = std::max<std::size_t>(1, ids.size() / 1000);
    for (std::size_t k = 0; k < ids.size(); k += step) {
      flat[f].at.push_back(c.flat(points[ids[k]]));
      flat[f].height.push_back(c.height[ids[k]]);
    }
  }
  for (bool joined = true; joined;) {
    joined = false;
    for (const auto& [a, b] : concave) {
      const int x = groups.find(a), y = groups.find(b);
      if (x == y || !rests(flat, groups, x, y, 2 * c.tolerance)) continue;
      groups.join(x, y);
      joined = true;
    }
  }
  std::vector<std::size_t> size(nf, 0);
  for (std::size_t f = 0; f < nf; ++f)
    if (piece_of_face[f] >= 0) size[groups.find(int(f))] += seg.faces[f].points.size();
  std::vector<int> small;
  for (std::size_t f = 0; f < nf; ++f)
    if (piece_of_face[f] >= 0 && groups.find(int(f)) == int(f) && size[f] < min_object)
      small.push_back(int(f));
  std::stable_sort(small.begin(), small.end(), [&](int x, int y) { return size[x] < size[y]; });
  for (int g : small) {
    if (groups.find(g) != g || size[g] >= min_object) continue;
    std::map<int, std::size_t> shared;
    for (const auto& [ab, e] : cr.edges) {
      const int x = groups.find(ab.first), y = groups.find(ab.second);
      if (x == g && y != g) shared[y] += e.first;
      if (y == g && x != g) shared[x] += e.first;
    }
    if (shared.empty()) continue;
    const int into =
        std::max_element(shared.begin(), shared.end(), [](const auto& x, const auto& y) {
          return x.second < y.second;
        })->first;
    groups.join(g, into);  // into's root stays
    size[into] += size[g];
  }
  return groups;
}

}  // namespace

std::optional<Scene> find_scene(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Eigen::Vector3d>& normals,
                                const Neighborhoods& graph, Segmentation& seg,
                                const ScanStats& stats, const SceneOptions& opt) {
  const std::size_t n = points.size();
  const std::size_t min_object =
      opt.min_object_points.value_or(std::max<std::size_t>(50, n / 1000));
  auto chosen = choose_support(points, normals, graph, seg, stats, opt, min_object);
  if (!chosen) return std::nullopt;
  const Candidate& c = chosen->first;
  const std::vector<int>& pieces = chosen->second;
  std::vector<char> in_support(seg.faces.size(), 0);
  for (int g : c.faces) in_support[g] = 1;
  // Split on a copy: the segmentation is the scene's only when one is found.
  Segmentation split = seg;
  split_across_pieces(split, pieces, in_support, min_object,
                      opt.min_face_points.value_or(default_min_face_points(n)));
  const std::size_t nf = split.faces.size();
  in_support.resize(nf, 0);
  const std::vector<int> piece_of_face = piece_of_faces(split, pieces, in_support);
  const Creases creases = find_creases(points, normals, graph, split, pieces, piece_of_face);
  UnionFind groups = group_faces(creases, points, c, split, piece_of_face, min_object);
  // Objects by key: a face group's root face id, or nf + the piece of points no face reaches;
  // the largest first, those of at least min_object points.
  std::vector<int> key(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (creases.near[i] >= 0)
      key[i] = groups.find(creases.near[i]);
    else if (split.labels[i] < 0 && pieces[i] >= 0)
      key[i] = static_cast<int>(nf) + pieces[i];
  std::vector<std::size_t> size(nf + n, 0);
  for (int k : key)
    if (k >= 0) ++size[k];
  std::vector<int> roots;
  for (std::size_t k = 0; k < size.size(); ++k)
    if (size[k] >= min_object) roots.push_back(static_cast<int>(k));
  if (roots.empty()) return std::nullopt;
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> object_of_key(nf + n, -1);
  for (std::size_t k = 0; k < roots.size(); ++k) object_of_key[roots[k]] = static_cast<int>(k);
  Scene scene;
  scene.plane = c.plane;
  scene.objects.resize(roots.size());
  scene.object_of.assign(n, -2);
  for (std::size_t i = 0; i < n; ++i) {
    if (split.labels[i] >= 0 && in_support[split.labels[i]]) {
      scene.object_of[i] = -1;
    } else if (key[i] >= 0 && object_of_key[key[i]] >= 0) {
      scene.object_of[i] = object_of_key[key[i]];
      scene.objects[scene.object_of[i]].points.push_back(static_cast<PointId>(i));
    }
  }
  seg = std::move(split);
  const std::vector<int> id = merge_support(seg, c, points);
  scene.support = id[c.faces.front()];
  for (std::size_t f = 0; f < nf; ++f)
    if (piece_of_face[f] >= 0 && object_of_key[groups.find(int(f))] >= 0)
      scene.objects[object_of_key[groups.find(int(f))]].faces.push_back(id[f]);
  return scene;
}

}  // namespace c2c
