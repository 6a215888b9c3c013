// is_exterior, by which the arrangement tells the boolean's cells from the space outside them: a
// cell is finite; a shell read inside out bounds the exterior. (That `arrange` skips such a solid
// is seen end to end only: no small input is known that makes the boolean return one.)
#include "arrangement.h"

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

namespace c2c::detail {
namespace {

TEST(Arrangement, ABoxIsACellAndItsComplementTheExterior) {
  const TopoDS_Solid box = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 10, 20, 30).Solid();
  EXPECT_FALSE(is_exterior(box));
  EXPECT_TRUE(is_exterior(box.Reversed()));
  // A box with a cavity (its inner shell reversed) is finite too.
  const TopoDS_Solid inner = BRepPrimAPI_MakeBox(gp_Pnt(2, 2, 2), 4, 4, 4).Solid();
  TopoDS_Shell outer_shell, inner_shell;
  for (TopExp_Explorer e(box, TopAbs_SHELL); e.More(); e.Next())
    outer_shell = TopoDS::Shell(e.Current());
  for (TopExp_Explorer e(inner, TopAbs_SHELL); e.More(); e.Next())
    inner_shell = TopoDS::Shell(e.Current());
  BRepBuilderAPI_MakeSolid hollow(outer_shell);
  hollow.Add(TopoDS::Shell(inner_shell.Reversed()));
  EXPECT_FALSE(is_exterior(hollow.Solid()));
}

}  // namespace
}  // namespace c2c::detail
