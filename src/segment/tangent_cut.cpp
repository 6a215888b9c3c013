// The tangent cut: where two faces meet tangentially, each side read from the band's rim.
#include "segmenter.h"

namespace c2c::segment_detail {

std::vector<char> Segmenter::cut_tangent_contacts() {
  std::vector<char> changed(faces_.size(), 0);
  std::vector<char>& in = scratch_;  // all zero between calls; 1 in the band, 2 once reached
  for (const auto& [ab, c] : boundary_smoothness()) {
    const int a = ab.first, b = ab.second;  // (clang 14 cannot capture structured bindings)
    if (c.first < 10 || c.second / c.first < std::cos(30 * std::numbers::pi / 180)) continue;
    const Surface& sa = *faces_[a].surface;
    const Surface& sb = *faces_[b].surface;
    const auto ours = [&](PointId i) { return label_[i] == a || label_[i] == b; };
    const auto within = [&](const Surface& s, PointId i, double t) {
      return std::abs(signed_distance(s, pts_[i])) <= t;
    };
    const auto near = [&](const Surface& s, PointId i) { return within(s, i, eps_); };
    const auto in_band = [&](PointId i) {
      return ours(i) && within(sa, i, 2 * eps_) && within(sb, i, 2 * eps_);
    };
    std::vector<PointId> band;
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      if (!ours(static_cast<PointId>(i)) || !in_band(static_cast<PointId>(i))) continue;
      const int other = label_[i] == a ? b : a;
      for (PointId q : graph_.of(i))
        if (label_[q] == other) {
          band.push_back(static_cast<PointId>(i));
          in[i] = 1;
          break;
        }
    }
    for (std::size_t h = 0; h < band.size(); ++h)
      for (PointId q : graph_.of(band[h]))
        if (!in[q] && in_band(q)) {
          in[q] = 1;
          band.push_back(q);
        }
    const auto d = [&](PointId i) -> Vec3 {
      const Vec3 n_a = surface_normal(sa, pts_[i]);
      Vec3 n_b = surface_normal(sb, pts_[i]);
      if (n_b.dot(n_a) < 0) n_b = -n_b;
      return n_b - n_a;
    };
    // The rim, then the band breadth-first: each reached point's reference d and side.
    struct Ref {
      Vec3 d;
      int side;
    };
    std::unordered_map<PointId, Ref> ref;
    std::vector<PointId> queue;
    for (PointId i : band)
      for (PointId q : graph_.of(i))
        if (!in[q] && ours(q) && !ref.count(q) && near(sa, q) != near(sb, q)) {
          ref.emplace(q, Ref{d(q), near(sa, q) ? a : b});
          queue.push_back(q);
        }
    std::size_t opposite = 0, meetings = 0;
    for (std::size_t h = 0; h < queue.size(); ++h) {
      const Ref r = ref.at(queue[h]);
      for (PointId q : graph_.of(queue[h])) {
        if (in[q] == 1) {
          in[q] = 2;
          ref.emplace(q, r);
          queue.push_back(q);
        } else if (in[q] == 2) {
          const Ref& o = ref.at(q);
          if (o.side != r.side) ++meetings, opposite += o.d.dot(r.d) < 0;
        }
      }
    }
    for (PointId i : band) in[i] = 0;
    if (2 * opposite <= meetings) continue;
    for (PointId i : band) {
      const auto r = ref.find(i);  // a band enclosed by other faces has no rim
      if (r == ref.end()) continue;
      const int to = d(i).dot(r->second.d) >= 0 ? r->second.side : (r->second.side == a ? b : a);
      if (to == label_[i] || !near(to == a ? sa : sb, i)) continue;
      label_[i] = to;
      changed[a] = changed[b] = 1;
    }
  }
  return changed;
}

void Segmenter::settle_tangent_contacts() {
  for (int round = 0; round < 4; ++round) {
    const std::vector<char> changed = cut_tangent_contacts();
    if (std::none_of(changed.begin(), changed.end(), [](char c) { return c; })) break;
    const std::vector<std::vector<PointId>> members = face_members();
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (changed[f] && faces_[f].surface && members[f].size() >= min_face_)
        if (auto s = refine(*faces_[f].surface, members[f])) faces_[f].surface = s;
  }
}

}  // namespace c2c::segment_detail
