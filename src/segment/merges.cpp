// Merges: faces of one surface joined, fragments joined into the face that explains them.
#include <set>

#include "segmenter.h"

namespace c2c::segment_detail {
namespace {

// Pairs of faces already refused a merge: the test depends on nothing but the two faces, so it is
// not run again until one of them changes (a merge of a with b changes both).
class Refused {
 public:
  bool has(int a, int b) const { return pairs_.contains(std::minmax(a, b)); }
  void add(int a, int b) { pairs_.insert(std::minmax(a, b)); }
  void merged(int a, int b) {
    std::erase_if(pairs_, [&](const std::pair<int, int>& p) {
      return p.first == a || p.second == a || p.first == b || p.second == b;
    });
  }

 private:
  std::set<std::pair<int, int>> pairs_;
};

bool analytic_curved(const Surface& s) {
  const SurfaceKind k = kind_of(s);
  return k != SurfaceKind::kPlane && k != SurfaceKind::kBSpline;
}

}  // namespace

bool Segmenter::merge_if_explained(int a, int b, const Surface& start, std::string rule,
                                   Explains explains) {
  SegmentFace& fa = faces_[a];
  SegmentFace& fb = faces_[b];
  if (colours_differ(fa.points, fb.points)) return false;
  std::vector<PointId> both = fa.points;
  both.insert(both.end(), fb.points.begin(), fb.points.end());
  const auto s = refine(start, both);
  if (!s || degenerate_for(*s, extent_of(both))) return false;
  // One surface explains them when it takes 95% of their points within the tolerance, and
  // misses them about as well as their own surfaces do (or the noise): a cone through a sphere
  // corner and the ends of its three fillets accepts them all but misses by 1.2-1.6 times as
  // much; fragments of one surface by under 1.05 times. Or when, on each fragment's points, it
  // misses by no more than kSystematicMargin times the smaller systematic error of the two
  // fragments' own surfaces (what their residuals hold beyond the random noise), the tolerance
  // widened by as much: each fragment of a surface a depth camera warped follows its own part of
  // the warp, and one surface over both misses each by that much more (a pipe in two cylinders 5 mm
  // apart in radius, a table top in two planes a degree apart). Each fragment on its own points, so
  // that a fillet's misfit is not averaged away over the large plane beside it. With kWithinNoise
  // the surface must also miss them by no more than the noise, so it explains them as well and
  // the systematic allowance is never used.
  const double n = double(both.size());
  const double own_a = sum_squares(*fa.surface, fa.points),
               own_b = sum_squares(*fb.surface, fb.points);
  const double pooled2 = (own_a + own_b) / n;
  if (explains == Explains::kWithinNoise && rms(*s, both) > noise_) return false;
  const bool as_well = rms(*s, both) <= kClearlyWorse * std::max(std::sqrt(pooled2), noise_);
  double allowed = 0;
  if (!as_well) {
    const double na = double(fa.points.size()), nb = double(fb.points.size());
    const double systematic2 = std::min(own_a / na, own_b / nb) - random_noise_ * random_noise_;
    const double extra2 = std::max(sum_squares(*s, fa.points) - own_a, 0.0) / na;
    const double extra2b = std::max(sum_squares(*s, fb.points) - own_b, 0.0) / nb;
    allowed = kSystematicMargin * std::sqrt(std::max(0.0, systematic2));
    if (std::sqrt(std::max(extra2, extra2b)) > allowed) return false;
  }
  const double reach = eps_ + allowed;
  std::size_t ok = 0;
  for (PointId i : both) ok += std::abs(signed_distance(*s, pts_[i])) <= reach;
  if (ok < both.size() * 95 / 100) return false;
  fa.surface = s;
  fa.kind_rule = std::move(rule);
  fa.points = std::move(both);
  fb.points.clear();
  for (PointId i : fa.points) label_[i] = a;
  return true;
}

void Segmenter::merge_faces() {
  sync_points();
  Refused refused;
  bool merged = true;
  while (merged && !deadline_.passed()) {  // past the time limit the faces stay as they are
    merged = false;
    for (std::size_t a = 0; a < faces_.size() && !merged; ++a)
      for (std::size_t b = a + 1; b < faces_.size() && !merged; ++b) {
        SegmentFace& fa = faces_[a];
        SegmentFace& fb = faces_[b];
        if (fa.points.empty() || fb.points.empty() || !fa.surface || !fb.surface ||
            refused.has(int(a), int(b)))
          continue;
        // Faces of one kind; or a smaller face of a simpler kind that lies on the larger's
        // surface (a strip of a cylinder too narrow to show its curvature, fitted as a plane).
        int host = static_cast<int>(a), guest = static_cast<int>(b);
        if (kind_of(*fa.surface) != kind_of(*fb.surface)) {
          if (fb.points.size() > fa.points.size()) std::swap(host, guest);
          if (curvature_rank(kind_of(*faces_[host].surface)) <=
              curvature_rank(kind_of(*faces_[guest].surface)))
            continue;
        }
        // Cheap test first: the guest's points near the host's surface.
        std::size_t near = 0;
        const std::vector<Vec3> sample = subset(faces_[guest].points, false);
        for (const Vec3& p : sample)
          near += std::abs(signed_distance(*faces_[host].surface, p)) <= eps_;
        merged = near >= sample.size() * 8 / 10 &&
                 merge_if_explained(host, guest, *faces_[host].surface, faces_[host].kind_rule);
        if (merged)
          refused.merged(host, guest);
        else
          refused.add(host, guest);
      }
  }
}

std::map<std::pair<int, int>, std::pair<int, double>> Segmenter::boundary_smoothness() const {
  std::map<std::pair<int, int>, std::pair<int, double>> cross;
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    const int a = label_[i];
    if (a < 0 || !faces_[a].surface) continue;
    for (PointId q : graph_.of(i)) {
      const int b = label_[q];
      if (b <= a || !faces_[b].surface) continue;
      auto& c = cross[{a, b}];
      ++c.first;
      c.second += std::abs(surface_normal(*faces_[a].surface, pts_[i])
                               .dot(surface_normal(*faces_[b].surface, pts_[q])));
    }
  }
  return cross;
}

void Segmenter::merge_fragments() {
  sync_points();
  const std::size_t small = std::max<std::size_t>(min_face_, pts_.size() / 50);
  Refused refused;
  for (bool merged = true; merged && !deadline_.passed();) {
    merged = false;
    const auto cross = boundary_smoothness();
    std::vector<std::pair<std::size_t, std::pair<int, int>>> pairs;
    for (const auto& [ab, c] : cross) {
      const std::size_t na = faces_[ab.first].points.size(), nb = faces_[ab.second].points.size();
      if (c.first < 5 || c.second / c.first < std::cos(20 * 3.14159265358979 / 180)) continue;
      if (std::min(na, nb) > small && (!analytic_curved(*faces_[ab.first].surface) ||
                                       !analytic_curved(*faces_[ab.second].surface)))
        continue;  // two large faces: curved analytic kinds only (below)
      pairs.push_back({std::min(na, nb), ab});
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [size, ab] : pairs) {
      SegmentFace& fa = faces_[ab.first];
      SegmentFace& fb = faces_[ab.second];
      if (fa.points.empty() || fb.points.empty() || refused.has(ab.first, ab.second)) continue;
      // A large face's kind is settled: a fragment joins it as that kind (a sliver of a
      // tangent sphere turns no cylinder into a torus); fragments among themselves may be any.
      // Two large faces of curved analytic kinds become one where a surface explains them
      // within the noise (an elbow seen as two tori of different radii, each fitted below the
      // noise on its own points: one torus misses them by 1.34 mm, the noise 1.47). Not within
      // their systematic error, nor where one is a plane: a depth camera's warp bends a table's
      // pieces into a cylinder or a cone that explains them about as well as their own planes,
      // and their error is then read as the scan's noise. Nor merely as well as their own
      // surfaces: a bottle's lofted shoulder is two cones that one cone explains as well, both
      // over the noise, which one B-spline face explains.
      const SegmentFace& larger = fa.points.size() >= fb.points.size() ? fa : fb;
      const bool fragments = larger.points.size() <= small, large = size > small;
      const Explains explains = large ? Explains::kWithinNoise : Explains::kWithinSystematic;
      bool joined = !fragments && merge_if_explained(ab.first, ab.second, *larger.surface,
                                                     larger.kind_rule, explains);
      if (!joined && (fragments || large)) {
        std::vector<PointId> both = fa.points;
        both.insert(both.end(), fb.points.begin(), fb.points.end());
        const std::optional<Surface> start = select(both);
        joined =
            start && merge_if_explained(ab.first, ab.second, *start,
                                        fragments ? "the lowest score over two fragments joined"
                                                  : "the lowest score over two faces joined",
                                        explains);
      }
      if (joined) {
        refused.merged(ab.first, ab.second);
        merged = true;
        break;
      }
      refused.add(ab.first, ab.second);
    }
  }
}

}  // namespace c2c::segment_detail
