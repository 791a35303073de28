# FreeCAD GUI macro behind docs/images/freecad_sketch.png: runs the script that
# `prismcad reconstruct --freecad` wrote (PRISMCAD_SCRIPT), makes the first hole 10 % larger through its
# named dimension (the second hole follows through its Equal constraint), recomputes, and opens Sketch0 for editing. To remake the picture:
#   build/bin/prismcad synth -n 7 --seed 2000001 -o parts
#   build/bin/prismcad reconstruct parts/sample_000006/input.npy -o plate.step --freecad plate.py
#   PRISMCAD_SCRIPT=$PWD/plate.py QTWEBENGINE_CHROMIUM_FLAGS=--no-sandbox \
#     xvfb-run -a -s "-screen 0 1280x800x24" bash -c \
#     'freecad docs/images/freecad_shot.py & sleep 60; import -window root freecad_sketch.png; kill $!'
import os
import FreeCAD as App
import FreeCADGui as Gui

exec(open(os.environ['PRISMCAD_SCRIPT']).read())
doc = App.ActiveDocument
sketch = doc.getObject('Sketch0')
d = sketch.getDatum('hole1_diameter').Value
sketch.setDatum('hole1_diameter', App.Units.Quantity(d * 1.1))
doc.recompute()
App.Console.PrintMessage('hole1_diameter %g -> %g, body valid: %s\n' %
                         (d, sketch.getDatum('hole1_diameter').Value, doc.getObject('Body').Shape.isValid()))
Gui.activeDocument().setEdit('Sketch0')
Gui.SendMsgToActiveView('ViewFit')
