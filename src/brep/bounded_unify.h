// ShapeUpgrade_UnifySameDomain under a time limit. OCCT 7.6's unify has no progress or cancel
// hook and can run for many minutes on some arrangements of curved pieces, so it runs in a forked
// child that hands back the result as BREP text, and is killed when it runs out of time.
#pragma once

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace c2c::occt {

struct Unified {
  TopoDS_Shape shape;
  std::vector<std::pair<TopoDS_Shape, int>> images;  // result face, index of the input face it came from
};

// Faces of one surface in `shape` merged (edges too); `faces` are the faces whose images are
// wanted. nullopt, with `why` set, when the unify failed or ran past `seconds`.
std::optional<Unified> unify_same_domain(const TopoDS_Shape& shape, const std::vector<TopoDS_Face>& faces,
                                         double seconds, std::string& why);

}  // namespace c2c::occt
