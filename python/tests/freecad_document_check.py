# Run by freecadcmd: opens the document $C2C_DOC and prints, per Part::Feature, one line
# "C2C_FEATURE <solids> <valid 0|1> <closed 0|1> <volume> <faces> <face kinds, comma-separated>
# <faces whose FaceKinds entry is not their surface's type>".
import os

import FreeCAD

doc = FreeCAD.openDocument(os.environ["C2C_DOC"])
for obj in doc.Objects:
    if obj.TypeId != "Part::Feature":
        continue
    shape = obj.Shape
    closed = bool(shape.Shells) and all(s.isClosed() for s in shape.Shells)
    kinds = list(getattr(obj, "FaceKinds", []))
    surface = {"plane": "Plane", "cylinder": "Cylinder", "sphere": "Sphere", "cone": "Cone",
               "torus": "Toroid", "bspline": "BSplineSurface"}
    wrong = sum(1 for face, kind in zip(shape.Faces, kinds)
                if surface.get(kind.split(" ")[0]) != type(face.Surface).__name__)
    print("C2C_FEATURE %d %d %d %.9g %d %s %d" % (
        len(shape.Solids), int(shape.isValid()), int(closed), shape.Volume, len(shape.Faces),
        ",".join(k.replace(" ", "_") for k in kinds), wrong + abs(len(kinds) - len(shape.Faces))))
