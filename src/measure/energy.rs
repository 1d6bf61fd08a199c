//! Energies of the material points (per unit thickness in 2D, J/m; in 3D, J):
//! kinetic Σ ½ m |v|², stored elastic Σ V₀ ψ(bᵉ), gravitational −Σ m g·x. In the mixed
//! formulation the volumetric part of ψ is taken in mixed form with the points' pressure (see
//! [`crate::material::ConstitutiveLaw::stored_energy`]).

use crate::material::ConstitutiveLaw;
use crate::model::Model;
use crate::particles::Particles;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    pub kinetic: f64,
    pub strain: f64,
    pub gravitational: f64,
}

impl Energies {
    pub fn total(&self) -> f64 {
        self.kinetic + self.strain + self.gravitational
    }
}

pub fn energies<const D: usize>(model: &Model<D>, p: &Particles<D>, mixed: bool) -> Energies {
    let mut e = Energies::default();
    let g = model.gravity;
    for i in 0..p.len() {
        e.kinetic += 0.5 * p.mass[i] * p.v[i].iter().map(|v| v.powi(2)).sum::<f64>();
        let pressure = mixed.then_some(p.mean_stress[i]);
        e.strain += p.volume0[i] * model.materials[p.material[i] as usize].law.stored_energy(&p.history[i].be, pressure);
        e.gravitational -= p.mass[i] * crate::math::dim::dot(&g, &p.x[i]);
    }
    e
}
