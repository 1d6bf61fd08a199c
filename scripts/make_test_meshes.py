"""Write the Gmsh meshes under tests/data/ (and cases/meshes/) that tests/gmsh_bodies.rs, tests/surface_pressure.rs and
tests/unstructured_grid.rs read.

Run with the gmsh Python wheel (pip install gmsh; 4.15.2 wrote the committed files):
    python3 scripts/make_test_meshes.py
"""
import os
import gmsh

OUT = os.path.join(os.path.dirname(__file__), "..", "tests", "data")


def layered(name, quads=False, binary=False, order=1):
    """A 1 m wide ground: clay 0-0.6 m (physical "clay") under sand 0.6-1.0 m ("sand")."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add(name)
    occ = gmsh.model.occ
    a = occ.addRectangle(0, 0, 0, 1, 0.6)
    b = occ.addRectangle(0, 0.6, 0, 1, 0.4)
    occ.fragment([(2, a)], [(2, b)])
    occ.synchronize()
    gmsh.model.addPhysicalGroup(2, [a], name="clay")
    gmsh.model.addPhysicalGroup(2, [b], name="sand")
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.1)
    if quads:
        gmsh.option.setNumber("Mesh.RecombineAll", 1)
        gmsh.option.setNumber("Mesh.Algorithm", 8)
    gmsh.model.mesh.generate(2)
    if order > 1:
        gmsh.model.mesh.setOrder(order)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
    gmsh.write(os.path.join(OUT, name + ".msh"))
    gmsh.finalize()


def slope3d(name, hexes=False):
    """A 3D wedge: the prism over the triangle (0,0) (1,0) (0,0.5) in (x, z), 0.4 m deep in y."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add(name)
    occ = gmsh.model.occ
    if hexes:
        v = occ.addBox(0, 0, 0, 1, 0.4, 0.5)
    else:
        p = [occ.addPoint(0, 0, 0), occ.addPoint(1, 0, 0), occ.addPoint(0, 0, 0.5)]
        loop = occ.addCurveLoop([occ.addLine(p[0], p[1]), occ.addLine(p[1], p[2]), occ.addLine(p[2], p[0])])
        s = occ.addPlaneSurface([loop])
        v = occ.extrude([(2, s)], 0, 0.4, 0)[1][1]
    occ.synchronize()
    gmsh.model.addPhysicalGroup(3, [v], name="soil")
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.2)
    if hexes:
        for c in gmsh.model.getEntities(1):
            gmsh.model.mesh.setTransfiniteCurve(c[1], 4)
        for s in gmsh.model.getEntities(2):
            gmsh.model.mesh.setTransfiniteSurface(s[1])
            gmsh.model.mesh.setRecombine(2, s[1])
        gmsh.model.mesh.setTransfiniteVolume(v)
    gmsh.model.mesh.generate(3)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.write(os.path.join(OUT, name + ".msh"))
    gmsh.finalize()


def quarter_ring(name, size, depth=None, out=OUT):
    """A quarter of a thick cylinder, 0.5 <= r <= 1 m, x, y >= 0 (physical "steel"), with its
    bore (r = 0.5) and rim (r = 1) as named physical curves; with `depth`, extruded along z
    (a volume "steel" with surfaces "bore" and "rim")."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add(name)
    occ = gmsh.model.occ
    outer = occ.addDisk(0, 0, 0, 1.0, 1.0)
    inner = occ.addDisk(0, 0, 0, 0.5, 0.5)
    quad = occ.addRectangle(0, 0, 0, 2, 2)
    ring, _ = occ.cut([(2, outer)], [(2, inner)])
    piece, _ = occ.intersect(ring, [(2, quad)])
    if depth is not None:
        piece = [e for e in occ.extrude(piece, 0, 0, depth) if e[0] == 3]
    occ.synchronize()
    dim = 3 if depth is not None else 2
    gmsh.model.addPhysicalGroup(dim, [e[1] for e in piece], name="steel")
    bore, rim = [], []
    for d, t in gmsh.model.getEntities(dim - 1):
        x, y, z = gmsh.model.occ.getCenterOfMass(d, t)
        r = (x * x + y * y) ** 0.5
        if min(x, y) > 1e-6:
            (bore if r < 0.75 else rim).append(t)
    gmsh.model.addPhysicalGroup(dim - 1, bore, name="bore")
    gmsh.model.addPhysicalGroup(dim - 1, rim, name="rim")
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.model.mesh.generate(dim)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.write(os.path.join(out, name + ".msh"))
    gmsh.finalize()


def column_grid(name, size):
    """An unstructured background grid of the box [0, 0.25] x [0, 1.25] m (tests/unstructured_grid.rs):
    the physical surfaces "soil" (y < 1 m) and "air" above it, meshed together (the line y = 1
    shared), elements of about `size`; its base y = 0 the named physical curve "base"."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add(name)
    occ = gmsh.model.occ
    soil = occ.addRectangle(0, 0, 0, 0.25, 1.0)
    air = occ.addRectangle(0, 1.0, 0, 0.25, 0.25)
    occ.fragment([(2, soil)], [(2, air)])
    occ.synchronize()
    gmsh.model.addPhysicalGroup(2, [soil], name="soil")
    gmsh.model.addPhysicalGroup(2, [air], name="air")
    base = [t for d, t in gmsh.model.getEntities(1) if abs(occ.getCenterOfMass(d, t)[1]) < 1e-9]
    gmsh.model.addPhysicalGroup(1, base, name="base")
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.model.mesh.generate(2)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.write(os.path.join(OUT, name + ".msh"))
    gmsh.finalize()


os.makedirs(OUT, exist_ok=True)
layered("layers_tri")
layered("layers_quad", quads=True)
layered("layers_tri_binary", binary=True)
layered("layers_tri6", order=2)
slope3d("wedge_tet")
slope3d("block_hex", hexes=True)
quarter_ring("ring_tri", 0.05)
quarter_ring("ring_tri_fine", 0.025)
quarter_ring("ring_tet", 0.1, depth=0.2)
# The grid and body of cases/ring_held_on_rim.toml.
os.makedirs(os.path.join(OUT, "..", "..", "cases", "meshes"), exist_ok=True)
quarter_ring("quarter_ring", 0.05, out=os.path.join(OUT, "..", "..", "cases", "meshes"))
column_grid("column_grid_coarse", 0.0625)
column_grid("column_grid", 0.03125)
column_grid("column_grid_fine", 0.015625)
