//! Helpers shared by the integration tests: small models built in code.
#![allow(dead_code)]

use talus::grid::{Diagonal, ElementKind, Mesh, StructuredGrid};
use talus::material::{Law, Material, NeoHookean};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::particles::generate::{BodyShape, seed_points};

pub fn grid(min: [f64; 2], max: [f64; 2], h: f64, kind: ElementKind, diagonal: Diagonal) -> Mesh {
    let nx = ((max[0] - min[0]) / h).round() as usize;
    let ny = ((max[1] - min[1]) / h).round() as usize;
    StructuredGrid { origin: min, cell: [(max[0] - min[0]) / nx as f64, (max[1] - min[1]) / ny as f64], nx, ny, kind, diagonal }.build()
}

pub fn neo_hookean(density: f64, youngs: f64, poisson: f64) -> Material {
    Material { name: "solid".into(), density, law: Law::NeoHookean(NeoHookean::from_youngs(youngs, poisson)) }
}

pub fn fill_rectangle(model: &Model, p: &mut Particles, min: [f64; 2], max: [f64; 2], h: f64, ppc: usize, velocity: [f64; 2]) {
    let (kind, diagonal) = (model.mesh.kind, model.mesh.structured.map(|g| g.diagonal).unwrap_or(Diagonal::Right));
    let seeds = seed_points(&BodyShape::Rectangle { min, max }, h, ppc, kind, diagonal).unwrap();
    p.add_body(&seeds, model.materials[0].density, velocity, 0, 0);
}

pub fn constrain(model: &mut Model, sides: &[(&str, SideCondition)]) {
    for (s, c) in sides {
        model.constrain(s, *c).unwrap();
    }
}

/// Convergence order from successive errors at halved mesh sizes.
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}
