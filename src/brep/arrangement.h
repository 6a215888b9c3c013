// Internal to brep: the first half of build_solid's route. The fitted surfaces, extended, split
// space into cells (BOPAlgo_MakerVolume); the oriented points on the cells' faces are the
// evidence by which a minimum cut labels each cell inside or outside.
#pragma once
#include <Geom_Surface.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Face.hxx>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "c2c/brep/solid.h"

namespace c2c::detail {

struct Occurrence {
  int cell;
  TopoDS_Face face;  // oriented as in the cell's shell: its normal points out of the cell
};

// The arrangement: the cells the extended surfaces enclose and the cells' faces ("pieces"),
// each on one input surface.
struct Arrangement {
  std::vector<Handle(Geom_Surface)> geoms;  // per input face
  std::map<const Geom_Surface*, int> origin_of_surface;
  TopTools_IndexedMapOfShape pieces;
  std::vector<std::vector<Occurrence>> occ;  // per piece: the cells it bounds
  std::vector<int> origin;                   // per piece: its input face (-1: none)
  int cells = 0;
};

struct PieceEvidence {
  double points = 0;    // points found on the piece (scaled back from the subsample)
  double agree = 0;     // of them: normal along the surface normal minus against it
  double expected = 0;  // points its area would hold
  double area = 0;
};

// Whether a solid holds the point at infinity: a shell read inside out, the space outside it.
bool is_exterior(const TopoDS_Shape& solid);

// The arrangement of the faces' surfaces, each extended beyond its points by at most margin (and
// over the box of `corners` with options.span_box), or none with `note` saying why the boolean gave
// none. fuzzy > 0 lets the boolean treat entities that close as coincident.
std::optional<Arrangement> arrange(const std::vector<SolidFace>& faces, const SolidOptions& options,
                                   double fuzzy, double margin,
                                   const std::vector<Eigen::Vector3d>& corners, std::string& note);

// The point evidence on every piece.
std::vector<PieceEvidence> gather_evidence(const Arrangement& a,
                                           const std::vector<SolidFace>& faces,
                                           const SolidOptions& options);

// Inside or outside for every cell, reading the normals of `flipped` faces reversed.
std::vector<bool> label_cells(const Arrangement& a, const std::vector<PieceEvidence>& evidence,
                              const std::vector<SolidFace>& faces, int& flipped);

}  // namespace c2c::detail
