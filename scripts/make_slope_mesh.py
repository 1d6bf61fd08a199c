"""Write the unstructured background grid of the Griffiths & Lane slope (cases/slope_undrained.toml's
geometry) for cases/slope_undrained_gmsh.toml and scripts/slope_study.sh: quadrilaterals fitted to
the foundation [0, 90] x [0, 10] m, the embankment (crest 30 m wide at y = 20 m, slope down to the
toe at x = 50 m) and the air above them up to y = 22 m, as the physical surfaces "foundation",
"embankment" and "air" (the slope face a mesh line). Gmsh's Blossom recombination and one
subdivision into quadrilaterals: elements of about half `size`.

Run with the gmsh Python wheel (pip install gmsh; 4.15.2 wrote cases/meshes/slope_quad.msh):
    python3 scripts/make_slope_mesh.py 2.0 cases/meshes/slope_quad.msh
"""
import sys
import gmsh

size, out = float(sys.argv[1]), sys.argv[2]
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("slope")
occ = gmsh.model.occ


def polygon(points):
    p = [occ.addPoint(x, y, 0) for x, y in points]
    lines = [occ.addLine(p[i], p[(i + 1) % len(p)]) for i in range(len(p))]
    return occ.addPlaneSurface([occ.addCurveLoop(lines)])


foundation = polygon([(0, 0), (90, 0), (90, 10), (0, 10)])
embankment = polygon([(0, 10), (50, 10), (30, 20), (0, 20)])
air = polygon([(0, 10), (90, 10), (90, 22), (0, 22), (0, 20), (30, 20), (50, 10)])
occ.fragment([(2, foundation), (2, embankment), (2, air)], [])
occ.synchronize()


def region(tag):
    x, y, _ = occ.getCenterOfMass(2, tag)
    if y < 10:
        return "foundation"
    return "embankment" if y < 20 and x < 30 + 2 * (20 - y) else "air"


groups = {}
for _, tag in gmsh.model.getEntities(2):
    groups.setdefault(region(tag), []).append(tag)
for name in ("foundation", "embankment", "air"):
    gmsh.model.addPhysicalGroup(2, groups[name], name=name)
gmsh.option.setNumber("Mesh.MeshSizeMax", size)
gmsh.option.setNumber("Mesh.RecombineAll", 1)
gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 1)
gmsh.model.mesh.generate(2)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write(out)
gmsh.finalize()
