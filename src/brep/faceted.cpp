#include "c2c/brep/faceted.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepGProp.hxx>
#include <BRep_Builder.hxx>
#include <Eigen/Geometry>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <gp_Pnt.hxx>
#include <unordered_map>

#include "c2c/core/error.h"
#include "occt_shape.h"

namespace c2c {

namespace {
std::uint64_t edge_key(PointId a, PointId b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)),
             hi = static_cast<std::uint32_t>(std::max(a, b));
  return (std::uint64_t{lo} << 32) | hi;
}
}  // namespace

FacetedResult build_faceted(const PointCloud& mesh, const ProgressFn& progress) {
  if (!mesh.is_mesh())
    throw Error(ErrorCode::kInput,
                "faceted conversion needs triangles: the scan is a bare point "
                "cloud (give a scan mesh or an organised grid)");
  FacetedResult result;
  try {
    std::vector<TopoDS_Vertex> vertices(mesh.size());
    auto vertex = [&](PointId i) -> const TopoDS_Vertex& {
      if (vertices[i].IsNull()) {
        const Eigen::Vector3d& p = mesh.positions[i];
        vertices[i] = BRepBuilderAPI_MakeVertex(gp_Pnt(p.x(), p.y(), p.z()));
      }
      return vertices[i];
    };
    struct EdgeUse {
      TopoDS_Edge edge;  // oriented from the lower to the higher point id
      int uses = 0;
      int forward = 0;  // uses running from the lower to the higher id
    };
    std::unordered_map<std::uint64_t, EdgeUse> edges;
    edges.reserve(mesh.triangles.size() * 2);
    BRep_Builder builder;
    TopoDS_Shell shell;
    builder.MakeShell(shell);
    const std::size_t total = mesh.triangles.size();
    for (std::size_t t = 0; t < total; ++t) {
      const Triangle& tri = mesh.triangles[t];
      const Eigen::Vector3d a = mesh.positions[tri[0]], b = mesh.positions[tri[1]],
                            c = mesh.positions[tri[2]];
      const double scale = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      if (!((b - a).cross(c - a).norm() > 1e-12 * scale * scale)) {
        ++result.skipped_degenerate;
        continue;
      }
      BRepBuilderAPI_MakeWire wire;
      for (int k = 0; k < 3; ++k) {
        const PointId p = tri[k], q = tri[(k + 1) % 3];
        EdgeUse& use = edges[edge_key(p, q)];
        if (use.edge.IsNull())
          use.edge = BRepBuilderAPI_MakeEdge(vertex(std::min(p, q)), vertex(std::max(p, q)));
        ++use.uses;
        const bool fwd = p < q;
        if (fwd) ++use.forward;
        wire.Add(TopoDS::Edge(fwd ? use.edge : use.edge.Reversed()));
      }
      BRepBuilderAPI_MakeFace face(wire.Wire(), /*OnlyPlane=*/true);
      if (!face.IsDone()) {
        ++result.skipped_degenerate;
        continue;
      }
      builder.Add(shell, face.Face());
      ++result.faces;
      if (progress && (t + 1) % 4096 == 0) progress("faceting", double(t + 1) / total);
    }
    report_progress(progress, "faceting", 1.0);
    if (result.faces == 0)
      throw Error(ErrorCode::kInput, "faceted conversion: every triangle is degenerate");
    // Closed and consistently oriented: each edge used by two faces, once in each direction.
    bool closed = true;
    for (const auto& [key, use] : edges) closed = closed && use.uses == 2 && use.forward == 1;
    closed = closed && result.skipped_degenerate == 0;
    shell.Closed(closed);
    if (closed) {
      TopoDS_Solid solid = BRepBuilderAPI_MakeSolid(shell);
      GProp_GProps props;
      BRepGProp::VolumeProperties(solid, props);
      if (props.Mass() < 0) solid.Reverse();  // inward-facing triangles
      result.shape = make_shape(solid);
      result.solid = true;
    } else {
      result.shape = make_shape(shell);
    }
  } catch (const Standard_Failure& f) {
    throw Error(ErrorCode::kInternal,
                std::string("faceted conversion: OpenCASCADE failed: ") + f.GetMessageString());
  }
  return result;
}

}  // namespace c2c
