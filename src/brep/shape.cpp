#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <algorithm>
#include <cstdlib>
#include <gp_Trsf.hxx>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "c2c/core/error.h"
#include "guarded_occt.h"
#include "occt_shape.h"

namespace c2c {

Shape::Shape() : impl_(std::make_unique<Impl>()) {}
Shape::~Shape() = default;
Shape::Shape(const Shape& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Shape& Shape::operator=(const Shape& o) {
  *impl_ = *o.impl_;
  return *this;
}
Shape::Shape(Shape&&) noexcept = default;
Shape& Shape::operator=(Shape&&) noexcept = default;

bool Shape::is_null() const { return impl_->shape.IsNull(); }

void silence_occt_messages() {
  static std::once_flag once;
  std::call_once(once, [] {
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    for (Message_SequenceOfPrinters::Iterator it(m->Printers()); it.More(); it.Next())
      it.Value()->SetTraceLevel(Message_Fail);
  });
}

Shape make_shape(const TopoDS_Shape& s) {
  Shape out;
  out.impl().shape = s;
  return out;
}

ShapeSummary Shape::summary() const {
  ShapeSummary s;
  const TopoDS_Shape& sh = impl_->shape;
  if (sh.IsNull()) return s;
  auto count = [&sh](TopAbs_ShapeEnum t) {
    TopTools_IndexedMapOfShape m;
    TopExp::MapShapes(sh, t, m);
    return m.Extent();
  };
  s.solids = count(TopAbs_SOLID);
  s.shells = count(TopAbs_SHELL);
  s.faces = count(TopAbs_FACE);
  s.edges = count(TopAbs_EDGE);
  s.vertices = count(TopAbs_VERTEX);
  s.tolerance = largest_tolerance(sh);
  s.closed = s.shells > 0;
  for (TopExp_Explorer e(sh, TopAbs_SHELL); e.More(); e.Next())
    s.closed = s.closed && BRep_Tool::IsClosed(e.Current());
  try {
    s.valid = BRepCheck_Analyzer(sh).IsValid();
    GProp_GProps area;
    BRepGProp::SurfaceProperties(sh, area, kMassPrecision);
    s.area = area.Mass();
    if (s.solids > 0) {
      GProp_GProps vol;
      BRepGProp::VolumeProperties(solids_of(sh), vol, kMassPrecision);
      s.volume = vol.Mass();
    }
  } catch (const Standard_Failure& f) {
    s.valid = false;
  }
  return s;
}

Shape scaled_shape(const Shape& shape, double factor) {
  if (shape.is_null()) return shape;
  gp_Trsf t;
  t.SetScale(gp_Pnt(0, 0, 0), factor);
  try {
    return make_shape(BRepBuilderAPI_Transform(shape.impl().shape, t, Standard_True).Shape());
  } catch (const Standard_Failure& f) {
    throw Error(ErrorCode::kInternal,
                std::string("scaling a shape failed: ") + f.GetMessageString());
  }
}

double largest_tolerance(const TopoDS_Shape& s) {
  double worst = 0;
  for (TopExp_Explorer e(s, TopAbs_VERTEX); e.More(); e.Next())
    worst = std::max(worst, BRep_Tool::Tolerance(TopoDS::Vertex(e.Current())));
  for (TopExp_Explorer e(s, TopAbs_EDGE); e.More(); e.Next())
    worst = std::max(worst, BRep_Tool::Tolerance(TopoDS::Edge(e.Current())));
  return worst;
}

TopoDS_Compound solids_of(const TopoDS_Shape& s) {
  TopoDS_Compound all;
  BRep_Builder builder;
  builder.MakeCompound(all);
  for (TopExp_Explorer e(s, TopAbs_SOLID); e.More(); e.Next()) builder.Add(all, e.Current());
  return all;
}

Shape compound_of(const std::vector<Shape>& parts) {
  TopoDS_Compound all;
  BRep_Builder builder;
  builder.MakeCompound(all);
  for (const Shape& p : parts)
    if (!p.is_null()) builder.Add(all, p.impl().shape);
  return make_shape(all);
}

namespace {

// Long enough for a large assembly; a reader caught in a loop by a hostile file is stopped there.
constexpr double kReadTimeLimitSeconds = 300;

// OpenCASCADE's readers, unguarded: c2c::Error or Standard_Failure on what they refuse.
TopoDS_Shape read_cad_here(const std::filesystem::path& path, const std::string& ext,
                           const std::string& unit) {
  silence_occt_messages();
  TopoDS_Shape shape;
  if (ext == ".step" || ext == ".stp") {
    STEPControl_Reader reader;  // registers the xstep parameters
    Interface_Static::SetCVal("xstep.cascade.unit", unit.c_str());
    if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone)
      throw Error(ErrorCode::kFormat, "not a readable STEP file");
    reader.TransferRoots();
    shape = reader.OneShape();
  } else if (ext == ".iges" || ext == ".igs") {
    IGESControl_Reader reader;
    Interface_Static::SetCVal("xstep.cascade.unit", unit.c_str());
    if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone)
      throw Error(ErrorCode::kFormat, "not a readable IGES file");
    reader.TransferRoots();
    shape = reader.OneShape();
  } else {
    BRep_Builder builder;
    if (!BRepTools::Read(shape, path.string().c_str(), builder))
      throw Error(ErrorCode::kFormat, "not a readable BREP file");
  }
  if (shape.IsNull()) throw Error(ErrorCode::kFormat, "the file holds no shape");
  return shape;
}

// The file's extension, lower case, once the file is known to exist and to be STEP, IGES or BREP.
std::string cad_extension(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(ErrorCode::kFileNotFound, path.string() + ": no such file");
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".step" && ext != ".stp" && ext != ".iges" && ext != ".igs" && ext != ".brep")
    throw Error(ErrorCode::kFormat, path.string() +
                                        ": unknown CAD format (expected .step, "
                                        ".stp, .iges, .igs or .brep)");
  return ext;
}

}  // namespace

Shape read_cad(const std::filesystem::path& path, const std::string& unit) {
  const std::string ext = cad_extension(path);
  // The readers are not hardened against hostile input: they read the file first in a child
  // process, so that one that crashes or hangs them is a format error here, not the end of `index`
  // over a whole library; then here, where the same reading of the same bytes gives the shape.
  std::string why;
  const auto probe = [&] {
    read_cad_here(path, ext, unit);
    return std::string();
  };
  if (!occt::run_in_child("OpenCASCADE's reader", probe, kReadTimeLimitSeconds, why))
    throw Error(ErrorCode::kFormat, path.string() + ": " + why);
  return make_shape(read_cad_here(path, ext, unit));
}

ShapeSummary read_cad_summary(const std::filesystem::path& path, const std::string& unit) {
  const std::string ext = cad_extension(path);
  const auto summarise = [&] {
    const ShapeSummary s = make_shape(read_cad_here(path, ext, unit)).summary();
    std::ostringstream out;
    out << std::setprecision(17) << s.solids << ' ' << s.shells << ' ' << s.faces << ' ' << s.edges
        << ' ' << s.vertices << ' ' << s.closed << ' ' << s.valid << ' ' << s.area << ' '
        << s.volume;
    return out.str();
  };
  std::string why;
  const auto text =
      occt::run_in_child("OpenCASCADE's reader", summarise, kReadTimeLimitSeconds, why);
  if (!text) throw Error(ErrorCode::kFormat, path.string() + ": " + why);
  // strtod, not operator>>, so that a non-finite volume the reader's shape gave reads back.
  std::istringstream in(*text);
  std::vector<std::string> field;
  for (std::string f; in >> f;) field.push_back(f);
  if (field.size() != 9)
    throw Error(ErrorCode::kInternal, path.string() + ": the reader's summary is garbled");
  const auto number = [&field](int k) { return std::strtod(field[k].c_str(), nullptr); };
  ShapeSummary s;
  s.solids = static_cast<int>(number(0));
  s.shells = static_cast<int>(number(1));
  s.faces = static_cast<int>(number(2));
  s.edges = static_cast<int>(number(3));
  s.vertices = static_cast<int>(number(4));
  s.closed = number(5) != 0;
  s.valid = number(6) != 0;
  s.area = number(7);
  s.volume = number(8);
  return s;
}

}  // namespace c2c
