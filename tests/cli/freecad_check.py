# Loads the STEP file named by $C2C_STEP in FreeCAD and prints what a CAD user would check: one line
# "C2C_RESULT <solids> <valid 0|1> <closed 0|1> <volume> <faces>".
import os
import Part

shape = Part.read(os.environ["C2C_STEP"])
closed = all(s.isClosed() for s in shape.Shells) if shape.Shells else False
print("C2C_RESULT %d %d %d %.9g %d" % (len(shape.Solids), int(shape.isValid()), int(closed),
                                        shape.Volume, len(shape.Faces)))
