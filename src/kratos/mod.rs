//! `talus import kratos`: a Kratos MPM case (ProjectParameters.json, its grid and body `.mdpa`
//! files and its materials JSON) translated into a talus case file and Gmsh meshes of its bodies.
//!
//! What translates:
//! - the background grid: a uniform lattice talus can build as its structured grid ([`grid`]),
//!   any other grid of one linear element kind as an unstructured grid (`grid.mesh`, its
//!   elements written as a Gmsh mesh: [`unstructured`]);
//! - each material's model part as a `shape = "mesh"` body (its elements written as a `.msh`),
//!   with Kratos' `MATERIAL_POINTS_PER_ELEMENT` as the points per element;
//! - the laws: `HenckyMCPlastic…` (and their `UP` twins) → `mohr_coulomb` (friction and
//!   dilatancy angles from radians), linear-elastic and Neo-Hookean laws → `neo_hookean`;
//! - `assign_vector_variable_process` on DISPLACEMENT of grid sub model parts — whole sides of a
//!   lattice, or on an unstructured grid the boundary faces whose nodes the part holds (a named
//!   group of the mesh): all components fixed → `fixed`, the normal one → `slip`;
//!   `apply_mpm_slip_boundary_process` → `slip`;
//! - gravity (`assign_gravity_to_material_point_process`), the time step and end time, the scheme
//!   (newmark, bossak, quasi-static), `pressure_dofs` → the mixed formulation, Newton's iteration
//!   cap and relative residual tolerance.
//!
//! Anything else is refused with the file and key that hold it; what translates only
//! approximately (an explicit Kratos solver run by talus' implicit one, a linear-elastic law as
//! Neo-Hookean) is listed in the notes the command prints and writes at the top of the case.

pub mod grid;
pub mod mdpa;
pub mod unstructured;

use crate::gmsh::CellKind;
use crate::grid::Diagonal;
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The files of an imported case, not yet written.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The case file's text.
    pub case: String,
    /// Body meshes: file name (beside the case) and contents.
    pub meshes: Vec<(String, String)>,
    /// What was translated approximately, or left out.
    pub notes: Vec<String>,
}

/// Read and translate the Kratos case whose ProjectParameters.json is `project`.
pub fn translate(project: &Path) -> Result<Imported, String> {
    let dir = project.parent().unwrap_or(Path::new("."));
    let p = Project { value: read_json(project)?, name: project.display().to_string() };
    let mut notes = Vec::new();

    let dim = p.get("solver_settings.domain_size").and_then(Value::as_u64).unwrap_or(2) as usize;
    if dim != 2 && dim != 3 {
        return Err(p.err("solver_settings.domain_size", &format!("{dim}: talus runs 2 (plane strain) or 3")));
    }
    if p.get("problem_data.start_time").and_then(Value::as_f64).unwrap_or(0.0) != 0.0 {
        return Err(p.err("problem_data.start_time", "talus runs start at t = 0"));
    }
    let end_time = p.need_f64("problem_data.end_time")?;
    let dt = p.need_f64("solver_settings.time_stepping.time_step")?;
    let title = p.get("problem_data.problem_name").and_then(Value::as_str).unwrap_or("kratos case").to_string();

    // Time integration.
    let explicit = p.get("solver_settings.time_integration_method").and_then(Value::as_str) == Some("explicit");
    let solver_type = p.get("solver_settings.solver_type").and_then(Value::as_str).unwrap_or("Dynamic");
    let scheme = match (solver_type, p.get("solver_settings.scheme_type").and_then(Value::as_str).unwrap_or("newmark")) {
        ("Quasi-static" | "Static" | "quasi_static" | "static", _) => "quasi_static",
        (_, "newmark") => "newmark",
        (_, "bossak") => "bossak",
        (_, "central_difference") if explicit => "newmark",
        (_, other) => {
            return Err(p.err("solver_settings.scheme_type", &format!("\"{other}\": talus has newmark, bossak and quasi-static")));
        }
    };
    if explicit {
        notes.push(format!(
            "solver_settings.time_integration_method = \"explicit\": talus is implicit; the case runs with its Newmark scheme at the same Δt = {dt} s (which it does not need: a larger Δt is stable)"
        ));
    }
    let mixed = p.get("solver_settings.pressure_dofs").and_then(Value::as_bool).unwrap_or(false);

    // The background grid.
    let grid_file = mdpa_path(dir, p.need_str("solver_settings.grid_model_import_settings.input_filename")?);
    let grid_mdpa = mdpa::read(&grid_file)?;
    let background = match grid::lattice(&grid_mdpa, dim) {
        Ok(lattice) => Background::Lattice(lattice),
        Err(why) => Background::Mesh(unstructured::mesh_grid(&grid_mdpa, dim).map_err(|m| {
            format!(
                "{}: {why}, and not an unstructured grid talus takes: {m} (key solver_settings.grid_model_import_settings of {})",
                grid_file.display(),
                p.name
            )
        })?),
    };
    let (condition, groups) = boundary(&p, &grid_mdpa, &background, dim, &grid_file)?;
    let gravity = gravity(&p, dim)?;
    let (materials, bodies, meshes) = materials_and_bodies(&p, dir, dim, mixed, &mut notes)?;

    // The case file.
    let mut case = String::new();
    let _ = writeln!(case, "# Imported from the Kratos MPM case {} by `talus import kratos`.", p.name);
    for n in &notes {
        let _ = writeln!(case, "# note: {n}");
    }
    let _ = writeln!(case, "title = {:?}", format!("{title} (imported from Kratos MPM)"));
    let mut meshes = meshes;
    match &background {
        Background::Lattice(lattice) => {
            let _ = writeln!(
                case,
                "\n[grid]\nmin = {:?}\nmax = {:?}\ncell_size = {:?}\nelement = \"{}\"",
                lattice.min, lattice.max, lattice.cell_size, lattice.element
            );
            if let Some(d) = lattice.diagonal {
                let name = match d {
                    Diagonal::Right => "right",
                    Diagonal::Left => "left",
                    Diagonal::Alternate => "alternate",
                };
                let _ = writeln!(case, "diagonal = \"{name}\"");
            }
            let _ = writeln!(case, "\n[boundary]");
            for (s, c) in &condition {
                let _ = writeln!(case, "{s} = \"{c}\"");
            }
        }
        Background::Mesh(grid) => {
            let file = "background_grid.msh";
            let _ = writeln!(case, "\n[grid]\nmesh = \"{file}\"     # Kratos' grid {}, not a lattice", grid_file.display());
            let mut parts = vec![crate::gmsh::Group { dim, name: "grid", elements: &grid.cells }];
            for (name, faces) in &groups {
                parts.push(crate::gmsh::Group { dim: dim - 1, name, elements: faces });
            }
            meshes.push((file.to_string(), crate::gmsh::write_groups(&grid_mdpa.nodes, &parts)));
            let _ = writeln!(case, "\n[boundary.groups]");
            for (s, c) in &condition {
                let _ = writeln!(case, "{s:?} = \"{c}\"");
            }
        }
    }
    let _ = writeln!(case, "\n[loads]\ngravity = {gravity:?}");
    case.push_str(&materials);
    case.push_str(&bodies);
    let _ = writeln!(
        case,
        "\n[solver]\nformulation = \"{}\"\ntime_scheme = \"{scheme}\"\ndt = {dt:?}\nend_time = {end_time:?}",
        if mixed { "mixed" } else { "irreducible" }
    );
    if let Some(n) = p.get("solver_settings.max_iteration").and_then(Value::as_u64) {
        let _ = writeln!(case, "max_iterations = {n}");
    }
    if let Some(r) = p.get("solver_settings.residual_relative_tolerance").and_then(Value::as_f64) {
        let _ = writeln!(case, "rel_tol = {r:?}");
    }
    let every = end_time / 20.0;
    let _ = writeln!(case, "\n[output]\nevery = {every:?}      # a twentieth of the run");
    Ok(Imported { case, meshes, notes })
}

/// The condition of each grid side, from the constraint processes (and the refusal of loads).
fn boundary(
    p: &Project,
    grid_mdpa: &mdpa::Mdpa,
    background: &Background,
    dim: usize,
    grid_file: &Path,
) -> Result<(Conditions, FaceGroups), String> {
    let mut condition: BTreeMap<String, &str> = BTreeMap::new();
    let mut groups = Vec::new();
    if let Background::Lattice(_) = background {
        condition = crate::math::dim::all_side_names(dim).iter().map(|s| (s.to_string(), "free")).collect();
    }
    for (i, proc) in p.processes("constraints_process_list").iter().enumerate() {
        let key = format!("processes.constraints_process_list[{i}]");
        let module = proc.get("python_module").and_then(Value::as_str).unwrap_or("");
        let params = proc.get("Parameters").cloned().unwrap_or(Value::Null);
        let part = params.get("model_part_name").and_then(Value::as_str).unwrap_or("");
        let local = part.rsplit_once('.').map_or(part, |(_, l)| l);
        let nodes = &grid_mdpa
            .sub_model_parts
            .get(local)
            .ok_or_else(|| {
                p.err(&format!("{key}.Parameters.model_part_name"), &format!("\"{part}\" is no sub model part of {}", grid_file.display()))
            })?
            .nodes;
        let (side, normal) = match background {
            Background::Lattice(lattice) => {
                let (side, axis) = whole_side(grid_mdpa, lattice, nodes).ok_or_else(|| {
                    p.err(
                        &format!("{key}.Parameters.model_part_name"),
                        &format!("\"{part}\" is not one whole side of the grid (talus constrains whole sides)"),
                    )
                })?;
                (side.to_string(), Some(axis))
            }
            Background::Mesh(grid) => {
                let (faces, axis) = grid
                    .faces_of(grid_mdpa, nodes, dim)
                    .map_err(|m| p.err(&format!("{key}.Parameters.model_part_name"), &format!("\"{part}\": {m}")))?;
                groups.push((local.to_string(), faces));
                (local.to_string(), axis)
            }
        };
        let cond = match module {
            "assign_vector_variable_process" => {
                let var = params.get("variable_name").and_then(Value::as_str).unwrap_or("");
                if var != "DISPLACEMENT" {
                    return Err(
                        p.err(&format!("{key}.Parameters.variable_name"), &format!("\"{var}\": talus imports DISPLACEMENT constraints"))
                    );
                }
                let constrained: Vec<bool> = params
                    .get("constrained")
                    .and_then(Value::as_array)
                    .map(|a| a.iter().map(|v| v.as_bool().unwrap_or(false)).collect())
                    .unwrap_or_default();
                let values = params.get("value").and_then(Value::as_array).cloned().unwrap_or_default();
                for (c, v) in values.iter().enumerate().take(dim) {
                    if constrained.get(c) == Some(&true) && v.as_f64().is_some_and(|x| x != 0.0) {
                        return Err(p.err(
                            &format!("{key}.Parameters.value"),
                            "a non-zero prescribed displacement (talus moves rigid bodies instead)",
                        ));
                    }
                }
                let fixed: Vec<bool> = (0..dim).map(|c| constrained.get(c) == Some(&true)).collect();
                if fixed.iter().all(|&f| f) {
                    "fixed"
                } else if fixed.iter().enumerate().all(|(c, &f)| f == (Some(c) == normal)) {
                    "slip"
                } else {
                    return Err(p.err(
                        &format!("{key}.Parameters.constrained"),
                        &format!("{constrained:?} on {side}: talus fixes all components, or the normal one of a side along an axis"),
                    ));
                }
            }
            "apply_mpm_slip_boundary_process" => "slip",
            other => return Err(p.err(&format!("{key}.python_module"), &format!("\"{other}\" is not a constraint talus imports"))),
        };
        let interval = params.get("interval").and_then(Value::as_array);
        if interval.is_some_and(|a| a.first().and_then(Value::as_f64) != Some(0.0) || a.get(1).and_then(Value::as_str) != Some("End")) {
            return Err(p.err(&format!("{key}.Parameters.interval"), "talus conditions hold for the whole run ([0.0, \"End\"])"));
        }
        condition.insert(side, cond);
    }
    if let Some(proc) = p.processes("loads_process_list").first() {
        let module = proc.get("python_module").and_then(Value::as_str).unwrap_or("?");
        return Err(p.err("processes.loads_process_list[0].python_module", &format!("\"{module}\": loads are not imported yet")));
    }
    Ok((condition, groups))
}

/// The grid as talus will build it.
enum Background {
    Lattice(grid::Lattice),
    Mesh(unstructured::MeshGrid),
}

/// Each side's or group's condition.
type Conditions = BTreeMap<String, &'static str>;

/// An unstructured grid's constrained groups: name and boundary faces.
type FaceGroups = Vec<(String, Vec<(CellKind, Vec<usize>)>)>;

/// Gravity from the gravity processes.
fn gravity(p: &Project, dim: usize) -> Result<Vec<f64>, String> {
    let mut gravity = vec![0.0; dim];
    for (i, proc) in p.processes("gravity").iter().enumerate() {
        let key = format!("processes.gravity[{i}]");
        let module = proc.get("python_module").and_then(Value::as_str).unwrap_or("?");
        if module != "assign_gravity_to_material_point_process" {
            return Err(p.err(&format!("{key}.python_module"), &format!("\"{module}\" is not a gravity process talus imports")));
        }
        let params = proc.get("Parameters").cloned().unwrap_or(Value::Null);
        let modulus =
            params.get("modulus").and_then(Value::as_f64).ok_or_else(|| p.err(&format!("{key}.Parameters.modulus"), "missing"))?;
        let direction: Vec<f64> =
            params.get("direction").and_then(Value::as_array).map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        let norm = direction.iter().map(|d| d * d).sum::<f64>().sqrt();
        if direction.len() < dim || norm == 0.0 {
            return Err(p.err(&format!("{key}.Parameters.direction"), "needs a non-zero direction"));
        }
        for k in 0..dim {
            gravity[k] += modulus * direction[k] / norm;
        }
    }

    Ok(gravity)
}

/// The materials' and bodies' tables of the case, and the bodies' meshes.
fn materials_and_bodies(
    p: &Project,
    dir: &Path,
    dim: usize,
    mixed: bool,
    notes: &mut Vec<String>,
) -> Result<(String, String, Vec<(String, String)>), String> {
    let mat_file = dir.join(p.need_str("solver_settings.material_import_settings.materials_filename")?);
    let mat_name = mat_file.display().to_string();
    let mats: Value = read_json(&mat_file)?;
    let body_file = mdpa_path(dir, p.need_str("solver_settings.model_import_settings.input_filename")?);
    let body_mdpa = mdpa::read(&body_file)?;
    let props = mats.get("properties").and_then(Value::as_array).ok_or_else(|| format!("{mat_name}: properties: missing (a list)"))?;
    let mut materials = String::new();
    let mut bodies = String::new();
    let mut meshes = Vec::new();
    for (i, prop) in props.iter().enumerate() {
        let key = |k: &str| format!("properties[{i}].{k}");
        let merr = |k: &str, msg: String| format!("{mat_name}: {}: {msg}", key(k));
        let part = prop.get("model_part_name").and_then(Value::as_str).ok_or_else(|| merr("model_part_name", "missing".into()))?;
        let local = part.rsplit_once('.').map_or(part, |(_, l)| l).to_string();
        let law = prop
            .pointer("/Material/constitutive_law/name")
            .and_then(Value::as_str)
            .ok_or_else(|| merr("Material.constitutive_law.name", "missing".into()))?;
        let vars =
            prop.pointer("/Material/Variables").and_then(Value::as_object).ok_or_else(|| merr("Material.Variables", "missing".into()))?;
        let var = |name: &str| vars.get(name).and_then(Value::as_f64);
        let need = |name: &str| var(name).ok_or_else(|| merr(&format!("Material.Variables.{name}"), "missing".into()));
        let (model, known): (&str, &[&str]) = if law.starts_with("HenckyMCPlastic") && !law.contains("Axisym") {
            if law.contains("UP") && !mixed {
                notes.push(format!(
                    "{}: {law} is Kratos' u-p law; with pressure_dofs false the case runs irreducible",
                    key("Material.constitutive_law.name")
                ));
            }
            ("mohr_coulomb", &["COHESION", "INTERNAL_FRICTION_ANGLE", "INTERNAL_DILATANCY_ANGLE"])
        } else if law.starts_with("LinearElastic") && !law.contains("Axisym")
            || law.starts_with("HyperElasticNeoHookean")
            || law.starts_with("HyperElastic") && law.contains("NeoHookean")
        {
            if law.starts_with("LinearElastic") {
                notes.push(format!(
                    "{}: {law} runs as talus' Neo-Hookean law (the same small-strain response)",
                    key("Material.constitutive_law.name")
                ));
            }
            ("neo_hookean", &[])
        } else {
            return Err(merr(
                "Material.constitutive_law.name",
                format!(
                    "\"{law}\" has no talus counterpart (it imports HenckyMCPlastic… as mohr_coulomb, linear-elastic and Neo-Hookean laws)"
                ),
            ));
        };
        for name in vars.keys() {
            let common = ["DENSITY", "YOUNG_MODULUS", "POISSON_RATIO", "MATERIAL_POINTS_PER_ELEMENT", "THICKNESS"];
            if !common.contains(&name.as_str()) && !known.contains(&name.as_str()) {
                return Err(merr(&format!("Material.Variables.{name}"), format!("talus' {model} has no such parameter")));
            }
        }
        if var("THICKNESS").is_some_and(|t| t != 1.0) {
            notes.push(format!("{}: talus reports plane-strain quantities per metre of thickness", key("Material.Variables.THICKNESS")));
        }
        let name = toml_key(&local);
        let _ = writeln!(materials, "\n[materials.{name}]\nmodel = \"{model}\"");
        let _ = writeln!(
            materials,
            "density = {:?}\nyoungs_modulus = {:?}\npoisson_ratio = {:?}",
            need("DENSITY")?,
            need("YOUNG_MODULUS")?,
            need("POISSON_RATIO")?
        );
        if model == "mohr_coulomb" {
            let phi = need("INTERNAL_FRICTION_ANGLE")?;
            let psi = var("INTERNAL_DILATANCY_ANGLE").unwrap_or(0.0);
            let _ = writeln!(materials, "friction_angle = {:?}      # {phi} rad", phi.to_degrees());
            let _ = writeln!(materials, "dilatancy_angle = {:?}", psi.to_degrees());
            let _ = writeln!(materials, "cohesion = {:?}", var("COHESION").unwrap_or(0.0));
        }
        // The body: the part's elements as a Gmsh mesh.
        let smp = body_mdpa
            .sub_model_parts
            .get(&local)
            .ok_or_else(|| merr("model_part_name", format!("\"{part}\": {} has no sub model part {local}", body_file.display())))?;
        let mut cells = Vec::new();
        let mut used = BTreeMap::new();
        for id in &smp.elements {
            let e = body_mdpa.elements.get(id).ok_or_else(|| {
                format!("{}: sub model part {local} names element {id}, which the file does not hold", body_file.display())
            })?;
            let kind = match (&e.kind[e.kind.len().saturating_sub(4)..], dim) {
                ("2D3N", 2) => CellKind::Triangle,
                ("2D4N", 2) => CellKind::Quad,
                ("3D4N", 3) => CellKind::Tetrahedron,
                ("3D8N", 3) => CellKind::Hexahedron,
                _ => return Err(format!("{}: element {id} is a {}, not a linear {dim}D element talus reads", body_file.display(), e.kind)),
            };
            for n in &e.nodes {
                let x = body_mdpa
                    .nodes
                    .get(n)
                    .ok_or_else(|| format!("{}: element {id} names node {n}, which the file does not hold", body_file.display()))?;
                used.insert(*n, *x);
            }
            cells.push((kind, e.nodes.clone()));
        }
        if cells.is_empty() {
            return Err(format!("{}: sub model part {local} has no elements", body_file.display()));
        }
        let mesh_name = format!("{local}.msh");
        meshes.push((mesh_name.clone(), crate::gmsh::write_ascii(dim, &local, &used, &cells)));
        let _ = writeln!(bodies, "\n[[bodies]]\nname = \"{local}\"\nshape = \"mesh\"\nfile = \"{mesh_name}\"\nmaterial = \"{local}\"");
        if let Some(n) = var("MATERIAL_POINTS_PER_ELEMENT") {
            let _ = writeln!(bodies, "points_per_cell = {}", n as usize);
        }
    }

    Ok((materials, bodies, meshes))
}

/// ProjectParameters.json, read: its keys by dotted path, errors naming the file and key.
struct Project {
    value: Value,
    name: String,
}

impl Project {
    fn get(&self, path: &str) -> Option<&Value> {
        path.split('.').try_fold(&self.value, |v, k| v.get(k))
    }
    fn err(&self, key: &str, msg: &str) -> String {
        format!("{}: {key}: {msg}", self.name)
    }
    fn need_str(&self, path: &str) -> Result<&str, String> {
        self.get(path).and_then(Value::as_str).ok_or_else(|| self.err(path, "missing (a string)"))
    }
    fn need_f64(&self, path: &str) -> Result<f64, String> {
        self.get(path).and_then(Value::as_f64).ok_or_else(|| self.err(path, "missing (a number)"))
    }
    fn processes(&self, list: &str) -> Vec<Value> {
        self.get(&format!("processes.{list}")).and_then(Value::as_array).cloned().unwrap_or_default()
    }
}

/// Write an imported case into `out` (created; refused when it already holds a case.toml).
pub fn write(imported: &Imported, out: &Path) -> Result<PathBuf, String> {
    let case = out.join("case.toml");
    if case.exists() {
        return Err(format!("{} exists: import into a new folder", case.display()));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, text) in &imported.meshes {
        crate::output::atomic::write_atomic(&out.join(name), text.as_bytes()).map_err(|e| format!("{}: {e}", out.join(name).display()))?;
    }
    crate::output::atomic::write_atomic(&case, imported.case.as_bytes()).map_err(|e| format!("{}: {e}", case.display()))?;
    Ok(case)
}

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", path.display()))
}

fn mdpa_path(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    if p.extension().is_some_and(|e| e == "mdpa") { p } else { dir.join(format!("{name}.mdpa")) }
}

/// A bare TOML key when the name allows one, else quoted.
fn toml_key(name: &str) -> String {
    if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
        name.to_string()
    } else {
        format!("{name:?}")
    }
}

/// The side whose nodes are exactly `nodes`, with its normal axis.
fn whole_side(m: &mdpa::Mdpa, l: &grid::Lattice, nodes: &[usize]) -> Option<(&'static str, usize)> {
    let dim = l.min.len();
    let names = crate::math::dim::all_side_names(dim);
    let tol = 1e-6 * l.cell_size;
    for axis in 0..dim {
        for (end, bound) in [(0, l.min[axis]), (1, l.max[axis])] {
            let on: Vec<usize> = m.nodes.iter().filter(|(_, x)| (x[axis] - bound).abs() <= tol).map(|(id, _)| *id).collect();
            let mut given: Vec<usize> = nodes.to_vec();
            given.sort();
            given.dedup();
            if given == on {
                return Some((names[2 * axis + end], axis));
            }
        }
    }
    None
}
