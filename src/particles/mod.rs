//! Material points: storage (struct of arrays) and generation inside bodies.
//!
//! Each point carries mass, reference volume V₀, position, displacement, velocity, acceleration
//! (D-vectors), deformation gradient F (3×3; plane strain in 2D), the constitutive history (bᵉ, ε_p), the Cauchy
//! stress, the Kirchhoff mean stress π (the mixed formulation's pressure variable), the branch of
//! its last stress update, and its material and body ids. The current volume is V = det F · V₀.
//! Under the affine transfer each point also carries the gradients of its velocity and
//! acceleration fields ([`Affine`]; see [`crate::step::transfer`]).

pub mod boundary;
pub mod generate;
pub mod geostatic;
pub mod mesh_body;

use crate::material::History;
use crate::math::tensor::Mat3;

#[derive(Clone, Debug, PartialEq)]
pub struct Particles<const D: usize> {
    pub x: Vec<[f64; D]>,
    pub u: Vec<[f64; D]>,
    pub v: Vec<[f64; D]>,
    pub a: Vec<[f64; D]>,
    pub mass: Vec<f64>,
    pub volume0: Vec<f64>,
    pub f: Vec<Mat3>,
    pub history: Vec<History>,
    /// Cauchy stress σ (Pa).
    pub stress: Vec<Mat3>,
    /// Kirchhoff mean stress π = J tr σ / 3 (Pa, tension positive).
    pub mean_stress: Vec<f64>,
    /// [`crate::material::Regime`] of the last stress update.
    pub regime: Vec<u8>,
    pub material: Vec<u16>,
    pub body: Vec<u16>,
    /// Each point's identity, its index when it was made: the points are stored in the order
    /// of the grid's elements ([`Self::permute`]), which changes as they move.
    pub id: Vec<u32>,
    /// The affine parts of the points' velocity and acceleration: one per point under the
    /// affine transfer, empty otherwise.
    pub affine: Vec<Affine<D>>,
}

/// A point's velocity and acceleration gradients C_v = ∂v/∂x, C_a = ∂a/∂x (row i, column j:
/// ∂v_i/∂x_j): near the point, v(x) = v_p + C_v (x − x_p).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine<const D: usize> {
    pub v: [[f64; D]; D],
    pub a: [[f64; D]; D],
}

impl<const D: usize> Default for Affine<D> {
    fn default() -> Self {
        Self { v: [[0.0; D]; D], a: [[0.0; D]; D] }
    }
}

impl<const D: usize> Default for Particles<D> {
    fn default() -> Self {
        Self {
            x: Vec::new(),
            u: Vec::new(),
            v: Vec::new(),
            a: Vec::new(),
            mass: Vec::new(),
            volume0: Vec::new(),
            f: Vec::new(),
            history: Vec::new(),
            stress: Vec::new(),
            mean_stress: Vec::new(),
            regime: Vec::new(),
            material: Vec::new(),
            body: Vec::new(),
            id: Vec::new(),
            affine: Vec::new(),
        }
    }
}

impl<const D: usize> Particles<D> {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Add an unstressed point at rest in its reference state.
    pub fn push(&mut self, x: [f64; D], volume0: f64, density: f64, velocity: [f64; D], material: u16, body: u16) {
        self.x.push(x);
        self.u.push([0.0; D]);
        self.v.push(velocity);
        self.a.push([0.0; D]);
        self.mass.push(density * volume0);
        self.volume0.push(volume0);
        self.f.push(Mat3::identity());
        self.history.push(History::virgin());
        self.stress.push(Mat3::zeros());
        self.mean_stress.push(0.0);
        self.regime.push(0);
        self.material.push(material);
        self.body.push(body);
        self.id.push(self.id.len() as u32);
    }

    /// Current volume V = det F V₀.
    #[inline]
    pub fn volume(&self, p: usize) -> f64 {
        self.f[p].determinant() * self.volume0[p]
    }

    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// The index of every point by its id (the inverse of [`Self::id`]).
    pub fn index_by_id(&self) -> Vec<u32> {
        let mut index = vec![0u32; self.len()];
        for (p, &i) in self.id.iter().enumerate() {
            index[i as usize] = p as u32;
        }
        index
    }

    /// Store the points in the order they were made (point k is the one with id k), as a
    /// comparison with their initial state needs.
    pub fn restore_made_order(&mut self) {
        let index = self.index_by_id();
        self.permute(&index);
    }

    /// Reorder the points: point k becomes the old point `order[k]` (a permutation).
    pub fn permute(&mut self, order: &[u32]) {
        fn take<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            if !v.is_empty() {
                *v = order.iter().map(|&p| v[p as usize]).collect();
            }
        }
        debug_assert_eq!(order.len(), self.len());
        let Self { x, u, v, a, mass, volume0, f, history, stress, mean_stress, regime, material, body, id, affine } = self;
        take(x, order);
        take(u, order);
        take(v, order);
        take(a, order);
        take(mass, order);
        take(volume0, order);
        take(f, order);
        take(history, order);
        take(stress, order);
        take(mean_stress, order);
        take(regime, order);
        take(material, order);
        take(body, order);
        take(id, order);
        take(affine, order);
    }
}

impl<const D: usize> Particles<D> {
    /// Add the points of a body.
    pub fn add_body(&mut self, seeds: &[generate::Seed<D>], density: f64, velocity: [f64; D], material: u16, body: u16) {
        for s in seeds {
            self.push(s.x, s.volume, density, velocity, material, body);
        }
    }
}

/// A body's initial velocity field, v(x) = v₀ + ω × (x − c) + L (x − c): uniform, rigid rotation
/// about c (in 2D ω is the out-of-plane component: ω × r = ω (−r_y, r_x)), and any linear field
/// (L the velocity gradient; a skew L is a rotation too).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialVelocity<const D: usize> {
    pub uniform: [f64; D],
    /// ω (rad/s); in 2D only the last component is used.
    pub angular: [f64; 3],
    pub gradient: [[f64; D]; D],
    pub centre: [f64; D],
}

impl<const D: usize> InitialVelocity<D> {
    pub fn at(&self, x: &[f64; D]) -> [f64; D] {
        let g = self.velocity_gradient();
        std::array::from_fn(|i| self.uniform[i] + (0..D).map(|j| g[i][j] * (x[j] - self.centre[j])).sum::<f64>())
    }

    /// ∂v/∂x, uniform: the spin's skew tensor [ω]ₓ (in 2D ω × r = ω (−r_y, r_x)) plus L.
    pub fn velocity_gradient(&self) -> [[f64; D]; D] {
        let w = self.angular;
        let spin = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
        std::array::from_fn(|i| std::array::from_fn(|j| spin[i][j] + self.gradient[i][j]))
    }
}
