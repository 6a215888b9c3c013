// Kinds: bands the neighbours explain dissolved, each face's kind settled on all its points, and
// after the passes the cones and tori a cylinder explains within the systematic error unbent.
#include "segmenter.h"

namespace c2c::segment_detail {

namespace {

// The sigma of residuals from their median absolute value (1.4826 times it, for a normal law).
double robust_sigma(std::vector<double> r) {
  if (r.empty()) return 0;
  for (double& e : r) e = std::abs(e);
  const auto mid = r.begin() + std::ptrdiff_t(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return 1.4826 * *mid;
}

// Why the selection's winner won: it scored lowest, or a kind that scored lower was vetoed.
std::string decided_by(const Selection& sel) {
  std::size_t lowest = 0;
  for (std::size_t i = 1; i < sel.scores.size(); ++i)
    if (sel.scores[i] < sel.scores[lowest]) lowest = i;
  if (sel.scores.empty()) return "the only kind fitted";
  for (std::size_t i = 0; i < sel.candidates.size(); ++i)
    if (kind_of(sel.candidates[i].surface) == kind_of(sel.best.surface) && !sel.vetoes[i].empty())
      return "every kind was vetoed; the first fitted stands";
  if (kind_of(sel.candidates[lowest].surface) == kind_of(sel.best.surface))
    return "the lowest score against the noise (BIC)";
  return "a " + kind_name(kind_of(sel.candidates[lowest].surface)) +
         " scored lower but was vetoed: " + sel.vetoes[lowest];
}

}  // namespace

void Segmenter::dissolve_explained_faces() {
  std::vector<std::vector<PointId>> members = face_members();
  std::vector<std::size_t> order(faces_.size());
  for (std::size_t f = 0; f < order.size(); ++f) order[f] = f;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return members[a].size() < members[b].size();
  });
  for (std::size_t f : order) {
    if (members[f].empty() || !faces_[f].surface) continue;
    std::vector<int> adjacent;
    for (PointId i : members[f])
      for (PointId q : graph_.of(i)) {
        const int l = label_[q];
        if (l >= 0 && l != static_cast<int>(f) && faces_[l].surface &&
            std::find(adjacent.begin(), adjacent.end(), l) == adjacent.end())
          adjacent.push_back(l);
      }
    if (adjacent.empty()) continue;
    if (own_colour(members[f]) && std::all_of(adjacent.begin(), adjacent.end(), [&](int l) {
          return colours_differ(members[f], members[l]);
        }))
      continue;  // a patch of its own colour (not the blend along a colour edge)
    std::vector<int> to(members[f].size(), -1);
    std::size_t explained = 0;
    double squares = 0;        // of the explained points' distances to the neighbours taking them
    std::size_t agreeing = 0;  // explained points whose normals the neighbour accepts too
    for (std::size_t k = 0; k < members[f].size(); ++k) {
      double best = eps_;
      for (int l : adjacent) {
        const double d = std::abs(signed_distance(*faces_[l].surface, pts_[members[f][k]]));
        if (d <= best) {
          best = d;
          to[k] = l;
        }
      }
      if (to[k] >= 0) {
        ++explained;
        squares += best * best;
        agreeing += accepts(*faces_[to[k]].surface, members[f][k]);
      }
    }
    if (explained < most_of(members[f].size())) continue;
    // ... about as well as its own surface does (or the noise), or with the normals too: under
    // noise of a third of a 5-mm fillet's depth the planes beside it are within the tolerance
    // everywhere, but miss its points clearly more than its own surface, and its normals by 25
    // to 45 degrees (a piece of a cone seen at a grazing angle misses more, normals agreeing).
    const double own = rms(*faces_[f].surface, members[f]);
    if (std::sqrt(squares / double(explained)) > kClearlyWorse * std::max(own, noise_) &&
        agreeing < most_of(members[f].size()))
      continue;
    for (std::size_t k = 0; k < members[f].size(); ++k) {
      const PointId i = members[f][k];
      label_[i] = to[k];
      if (to[k] >= 0) members[to[k]].push_back(i);
    }
    members[f].clear();
  }
}

bool Segmenter::bends_beyond_systematic(const std::vector<double>& simpler,
                                        const std::vector<double>& curved) const {
  const double a = robust_sigma(simpler), b = robust_sigma(curved);
  const double bend = std::sqrt(std::max(0.0, a * a - b * b));
  const double left = std::sqrt(std::max(0.0, b * b - random_noise_ * random_noise_));
  return bend > kSystematicMargin * left;
}

std::optional<Surface> Segmenter::unbent(const Selection& sel, const std::vector<PointId>& ids,
                                         const std::vector<Vec3>& p,
                                         const FitResult& curved) const {
  // A cylinder follows a torus's tube only where the spine turns by under a radian over the
  // face (the major radius over its extent): a groove round a shaft seen over 60 degrees of its
  // 10-mm spine is a torus however noisy.
  const Torus* torus = std::get_if<Torus>(&curved.surface);
  if (torus && torus->major_radius <= extent_of(ids)) return std::nullopt;
  for (const FitResult& c : sel.candidates) {
    if (kind_of(c.surface) != SurfaceKind::kCylinder) continue;
    const std::optional<Surface> r = refine(c.surface, ids);
    if (r && !degenerate_for(*r, extent_of(ids)) &&
        !bends_beyond_systematic(make_result(*r, p).residuals, curved.residuals))
      return r;
  }
  return std::nullopt;
}

void Segmenter::settle_kinds() {
  std::vector<std::vector<PointId>> members = face_members();
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    if (members[f].size() < min_face_ || !faces_[f].surface) continue;
    const auto sel = selection(members[f], false);
    std::optional<Surface> s;
    std::string rule;
    if (sel) s = sel->best.surface, rule = decided_by(*sel);
    // A curved face that a plane explains about as well is a plane: a few of its neighbours'
    // points along the edges of a 6 x 12 mm face bend the choice into a cylinder. So is one whose
    // bend away from the plane is not clearly more than the systematic error it leaves: that
    // curvature follows the error's structure, not the shape (a cardboard box side under a depth
    // camera bends 2.6 mm rms into a 1.4-m cylinder that still misses it by 1.5 mm beyond the
    // noise). Settled faces only: a region still growing across two surfaces leaves residuals that
    // read as systematic error. Robust scales (the median absolute residual) keep a few points of
    // a neighbouring face out of both sides.
    if (s && kind_of(*s) != SurfaceKind::kPlane) {
      const std::vector<Vec3> p = subset(members[f], false);
      const auto plane = fit_plane(p);
      const FitResult curved = make_result(*s, p);
      const std::string from = "a " + kind_name(kind_of(*s));
      if (plane && plane->rms <= kClearlyWorse * std::max(curved.rms, noise_))
        s = plane->surface, rule = "a plane explains the points about as well as " + from;
      else if (plane && !bends_beyond_systematic(plane->residuals, curved.residuals))
        s = plane->surface, rule = from + " bends from the plane by under " +
                                   std::to_string(int(kSystematicMargin)) +
                                   " times the systematic error it leaves";
    }
    if (!s) {
      faces_[f].kind_rule = "kept: no kind could be fitted to its final points";
      continue;
    }
    // A degenerate surface (a seed's, kept through growth) is chosen again even when the kind
    // stays.
    const double extent = extent_of(members[f]);
    const bool degenerate = degenerate_for(*faces_[f].surface, extent).has_value();
    if (kind_of(*s) == kind_of(*faces_[f].surface) && !degenerate) {
      faces_[f].kind_rule = rule;
      continue;
    }
    if (auto r = refine(*s, members[f])) s = r;
    std::size_t ok = 0;
    for (PointId i : members[f]) ok += within(*s, i);
    const std::string kept = "kept as a " + kind_name(kind_of(*faces_[f].surface)) +
                             (degenerate ? " (degenerate)" : "") + ": a " + kind_name(kind_of(*s));
    if (ok < most_of(members[f].size())) {
      faces_[f].kind_rule = kept + " would not take most of its points";
      continue;
    }
    // A kind with more curvature must also explain the points clearly better than the old
    // kind refitted on them (a fillet whose ends reach into its sphere corners is no cone).
    if (!degenerate && curvature_rank(kind_of(*s)) > curvature_rank(kind_of(*faces_[f].surface))) {
      const auto old = refine(*faces_[f].surface, members[f]);
      if (old && rms(*old, members[f]) <= kClearlyWorse * std::max(rms(*s, members[f]), noise_)) {
        faces_[f].surface = old;
        faces_[f].kind_rule = kept + " would not explain the points clearly better";
        continue;
      }
    }
    faces_[f].surface = s;
    faces_[f].kind_rule = rule;
    for (PointId i : members[f])
      if (!within(*s, i)) label_[i] = -1;
  }
  join_free_points();
}

void Segmenter::unbend(Segmentation& seg) const {
  for (SegmentFace& face : seg.faces) {
    const std::vector<PointId>& ids = face.points;
    const SurfaceKind kind = face.surface ? kind_of(*face.surface) : SurfaceKind::kPlane;
    if (ids.size() < min_face_ || (kind != SurfaceKind::kCone && kind != SurfaceKind::kTorus))
      continue;
    const auto sel = selection(ids, false);
    if (!sel) continue;
    const std::vector<Vec3> p = subset(ids, false);
    const FitResult curved = make_result(*face.surface, p);
    const std::optional<Surface> lower = unbent(*sel, ids, p, curved);
    if (!lower) continue;
    std::vector<PointId> kept;
    for (PointId i : ids)
      if (within(*lower, i)) kept.push_back(i);
    if (kept.size() < most_of(ids.size())) continue;
    face.kind_rule = "a " + kind_name(kind_of(curved.surface)) + " bends from the " +
                     kind_name(kind_of(*lower)) + " by under " +
                     std::to_string(int(kSystematicMargin)) +
                     " times the systematic error it leaves";
    for (PointId i : ids) seg.residuals[i] = 0, seg.labels[i] = -1;
    const int id = static_cast<int>(&face - seg.faces.data());
    for (PointId i : kept) seg.residuals[i] = signed_distance(*lower, pts_[i]), seg.labels[i] = id;
    face.surface = lower;
    face.points = std::move(kept);
    set_face_errors(face, seg.residuals);
  }
}

}  // namespace c2c::segment_detail
