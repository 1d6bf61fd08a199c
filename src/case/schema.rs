//! The case file schema (TOML). Every key, its unit and default are documented in
//! `docs/case-reference.md`. The dimension of a case is the length of `grid.min` (2 or 3); the
//! solver's defaults are those of [`StepSettings::default`], the one place they are set.

use crate::grid::Diagonal;
use crate::linalg::{LinearSolverKind, Preconditioner};
use crate::model::{SideCondition, TimeFunction};
use crate::output::vtk_encoding::Compression;
use crate::output::vtu::{GridField, ParticleField, Precision};
use crate::step::{Formulation, PppIntegration, StepSettings, Transfer};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Free text shown in the summary.
    #[serde(default)]
    pub title: String,
    pub grid: GridSpec,
    #[serde(default)]
    pub boundary: BoundarySpec,
    #[serde(default)]
    pub loads: LoadsSpec,
    pub materials: BTreeMap<String, MaterialSpec>,
    pub bodies: Vec<BodySpec>,
    /// Boxes moving at a prescribed velocity, taking the grid nodes they cover with them.
    #[serde(default)]
    pub rigid_bodies: Vec<RigidBodySpec>,
    /// The stress the material starts under (default none).
    #[serde(default)]
    pub initial_stress: Option<InitialStressSpec>,
    pub solver: SolverSpec,
    #[serde(default)]
    pub output: OutputSpec,
    /// Reference lengths for the dimensionless time T = t √(g h₀) / l₀.
    #[serde(default)]
    pub scales: Option<ScalesSpec>,
    /// Granular-column measurements (runout, heights) and stopping at rest.
    #[serde(default)]
    pub column: Option<ColumnSpec>,
}

/// Element of the grid: a simplex (`triangle`, `tetrahedron`) or a cube (`quad`, `hexahedron`);
/// each name asks for its family, in the grid's dimension.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ElementName {
    Triangle,
    Quad,
    Tetrahedron,
    Hexahedron,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Lowest corner (m): 2 components (plane strain) or 3 (3D). Not with `mesh`.
    #[serde(default)]
    pub min: Vec<f64>,
    /// Highest corner (m), as many components as `min`. Not with `mesh`.
    #[serde(default)]
    pub max: Vec<f64>,
    /// Side of the cubic (square) cells (m); must divide the grid along every axis. With `mesh`:
    /// the spacing boxes, polygons and cylinders are seeded at (default: the mesh's
    /// characteristic size, the side of the square or cube of its mean cell).
    #[serde(default)]
    pub cell_size: Option<f64>,
    /// An unstructured grid: a Gmsh `.msh` 4.1 file (relative to the case file) of linear
    /// elements of one kind, instead of the box `min`, `max`, `cell_size`. Its physical groups of
    /// faces are the boundary groups `[boundary.groups]` names.
    #[serde(default)]
    pub mesh: Option<String>,
    /// Default: the simplex of the dimension (triangle, tetrahedron).
    #[serde(default)]
    pub element: Option<ElementName>,
    /// Simplices only: how each square or cube is split.
    #[serde(default = "default_diagonal")]
    pub diagonal: Diagonal,
    /// The shape functions points see: the elements' own ("linear", default) or GIMP's over
    /// each point's domain, undeformed ("gimp") or stretched with the point ("cpgimp"); GIMP
    /// needs quad or hexahedron cells.
    #[serde(default)]
    pub basis: BasisName,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BasisName {
    #[default]
    Linear,
    Gimp,
    Cpgimp,
}

fn default_diagonal() -> Diagonal {
    Diagonal::Right
}

/// Conditions on the sides of the grid box. `front` and `back` (the y sides) exist in 3D only.
#[derive(Clone, Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    #[serde(default)]
    pub left: SideCondition,
    #[serde(default)]
    pub right: SideCondition,
    #[serde(default)]
    pub bottom: SideCondition,
    #[serde(default)]
    pub top: SideCondition,
    #[serde(default)]
    pub front: Option<SideCondition>,
    #[serde(default)]
    pub back: Option<SideCondition>,
    /// Axes ("x", "y", "z") along which the grid is periodic: their two sides are one.
    #[serde(default)]
    pub periodic: Vec<String>,
    /// Friction of the side walls of a plane-strain channel (2D only).
    #[serde(default)]
    pub side_walls: Option<SideWallsSpec>,
    /// Rigid slip planes of any orientation (inclined floors, smooth walls inside the grid).
    #[serde(default)]
    pub planes: Vec<PlaneSpec>,
    /// Conditions on an unstructured grid's named boundary groups (`group = "slip"` …), as on
    /// the sides.
    #[serde(default)]
    pub groups: BTreeMap<String, SideCondition>,
}

/// `[[boundary.planes]]`: a rigid slip plane through `point` with `normal` pointing into the
/// material (its nodes' normal motion held both ways, as a side's `slip`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    /// A point on the plane (m).
    pub point: Vec<f64>,
    /// Its normal, from the wall into the material (any length).
    pub normal: Vec<f64>,
    /// Coulomb coefficient μ of the wall (0, the default: smooth).
    #[serde(default)]
    pub friction: f64,
}

/// `boundary.side_walls`: the channel's width and the walls' Coulomb coefficient.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SideWallsSpec {
    /// Width W of the channel (m): the distance between its walls.
    pub width: f64,
    /// Coulomb friction coefficient μ_w of material on the walls.
    pub friction: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct LoadsSpec {
    /// Body force per unit mass (m/s²), one component per axis; default 9.81 m/s² down the
    /// last axis.
    #[serde(default)]
    pub gravity: Option<Vec<f64>>,
    /// λ(t) scaling gravity: "constant" (default), { ramp = T } or { table = [[t, λ], ...] }.
    #[serde(default)]
    pub gravity_factor: TimeFunction,
    /// Uniform tractions on the grid's sides.
    #[serde(default)]
    pub tractions: Vec<TractionSpec>,
    /// Uniform tractions on bodies' faces, carried by their points.
    #[serde(default)]
    pub surface: Vec<SurfaceLoadSpec>,
}

/// A uniform traction (dead) or pressure (following the deformation) on a body's boundary, or
/// the part of it chosen by `side` (a box's face), `group` (a mesh body's named faces) or
/// `min`/`max` (a window), carried by the
/// points nearest it.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceLoadSpec {
    /// The body's name.
    pub body: String,
    /// A box body's face: `left`, `right`, `bottom`, `top` (and `front`, `back` in 3D).
    #[serde(default)]
    pub side: Option<String>,
    /// A mesh body's named group of faces (a physical group of lines in 2D, of surfaces in 3D).
    #[serde(default)]
    pub group: Option<String>,
    /// Load only the boundary whose pieces' centres lie within [min, max] (m).
    #[serde(default)]
    pub min: Option<Vec<f64>>,
    #[serde(default)]
    pub max: Option<Vec<f64>>,
    /// Force per unit reference area (Pa), one component per axis: a dead load.
    #[serde(default)]
    pub traction: Option<Vec<f64>>,
    /// Pressure (Pa, positive pushing into the body) on the current, deformed boundary.
    #[serde(default)]
    pub pressure: Option<f64>,
    #[serde(default)]
    pub factor: TimeFunction,
}

/// A uniform traction on a grid side, or on the part of it inside a box; or a traction or
/// pressure on an unstructured grid's named boundary group.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TractionSpec {
    /// `left`, `right`, `bottom`, `top` (and `front`, `back` in 3D).
    #[serde(default)]
    pub side: String,
    /// Or an unstructured grid's named boundary group.
    #[serde(default)]
    pub group: Option<String>,
    /// Force per unit area (Pa), one component per axis.
    #[serde(default)]
    pub traction: Vec<f64>,
    /// Groups only: a pressure (Pa) along the faces' inward normals, instead of `traction`.
    #[serde(default)]
    pub pressure: Option<f64>,
    /// Load only where the side lies within [min, max] (m); default the whole side.
    #[serde(default)]
    pub min: Option<Vec<f64>>,
    #[serde(default)]
    pub max: Option<Vec<f64>>,
    #[serde(default)]
    pub factor: TimeFunction,
}

/// A geostatic initial stress: assumed (K0: σ_v the overburden, σ_h = K0 σ_v) or solved (a gravity
/// stage).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InitialStressSpec {
    /// K0: one number for every material, or a table by material name covering them all.
    #[serde(default)]
    pub k0: Option<K0Spec>,
    /// Or: solve the initial state in this many quasi-static load steps (a gravity stage).
    #[serde(default)]
    pub gravity_steps: Option<usize>,
}

#[derive(Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum K0Spec {
    All(f64),
    ByMaterial(BTreeMap<String, f64>),
}

/// As the case file writes it (messages quote it).
impl std::fmt::Debug for K0Spec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            K0Spec::All(k) => write!(f, "{k}"),
            K0Spec::ByMaterial(t) => {
                write!(f, "{{ {} }}", t.iter().map(|(m, k)| format!("{m} = {k}")).collect::<Vec<_>>().join(", "))
            }
        }
    }
}

/// How the material touching a rigid body moves with it.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ContactName {
    /// Every component (a rough body).
    #[default]
    Stick,
    /// The component along `normal` only (a smooth body).
    Slip,
}

/// A rigid box with prescribed motion.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodySpec {
    /// Names its columns in the time series.
    pub name: String,
    /// Corners at t = 0 (m).
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Constant velocity (m/s); default at rest.
    #[serde(default)]
    pub velocity: Vec<f64>,
    #[serde(default)]
    pub contact: ContactName,
    /// `slip` only: the axis of the body's face normal, the one component it prescribes.
    #[serde(default)]
    pub normal: Option<AxisName>,
}

/// Standard gravity down the last axis.
pub fn default_gravity(dim: usize) -> Vec<f64> {
    let mut g = vec![0.0; dim];
    g[dim - 1] = -9.81;
    g
}

/// A `[materials.NAME]` table: which law (`model`), the keys every law has, and the law's own
/// keys, which the law reads and checks itself (see [`crate::material::registry`]).
#[derive(Clone, Debug, Deserialize, Serialize)]
pub struct MaterialSpec {
    /// The law, by its registered name (`drucker_prager`, `mohr_coulomb`, …).
    pub model: String,
    /// kg/m³
    pub density: f64,
    /// Pa
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    /// The law's own keys.
    #[serde(flatten)]
    pub law: toml::Table,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum BodySpec {
    /// An axis-aligned box: a rectangle in 2D, a box in 3D (`shape = "rectangle"` or `"box"`).
    #[serde(alias = "box")]
    Rectangle {
        #[serde(default)]
        name: String,
        material: String,
        min: Vec<f64>,
        max: Vec<f64>,
        #[serde(default)]
        points_per_cell: Option<usize>,
        /// Initial velocity (m/s); default at rest.
        #[serde(default)]
        velocity: Vec<f64>,
        /// ω (rad/s): v += ω × (x − centre); one number in 2D, three in 3D.
        #[serde(default)]
        angular_velocity: Vec<f64>,
        /// L (1/s), one row per axis: v += L (x − centre).
        #[serde(default)]
        velocity_gradient: Vec<Vec<f64>>,
        /// Centre of `angular_velocity` and `velocity_gradient` (m); default the centre of the
        /// body's bounding box.
        #[serde(default)]
        centre: Vec<f64>,
    },
    /// A simple polygon (2D), optionally with holes.
    Polygon {
        #[serde(default)]
        name: String,
        material: String,
        vertices: Vec<[f64; 2]>,
        /// Polygons cut out of it (inside it, apart from each other).
        #[serde(default)]
        holes: Vec<Vec<[f64; 2]>>,
        #[serde(default)]
        points_per_cell: Option<usize>,
        #[serde(default)]
        velocity: Vec<f64>,
        /// ω (rad/s): v += ω × (x − centre); one number in 2D, three in 3D.
        #[serde(default)]
        angular_velocity: Vec<f64>,
        /// L (1/s), one row per axis: v += L (x − centre).
        #[serde(default)]
        velocity_gradient: Vec<Vec<f64>>,
        /// Centre of `angular_velocity` and `velocity_gradient` (m); default the centre of the
        /// body's bounding box.
        #[serde(default)]
        centre: Vec<f64>,
    },
    /// A Gmsh mesh (`.msh` 4.1): its elements of the grid's dimension, one material for all or
    /// one per physical group.
    Mesh {
        #[serde(default)]
        name: String,
        /// Path of the `.msh` file, relative to the case file.
        file: String,
        /// The material of every element.
        #[serde(default)]
        material: Option<String>,
        /// Or the material of each physical group, by its name (or its tag, as a string).
        #[serde(default)]
        materials: BTreeMap<String, String>,
        /// The physical groups (names, or tags as strings) that are the body, when not all are:
        /// an unstructured grid's file whose groups are soil and the space around it.
        #[serde(default)]
        groups: Vec<String>,
        /// Points per mesh element (default: each element kind's default).
        #[serde(default)]
        points_per_cell: Option<usize>,
        #[serde(default)]
        velocity: Vec<f64>,
        /// ω (rad/s): v += ω × (x − centre); one number in 2D, three in 3D.
        #[serde(default)]
        angular_velocity: Vec<f64>,
        /// L (1/s), one row per axis: v += L (x − centre).
        #[serde(default)]
        velocity_gradient: Vec<Vec<f64>>,
        /// Centre of `angular_velocity` and `velocity_gradient` (m); default the centre of the
        /// body's bounding box.
        #[serde(default)]
        centre: Vec<f64>,
    },
    /// A circular cylinder (3D): centre of the base, axis, radius and height.
    Cylinder {
        #[serde(default)]
        name: String,
        material: String,
        base: Vec<f64>,
        #[serde(default = "default_axis")]
        axis: AxisName,
        radius: f64,
        height: f64,
        /// [θ₀, θ₁] in degrees: a sector of the cylinder (a quarter for two symmetry planes);
        /// default the whole turn.
        #[serde(default)]
        sector: Option<[f64; 2]>,
        #[serde(default)]
        points_per_cell: Option<usize>,
        #[serde(default)]
        velocity: Vec<f64>,
        /// ω (rad/s): v += ω × (x − centre); one number in 2D, three in 3D.
        #[serde(default)]
        angular_velocity: Vec<f64>,
        /// L (1/s), one row per axis: v += L (x − centre).
        #[serde(default)]
        velocity_gradient: Vec<Vec<f64>>,
        /// Centre of `angular_velocity` and `velocity_gradient` (m); default the centre of the
        /// body's bounding box.
        #[serde(default)]
        centre: Vec<f64>,
    },
}

/// A body's initial velocity field beyond the uniform `velocity`:
/// v(x) = velocity + ω × (x − centre) + L (x − centre).
#[derive(Clone, Copy, Debug)]
pub struct BodyMotion<'a> {
    pub angular_velocity: &'a [f64],
    pub velocity_gradient: &'a [Vec<f64>],
    pub centre: &'a [f64],
}

impl BodySpec {
    pub fn motion(&self) -> BodyMotion<'_> {
        match self {
            BodySpec::Rectangle { angular_velocity, velocity_gradient, centre, .. }
            | BodySpec::Polygon { angular_velocity, velocity_gradient, centre, .. }
            | BodySpec::Cylinder { angular_velocity, velocity_gradient, centre, .. }
            | BodySpec::Mesh { angular_velocity, velocity_gradient, centre, .. } => {
                BodyMotion { angular_velocity, velocity_gradient, centre }
            }
        }
    }

    /// Points per element as the case gives it (None: the default).
    pub fn points_per_cell(&self) -> Option<usize> {
        match self {
            BodySpec::Rectangle { points_per_cell, .. }
            | BodySpec::Polygon { points_per_cell, .. }
            | BodySpec::Cylinder { points_per_cell, .. }
            | BodySpec::Mesh { points_per_cell, .. } => *points_per_cell,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AxisName {
    X,
    Y,
    Z,
}

impl AxisName {
    pub fn index(self) -> usize {
        self as usize
    }
}

fn default_axis() -> AxisName {
    AxisName::Z
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SchemeName {
    Newmark,
    Bossak,
    QuasiStatic,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NewtonName {
    /// Reuse the factored tangent while the residual falls fast.
    Adaptive,
    /// A fresh tangent at every iteration.
    Full,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    #[serde(default = "default_formulation")]
    pub formulation: Formulation,
    /// Time step (s), or "auto" for adaptive steps with error control (`[solver.adaptive]`).
    pub dt: DtSpec,
    /// Bounds and tolerance of the adaptive step (with dt = "auto" only).
    #[serde(default)]
    pub adaptive: Option<AdaptiveSpec>,
    /// Simulated time to reach (s).
    pub end_time: f64,
    #[serde(default = "default_scheme")]
    pub time_scheme: SchemeName,
    /// α_m of the Bossak scheme (−1/3 ≤ α_m ≤ 0).
    #[serde(default = "default_bossak")]
    pub bossak_alpha: f64,
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    #[serde(default = "default_rel_tol")]
    pub rel_tol: f64,
    /// N/m.
    #[serde(default = "default_abs_tol")]
    pub abs_tol: f64,
    /// Times a failed step is halved and retried before the run stops.
    #[serde(default = "default_cuts")]
    pub max_step_cuts: usize,
    #[serde(default = "default_linear")]
    pub linear_solver: LinearSolverKind,
    #[serde(default = "default_preconditioner")]
    pub preconditioner: Preconditioner,
    #[serde(default = "default_newton")]
    pub newton: NewtonName,
    /// PPP factor: α = stabilization / G.
    #[serde(default = "default_stabilization")]
    pub stabilization: f64,
    /// Where the PPP term is integrated: "element" (area) or "points".
    #[serde(default = "default_ppp")]
    pub ppp: PppIntegration,
    /// Velocity transfer: "flip" (incremental) or "apic" (affine).
    #[serde(default)]
    pub transfer: Transfer,
    /// Share of the grid (PIC) velocity in the point velocity update, in [0, 1].
    #[serde(default)]
    pub pic_fraction: f64,
    /// The FLIP update at fixed nodes: "kept" (default) or "removed".
    #[serde(default)]
    pub wall_momentum: crate::step::WallMomentum,
    /// Commit each step with the points' volume ratio relaxed towards its projection onto the grid.
    #[serde(default)]
    pub volume_smoothing: bool,
    /// Ghost penalty factor γ on the material's boundary layer (0: none).
    #[serde(default)]
    pub ghost_penalty: f64,
    /// Shear stiffness η (share of G) Newton adds at points at a law's apex while the active
    /// set changes (0: none).
    #[serde(default)]
    pub apex_stiffness: f64,
    /// Worker threads (0: all cores).
    #[serde(default)]
    pub threads: usize,
}

/// `solver.dt`: seconds, or a name ("auto").
#[derive(Clone, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum DtSpec {
    Seconds(f64),
    Named(String),
}

/// As the case file writes it (messages quote it).
impl std::fmt::Debug for DtSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DtSpec::Seconds(v) => write!(f, "{v}"),
            DtSpec::Named(n) => write!(f, "{n:?}"),
        }
    }
}

/// `[solver.adaptive]`: the adaptive time step (see [`crate::simulation::step_size`]).
#[derive(Clone, Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSpec {
    /// Local error per step allowed, relative to the step's displacement (default 1e-2).
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// The error allowed at rest, as a fraction of the cell size (default 1e-4).
    #[serde(default)]
    pub abs_tolerance: Option<f64>,
    /// First step (s); default: the elastic wave's time to cross a cell, h / c.
    #[serde(default)]
    pub start: Option<f64>,
    /// Smallest step (s); default: start / 1000.
    #[serde(default)]
    pub min: Option<f64>,
    /// Longest step (s); default: output.every (steps land on output times anyway).
    #[serde(default)]
    pub max: Option<f64>,
    /// Longest travel of a point in one step, in cells (default 0.5).
    #[serde(default)]
    pub cell_fraction: Option<f64>,
    /// Largest plastic shear increment √2 Δγ of a point in one step (default: no limit).
    #[serde(default)]
    pub plastic_increment: Option<f64>,
    /// Share of the allowed error left to Newton's own error (default 0.1; 0: solve every step
    /// to the residual tolerance).
    #[serde(default)]
    pub newton_share: Option<f64>,
}

fn default_formulation() -> Formulation {
    StepSettings::default().formulation
}
fn default_scheme() -> SchemeName {
    SchemeName::Newmark
}
fn default_bossak() -> f64 {
    -0.3
}
fn default_max_iterations() -> usize {
    StepSettings::default().max_iterations
}
fn default_rel_tol() -> f64 {
    StepSettings::default().rel_tol
}
fn default_abs_tol() -> f64 {
    StepSettings::default().abs_tol
}
fn default_cuts() -> usize {
    5
}
fn default_ppp() -> PppIntegration {
    StepSettings::default().ppp
}

fn default_linear() -> LinearSolverKind {
    StepSettings::default().linear_solver
}
fn default_preconditioner() -> Preconditioner {
    StepSettings::default().preconditioner
}
fn default_newton() -> NewtonName {
    if StepSettings::default().reuse_tangent { NewtonName::Adaptive } else { NewtonName::Full }
}
fn default_stabilization() -> f64 {
    StepSettings::default().stabilization
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Simulated time between snapshots (s); default: end_time / 20.
    #[serde(default)]
    pub every: Option<f64>,
    /// Write particle and grid VTU snapshots.
    #[serde(default = "yes")]
    pub vtu: bool,
    /// Write checkpoints (for `--resume`).
    #[serde(default = "yes")]
    pub checkpoint: bool,
    /// Wall-clock seconds between checkpoints (taken at snapshots; 0: at every snapshot). The
    /// end of a run and `--until` always write one.
    #[serde(default = "default_checkpoint_every")]
    pub checkpoint_every: f64,
    /// Floating-point values in the VTU files: "single" (Float32) or "double".
    #[serde(default)]
    pub precision: Precision,
    /// Compressor of the VTU arrays: "zlib" (fast; ParaView ≥ 5.0) or "lzma" (0.8 of the bytes
    /// at 14× the time; ParaView ≥ 5.5).
    #[serde(default)]
    pub compression: Compression,
    /// Particle fields of the snapshots; default: all.
    #[serde(default)]
    pub particle_fields: Option<Vec<ParticleField>>,
    /// Nodal fields of grid snapshots; default none (the grid is written once).
    #[serde(default)]
    pub grid_fields: Vec<GridField>,
}

fn default_checkpoint_every() -> f64 {
    30.0
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            every: None,
            vtu: true,
            checkpoint: true,
            checkpoint_every: default_checkpoint_every(),
            precision: Precision::default(),
            compression: Compression::default(),
            particle_fields: None,
            grid_fields: Vec::new(),
        }
    }
}

fn yes() -> bool {
    true
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScalesSpec {
    /// l₀ (m).
    pub length: f64,
    /// h₀ (m).
    pub height: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
    /// Initial left edge of the column (m); omit when that side is a wall.
    #[serde(default)]
    pub left_edge: Option<f64>,
    /// Initial right edge (m); omit when that side is a wall.
    #[serde(default)]
    pub right_edge: Option<f64>,
    /// Abscissae of the original upper corners (m) [default: the free edges].
    #[serde(default)]
    pub corners: Option<Vec<f64>>,
    /// Base level (m).
    #[serde(default)]
    pub base: f64,
    /// 3D: the (x, y) of an axisymmetric column's vertical axis; fronts and heights are then
    /// measured along the radius from it, and `right_edge` is the radius r₀.
    #[serde(default)]
    pub axis: Option<[f64; 2]>,
    /// Stop when the kinetic energy falls below this fraction of the potential energy released
    /// so far (checked at every snapshot); 0 never stops early.
    #[serde(default = "default_rest")]
    pub rest_fraction: f64,
    /// The deposit's thickness at its edge (m) [default: 10% of scales.height].
    #[serde(default)]
    pub edge_thickness: Option<f64>,
}

fn default_rest() -> f64 {
    1e-3
}
