#include "c2c/export/write_shape.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <Bnd_Box.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message_ProgressIndicator.hxx>
#include <Message_ProgressScope.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StlAPI_Writer.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Iterator.hxx>
#include <UnitsMethods.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <cmath>
#include <gp_Trsf.hxx>

#include "c2c/core/error.h"
#include "c2c/core/palette.h"
#include "c2c/io/atomic_file.h"
#include "occt_shape.h"

namespace c2c {

CadFormat cad_format_from_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".step" || ext == ".stp") return CadFormat::kStep;
  if (ext == ".iges" || ext == ".igs") return CadFormat::kIges;
  if (ext == ".brep") return CadFormat::kBrep;
  if (ext == ".stl") return CadFormat::kStl;
  throw Error(ErrorCode::kUsage, path.string() + ": unknown output format '" + ext +
                                     "' (use .step, .stp, .iges, .igs, .brep or .stl)");
}

namespace {

// Forwards OCCT's progress to a cloud2cad progress callback.
class ProgressBridge : public Message_ProgressIndicator {
 public:
  explicit ProgressBridge(ProgressFn fn) : fn_(std::move(fn)) {}
  void Show(const Message_ProgressScope&, const Standard_Boolean) override {
    report_progress(fn_, "writing", GetPosition());
  }

 private:
  ProgressFn fn_;
};

// A face's surface kind, as report.json names it.
std::string kind_of_face(const TopoDS_Face& f) {
  switch (BRepAdaptor_Surface(f, Standard_False).GetType()) {
    case GeomAbs_Plane:
      return "plane";
    case GeomAbs_Cylinder:
      return "cylinder";
    case GeomAbs_Cone:
      return "cone";
    case GeomAbs_Sphere:
      return "sphere";
    case GeomAbs_Torus:
      return "torus";
    default:
      return "bspline";
  }
}

// The colour STEP gives a face: its kind's in the palette, as the HTML report shows it (the
// palette is sRGB, as STEP files and browsers take colours; OCCT keeps colours linear).
std::pair<std::string, Quantity_Color> kind_style(const TopoDS_Face& f) {
  std::string kind = kind_of_face(f);
  const Colour c = kind_colour(kind);
  return {std::move(kind), Quantity_Color(c[0], c[1], c[2], Quantity_TOC_sRGB)};
}

}  // namespace

void write_shape(const std::filesystem::path& path, const Shape& shape,
                 const WriteShapeOptions& options, const ProgressFn& progress) {
  const CadFormat format = cad_format_from_extension(path);
  if (shape.is_null()) throw Error(ErrorCode::kInternal, path.string() + ": nothing to write");
  const TopoDS_Shape& s = shape.impl().shape;
  silence_occt_messages();
  io::AtomicFile file(path);
  const std::string tmp = file.temp_path().string();
  bool ok = false;
  try {
    switch (format) {
      case CadFormat::kStep: {
        // Through XDE, so that every face carries its name and its kind's colour.
        Handle(TDocStd_Document) doc;
        XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
        const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
        const Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(doc->Main());
        TopTools_IndexedMapOfShape faces;
        TopExp::MapShapes(s, TopAbs_FACE, faces);
        // Each face of `part` (on the document's label `at`) named and coloured.
        auto name_faces = [&](const TDF_Label& at, const TopoDS_Shape& part) {
          TopTools_IndexedMapOfShape own;
          TopExp::MapShapes(part, TopAbs_FACE, own);
          for (int k = 1; k <= own.Extent(); ++k) {
            const TDF_Label l = shapes->AddSubShape(at, own(k));
            if (l.IsNull()) continue;
            const int i = faces.FindIndex(own(k));
            const auto [kind, colour] = kind_style(TopoDS::Face(own(k)));
            const std::string name = static_cast<std::size_t>(i - 1) < options.face_names.size()
                                         ? options.face_names[i - 1]
                                         : kind + " " + std::to_string(i - 1);
            TDataStd_Name::Set(l, name.c_str());
            colours->SetColor(l, colour, XCAFDoc_ColorSurf);
          }
        };
        std::vector<TopoDS_Shape> parts;
        if (s.ShapeType() == TopAbs_COMPOUND)
          for (TopoDS_Iterator it(s); it.More(); it.Next()) parts.push_back(it.Value());
        if (!options.part_names.empty() && parts.size() == options.part_names.size()) {
          const TDF_Label root = shapes->NewShape();  // the assembly
          TDataStd_Name::Set(root, "cloud2cad model");
          for (std::size_t k = 0; k < parts.size(); ++k) {
            const TDF_Label part = shapes->AddShape(parts[k], Standard_False);
            TDataStd_Name::Set(part, options.part_names[k].c_str());
            shapes->AddComponent(root, part, TopLoc_Location());
            name_faces(part, parts[k]);
          }
          shapes->UpdateAssemblies();
        } else {
          const TDF_Label root = shapes->AddShape(s, Standard_False);
          TDataStd_Name::Set(root, "cloud2cad model");
          name_faces(root, s);
        }
        // The parameters first, then the writer: its model takes the units when it is made (set
        // after it, they reached only the next file written in this process). The coordinates
        // are in `unit` already: the session's unit is the file's, so the writer scales nothing.
        STEPCAFControl_Controller::Init();                             // registers the parameters
        Interface_Static::SetIVal("write.stepcaf.subshapes.name", 1);  // face names too
        Interface_Static::SetCVal("write.step.schema", "AP214IS");
        Interface_Static::SetCVal("xstep.cascade.unit", options.unit.c_str());
        Interface_Static::SetCVal("write.step.unit", options.unit.c_str());
        Interface_Static::SetCVal("write.step.product.name", "cloud2cad");
        STEPCAFControl_Writer writer;
        writer.SetColorMode(Standard_True);
        writer.SetNameMode(Standard_True);
        Handle(ProgressBridge) bridge = new ProgressBridge(progress);
        ok = writer.Transfer(doc, STEPControl_AsIs, nullptr, bridge->Start()) &&
             writer.Write(tmp.c_str()) == IFSelect_RetDone;
        XCAFApp_Application::GetApplication()->Close(doc);
        break;
      }
      case CadFormat::kIges: {
        IGESControl_Controller::Init();
        // The IGES writer takes the shape to be in millimetres and scales it to the file's
        // unit; the coordinates are in that unit already, so scale them to millimetres first.
        const UnitsMethods_LengthUnit unit =
            UnitsMethods::LengthUnitFromString(options.unit.c_str(), false);
        const double mm =
            unit == UnitsMethods_LengthUnit_Undefined
                ? 1.0
                : UnitsMethods::GetLengthUnitScale(unit, UnitsMethods_LengthUnit_Millimeter);
        TopoDS_Shape in_mm = s;
        if (std::abs(mm - 1.0) > 1e-12) {
          gp_Trsf scale;
          scale.SetScale(gp_Pnt(0, 0, 0), mm);
          in_mm = BRepBuilderAPI_Transform(s, scale, /*copy=*/Standard_True).Shape();
        }
        IGESControl_Writer writer(options.unit.c_str(), /*modecr=*/1);  // BRep mode
        ok = writer.AddShape(in_mm);
        writer.ComputeModel();
        ok = ok && writer.Write(tmp.c_str());
        break;
      }
      case CadFormat::kBrep:
        ok = BRepTools::Write(s, tmp.c_str());
        break;
      case CadFormat::kStl: {
        double deflection = options.stl_deflection;
        if (deflection <= 0) {
          Bnd_Box box;
          BRepBndLib::Add(s, box);
          const double diag = box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());
          deflection = 1e-3 * diag;
        }
        BRepMesh_IncrementalMesh mesher(s, deflection);
        StlAPI_Writer writer;
        writer.ASCIIMode() = false;
        ok = writer.Write(s, tmp.c_str());
        break;
      }
    }
  } catch (const Standard_Failure& f) {
    throw Error(ErrorCode::kInternal,
                path.string() + ": OpenCASCADE failed to write it: " + f.GetMessageString());
  }
  if (!ok) throw Error(ErrorCode::kIo, path.string() + ": OpenCASCADE could not write the file");
  file.commit();
  report_progress(progress, "writing", 1.0);
}

}  // namespace c2c
