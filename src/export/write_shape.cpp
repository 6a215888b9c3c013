#include "c2c/export/write_shape.h"

#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <Bnd_Box.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Message_ProgressIndicator.hxx>
#include <Message_ProgressScope.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StlAPI_Writer.hxx>
#include <cmath>

#include "c2c/brep/occt_shape.h"
#include "c2c/core/error.h"
#include "c2c/io/atomic_file.h"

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
        STEPControl_Writer writer;
        Interface_Static::SetCVal("write.step.schema", "AP214IS");
        Interface_Static::SetCVal("write.step.unit", options.unit.c_str());
        Interface_Static::SetCVal("write.step.product.name", "cloud2cad");
        Handle(ProgressBridge) bridge = new ProgressBridge(progress);
        ok = writer.Transfer(s, STEPControl_AsIs, Standard_True, bridge->Start()) == IFSelect_RetDone &&
             writer.Write(tmp.c_str()) == IFSelect_RetDone;
        break;
      }
      case CadFormat::kIges: {
        IGESControl_Controller::Init();
        IGESControl_Writer writer(options.unit.c_str(), /*modecr=*/1);  // BRep mode
        ok = writer.AddShape(s);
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
