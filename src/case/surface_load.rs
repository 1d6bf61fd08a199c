//! `[[loads.surface]]`: a uniform traction or pressure on a body's boundary, carried by the
//! body's own points nearest it.
//!
//! The boundary — a box's faces, a polygon's edges (holes included), a mesh body's free element
//! faces or a named group of them ([`crate::particles::boundary`]) — is cut into pieces of at
//! most a quarter cell, and the part chosen (a box's `side`, a mesh body's `group`, the pieces
//! whose centres lie in a `min`/`max` window, or all of it) hands each piece's reference area vector N dA to the body's point nearest the
//! piece's centre. A point's share A_p is the sum of its pieces', so Σ_p A_p is the chosen
//! boundary's exact Σ N dA, and the load moves with the material (a soil surface below the
//! grid's top, a tunnel's lining, a block's side):
//!
//! - `traction = t` (force per unit reference area) is a dead load, f_p = λ(t) t |A_p|;
//! - `pressure = p` follows the boundary as it deforms, f_p = −λ(t) p cof(F_p) A_p
//!   ([`crate::model::PressureLoad`]).
//!
//! The points nearest a boundary sit inside it (a quarter of a cell for 2 × 2 points per cell),
//! which is where the load acts.

use super::CaseError;
use super::build::Checker;
use super::schema::SurfaceLoadSpec;
use crate::math::dim::{Vector, distance, side_names};
use crate::model::{Model, PressureLoad, SurfaceLoad};
use crate::particles::Particles;
use crate::particles::boundary::{Facet, facets, group_facets};
use crate::particles::generate::BodyShape;
use std::collections::{BTreeMap, HashMap};

/// Pieces of the boundary per cell width.
const PIECES_PER_CELL: f64 = 4.0;

/// The farthest (in cells) a boundary piece may be from the body's nearest point.
const REACH: f64 = 3.0;

pub(super) fn apply<const D: usize>(
    c: &Checker,
    specs: &[SurfaceLoadSpec],
    shapes: &[BodyShape<D>],
    names: &[String],
    h: f64,
    particles: &Particles<D>,
    model: &mut Model<D>,
) -> Result<(), CaseError> {
    for (i, s) in specs.iter().enumerate() {
        let key = |k: &str| format!("loads.surface[{i}].{k}");
        let b = names
            .iter()
            .position(|n| *n == s.body)
            .ok_or_else(|| c.err(key("body"), &s.body, format!("no such body (defined: {})", names.join(", "))))?;
        s.factor.check().map_err(|m| c.err(key("factor"), &s.factor, m))?;
        let all = match (&s.group, &shapes[b]) {
            (None, shape) => facets(shape, h / PIECES_PER_CELL).map_err(|m| c.err(key("body"), &s.body, m))?,
            (Some(g), BodyShape::Mesh(m)) => group_facets(m, g, h / PIECES_PER_CELL).map_err(|m| c.err(key("group"), g, m))?,
            (Some(g), _) => return Err(c.err(key("group"), g, "names a mesh body's group of faces; this body is not a mesh")),
        };
        let chosen = choose(c, s, &key, &shapes[b], all)?;
        let areas = carry(c, &key, &s.body, b, &chosen, h, particles)?;
        match (&s.traction, s.pressure) {
            (Some(t), None) => {
                c.require(
                    t.len() == D && t.iter().all(|v| v.is_finite()),
                    &key("traction"),
                    t,
                    &format!("needs {D} finite components (Pa)"),
                )?;
                let forces = areas
                    .into_iter()
                    .map(|(p, a)| {
                        let size = a.iter().map(|v| v * v).sum::<f64>().sqrt();
                        (p, std::array::from_fn(|k| t[k] * size))
                    })
                    .collect();
                model.surface_loads.push(SurfaceLoad { forces, factor: s.factor.clone() });
            }
            (None, Some(p)) => {
                c.require(p.is_finite(), &key("pressure"), p, "must be a finite number (Pa)")?;
                model.pressures.push(PressureLoad { areas, pressure: p, factor: s.factor.clone() });
            }
            (Some(t), Some(_)) => return Err(c.err(key("traction"), t, "give either traction or pressure, not both")),
            (None, None) => return Err(c.err(key("traction"), "missing", "give traction (Pa, one per axis) or pressure (Pa)")),
        }
    }
    Ok(())
}

/// The pieces of the boundary a load names: a box's face, a window, or all.
fn choose<const D: usize>(
    c: &Checker,
    s: &SurfaceLoadSpec,
    key: &dyn Fn(&str) -> String,
    shape: &BodyShape<D>,
    all: Vec<Facet<D>>,
) -> Result<Vec<Facet<D>>, CaseError> {
    let mut chosen = all;
    if let Some(side) = &s.side {
        let BodyShape::Box { min, max } = shape else {
            return Err(c.err(key("side"), side, "names a box body's face; choose part of another body's boundary with min and max"));
        };
        let sides = side_names(D);
        let (axis, high) = sides
            .iter()
            .enumerate()
            .find_map(|(k, &(lo, hi))| (side == lo).then_some((k, false)).or((side == hi).then_some((k, true))))
            .ok_or_else(|| {
                c.err(key("side"), side, format!("must be one of {:?}", sides.iter().flat_map(|&(a, b)| [a, b]).collect::<Vec<_>>()))
            })?;
        let face = if high { max[axis] } else { min[axis] };
        let sign = if high { 1.0 } else { -1.0 };
        chosen.retain(|f| f.centre[axis] == face && f.area[axis] * sign > 0.0);
    }
    if s.min.is_some() || s.max.is_some() {
        let corner = |v: &Option<Vec<f64>>, k: &str, default: f64| -> Result<Vector<D>, CaseError> {
            match v {
                None => Ok([default; D]),
                Some(v) => {
                    c.require(v.len() == D && v.iter().all(|x| !x.is_nan()), &key(k), v, &format!("needs {D} components (m)"))?;
                    Ok(std::array::from_fn(|j| v[j]))
                }
            }
        };
        let lo = corner(&s.min, "min", f64::NEG_INFINITY)?;
        let hi = corner(&s.max, "max", f64::INFINITY)?;
        chosen.retain(|f| (0..D).all(|k| f.centre[k] >= lo[k] && f.centre[k] <= hi[k]));
    }
    if chosen.is_empty() {
        let (k, v) = match (&s.side, &s.min, &s.max) {
            (Some(side), _, _) => ("side", format!("{side:?}")),
            (_, Some(m), _) => ("min", format!("{m:?}")),
            (_, _, Some(m)) => ("max", format!("{m:?}")),
            _ => ("group", format!("{:?}", s.group)),
        };
        return Err(c.err(key(k), v, "chooses no part of the body's boundary"));
    }
    Ok(chosen)
}

/// Each piece's area vector handed to the body's point nearest its centre; the points' sums, by
/// point id.
fn carry<const D: usize>(
    c: &Checker,
    key: &dyn Fn(&str) -> String,
    name: &str,
    body: usize,
    pieces: &[Facet<D>],
    h: f64,
    particles: &Particles<D>,
) -> Result<Vec<(u32, [f64; D])>, CaseError> {
    // The body's points in bins of one cell.
    let bin = |x: &Vector<D>| -> [i64; D] { std::array::from_fn(|k| (x[k] / h).floor() as i64) };
    let mut bins: HashMap<[i64; D], Vec<u32>> = HashMap::new();
    for p in (0..particles.len()).filter(|&p| particles.body[p] as usize == body) {
        bins.entry(bin(&particles.x[p])).or_default().push(p as u32);
    }
    let reach = REACH.ceil() as i64;
    let mut areas: BTreeMap<u32, [f64; D]> = BTreeMap::new();
    for f in pieces {
        let home = bin(&f.centre);
        let mut best: Option<(f64, u32)> = None;
        let count = (2 * reach + 1).pow(D as u32);
        for idx in 0..count {
            let mut rest = idx;
            let cell: [i64; D] = std::array::from_fn(|k| {
                let o = rest % (2 * reach + 1);
                rest /= 2 * reach + 1;
                home[k] + o - reach
            });
            for &p in bins.get(&cell).map_or(&[][..], |v| &v[..]) {
                let d = distance(&particles.x[p as usize], &f.centre);
                // Ties go to the lower point id, whatever the bins' order.
                if best.is_none_or(|(bd, bp)| d < bd || (d == bd && p < bp)) {
                    best = Some((d, p));
                }
            }
        }
        match best {
            Some((d, p)) if d <= REACH * h => {
                let a = areas.entry(p).or_insert([0.0; D]);
                for k in 0..D {
                    a[k] += f.area[k];
                }
            }
            _ => {
                let at: Vec<f64> = f.centre.to_vec();
                return Err(c.err(
                    key("body"),
                    name,
                    format!("has no point within {REACH} cells of its boundary at {at:?}: is the body inside the grid and seeded?"),
                ));
            }
        }
    }
    Ok(areas.into_iter().collect())
}
