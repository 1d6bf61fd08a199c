//! The case file schema (TOML). Every key, its unit and default are documented in
//! `docs/case-reference.md`; this module is the single source of the defaults.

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

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ElementName {
    Triangle,
    Quad,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DiagonalName {
    Right,
    Left,
    Alternate,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Lower-left corner (m).
    pub min: [f64; 2],
    /// Upper-right corner (m).
    pub max: [f64; 2],
    /// Side of the square cells (m); must divide the grid's width and height.
    pub cell_size: f64,
    #[serde(default = "default_element")]
    pub element: ElementName,
    /// Triangles only: how each square is split.
    #[serde(default = "default_diagonal")]
    pub diagonal: DiagonalName,
}

fn default_element() -> ElementName {
    ElementName::Triangle
}
fn default_diagonal() -> DiagonalName {
    DiagonalName::Right
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SideName {
    #[default]
    Free,
    /// No-slip.
    Fixed,
    /// No-penetration, free tangential motion.
    Slip,
}

#[derive(Clone, Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    #[serde(default)]
    pub left: SideName,
    #[serde(default)]
    pub right: SideName,
    #[serde(default)]
    pub bottom: SideName,
    #[serde(default)]
    pub top: SideName,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoadsSpec {
    /// Body force per unit mass (m/s²).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
}

impl Default for LoadsSpec {
    fn default() -> Self {
        Self { gravity: default_gravity() }
    }
}

fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum MaterialSpec {
    NeoHookean {
        /// kg/m³
        density: f64,
        /// Pa
        youngs_modulus: f64,
        poisson_ratio: f64,
    },
    DruckerPrager {
        density: f64,
        youngs_modulus: f64,
        poisson_ratio: f64,
        /// Internal friction angle φ (degrees). Exactly one of this and `friction_coefficient`.
        #[serde(default)]
        friction_angle: Option<f64>,
        /// tan φ.
        #[serde(default)]
        friction_coefficient: Option<f64>,
        /// Dilatancy angle ψ (degrees), 0: plastically incompressible.
        #[serde(default)]
        dilatancy_angle: f64,
        /// κ of seed eq. 14: shear strength at zero mean stress (Pa).
        #[serde(default)]
        cohesion: f64,
        /// dκ/dε_p (Pa); negative softens (down to κ = 0).
        #[serde(default)]
        hardening_modulus: f64,
    },
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum BodySpec {
    Rectangle {
        #[serde(default)]
        name: String,
        material: String,
        min: [f64; 2],
        max: [f64; 2],
        #[serde(default)]
        points_per_cell: Option<usize>,
        #[serde(default)]
        velocity: [f64; 2],
    },
    Polygon {
        #[serde(default)]
        name: String,
        material: String,
        vertices: Vec<[f64; 2]>,
        #[serde(default)]
        points_per_cell: Option<usize>,
        #[serde(default)]
        velocity: [f64; 2],
    },
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FormulationName {
    Irreducible,
    Mixed,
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
pub enum LinearSolverName {
    Direct,
    Iterative,
    Auto,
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
    pub formulation: FormulationName,
    /// Time step (s).
    pub dt: f64,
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
    pub linear_solver: LinearSolverName,
    #[serde(default = "default_newton")]
    pub newton: NewtonName,
    /// PPP factor: α = stabilization / G.
    #[serde(default = "default_stabilization")]
    pub stabilization: f64,
    /// Where the PPP term is integrated: "element" (area) or "points".
    #[serde(default = "default_ppp")]
    pub ppp: PppName,
    /// Share of the grid (PIC) velocity in the point velocity update, in [0, 1].
    #[serde(default)]
    pub pic_fraction: f64,
    /// Worker threads (0: all cores).
    #[serde(default)]
    pub threads: usize,
}

fn default_formulation() -> FormulationName {
    FormulationName::Irreducible
}
fn default_scheme() -> SchemeName {
    SchemeName::Newmark
}
fn default_bossak() -> f64 {
    -0.3
}
fn default_max_iterations() -> usize {
    20
}
fn default_rel_tol() -> f64 {
    1e-6
}
fn default_abs_tol() -> f64 {
    1e-9
}
fn default_cuts() -> usize {
    5
}
fn default_linear() -> LinearSolverName {
    LinearSolverName::Auto
}
fn default_newton() -> NewtonName {
    NewtonName::Adaptive
}
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PppName {
    Element,
    Points,
}

fn default_ppp() -> PppName {
    PppName::Element
}

fn default_stabilization() -> f64 {
    1.0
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
    /// Write a checkpoint at every snapshot (for `--resume`).
    #[serde(default = "yes")]
    pub checkpoint: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self { every: None, vtu: true, checkpoint: true }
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
    /// Stop when the kinetic energy falls below this fraction of the potential energy released
    /// so far (checked at every snapshot); 0 never stops early.
    #[serde(default = "default_rest")]
    pub rest_fraction: f64,
}

fn default_rest() -> f64 {
    1e-3
}
