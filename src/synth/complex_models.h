// Internal to synth: the library's tier of parts with 10 to 400 faces (issue 23), patterns of one
// feature on a plate as machined parts have them, so that the stages' cost can be measured against
// the face count. Millimetres.
#pragma once

#include <TopoDS_Shape.hxx>

namespace c2c::synth::detail {

// A 12-mm plate with `holes` through holes of radius 4 on a 16-mm grid: 6 + holes faces.
TopoDS_Shape hole_plate(int holes);
// A 16-mm plate with `pockets` 6-mm-deep pockets of 14 x 10 mm whose corners are rounded
// (radius 3): 6 + 9 pockets faces (a floor, four walls, four corner cylinders each).
TopoDS_Shape pocket_plate(int pockets);
// A 10-mm plate with `bosses` bosses of radius 6 and height 8, their top edges chamfered 1 mm
// and a blind hole of radius 2.5, 6 mm deep, in each: 6 + 5 bosses faces (side, chamfer, top, bore,
// bottom).
TopoDS_Shape boss_plate(int bosses);

}  // namespace c2c::synth::detail
