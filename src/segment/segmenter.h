// Private to segment: the surface-fitting segmenter, one class whose stages live in their own
// files (growth, merges, boundaries, the tangent cut, kinds, double walls), sharing the labels,
// the faces and the tolerances held here.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <unordered_map>

#include "c2c/core/deadline.h"
#include "c2c/fit/geometric_fit.h"
#include "c2c/fit/select_surface.h"
#include "c2c/neigh/normals.h"
#include "c2c/segment/segmentation.h"

namespace c2c::segment_detail {

using Vec3 = Eigen::Vector3d;
constexpr std::size_t kFitPoints = 2048;  // refits use at most this many (strided) points
constexpr double kFreeFormSigmas = 1.5;   // a B-spline face's rms may reach this many sigmas
// A B-spline face holds at least 30 points a pole of one bicubic patch (16 poles).
constexpr std::size_t kFreeFormMinPoints = 30 * 16;

// A surface explains points clearly worse than another when its rms is over this many times the
// other's (or the noise's, when that is larger): fragments of one surface refit at 0.99-1.05 of
// their own rms, a cone through a sphere corner and three fillet ends misses by 1.2-1.6.
constexpr double kClearlyWorse = 1.1;

// Systematic error (what a face's residuals hold beyond the random noise: a calibration warp,
// disparity terraces, a bulging cardboard side) is structure no surface of these kinds explains.
// A settled curved face must bend away from its plane by over this many times the systematic
// error it leaves to stay curved, and one surface may miss two fragments by up to this many times
// theirs more than their own surfaces do.
constexpr double kSystematicMargin = 2;

// The distance tolerance in noise sigmas (at least a fifth of the spacing: derive_tolerances).
constexpr double kToleranceSigmas = 3;

// Most of a face, `n` points: the share a surface must explain (within the tolerance) to take it.
constexpr std::size_t most_of(std::size_t n) { return n * 9 / 10; }

// What the segmenter derives from the scan: its tolerances and sizes.
struct Tolerances {
  double eps = 0;      // distance tolerance
  double cos_max = 0;  // cosine of the normal-angle tolerance
  double noise = 0;    // sigma the kind choice scores against
  // Sigma of the scanner's random error alone: the scan's local estimate, which a pass segmenting
  // with the noise the faces showed widens `noise` beyond (the rest is systematic error).
  double random_noise = 0;
  std::size_t min_face = 30;
  int seed_size = 30;
  int core_rings = 3;  // border rings left out when a region's kind is decided
};

// The tolerances for `n` points `spacing` apart, whose normals were estimated over
// `normal_neighbours` points.
Tolerances derive_tolerances(std::size_t n, double spacing, double normal_neighbours,
                             const ScanStats& stats, const SegmentOptions& options);

// Two clusters of values by 1-D 2-means: their means, the threshold between them, and whether a
// valley divides them: values within an eighth of the gap of the threshold under 3/4 as dense as
// about the sparser mean (a normal law split so is 1.4 times as dense at the threshold, a
// uniform one as dense; two walls four sigmas apart, one holding 60% of the points, 0.4 times).
struct Clusters {
  double lo = 0, hi = 0, threshold = 0;
  bool valley = false;
};

Clusters two_means(const std::vector<double>& d);

class Segmenter {
 public:
  Segmenter(const PointCloud& cloud, const Neighborhoods& graph, const std::vector<Vec3>& normals,
            const Tolerances& tolerances, const SegmentOptions& options);

  Segmentation run(const ProgressFn& progress);

  // The labels of a segmentation of a subsample (`cell`: each point's subsample point) carried
  // to every point: a point takes its cell's face where that face's surface accepts it (an
  // unknown region takes all of its cells' points); then the boundaries are settled at full
  // resolution, and what no face reaches is unknown or unassigned as before.
  Segmentation refine_from(const Segmentation& coarse, const std::vector<PointId>& cell);
  // A segmentation's cone and torus faces made cylinders where `unbent` finds one that takes
  // most of the face's points (the others are left unassigned): once, on the passes' result,
  // whose noise these tolerances are at (within the passes, a kind changed so changes the noise
  // the faces show, and with it every later pass: the mug scene's body then came apart).
  void unbend(Segmentation& seg) const;

 private:
  // Regions grown from the free points that have not yet failed as seeds, smoothest first.
  void grow_faces(std::vector<char>& tried, const ProgressFn& progress);

  // A face whose surface misses its points clearly more than the scan's faces do (by 1.1 times
  // the point-weighted median rms of the faces, or of the noise when that is larger) is a region
  // grown across an edge its tolerances could not see (a plane that bent round the 16-degree crease
  // where a cylinder rises out of it, into a 140-mm cylinder). Its points are freed: the neighbours
  // take what their surfaces explain (as far as they reach: the plane that the crease cut off is
  // taken back whole), the rest grows again (returns whether any face was freed).
  bool free_misfits(std::vector<char>& tried);

  // Growth takes a point on distance and normal; the stages after it judge a face's surface on
  // distances (and rms) alone, since within a normal neighbourhood's radius of an edge the
  // normals are blurred, and on a 6-mm face that is half of it.
  bool within(const Surface& s, PointId i) const {
    return std::abs(signed_distance(s, pts_[i])) <= eps_;
  }

  bool accepts(const Surface& s, PointId i) const {
    return within(s, i) && std::abs(surface_normal(s, pts_[i]).dot(normals_[i])) >= cos_max_;
  }

  // The points of `ids`, in order, that have a neighbour q with outside(q): found in parallel.
  template <typename Outside>
  std::vector<PointId> bordering(const std::vector<PointId>& ids, const Outside& outside) const {
    std::vector<char> on(ids.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 4096), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k)
        for (PointId q : graph_.of(ids[k]))
          if (outside(q)) {
            on[k] = 1;
            break;
          }
    });
    std::vector<PointId> out;
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (on[k]) out.push_back(ids[k]);
    return out;
  }

  // accepts() of each point, evaluated in parallel.
  std::vector<char> accepted(const Surface& s, const std::vector<PointId>& ids) const {
    std::vector<char> ok(ids.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 1024), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) ok[k] = accepts(s, ids[k]);
    });
    return ok;
  }

  // Each face's points, as the labels now say.
  std::vector<std::vector<PointId>> face_members() const {
    std::vector<std::vector<PointId>> members(faces_.size());
    for (std::size_t i = 0; i < pts_.size(); ++i)
      if (label_[i] >= 0) members[label_[i]].push_back(static_cast<PointId>(i));
    return members;
  }

  double sum_squares(const Surface& s, const std::vector<PointId>& ids) const {
    double sum = 0;
    for (PointId i : ids) {
      const double d = signed_distance(s, pts_[i]);
      sum += d * d;
    }
    return sum;
  }

  double rms(const Surface& s, const std::vector<PointId>& ids) const {
    return ids.empty() ? 0.0 : std::sqrt(sum_squares(s, ids) / double(ids.size()));
  }

  // Each face's point list made what the labels say (the stages after growth move labels only).
  void sync_points() {
    std::vector<std::vector<PointId>> members = face_members();
    for (std::size_t f = 0; f < faces_.size(); ++f) faces_[f].points = std::move(members[f]);
  }

  Eigen::Vector3f raw_colour(PointId i) const {
    return {float((*colors_)[i][0]), float((*colors_)[i][1]), float((*colors_)[i][2])};
  }

  Eigen::Vector3f mean_raw_colour(const std::vector<PointId>& ids) const {
    Eigen::Vector3f m = Eigen::Vector3f::Zero();
    for (PointId i : ids) m += raw_colour(i);
    return m / float(ids.size());
  }

  // The colour cue: a colour edge between neighbours i and q (never without colours).
  bool colour_edge(PointId i, PointId q) const {
    return colors_ && (colour_[i] - colour_[q]).norm() > options_.color_edge;
  }

  // Faces of clearly different mean colour stay apart (never without colours).
  bool colours_differ(const std::vector<PointId>& a, const std::vector<PointId>& b) const {
    // The raw colours: a strip along the edge has a blended smoothed colour, but not its points.
    if (!colors_ || a.empty() || b.empty()) return false;
    return (mean_raw_colour(a) - mean_raw_colour(b)).norm() > options_.color_edge;
  }

  // A face of one colour: its points' raw colours stay near their mean (a strip along a colour
  // edge, whose smoothed colours are a blend, holds points of both sides).
  bool own_colour(const std::vector<PointId>& ids) const {
    if (!colors_ || ids.empty()) return false;
    const Eigen::Vector3f mean = mean_raw_colour(ids);
    double spread = 0;
    for (PointId i : ids) spread += (raw_colour(i) - mean).norm();
    return spread / double(ids.size()) < 0.5 * options_.color_edge;
  }

  // The surface of face l; null for no face (l < 0) and for an unknown region.
  const Surface* surface_of(int l) const {
    return l >= 0 && faces_[l].surface ? &*faces_[l].surface : nullptr;
  }

  // The diagonal of the points' bounding box.
  double extent_of(const std::vector<PointId>& ids) const {
    if (ids.empty()) return 0;
    Vec3 lo = pts_[ids.front()], hi = lo;
    for (PointId i : ids) lo = lo.cwiseMin(pts_[i]), hi = hi.cwiseMax(pts_[i]);
    return (hi - lo).norm();
  }

  std::vector<Vec3> subset(const std::vector<PointId>& ids, bool normals) const {
    std::vector<Vec3> out;
    const std::size_t n = ids.size(), m = std::min(n, kFitPoints);
    out.reserve(m);
    for (std::size_t k = 0; k < m; ++k) {
      const PointId i = ids[k * n / m];
      out.push_back(normals ? normals_[i] : pts_[i]);
    }
    return out;
  }

  // `seed`: a small patch, where only the simple kinds are told apart; growth re-selects later.
  // `whole`: the region `ids` are the core of, whose extent judges degenerate kinds.
  std::optional<Selection> selection(const std::vector<PointId>& ids, bool seed,
                                     const std::vector<PointId>* whole = nullptr) const;

  std::optional<Surface> select(const std::vector<PointId>& ids,
                                const std::vector<PointId>* whole = nullptr) const;

  // The region without its outer rings: where a region meets a tangent neighbour (a fillet), its
  // border holds a few of the neighbour's points that bend the kind choice; its core does not.
  // Ring r (0 = the border, points with a neighbour outside) is peeled off while at least a
  // third of the region remains; rings are graph distances from outside, found breadth-first.
  std::vector<PointId> core(const std::vector<PointId>& region, int rings);

  std::optional<Surface> refine(const Surface& s, const std::vector<PointId>& ids) const;

  // Drops region points the surface no longer explains (they become free again).
  void prune(std::vector<PointId>& region, const Surface& s, int id);

  // The surface of the seed's patch (its `size` nearest free points through the graph) and the
  // patch points it accepts, or nullopt when most of the patch rejects every candidate. The
  // surface must agree with the points' normals too: under noise of a third of the patch's
  // radius a sphere bent through the noisy slab beats the plane on distances alone, its normals
  // 30-50 degrees off; the best-scoring candidate most of the patch accepts wins.
  std::optional<Surface> seed_surface(PointId seed, std::size_t size, std::vector<PointId>& patch,
                                      std::vector<PointId>& region);

  std::optional<SegmentFace> grow_from(PointId seed, std::vector<char>& tried);

  // How well one surface must explain two faces to join them: about as well as their own
  // surfaces or within their systematic error; with kWithinNoise, also within the noise.
  enum class Explains { kWithinSystematic, kWithinNoise };

  // Faces a and b become face a when one surface, refined from `start` over both, accepts 95%
  // of their points and explains them as `explains` asks; face a then says `rule` gave it its
  // kind.
  bool merge_if_explained(int a, int b, const Surface& start, std::string rule,
                          Explains explains = Explains::kWithinSystematic);

  // Faces that one surface explains (adjacent or not) become one face.
  void merge_faces();

  // Adjacent face pairs: graph edges between them, and the summed |cosine| between their fitted
  // surfaces' normals across those edges (the points' own normals blur across any edge).
  std::map<std::pair<int, int>, std::pair<int, double>> boundary_smoothness() const;

  // Fragments of one curved face, each fitted on too few points to recognise the others (a
  // fillet cut into pieces with different radii), or two large curved faces fitted with
  // different parameters (an elbow as two tori): adjacent faces that meet smoothly (their fitted
  // normals agree across the boundary) and whose union one surface explains become one face.
  // Smallest pairs first.
  void merge_fragments();

  // Free-form regions: a smooth surface no analytic kind explains comes out of growth as many
  // analytic fragments, each within the noise on its own part, each curved but gently (its fitted
  // normals within 60 degrees of their mean; a bore or a boss sweeps them further). A component of
  // such faces joined by smooth boundaries (fitted normals within 10 degrees across them), two of
  // them curved at least (planes alone are planes; a plane and one curved face, a plane and its
  // blend), becomes one B-spline face when one B-spline explains the union within kFreeFormSigmas
  // noise and costs less than the fragments, on an even subsample of n of its points: RSS / sigma^2
  // + poles ln n against the fragments' RSS on their own surfaces / sigma^2 + their parameters ln n
  // + a bit for each graph edge across their boundaries (at the subsample's density).
  void merge_free_form();

  // Boundary points go to the neighbouring face that explains them best, ring after ring (a
  // region grown across a tangent edge gives its intruding points back); free points next to a
  // face that explains them join it.
  // Unknown regions (surface-less faces, present when a coarse segmentation is carried to every
  // point) neither give nor take points.
  void reassign_boundaries();

  // Free points whose PCA normal is blurred by a nearby edge: the nearest adjacent face whose
  // surface passes within the tolerance takes them (growing out one ring per pass, `rings` at
  // most).
  void join_free_points(int rings = 4);

  // Where two faces meet tangentially (a fillet running into a plane), points up to
  // sqrt(2 r tolerance) either side of the contact are within the tolerance of both surfaces, so
  // distance cannot place them (and growth gave many of them to whichever face reached them
  // first); the contact can. d(p) = n_b(p) - n_a(p), the difference of the two surfaces' normals
  // at p, is to first order the curvature difference times the offset from the contact, so it
  // reverses across the contact, and it carries almost no noise: it depends on where a point
  // lies along the surfaces, not on its distance from them. The band of points within twice the
  // tolerance of both surfaces (twice: points the noise pushed just past one surface's tolerance
  // would otherwise be holes in the band with a side of their own) is entered breadth-first from
  // its rim, the points just outside it within the tolerance of one surface only, whose side is
  // certain; each band point takes the side of the rim point that reached it when its d points
  // the same way as that rim point's, the other side when it points the opposite way (and when
  // that side's surface is within the tolerance). A pair whose two rims' d do not point opposite
  // ways where they meet (two planes, a sharp edge: d constant) keeps its labels.
  // Returns the faces that gained or lost points.
  std::vector<char> cut_tangent_contacts();

  // The tangent cut places the contact where the two surfaces' normals agree; a fillet fitted on
  // the part of its arc that the planes left it (growth gave them the rest, as far as their
  // tolerance reaches) has too small a radius, which puts that place short of the true contact.
  // Refitting the faces on what the cut gave them and cutting again moves it out (a few rounds).
  void settle_tangent_contacts();

  // A face whose points its neighbours' surfaces explain (a band along an edge where blurred
  // normals stopped the neighbours' growth) is no face: its points go to the nearest of them.
  // Smallest first, so that a dissolved band's points can settle a larger face's case.
  void dissolve_explained_faces();

  // The kind chosen while a region grew saw points that its neighbours or the tangent cut have
  // since taken (the 6 x 12 mm end of a jaw, bent into a torus by the walls' points along its
  // edges; a fillet that had a strip of its plane), and on a core that leaves out the border
  // where a narrow band shows its shape (a 6-mm hole wall: a sphere on its middle 3 mm): with
  // its final points, all of them now, each face's kind is chosen once more and kept when the
  // new surface explains its points.
  void settle_kinds();
  // Whether a curved surface's residuals `curved` lie below a simpler one's `simpler` (on the
  // same points) by more than kSystematicMargin times the systematic error the curved one leaves.
  bool bends_beyond_systematic(const std::vector<double>& simpler,
                               const std::vector<double>& curved) const;
  // The cylinder `sel` fitted, refined on `ids`, from which `curved` (a cone or a torus, on `p`,
  // their subset) does not bend beyond the systematic error: a torus that a warp bent out of a
  // cylinder (a mug's body as a torus of 0.8-m major radius), a cone of a few degrees. The
  // cylinder is the limit of both (half-angle to zero, major radius to infinity: a torus whose
  // major radius is under the face's extent is not tried). nullopt when the curved surface bends
  // beyond that, or no cylinder refines into one no designer would draw for the points.
  std::optional<Surface> unbent(const Selection& sel, const std::vector<PointId>& ids,
                                const std::vector<Vec3>& p, const FitResult& curved) const;

  // Two walls a few noise sigmas apart (a thin tube's inner and outer wall under noise that the
  // local fits, straddling both, read as twice what it is) grow into one face whose surface runs
  // between them. Each face is tried as two: its points split where their signed residuals'
  // two clusters (1-D 2-means) divide, each part's surface refined on it and every point given
  // to the nearer, three rounds; the split stands when the residuals about one of the two
  // surfaces fall into two clusters with a valley between them (one surface's residuals,
  // split so, stay one cluster however the halves are refitted), each part is a face, and the
  // two do not face the same way (two layers that do are one surface seen twice by warped
  // views).
  void split_double_walls();

  // What no engineering surface explains (an organic shape, foliage, a random walk) is kept as
  // `unknown` faces, surface-less: the connected regions of unassigned points at least twice
  // the smallest face (the crumbs along edges stay unassigned).
  void mark_unknown_regions();

  Segmentation finish();

  const std::vector<Vec3>& pts_;
  const Neighborhoods& graph_;
  const std::vector<Vec3>& normals_;
  const SegmentOptions& options_;
  std::vector<int> label_;
  std::vector<char> scratch_;  // core()'s membership marks
  std::vector<SegmentFace> faces_;
  std::vector<PointId> order_;                // seeds, smoothest (lowest PCA variation) first
  Deadline deadline_;                         // of options_.time_limit_s, from run()
  const std::vector<Rgb>* colors_ = nullptr;  // the scan's colours, with the colour cue
  // With the colour cue: colours averaged over each neighbourhood
  std::vector<Eigen::Vector3f> colour_;
  const double eps_, cos_max_, noise_, random_noise_;
  const std::size_t min_face_;
  const int seed_size_;
  const int core_rings_;
};

}  // namespace c2c::segment_detail
