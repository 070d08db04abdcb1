"""Generates examples/meshes/scordelis-lo-roof.msh: the quarter Scordelis-Lo roof (MacNeal &
Harder 1985) as 16 x 16 structured quadrilaterals, for examples/scordelis-lo-roof-static.toml.

Run with the Python gmsh wheel (pip install gmsh; made with gmsh 4.15.2):
    python3 examples/meshes/make_scordelis_lo_roof.py

Geometry (benchmark units, read as SI): radius 25, half-length 25, 40 degree half-angle; the
cylinder's axis is y, the crown line is x = 0, z = 25. Groups: roof (surface), crown (the line
phi = 0), midspan (the arc y = 0), diaphragm (the arc y = 25), A (the mid-point of the free edge:
phi = 40 degrees, y = 0).
"""
import math
import os

import gmsh

HERE = os.path.dirname(os.path.abspath(__file__))
RADIUS, HALF_LENGTH, ANGLE, CELLS = 25.0, 25.0, math.radians(40.0), 16

gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("scordelis-lo")
geo = gmsh.model.geo
edge_x, edge_z = RADIUS * math.sin(ANGLE), RADIUS * math.cos(ANGLE)
centre = [geo.addPoint(0, 0, 0), geo.addPoint(0, HALF_LENGTH, 0)]
crown = [geo.addPoint(0, 0, RADIUS), geo.addPoint(0, HALF_LENGTH, RADIUS)]
edge = [geo.addPoint(edge_x, 0, edge_z), geo.addPoint(edge_x, HALF_LENGTH, edge_z)]
midspan = geo.addCircleArc(crown[0], centre[0], edge[0])
free_edge = geo.addLine(edge[0], edge[1])
diaphragm = geo.addCircleArc(edge[1], centre[1], crown[1])
crown_line = geo.addLine(crown[1], crown[0])
surface = geo.addSurfaceFilling([geo.addCurveLoop([midspan, free_edge, diaphragm, crown_line])])
geo.synchronize()
for curve in [midspan, free_edge, diaphragm, crown_line]:
    gmsh.model.mesh.setTransfiniteCurve(curve, CELLS + 1)
gmsh.model.mesh.setTransfiniteSurface(surface)
gmsh.model.mesh.setRecombine(2, surface)
gmsh.model.addPhysicalGroup(2, [surface], name="roof")
gmsh.model.addPhysicalGroup(1, [crown_line], name="crown")
gmsh.model.addPhysicalGroup(1, [midspan], name="midspan")
gmsh.model.addPhysicalGroup(1, [diaphragm], name="diaphragm")
gmsh.model.addPhysicalGroup(0, [edge[0]], name="A")
gmsh.model.mesh.generate(2)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.option.setNumber("Mesh.Binary", 0)
gmsh.write(os.path.join(HERE, "scordelis-lo-roof.msh"))
gmsh.finalize()
