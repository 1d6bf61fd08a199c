//! One implicit MPM step (docs/theory.md §1), as its phases, in D = 2 or 3 dimensions:
//!
//! 1. [`locate`] — find every material point's element; group points by element;
//! 2. [`p2g`] — reset the grid, project mass, velocity, acceleration, weight (and pressure);
//! 3. equations — number the free unknowns of the active nodes; reuse or rebuild the sparsity
//!    pattern and scatter maps;
//! 4. [`newton`] — solve the linearised momentum balance (and continuity) for Δu (and π), with
//!    the [`time_scheme`] on the nodes and [`assemble`] for residual and tangent;
//! 5. [`g2p`] — move the points, update their velocity, deformation and stress; the grid resets.
//!
//! A step either completes and commits, or fails and leaves the particles untouched, so the
//! caller can cut the time step and retry.

pub mod assemble;
pub mod g2p;
pub mod ghost;
pub mod locate;
pub mod newton;
pub mod p2g;
pub mod pressure;
pub mod settings;
pub mod time_scheme;
pub mod transfer;
pub mod volume_smoothing;

pub use settings::{Formulation, PppIntegration, StepSettings, TimeScheme, Transfer, WallMomentum};

use crate::linalg::{DofMap, LinearSolver, Pattern, Scatter, make_solver};
use crate::material::ConstitutiveLaw;
use crate::model::{Constraints, Model, slip};
use crate::particles::Particles;
use assemble::{AssemblyBuffers, AssemblyInput};
use locate::Located;
use newton::{Equation, NewtonInput, NewtonWork};
use p2g::NodalFields;
use std::sync::Arc;
use std::time::Instant;
use time_scheme::Integrator;

/// Why a step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    /// `particle`: the point's id ([`crate::particles::Particles::id`]), as in the snapshots.
    #[error("material point {particle} at {} m left the background grid", point(x, *dim))]
    OutsideGrid { particle: usize, x: [f64; 3], dim: usize },
    #[error("Newton did not converge in {iterations} iterations (|r|/F = {residual:.3e})")]
    NotConverged { iterations: usize, residual: f64 },
    #[error("Newton diverged at iteration {iteration} (|r| = {residual:.3e})")]
    Diverged { iteration: usize, residual: f64 },
    /// `particle`: the point's id, as in the snapshots.
    #[error("an element inverted at Newton iteration {iteration} (det f = {det:.3e} at material point {particle}, {})", point(x, *dim))]
    Inverted { iteration: usize, det: f64, particle: usize, x: [f64; 3], dim: usize },
    #[error("linear solve failed at Newton iteration {iteration}: {message}")]
    Linear { iteration: usize, message: String },
    /// The step converged but its local error estimate exceeds the limit the caller set
    /// ([`Stepper::error_tolerance`]); `increment` is the RMS displacement increment.
    #[error("the local error estimate {error:.3e} m exceeds the limit {limit:.3e} m")]
    Inaccurate { error: f64, increment: f64, limit: f64, iterations: usize },
}

/// "(x, y)" or "(x, y, z)".
fn point(x: &[f64; 3], dim: usize) -> String {
    format!("({})", x[..dim].iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(", "))
}

impl StepError {
    /// Whether a smaller time step may succeed.
    pub fn is_recoverable(&self) -> bool {
        !matches!(self, StepError::OutsideGrid { .. })
    }
}

/// Wall time of each phase (seconds).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct PhaseTimes {
    pub locate: f64,
    pub p2g: f64,
    pub equations: f64,
    pub assemble: f64,
    pub solve: f64,
    pub g2p: f64,
}

impl std::ops::AddAssign for PhaseTimes {
    fn add_assign(&mut self, o: Self) {
        self.locate += o.locate;
        self.p2g += o.p2g;
        self.equations += o.equations;
        self.assemble += o.assemble;
        self.solve += o.solve;
        self.g2p += o.g2p;
    }
}

impl PhaseTimes {
    pub fn total(&self) -> f64 {
        self.locate + self.p2g + self.equations + self.assemble + self.solve + self.g2p
    }
}

/// What a completed step did.
#[derive(Clone, Debug, Default)]
pub struct StepReport {
    pub dt: f64,
    /// Mass-weighted RMS over the points of the local error estimate (β − ⅙) Δt² Δa (m; see
    /// [`crate::simulation::step_size`]) and of the displacement increment Δu; NaN unless the
    /// step's error is controlled ([`Stepper::error_tolerance`]).
    pub local_error: f64,
    pub increment: f64,
    /// The longest distance a material point travelled in the step (m).
    pub travel: f64,
    /// The largest plastic shear increment √2 Δγ of a point in the step (yielding points, not
    /// those at a stress-free apex).
    pub plastic: f64,
    pub newton: newton::NewtonReport,
    /// Free equations of the step.
    pub unknowns: usize,
    pub active_nodes: usize,
    pub times: PhaseTimes,
}

/// The force the material exerts on each rigid body at the end of the last step (N, per metre
/// in plane strain; see [`crate::model::rigid`]).
pub type BodyForces<const D: usize> = Vec<[f64; D]>;

/// The equation system of a set of active elements, kept while that set is unchanged.
struct System {
    active: Vec<u32>,
    dofs: DofMap,
    pattern: Arc<Pattern>,
    scatter: Scatter,
    eq: Vec<Equation>,
    /// The ghost faces of the active elements (none without a ghost penalty), and the nodes
    /// with mass they were chosen among (empty without a penalty): a system is reused only
    /// with the same, so that a resumed run finds the same faces.
    ghost: ghost::GhostFaces,
    ghost_nodes: Vec<bool>,
}

impl System {
    /// `ghost`: find the ghost faces (or, on the GIMP basis, rows; see [`ghost`]) among the
    /// nodes that carry mass (given).
    fn new<const D: usize>(mesh: &crate::grid::Mesh<D>, active: Vec<u32>, dofs: DofMap, ghost_nodes: Option<&[bool]>) -> Self {
        let ghost = match (ghost_nodes, mesh.gimp_domain()) {
            (None, _) => Default::default(),
            (Some(nodes), None) => ghost::GhostFaces::new(mesh, &active, nodes),
            (Some(nodes), Some(_)) => ghost::GhostFaces::new_gimp(mesh, &active, nodes),
        };
        let elements = active.iter().map(|&e| mesh.support(e as usize));
        let (pattern, scatter) = if ghost.is_empty() {
            Pattern::build(elements, mesh.support_size(), &dofs)
        } else {
            Pattern::build_with(elements, mesh.support_size(), &dofs, &ghost.nodes, &ghost.start)
        };
        let mut ghost = ghost;
        ghost.bind::<D>(&dofs, &pattern);
        let mut eq = vec![(0u32, 0u8); dofs.n_free];
        for node in 0..mesh.n_nodes() {
            for c in 0..dofs.ndn {
                let g = dofs.get(node as u32, c);
                if g != crate::linalg::NONE {
                    eq[g as usize] = (node as u32, c as u8);
                }
            }
        }
        Self {
            active,
            dofs,
            pattern: Arc::new(pattern),
            scatter,
            eq,
            ghost,
            ghost_nodes: ghost_nodes.map(<[bool]>::to_vec).unwrap_or_default(),
        }
    }
}

/// What one step hands the next besides the particles: Newton's force scale, the mixed
/// pressures it starts from, the element set of the last equation system (kept while it stays
/// the same) and the linear solver's memory. A checkpoint stores it, so that a resumed run takes
/// the same path through the same equations, bit for bit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepperState {
    /// ‖f_int‖ of the last converged step.
    pub previous_internal: f64,
    /// Nodal π of the last converged step, and which nodes were active then (all mesh nodes;
    /// empty before the first step).
    pub pressure: Vec<f64>,
    pub active_nodes: Vec<bool>,
    /// Active elements of the last equation system (empty: none yet).
    pub system_elements: Vec<u32>,
    pub solver: crate::linalg::SolverState,
}

/// The force of the material on each rigid body (see [`crate::model::rigid`]): minus the
/// residual of the components it prescribes, at the converged increments (with the follower
/// pressures' forces on its nodes, `pressures`).
#[allow(clippy::too_many_arguments)]
fn body_forces<const D: usize>(
    asm: &AssemblyInput<'_, D>,
    model: &Model<D>,
    cons: &Constraints<D>,
    nodal: &NodalFields<D>,
    du: &[[f64; D]],
    pi: &[f64],
    pressures: &[(u32, [f64; D])],
    f_int: &mut Vec<[f64; D]>,
) -> BodyForces<D> {
    let wanted: Vec<bool> = cons.body.iter().map(|&b| b != crate::linalg::NONE).collect();
    assemble::nodal_internal_forces(asm, du, pi, &wanted, f_int);
    let mut follow = Vec::new();
    if !pressures.is_empty() {
        pressure::nodal_forces(pressures, asm.mesh, asm.located, du, &mut follow);
    }
    let mut forces = vec![[0.0; D]; model.rigid.len()];
    for (i, &b) in cons.body.iter().enumerate() {
        if b == crate::linalg::NONE {
            continue;
        }
        for c in 0..D {
            if model.rigid[b as usize].follows[c] {
                // Nodes that follow the body do not accelerate: no inertia term.
                let f_ext = nodal.f_ext[i][c] + follow.get(i).map_or(0.0, |f| f[c]);
                forces[b as usize][c] -= f_int[i][c] - f_ext;
            }
        }
    }
    forces
}

/// The mass-weighted root mean squares over the material points of the local error estimate
/// (β − ⅙) Δt² (a_p,n+1 − a_p,n), the change of each point's acceleration along its path, and of
/// the points' displacement increments (see [`crate::simulation::step_size`]). `a_new` is
/// scratch for the nodal accelerations. (The same estimate on the nodes, with the a_n that P2G
/// projects, holds the projection's noise, which does not shrink with Δt.)
#[allow(clippy::too_many_arguments)]
fn local_error<const D: usize>(
    mesh: &crate::grid::Mesh<D>,
    located: &Located<D>,
    particles: &Particles<D>,
    eq: &[Equation],
    nodal: &NodalFields<D>,
    du: &[[f64; D]],
    integ: &Integrator,
    a_new: &mut Vec<[f64; D]>,
) -> (f64, f64) {
    use rayon::prelude::*;
    if !integ.dynamic {
        return (0.0, 0.0);
    }
    a_new.clear();
    a_new.resize(mesh.n_nodes(), [0.0; D]);
    for &(node, c) in eq {
        let (i, c) = (node as usize, c as usize);
        if c < D {
            a_new[i][c] = integ.acceleration(du[i][c], nodal.v[i][c], nodal.a[i][c]);
        }
    }
    let a_new = &*a_new;
    let nne = mesh.support_size();
    // Per point, then summed in point order: the same sums for any thread count.
    let terms: Vec<(f64, f64)> = (0..particles.len())
        .into_par_iter()
        .map(|p| {
            let e = located.elem[p] as usize;
            let nodes = mesh.support(e);
            let shape = located.shape(mesh, p);
            let (mut a, mut d) = ([0.0; D], [0.0; D]);
            for k in 0..nne {
                let i = nodes[k] as usize;
                for c in 0..D {
                    a[c] += shape.n[k] * a_new[i][c];
                    d[c] += shape.n[k] * du[i][c];
                }
            }
            let m = particles.mass[p];
            let (mut ee, mut dd) = (0.0, 0.0);
            for c in 0..D {
                let err = integ.local_error(particles.a[p][c], a[c]);
                ee += err * err;
                dd += d[c] * d[c];
            }
            (m * ee, m * dd)
        })
        .collect();
    let (mut se, mut sd) = (0.0, 0.0);
    for (e, d) in terms {
        se += e;
        sd += d;
    }
    let mass = particles.total_mass();
    if mass > 0.0 { ((se / mass).sqrt(), (sd / mass).sqrt()) } else { (0.0, 0.0) }
}

/// Advances particles in time; holds every buffer that lives from step to step.
pub struct Stepper<const D: usize> {
    pub settings: StepSettings,
    /// (relative, absolute in m): a converged step whose local error estimate exceeds
    /// relative × increment + absolute fails with [`StepError::Inaccurate`], leaving the points
    /// untouched (None: never).
    pub error_tolerance: Option<(f64, f64)>,
    /// Where the error is controlled, the share of it left to Newton's own error (0: none).
    pub newton_share: f64,
    located: Located<D>,
    nodal: NodalFields<D>,
    system: Option<System>,
    solver: Box<dyn LinearSolver>,
    buffers: AssemblyBuffers,
    work: NewtonWork,
    du: Vec<[f64; D]>,
    pi: Vec<f64>,
    a_new: Vec<[f64; D]>,
    v_new: Vec<[f64; D]>,
    /// Nodes whose pressure in `pi` is a converged solution of the last step.
    pi_active: Vec<bool>,
    /// ‖f_int‖ of the last converged step (the force scale of the next one).
    previous_internal: f64,
    /// Dirichlet conditions of the current step.
    constraints: Constraints<D>,
    /// Force of the material on each rigid body after the last step.
    body_forces: BodyForces<D>,
    nodal_internal: Vec<[f64; D]>,
    /// Frictional side nodes of the current step (see [`newton::NewtonInput::friction`]).
    friction: Vec<(crate::model::FrictionNode, [u32; 2])>,
    friction_mask: Vec<bool>,
    /// Prescribed nodal forces of the current step (with tractions).
    loads: Vec<[f64; D]>,
    /// Forces of surface loads on the points in the current step (empty: none).
    point_loads: Vec<[f64; D]>,
    /// Side walls' normal force on each node in the current step (see
    /// [`crate::model::side_walls`]; empty: none).
    wall_normal: Vec<f64>,
    /// Points carrying follower pressures in the current step, with their w_p (see
    /// [`pressure`]; empty: none).
    pressure_points: Vec<(u32, [f64; D])>,
    /// Nodes of slip surfaces in the current step with a free component: (node, its unit
    /// normal, surface).
    plane_contacts: Vec<(u32, [f64; D], u16)>,
    /// Force of the material on each slip surface after the last step.
    plane_forces: Vec<[f64; D]>,
    /// The bands of the slip surfaces that cross cells in the current step.
    bands: slip::Bands,
    /// The factor on each point's J in the current step (volume smoothing only; see
    /// [`volume_smoothing`]).
    volume_ratio: Vec<f64>,
}

impl<const D: usize> Stepper<D> {
    pub fn new(settings: StepSettings) -> Self {
        Self {
            settings,
            error_tolerance: None,
            newton_share: 0.0,
            located: Located::default(),
            nodal: NodalFields::default(),
            system: None,
            solver: make_solver(settings.linear_solver, settings.preconditioner),
            buffers: AssemblyBuffers::default(),
            work: NewtonWork::default(),
            du: Vec::new(),
            pi: Vec::new(),
            a_new: Vec::new(),
            v_new: Vec::new(),
            pi_active: Vec::new(),
            previous_internal: 0.0,
            constraints: Constraints::default(),
            body_forces: Vec::new(),
            nodal_internal: Vec::new(),
            friction: Vec::new(),
            friction_mask: Vec::new(),
            loads: Vec::new(),
            point_loads: Vec::new(),
            wall_normal: Vec::new(),
            pressure_points: Vec::new(),
            plane_contacts: Vec::new(),
            plane_forces: Vec::new(),
            bands: slip::Bands::default(),
            volume_ratio: Vec::new(),
        }
    }

    /// What the next step depends on besides the particles (see [`StepperState`]).
    pub fn state(&self) -> StepperState {
        let system = self.system.as_ref();
        StepperState {
            previous_internal: self.previous_internal,
            pressure: self.pi.clone(),
            active_nodes: self.pi_active.clone(),
            system_elements: system.map(|s| s.active.clone()).unwrap_or_default(),
            solver: system.map(|s| self.solver.state(s.pattern.generation)).unwrap_or_default(),
        }
    }

    /// Continue from `state` (written by [`Stepper::state`] for this model). The last equation
    /// system is rebuilt from its elements, the last step's active nodes and the constraints of
    /// that step, which started at `last_start`, as the step itself built it.
    pub fn restore(&mut self, model: &Model<D>, state: StepperState, last_start: f64) -> Result<(), String> {
        let nn = model.mesh.n_nodes();
        let ne = model.mesh.n_supports();
        for (what, len) in [("pressures", state.pressure.len()), ("active nodes", state.active_nodes.len())] {
            if len != 0 && len != nn {
                return Err(format!("holds {len} {what} for a grid of {nn} nodes"));
            }
        }
        if let Some(e) = state.system_elements.iter().find(|&&e| e as usize >= ne) {
            return Err(format!("names element {e} of a grid of {ne}"));
        }
        self.previous_internal = state.previous_internal;
        self.pi = state.pressure;
        self.pi_active = state.active_nodes;
        self.system = None;
        if !state.system_elements.is_empty() && self.pi_active.len() == nn {
            let ndn = if self.settings.formulation == Formulation::Mixed { D + 1 } else { D };
            model.constraints_at(last_start, &mut self.constraints);
            let dofs = DofMap::new(ndn, &self.pi_active, &self.constraints.fixed);
            let ghost = (self.settings.ghost_penalty > 0.0).then_some(&self.pi_active[..]);
            let system = System::new(&model.mesh, state.system_elements, dofs, ghost);
            self.solver.restore(state.solver, system.pattern.generation);
            self.system = Some(system);
        }
        Ok(())
    }

    /// The nodal fields of the last step (for output).
    pub fn nodal(&self) -> &NodalFields<D> {
        &self.nodal
    }

    /// Nodal displacement increments of the last converged step.
    pub fn nodal_increment(&self) -> &[[f64; D]] {
        &self.du
    }

    /// Kinetic energy of the grid at the end of the last step, Σ ½ m_I |v_I,n+1|²: the motion the
    /// grid resolves (the points may carry more, see [`g2p`]).
    pub fn grid_kinetic_energy(&self) -> f64 {
        self.nodal.mass.iter().zip(&self.v_new).map(|(m, v)| 0.5 * m * crate::math::dim::dot(v, v)).sum()
    }

    /// Force of the material on each rigid body of the model at the end of the last step (empty
    /// before the first).
    pub fn body_forces(&self) -> &[[f64; D]] {
        &self.body_forces
    }

    /// The force of the material on each slip surface after the last step (N/m in 2D, N in 3D).
    pub fn plane_forces(&self) -> &[[f64; D]] {
        &self.plane_forces
    }

    /// Nodal pressure (Kirchhoff mean stress) of the last converged step.
    pub fn nodal_pressure(&self) -> &[f64] {
        &self.pi
    }

    /// Advance from time t by dt. On error the particles are unchanged (but perhaps stored in
    /// another order, see [`locate`]).
    pub fn step(&mut self, model: &Model<D>, particles: &mut Particles<D>, t: f64, dt: f64) -> Result<StepReport, StepError> {
        let mesh = &model.mesh;
        let mixed = self.settings.formulation == Formulation::Mixed;
        let mut times = PhaseTimes::default();
        // The points carry affine fields under the affine transfer, none otherwise (a point
        // without them starts with uniform fields).
        match self.settings.transfer {
            Transfer::Apic => particles.affine.resize(particles.len(), Default::default()),
            Transfer::Flip => particles.affine.clear(),
        }

        let clock = Instant::now();
        // A point that left the grid, named by its id.
        let outside = |ids: &[u32], o: locate::Outside| StepError::OutsideGrid { particle: ids[o.particle] as usize, x: o.x, dim: D };
        locate::locate(mesh, particles, &mut self.located).map_err(|o| outside(&particles.id, o))?;
        if self.located.scattered() && model.surface_loads.is_empty() && model.pressures.is_empty() {
            // Store the points in element order (the loads on a body's boundary hold points by
            // index: with them the points keep their order).
            let order = std::mem::take(&mut self.located.order);
            particles.permute(&order);
            locate::locate(mesh, particles, &mut self.located).map_err(|o| outside(&particles.id, o))?;
        }
        times.locate = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        model.constraints_at(t, &mut self.constraints);
        let cons = &self.constraints;
        // Loads are those of the end of the step.
        let gravity = model.gravity_at(t + dt);
        let nodal_forces = if model.tractions.is_empty() {
            &model.nodal_forces
        } else {
            model.nodal_forces_at(t + dt, &mut self.loads);
            &self.loads
        };
        model.point_forces_at(t + dt, particles.len(), &mut self.point_loads);
        pressure::prepare(model, particles, t + dt, &mut self.pressure_points);
        p2g::p2g(mesh, particles, &self.located, gravity, cons, nodal_forces, &self.point_loads, &mut self.nodal);
        times.p2g = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let ndn = if mixed { D + 1 } else { D };
        let dofs = DofMap::new(ndn, &self.nodal.active, &cons.fixed);
        let ghost_on = self.settings.ghost_penalty > 0.0;
        let reuse = self
            .system
            .as_ref()
            .is_some_and(|s| s.active == self.located.active && s.dofs == dofs && (!ghost_on || s.ghost_nodes == self.nodal.active));
        if !reuse {
            self.system = Some(System::new(mesh, self.located.active.clone(), dofs, ghost_on.then_some(&self.nodal.active[..])));
        }
        let system = self.system.as_ref().unwrap();
        times.equations = clock.elapsed().as_secs_f64();

        self.plane_contacts.clear();
        for (p, surface) in model.slip.iter().enumerate() {
            for (&n, normal) in surface.nodes.iter().zip(&surface.normals) {
                if self.nodal.active[n as usize] && (0..D).any(|c| system.dofs.get(n, c) != crate::linalg::NONE) {
                    self.plane_contacts.push((n, *normal, p as u16));
                }
            }
        }
        // Each contact node starts the step without motion along its surfaces' normals, as a
        // side's slip node does (else Newmark would reflect the projected normal velocity every
        // step, and the penalty would meet the predictor's normal motion): on several surfaces
        // (where two planes meet) along all of them, their normals made orthonormal first. Before
        // the predictor, which is formed from the projected motion.
        let mut by_node: Vec<usize> = (0..self.plane_contacts.len()).collect();
        by_node.sort_by_key(|&i| self.plane_contacts[i].0);
        for group in by_node.chunk_by(|&i, &j| self.plane_contacts[i].0 == self.plane_contacts[j].0) {
            let n = self.plane_contacts[group[0]].0 as usize;
            let normals: Vec<[f64; D]> = group.iter().map(|&i| self.plane_contacts[i].1).collect();
            let basis = slip::orthonormal(&normals);
            for b in &basis {
                slip::tangential(b, &mut self.nodal.v[n]);
                slip::tangential(b, &mut self.nodal.a[n]);
            }
        }

        let integ = Integrator::new(self.settings.scheme, dt);
        let nn = mesh.n_nodes();
        self.du.clear();
        self.du.resize(nn, [0.0; D]);
        for &(node, c) in &system.eq {
            let (node, c) = (node as usize, c as usize);
            if c < D {
                self.du[node][c] = integ.predictor(self.nodal.v[node][c], self.nodal.a[node][c]);
            }
        }
        if !model.rigid.is_empty() {
            // Prescribed motion (the grid's sides prescribe none).
            for i in 0..nn {
                for c in 0..D {
                    if cons.fixed[i][c] {
                        self.du[i][c] = cons.velocity[i][c] * dt;
                    }
                }
            }
        }
        // Mixed: start the nodal pressures from the last step's solution where the node was
        // active then (the grid does not move), else from the projection of the points' values.
        // Only the Newton starting point changes, not the converged solution.
        let warm = self.pi.len() == nn && self.pi_active.len() == nn;
        self.pi.resize(nn, 0.0);
        for i in 0..nn {
            if !self.nodal.active[i] {
                self.pi[i] = 0.0;
            } else if !(warm && self.pi_active[i]) {
                self.pi[i] = self.nodal.pi[i];
            }
        }

        // Frictional sides: their active nodes whose normal component is held, with the
        // equations of the tangential components.
        self.friction.clear();
        self.friction_mask.clear();
        if !model.friction.is_empty() {
            self.friction_mask.resize(nn, false);
            for f in &model.friction {
                let (n, k) = (f.node as usize, f.axis as usize);
                if !self.nodal.active[n] || !cons.fixed[n][k] {
                    continue;
                }
                let mut eqs = [crate::linalg::NONE; 2];
                for (j, c) in (0..D).filter(|&c| c != k).enumerate() {
                    eqs[j] = system.dofs.get(f.node, c);
                }
                if eqs.iter().all(|&g| g == crate::linalg::NONE) {
                    continue;
                }
                self.friction.push((*f, eqs));
                self.friction_mask[n] = true;
            }
        }
        if let Some(walls) = &model.side_walls {
            walls.normal_forces(mesh, particles, &self.located, &mut self.wall_normal);
        }
        self.bands.build(&model.slip, &self.plane_contacts, mesh, particles, &self.located);
        let follower = !self.pressure_points.is_empty();
        let symmetric = !mixed && !follower && model.materials.iter().all(|m| m.law.symmetric_tangent());
        let input = NewtonInput {
            asm: AssemblyInput {
                mesh,
                particles,
                materials: &model.materials,
                located: &self.located,
                pattern: &system.pattern,
                scatter: &system.scatter,
                mixed,
                stabilization: self.settings.stabilization,
                ppp: self.settings.ppp,
                dt: integ.dt,
                apex_shear: 0.0,
            },
            pattern: &system.pattern,
            eq: &system.eq,
            nodal: &self.nodal,
            integ: &integ,
            settings: &self.settings,
            symmetric,
            pressure_scale: model.max_bulk_modulus() / mesh.characteristic_size(),
            previous_internal: self.previous_internal,
            error_tolerance: self.error_tolerance.filter(|_| self.newton_share > 0.0),
            newton_share: self.newton_share,
            pressure_length: mesh.characteristic_size() / model.max_bulk_modulus(),
            potential: !mixed && !follower,
            friction: &self.friction,
            friction_mask: &self.friction_mask,
            ghost: (!system.ghost.is_empty()).then(|| {
                let g = model.materials.iter().map(|m| m.law.shear_modulus()).fold(0.0, f64::max);
                (&system.ghost, self.settings.ghost_penalty * g, &system.dofs)
            }),
            walls: model.side_walls.map(|w| (&self.wall_normal[..], w.mu, &system.dofs)),
            pressures: follower.then_some((&self.pressure_points[..], &system.dofs)),
            slip: (!self.plane_contacts.is_empty()).then_some(newton::SlipInput {
                contacts: &self.plane_contacts,
                surfaces: &model.slip,
                bands: &self.bands,
                dofs: &system.dofs,
            }),
        };
        let report = newton::solve(&input, self.solver.as_mut(), &mut self.buffers, &mut self.work, &mut self.du, &mut self.pi);
        let report = match report {
            Ok(r) => r,
            Err(e) => {
                self.pi_active.clear();
                return Err(e);
            }
        };
        // A pass over the points: only where the error is controlled (NaN otherwise).
        let (local_error, increment) = match self.error_tolerance {
            Some(_) => local_error(mesh, &self.located, particles, &system.eq, &self.nodal, &self.du, &integ, &mut self.a_new),
            None => (f64::NAN, f64::NAN),
        };
        if let Some((rel, abs)) = self.error_tolerance {
            let limit = rel * increment + abs;
            if local_error > limit {
                self.pi_active.clear();
                return Err(StepError::Inaccurate { error: local_error, increment, limit, iterations: report.iterations });
            }
        }
        self.pi_active.clear();
        self.pi_active.extend_from_slice(&self.nodal.active);
        self.previous_internal = report.internal_force;
        times.assemble = report.assemble_s;
        times.solve = report.solve_s;

        if !model.slip.is_empty() {
            // The force of the material on each slip surface, Σ k (n·Δu) n over its nodes: the
            // residual's gain, minus the wall's force on the material ([`crate::model::slip`]).
            self.plane_forces.clear();
            self.plane_forces.resize(model.slip.len(), [0.0; D]);
            for (&(n, normal, p), &k) in self.plane_contacts.iter().zip(self.work.plane_penalties()) {
                let (r, _) = slip::response(&normal, k, &self.du[n as usize]);
                for c in 0..D {
                    self.plane_forces[p as usize][c] += r[c];
                }
            }
            for forces in [self.work.plane_friction(), self.work.plane_point_forces()] {
                for (p, f) in forces.chunks(D).enumerate() {
                    for c in 0..D {
                        self.plane_forces[p][c] += f[c];
                    }
                }
            }
        }
        if !model.rigid.is_empty() {
            self.body_forces =
                body_forces(&input.asm, model, cons, &self.nodal, &self.du, &self.pi, &self.pressure_points, &mut self.nodal_internal);
            // A body driven into the material loads it through its prescribed nodes alone: the
            // free equations' internal forces then balance to ~0 and would be no force scale
            // for the next step. The forces on the body's nodes count as well.
            let prescribed: f64 = (0..nn)
                .filter(|&i| cons.body[i] != crate::linalg::NONE)
                .flat_map(|i| (0..D).filter(move |&c| cons.fixed[i][c]).map(move |c| (i, c)))
                .map(|(i, c)| self.nodal_internal[i][c].powi(2))
                .sum();
            self.previous_internal = self.previous_internal.hypot(prescribed.sqrt());
        }

        let clock = Instant::now();
        self.a_new.clear();
        self.a_new.resize(nn, [0.0; D]);
        self.v_new.clear();
        self.v_new.resize(nn, [0.0; D]);
        for &(node, c) in &system.eq {
            let (node, c) = (node as usize, c as usize);
            if c < D {
                let (v, a) = (self.nodal.v[node][c], self.nodal.a[node][c]);
                self.a_new[node][c] = integ.acceleration(self.du[node][c], v, a);
                self.v_new[node][c] = integ.velocity(v, a, self.a_new[node][c]);
            }
        }
        if !model.rigid.is_empty() {
            // Nodes moving with a rigid body: its velocity, no acceleration.
            for i in 0..nn {
                for c in 0..D {
                    if cons.fixed[i][c] {
                        self.v_new[i][c] = cons.velocity[i][c];
                    }
                }
            }
        }
        let smoothing = self.settings.volume_smoothing.then(|| {
            volume_smoothing::ratios(
                model,
                particles,
                &self.located,
                self.buffers.trial(),
                integ.dynamic.then_some(dt),
                &mut self.volume_ratio,
            );
            volume_smoothing::Smoothing { ratio: &self.volume_ratio, mixed: self.settings.formulation == Formulation::Mixed }
        });
        let (travel, plastic) = g2p::g2p(
            model,
            particles,
            &self.located,
            &self.du,
            self.buffers.trial(),
            &self.a_new,
            &self.v_new,
            (self.settings.wall_momentum == WallMomentum::Removed).then_some(&self.nodal.constrained_jump[..]),
            self.settings.transfer,
            self.settings.pic_fraction,
            &integ,
            smoothing,
        );
        if self.settings.transfer == Transfer::Apic {
            if integ.dynamic {
                transfer::update_affine(mesh, &self.located, &self.du, &self.v_new, &mut particles.affine);
            } else {
                particles.affine.fill(Default::default());
            }
        }
        times.g2p = clock.elapsed().as_secs_f64();

        Ok(StepReport {
            dt,
            local_error,
            increment,
            travel,
            plastic,
            newton: report,
            unknowns: system.pattern.n,
            active_nodes: self.nodal.active.iter().filter(|&&a| a).count(),
            times,
        })
    }
}
