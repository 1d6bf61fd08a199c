#!/usr/bin/env python3
"""Write a Kratos MPM (10.4.4) input deck for the 3D column of cases/column_collapse_3d_quick.toml.

The 3D twin of ../shared/anchors/kratos/make_case.py (whose 2D case it follows key for key): a
quarter cylinder of the seed's sand (r0 = 0.1 m, h0 = 0.1 m), x = 0 and y = 0 symmetry planes
(grid nodes there have the normal displacement fixed), the outer sides held along their normal,
a no-slip floor. Background grid: structured hexahedra of size h on [0, Lx] x [0, Ly] x [0, Lz].
Body: the grid's hexahedra whose centre lies within r0 of the axis (a staircase of the cylinder;
talus imports the same cells), MATERIAL_POINTS_PER_ELEMENT Gauss points each. Hencky
Mohr-Coulomb (HenckyMCPlastic3DLaw), phi = atan(0.633), psi = 0. Kratos' time scale
T = t sqrt(g h0) / r0.

Usage: kratos_case_3d.py OUTDIR --h 0.01 --dt 1e-5 --tend_T 0.8 [--explicit] [--mp 8]
"""
import argparse, json, math, os

p = argparse.ArgumentParser()
p.add_argument("outdir")
p.add_argument("--h", type=float, default=0.01)
p.add_argument("--dt", type=float, default=1e-5)
p.add_argument("--tend_T", type=float, default=0.8)
p.add_argument("--r0", type=float, default=0.1)
p.add_argument("--h0", type=float, default=0.1)
p.add_argument("--Lx", type=float, default=0.35)
p.add_argument("--Lz", type=float, default=0.12)
p.add_argument("--mp", type=int, default=8)
p.add_argument("--explicit", action="store_true", help="Kratos' explicit solver (central difference, MUSL)")
p.add_argument("--max_iter", type=int, default=20)
p.add_argument("--rtol", type=float, default=1e-4)
p.add_argument("--atol", type=float, default=1e-9)
a = p.parse_args()

g = 9.81
rho, E, nu = 2200.0, 2.0e5, 0.29
phi, psi = math.atan(0.633), 0.0
os.makedirs(a.outdir, exist_ok=True)

n = round(a.Lx / a.h)
nz = round(a.Lz / a.h)
ncz = round(a.h0 / a.h)
assert abs(n * a.h - a.Lx) < 1e-9 and abs(nz * a.h - a.Lz) < 1e-9 and abs(ncz * a.h - a.h0) < 1e-9


def nid(i, j, k):
    return (k * (n + 1) + j) * (n + 1) + i + 1


def hexa(i, j, k):
    # Kratos Hexahedra3D8: the bottom face counter-clockwise seen from above, then the top face
    return [nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
            nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)]


nodes = [(nid(i, j, k), i * a.h, j * a.h, k * a.h) for k in range(nz + 1) for j in range(n + 1) for i in range(n + 1)]
grid = [hexa(i, j, k) for k in range(nz) for j in range(n) for i in range(n)]
body = [hexa(i, j, k) for k in range(ncz) for j in range(n) for i in range(n)
        if math.hypot((i + 0.5) * a.h, (j + 0.5) * a.h) <= a.r0]
side = {
    "DISPLACEMENT_Bottom": [nid(i, j, 0) for j in range(n + 1) for i in range(n + 1)],
    "DISPLACEMENT_SymX": [nid(0, j, k) for k in range(nz + 1) for j in range(n + 1)],
    "DISPLACEMENT_SymY": [nid(i, 0, k) for k in range(nz + 1) for i in range(n + 1)],
    "DISPLACEMENT_OuterX": [nid(n, j, k) for k in range(nz + 1) for j in range(n + 1)],
    "DISPLACEMENT_OuterY": [nid(i, n, k) for k in range(nz + 1) for i in range(n + 1)],
}
held = {  # components held on each side
    "DISPLACEMENT_Bottom": [True, True, True],
    "DISPLACEMENT_SymX": [True, False, False],
    "DISPLACEMENT_SymY": [False, True, False],
    "DISPLACEMENT_OuterX": [True, False, False],
    "DISPLACEMENT_OuterY": [False, True, False],
}


def write_smp(f, name, node_ids, elems=()):
    f.write("Begin SubModelPart %s\n    Begin SubModelPartNodes\n" % name)
    for i in node_ids:
        f.write("        %d\n" % i)
    f.write("    End SubModelPartNodes\n    Begin SubModelPartElements\n")
    for e in elems:
        f.write("        %d\n" % e)
    f.write("    End SubModelPartElements\n    Begin SubModelPartConditions\n    End SubModelPartConditions\nEnd SubModelPart\n")


def write_mdpa(path, node_rows, elems, first_id, parts):
    with open(path, "w") as f:
        f.write("Begin ModelPartData\nEnd ModelPartData\n\nBegin Properties 0\nEnd Properties\n\nBegin Nodes\n")
        for i, x, y, z in node_rows:
            f.write("  %d %.10f %.10f %.10f\n" % (i, x, y, z))
        f.write("End Nodes\n\nBegin Elements Element3D8N\n")
        for k, e in enumerate(elems):
            f.write("  %d 0 %s\n" % (first_id + k, " ".join(map(str, e))))
        f.write("End Elements\n\n")
        for name, ids, els in parts:
            write_smp(f, name, ids, els)


write_mdpa(os.path.join(a.outdir, "column_Grid.mdpa"), nodes, grid, 1,
           [("Parts_Grid", [r[0] for r in nodes], range(1, len(grid) + 1))] + [(s, ids, ()) for s, ids in side.items()])
body_ids = sorted({i for e in body for i in e})
by_id = {r[0]: r for r in nodes}
eid0 = len(grid) + 1
write_mdpa(os.path.join(a.outdir, "column_Body.mdpa"), [by_id[i] for i in body_ids], body, eid0,
           [("Parts_Column", body_ids, range(eid0, eid0 + len(body)))])

mat = {"properties": [{
    "model_part_name": "Initial_MPM_Material.Parts_Column",
    "properties_id": 1,
    "Material": {
        "constitutive_law": {"name": "HenckyMCPlastic3DLaw"},
        "Variables": {"MATERIAL_POINTS_PER_ELEMENT": a.mp, "DENSITY": rho, "YOUNG_MODULUS": E,
                      "POISSON_RATIO": nu, "COHESION": 0.0, "INTERNAL_FRICTION_ANGLE": phi,
                      "INTERNAL_DILATANCY_ANGLE": psi},
        "Tables": {}}}]}
with open(os.path.join(a.outdir, "column_materials.json"), "w") as f:
    json.dump(mat, f, indent=2)

t_scale = a.r0 / math.sqrt(g * a.h0)
params = {
    "problem_data": {"problem_name": "granular_column_3d", "parallel_type": "OpenMP", "echo_level": 0,
                     "start_time": 0.0, "end_time": a.tend_T * t_scale},
    "solver_settings": {
        "solver_type": "Dynamic", "model_part_name": "MPM_Material", "domain_size": 3, "echo_level": 0,
        "analysis_type": "non_linear", "time_integration_method": "implicit", "scheme_type": "newmark",
        "model_import_settings": {"input_type": "mdpa", "input_filename": "column_Body"},
        "material_import_settings": {"materials_filename": "column_materials.json"},
        "time_stepping": {"time_step": a.dt},
        "convergence_criterion": "residual_criterion",
        "displacement_relative_tolerance": 1e-4, "displacement_absolute_tolerance": 1e-9,
        "residual_relative_tolerance": a.rtol, "residual_absolute_tolerance": a.atol,
        "max_iteration": a.max_iter,
        "problem_domain_sub_model_part_list": ["Parts_Column", "Parts_Grid"],
        "processes_sub_model_part_list": list(side),
        "grid_model_import_settings": {"input_type": "mdpa", "input_filename": "column_Grid"},
        "pressure_dofs": False,
        "linear_solver_settings": {"solver_type": "LinearSolversApplication.sparse_lu"},
    },
    "processes": {
        "constraints_process_list": [
            {"python_module": "assign_vector_variable_process", "kratos_module": "KratosMultiphysics",
             "Parameters": {"model_part_name": "Background_Grid." + s, "variable_name": "DISPLACEMENT",
                            "constrained": held[s], "value": [0.0 if c else None for c in held[s]],
                            "interval": [0.0, "End"]}} for s in side],
        "loads_process_list": [],
        "gravity": [{"python_module": "assign_gravity_to_material_point_process",
                     "kratos_module": "KratosMultiphysics.MPMApplication",
                     "process_name": "AssignGravityToMaterialPointProcess",
                     "Parameters": {"model_part_name": "MPM_Material", "modulus": g, "direction": [0.0, 0.0, -1.0]}}],
    },
    "output_processes": {},
}
if a.explicit:
    ss = params["solver_settings"]
    ss.update({"analysis_type": "linear", "time_integration_method": "explicit",
               "scheme_type": "central_difference", "stress_update": "musl"})
    for k in ("convergence_criterion", "displacement_relative_tolerance", "displacement_absolute_tolerance",
              "residual_relative_tolerance", "residual_absolute_tolerance", "max_iteration", "linear_solver_settings"):
        ss.pop(k, None)
info = {"h": a.h, "dt": a.dt, "form": "U", "law": "HenckyMCPlastic3DLaw", "r0": a.r0, "h0": a.h0, "Lx": a.Lx,
        "Lz": a.Lz, "mp_per_cell": a.mp, "rho": rho, "E": E, "nu": nu, "phi_deg": math.degrees(phi), "psi": psi,
        "t_scale": t_scale, "tend_T": a.tend_T, "grid_nodes": len(nodes), "grid_hexa": len(grid),
        "body_hexa": len(body), "explicit": a.explicit, "dim": 3}
with open(os.path.join(a.outdir, "ProjectParameters.json"), "w") as f:
    json.dump(params, f, indent=2)
with open(os.path.join(a.outdir, "case_info.json"), "w") as f:
    json.dump(info, f, indent=2)
print(json.dumps(info))
