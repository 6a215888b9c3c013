// OCCT 7.6 operations that can run for many minutes or crash on some arrangements of curved
// pieces (the boolean arrangement's nested stages do not check its break; ShapeFix_Shape can
// recurse without end through its reshape history and overflow the stack). Each runs in a forked
// child that hands back the result as BREP text, and is killed when it runs out of time: the caller
// gets nullopt and a reason instead of a hang or a crash.
#pragma once

#include <TopoDS_Shape.hxx>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace c2c::occt {

struct Images {
  TopoDS_Shape shape;
  // Result face, index of the input face it came from
  std::vector<std::pair<TopoDS_Shape, int>> images;
};

using Operation = std::function<Images(const TopoDS_Shape&, const std::vector<TopoDS_Shape>&)>;

// fn() run in a forked child: the text it returns, or nullopt, with `why` naming `what` (and
// saying what a c2c::Error or Standard_Failure said), when it threw, crashed or ran past `seconds`.
std::optional<std::string> run_in_child(const std::string& what,
                                        const std::function<std::string()>& fn, double seconds,
                                        std::string& why);

// op(shape, faces) run in a forked child; nullopt, with `why` naming `what`, when it threw,
// crashed or ran past `seconds`.
std::optional<Images> run_guarded(const std::string& what, const Operation& op,
                                  const TopoDS_Shape& shape, const std::vector<TopoDS_Shape>& faces,
                                  double seconds, std::string& why);

// ShapeFix_Shape's repair of `shape`, with the images of `faces`; nullopt, with `why` set, when
// it failed, crashed or ran past `seconds`.
std::optional<Images> fix_shape(const TopoDS_Shape& shape, const std::vector<TopoDS_Shape>& faces,
                                double seconds, std::string& why);

}  // namespace c2c::occt
