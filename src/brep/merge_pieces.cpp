#include "merge_pieces.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Surface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <gp_Pnt2d.hxx>
#include <gp_Vec2d.hxx>
#include <map>
#include <numbers>
#include <optional>
#include <utility>

#include "c2c/core/union_find.h"

namespace c2c::detail {

namespace {

// An edge of a piece, oriented as on the piece's surface (the piece taken forward).
struct Use {
  int piece;
  TopoDS_Edge edge;
};

// The boundary edges of a face taken forward, their orientations relative to its surface; edges
// inside the face (INTERNAL, EXTERNAL) bound nothing and are left out.
std::vector<TopoDS_Edge> surface_edges(const TopoDS_Face& f) {
  std::vector<TopoDS_Edge> out;
  for (TopExp_Explorer e(f.Oriented(TopAbs_FORWARD), TopAbs_EDGE); e.More(); e.Next())
    if (e.Current().Orientation() == TopAbs_FORWARD || e.Current().Orientation() == TopAbs_REVERSED)
      out.push_back(TopoDS::Edge(e.Current()));
  return out;
}

// Where an oriented edge starts and ends on the surface of `on` (both ends of a seam lie on one
// vertex but at two places of the surface's parameters), and its direction there.
struct Ends {
  gp_Pnt2d start{1e300, 1e300}, end{-1e300, -1e300};
  gp_Vec2d start_dir{1, 0}, end_dir{1, 0};
};

Ends ends_on(const TopoDS_Edge& e, const TopoDS_Face& on) {
  double first = 0, last = 0;
  const Handle(Geom2d_Curve) c = BRep_Tool::CurveOnSurface(e, on, first, last);
  Ends out;
  if (c.IsNull()) return out;
  gp_Vec2d d0, d1;
  c->D1(first, out.start, d0);
  c->D1(last, out.end, d1);
  out.start_dir = d0;
  out.end_dir = d1;
  if (e.Orientation() == TopAbs_REVERSED) {
    std::swap(out.start, out.end);
    out.start_dir = -d1;
    out.end_dir = -d0;
  }
  return out;
}

// The turn from direction a to direction b, in (-pi, pi]: positive to the left.
double turn(const gp_Vec2d& a, const gp_Vec2d& b) {
  if (!(a.Magnitude() > 0 && b.Magnitude() > 0)) return 0;
  const double t = a.Angle(b);  // -pi for a U-turn: it turns left as far as any can
  return t <= -std::numbers::pi + 1e-12 ? std::numbers::pi : t;
}

// The oriented edges on the surface of `on` chained into closed wires. From the end of each edge
// the wire goes on with the edge that starts at the same vertex and the same place of the
// parameters (or closes back to its first edge); where several do (loops that touch), with the
// one that turns most to the left, so that the face, on the edges' left, is traced loop by loop.
// nullopt where a chain does not close or two choices turn alike.
std::optional<std::vector<std::vector<TopoDS_Edge>>> chain_wires(
    const std::vector<TopoDS_Edge>& edges, const TopoDS_Face& on) {
  constexpr double kClear = 10;       // a start this much nearer than the next is the one
  constexpr double kSameTurn = 1e-9;  // radians
  TopTools_IndexedMapOfShape vertices;
  std::vector<int> from(edges.size()), to(edges.size());
  std::vector<Ends> ends(edges.size());
  std::multimap<int, int> starting;  // vertex -> the edges that start there
  for (std::size_t k = 0; k < edges.size(); ++k) {
    from[k] = vertices.Add(TopExp::FirstVertex(edges[k], Standard_True));
    to[k] = vertices.Add(TopExp::LastVertex(edges[k], Standard_True));
    ends[k] = ends_on(edges[k], on);
    starting.emplace(from[k], static_cast<int>(k));
  }
  std::vector<bool> used(edges.size(), false);
  std::vector<std::vector<TopoDS_Edge>> wires;
  for (std::size_t first = 0; first < edges.size(); ++first) {
    if (used[first]) continue;
    std::vector<TopoDS_Edge> wire;
    for (int k = static_cast<int>(first);;) {
      used[k] = true;
      wire.push_back(edges[k]);
      // The candidates: unused edges from this vertex, and closing the wire (-1).
      std::vector<std::pair<double, int>> near;  // distance to this edge's end, candidate
      if (to[k] == from[first]) near.emplace_back(ends[first].start.Distance(ends[k].end), -1);
      for (auto [it, stop] = starting.equal_range(to[k]); it != stop; ++it)
        if (!used[it->second])
          near.emplace_back(ends[it->second].start.Distance(ends[k].end), it->second);
      if (near.empty()) return std::nullopt;
      std::sort(near.begin(), near.end());
      const double reach = kClear * near.front().first + 1e-12;
      std::erase_if(near, [reach](const auto& c) { return c.first > reach; });
      int next = near.front().second;
      if (near.size() > 1) {
        double best = -10, second = -10;
        for (const auto& [d, c] : near) {
          const double t = turn(ends[k].end_dir, ends[c < 0 ? first : c].start_dir);
          if (t > best) {
            second = best;
            best = t;
            next = c;
          } else {
            second = std::max(second, t);
          }
        }
        if (best - second < kSameTurn) return std::nullopt;
      }
      if (next == -1) break;
      k = next;
    }
    wires.push_back(std::move(wire));
  }
  return wires;
}

// One face on the surface of `like` bounded by `wires`, oriented as `like`; nullopt when
// BRepCheck refuses it.
std::optional<TopoDS_Face> face_of_wires(const TopoDS_Face& like,
                                         const std::vector<std::vector<TopoDS_Edge>>& wires,
                                         double tolerance) {
  TopLoc_Location loc;
  const Handle(Geom_Surface)& surface = BRep_Tool::Surface(like, loc);
  BRep_Builder builder;
  TopoDS_Face f;
  builder.MakeFace(f, surface, loc, tolerance);
  for (const auto& edges : wires) {
    TopoDS_Wire w;
    builder.MakeWire(w);
    for (const TopoDS_Edge& e : edges) builder.Add(w, e);
    w.Closed(Standard_True);
    builder.Add(f, w);
  }
  if (!BRepCheck_Analyzer(f).IsValid()) return std::nullopt;
  return TopoDS::Face(f.Oriented(like.Orientation()));
}

}  // namespace

PieceMerge merge_pieces(const std::vector<TopoDS_Face>& pieces) {
  const int n = static_cast<int>(pieces.size());
  // Every edge's uses, across all pieces.
  TopTools_IndexedMapOfShape edge_index;
  std::vector<std::vector<Use>> uses;
  for (int p = 0; p < n; ++p)
    for (const TopoDS_Edge& e : surface_edges(pieces[p])) {
      const int i = edge_index.Add(e) - 1;
      if (i == static_cast<int>(uses.size())) uses.emplace_back();
      uses[i].push_back({p, e});
    }
  // Pieces on one surface (handle and location), one orientation, across an edge only they use,
  // once each and in opposite senses.
  auto same_side = [&](int p, int q) {
    TopLoc_Location lp, lq;
    return BRep_Tool::Surface(pieces[p], lp) == BRep_Tool::Surface(pieces[q], lq) &&
           lp.IsEqual(lq) && pieces[p].Orientation() == pieces[q].Orientation();
  };
  // Not across a seam of the surface: the pieces' parameters are in one period, so a face across
  // it would need its curves on the surface moved by a period (the arrangement puts the seam where
  // the face has no points, occt::geom_surface).
  UnionFind groups(pieces.size());
  std::vector<bool> between(uses.size(), false);  // an edge two joined pieces share
  for (std::size_t i = 0; i < uses.size(); ++i) {
    if (uses[i].size() != 2) continue;
    const Use& a = uses[i][0];
    const Use& b = uses[i][1];
    if (a.piece == b.piece || a.edge.Orientation() == b.edge.Orientation()) continue;
    if (!same_side(a.piece, b.piece) || BRep_Tool::IsClosed(a.edge, pieces[a.piece])) continue;
    between[i] = true;
    groups.join(a.piece, b.piece);
  }
  std::map<int, std::vector<int>> members;
  for (int p = 0; p < n; ++p) members[groups.find(p)].push_back(p);
  PieceMerge out;
  out.face_of.assign(pieces.size(), -1);
  auto keep = [&](const std::vector<int>& group) {
    for (int p : group) {
      out.face_of[p] = static_cast<int>(out.faces.size());
      out.faces.push_back(pieces[p]);
    }
  };
  for (const auto& [root, group] : members) {
    if (group.size() == 1) {
      keep(group);
      continue;
    }
    std::vector<TopoDS_Edge> boundary;
    double tolerance = 0;
    for (int p : group) {
      tolerance = std::max(tolerance, BRep_Tool::Tolerance(pieces[p]));
      for (const TopoDS_Edge& e : surface_edges(pieces[p]))
        if (!between[edge_index.FindIndex(e) - 1]) boundary.push_back(e);
    }
    const TopoDS_Face on = TopoDS::Face(pieces[group.front()].Oriented(TopAbs_FORWARD));
    const auto wires = chain_wires(boundary, on);
    const auto face =
        wires ? face_of_wires(pieces[group.front()], *wires, tolerance) : std::nullopt;
    if (!face) {
      ++out.kept_groups;
      keep(group);
      continue;
    }
    for (int p : group) out.face_of[p] = static_cast<int>(out.faces.size());
    out.faces.push_back(*face);
  }
  return out;
}

}  // namespace c2c::detail
