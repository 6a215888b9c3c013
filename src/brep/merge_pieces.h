// Internal to brep: the boundary's pieces of one surface joined into one face. The arrangement
// splits every surface where any other crosses it, so one face of the solid comes out as many
// pieces; ShapeUpgrade_UnifySameDomain (OCCT 7.6) merges them, but ran for minutes on some
// arrangements of a hundred pieces (a plate with slots: over 5 minutes on 124). Here the pieces
// already know their surface: pieces of one surface, one orientation, that share an edge are
// joined by dropping the edges between them and chaining the rest into wires, in time linear in
// the edges.
#pragma once
#include <TopoDS_Face.hxx>
#include <vector>

namespace c2c::detail {

struct PieceMerge {
  std::vector<TopoDS_Face> faces;  // oriented as the pieces were
  std::vector<int> face_of;        // per input piece: the face it became part of
  int kept_groups = 0;  // groups left in their pieces: the boundary did not chain into a valid face
};

// `pieces`: the faces of a solid's boundary, oriented as in its shells.
PieceMerge merge_pieces(const std::vector<TopoDS_Face>& pieces);

}  // namespace c2c::detail
