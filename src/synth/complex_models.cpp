#include "complex_models.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS_Edge.hxx>
#include <cmath>
#include <gp_Ax2.hxx>
#include <utility>
#include <vector>

#include "model_tools.h"

namespace c2c::synth::detail {

namespace {

// n sites on a grid of the given pitch, about 1.5 times as wide as deep, row by row: their
// centres, and the plate's size with one pitch of border.
struct Grid {
  std::vector<std::pair<double, double>> sites;
  double width = 0, depth = 0;
};

Grid grid(int n, double pitch) {
  const int cols = static_cast<int>(std::ceil(std::sqrt(1.5 * n)));
  const int rows = (n + cols - 1) / cols;
  Grid g{{}, (cols + 1) * pitch, (rows + 1) * pitch};
  for (int k = 0; k < n; ++k) g.sites.emplace_back((k % cols + 1) * pitch, (k / cols + 1) * pitch);
  return g;
}

// a with every tool removed (op = cut) or added (fuse) in one boolean: the tools do not touch.
template <class Op>
TopoDS_Shape with_tools(const TopoDS_Shape& a, const std::vector<TopoDS_Shape>& tools) {
  TopTools_ListOfShape args, list;
  args.Append(a);
  for (const TopoDS_Shape& t : tools) list.Append(t);
  Op op;
  op.SetArguments(args);
  op.SetTools(list);
  op.Build();
  return op.Shape();
}

}  // namespace

TopoDS_Shape hole_plate(int holes) {
  constexpr double kPitch = 16, kRadius = 4, kThick = 12;
  const Grid g = grid(holes, kPitch);
  std::vector<TopoDS_Shape> tools;
  for (const auto& [x, y] : g.sites)
    tools.push_back(BRepPrimAPI_MakeCylinder(axis_z(x, y, -1), kRadius, kThick + 2).Shape());
  const TopoDS_Shape plate = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), g.width, g.depth, kThick).Shape();
  return clean(with_tools<BRepAlgoAPI_Cut>(plate, tools));
}

TopoDS_Shape pocket_plate(int pockets) {
  constexpr double kPitch = 22, kLong = 14, kShort = 10, kDeep = 6, kThick = 16, kCorner = 3;
  const Grid g = grid(pockets, kPitch);
  std::vector<TopoDS_Shape> tools;
  for (const auto& [x, y] : g.sites) {
    const TopoDS_Shape b =
        BRepPrimAPI_MakeBox(gp_Pnt(x - kLong / 2, y - kShort / 2, kThick - kDeep), kLong, kShort,
                            kDeep + 1)
            .Shape();
    BRepFilletAPI_MakeFillet f(b);
    for (const TopoDS_Edge& edge : straight_edges(b, gp_Dir(0, 0, 1))) f.Add(kCorner, edge);
    tools.push_back(f.Shape());
  }
  const TopoDS_Shape plate = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), g.width, g.depth, kThick).Shape();
  return clean(with_tools<BRepAlgoAPI_Cut>(plate, tools));
}

TopoDS_Shape boss_plate(int bosses) {
  constexpr double kPitch = 20, kRadius = 6, kHigh = 8, kThick = 10, kChamfer = 1, kBore = 2.5,
                   kFloor = 2;  // the bore's bottom above the plate's top
  const Grid g = grid(bosses, kPitch);
  std::vector<TopoDS_Shape> add, remove;
  for (const auto& [x, y] : g.sites) {
    // The boss sinks 1 mm into the plate so that the fuse meets it in a volume, not a face.
    const TopoDS_Shape side =
        BRepPrimAPI_MakeCylinder(axis_z(x, y, kThick - 1), kRadius, kHigh - kChamfer + 1).Shape();
    const TopoDS_Shape chamfer = BRepPrimAPI_MakeCone(axis_z(x, y, kThick + kHigh - kChamfer),
                                                      kRadius, kRadius - kChamfer, kChamfer)
                                     .Shape();
    add.push_back(BRepAlgoAPI_Fuse(side, chamfer).Shape());
    remove.push_back(BRepPrimAPI_MakeCylinder(axis_z(x, y, kThick + kFloor), kBore, kHigh).Shape());
  }
  const TopoDS_Shape plate = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), g.width, g.depth, kThick).Shape();
  const TopoDS_Shape fused = clean(with_tools<BRepAlgoAPI_Fuse>(plate, add));
  return clean(with_tools<BRepAlgoAPI_Cut>(fused, remove));
}

}  // namespace c2c::synth::detail
