//! Quadrature rules used to place material points: symmetric rules on simplices and tensor
//! Gauss-Legendre rules on cubes.
//!
//! A body is meshed into cells and a material point is put at each quadrature point of each cell
//! with volume = weight × cell volume, so the points integrate polynomials of the rule's degree
//! exactly over the body and the total volume (hence mass) is exact. Weights are normalised to
//! sum 1; all are positive, so every point carries mass.
//!
//! Triangle rules (barycentric coordinates): 1 point (degree 1), 3 (2), 6 (4), 12 (6), 16 (8) —
//! D. A. Dunavant, "High degree efficient symmetrical Gaussian quadrature rules for the
//! triangle", IJNME 21 (1985) 1129-1148.
//!
//! Tetrahedron rules (barycentric): 1 point (centroid, degree 1), 4 points (degree 2, at
//! λ = (a, b, b, b), a = (5 + 3√5)/20, b = (5 − √5)/20 — the classical rule of Hammer, Marlowe
//! & Stroud 1956).
//!
//! Cube rules: n^D Gauss-Legendre points, n = 1…5 (2D) and 1…4 (3D), degree 2n − 1 per axis;
//! or, [`Placement::Uniform`], the n^D centres of the cell's equal sub-cells with equal weights
//! (the midpoint rule, degree 1): the placement the GIMP basis needs, whose point domains then
//! tile the body ([`crate::grid::gimp`]).

/// One quadrature point and its weight normalised to the cell's volume. Coordinates:
/// barycentric (λ₀, …, λ_D) on simplices, natural ξ ∈ [−1, 1]^D on cubes (first D entries).
#[derive(Clone, Copy, Debug)]
pub struct QuadraturePoint {
    pub coords: [f64; 4],
    pub weight: f64,
}

/// Where a cube cell's points go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// At the Gauss-Legendre points.
    Gauss,
    /// At the centres of n^D equal sub-cells.
    Uniform,
}

/// Point counts with a triangle rule.
pub const TRIANGLE_COUNTS: [usize; 5] = [1, 3, 6, 12, 16];
/// Point counts with a quadrilateral (n × n) rule.
pub const QUAD_COUNTS: [usize; 5] = [1, 4, 9, 16, 25];
/// Point counts with a tetrahedron rule.
pub const TETRAHEDRON_COUNTS: [usize; 2] = [1, 4];
/// Point counts with a hexahedron (n × n × n) rule.
pub const HEX_COUNTS: [usize; 4] = [1, 8, 27, 64];

fn orbit3(a: f64, b: f64, w: f64, out: &mut Vec<QuadraturePoint>) {
    for c in [[a, b, b], [b, a, b], [b, b, a]] {
        out.push(QuadraturePoint { coords: [c[0], c[1], c[2], 0.0], weight: w });
    }
}

fn orbit6(a: f64, b: f64, c: f64, w: f64, out: &mut Vec<QuadraturePoint>) {
    for p in [[a, b, c], [a, c, b], [b, a, c], [b, c, a], [c, a, b], [c, b, a]] {
        out.push(QuadraturePoint { coords: [p[0], p[1], p[2], 0.0], weight: w });
    }
}

/// Tetrahedron rule with n points (n ∈ TETRAHEDRON_COUNTS).
pub fn tetrahedron(n: usize) -> Option<Vec<QuadraturePoint>> {
    match n {
        1 => Some(vec![QuadraturePoint { coords: [0.25; 4], weight: 1.0 }]),
        4 => {
            let a = (5.0 + 3.0 * 5f64.sqrt()) / 20.0;
            let b = (5.0 - 5f64.sqrt()) / 20.0;
            Some((0..4).map(|k| QuadraturePoint { coords: std::array::from_fn(|i| if i == k { a } else { b }), weight: 0.25 }).collect())
        }
        _ => None,
    }
}

/// Dunavant rule with n points (n ∈ TRIANGLE_COUNTS).
pub fn triangle(n: usize) -> Option<Vec<QuadraturePoint>> {
    let mut q = Vec::with_capacity(n);
    let third = 1.0 / 3.0;
    match n {
        1 => q.push(QuadraturePoint { coords: [third, third, third, 0.0], weight: 1.0 }),
        3 => orbit3(2.0 / 3.0, 1.0 / 6.0, third, &mut q),
        6 => {
            orbit3(0.108103018168070, 0.445948490915965, 0.223381589678011, &mut q);
            orbit3(0.816847572980459, 0.091576213509771, 0.109951743655322, &mut q);
        }
        12 => {
            orbit3(0.501426509658179, 0.249286745170910, 0.116786275726379, &mut q);
            orbit3(0.873821971016996, 0.063089014491502, 0.050844906370207, &mut q);
            orbit6(0.053145049844817, 0.310352451033784, 0.636502499121399, 0.082851075618374, &mut q);
        }
        16 => {
            q.push(QuadraturePoint { coords: [third, third, third, 0.0], weight: 0.144315607677787 });
            orbit3(0.081414823414554, 0.459292588292723, 0.095091634267285, &mut q);
            orbit3(0.658861384496480, 0.170569307751760, 0.103217370534718, &mut q);
            orbit3(0.898905543365938, 0.050547228317031, 0.032458497623198, &mut q);
            orbit6(0.008394777409958, 0.263112829634638, 0.728492392955404, 0.027230314174435, &mut q);
        }
        _ => return None,
    }
    // The tabulated weights carry 15 digits; renormalise so the cell volume is exact.
    let sum: f64 = q.iter().map(|p| p.weight).sum();
    q.iter_mut().for_each(|p| p.weight /= sum);
    Some(q)
}

/// Gauss-Legendre points and weights on [−1, 1] (weights sum to 2).
pub fn gauss_legendre(n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    Some(match n {
        1 => (vec![0.0], vec![2.0]),
        2 => {
            let a = 1.0 / 3f64.sqrt();
            (vec![-a, a], vec![1.0, 1.0])
        }
        3 => {
            let a = 0.6f64.sqrt();
            (vec![-a, 0.0, a], vec![5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])
        }
        4 => {
            let (a, b) = (0.3399810435848563, 0.8611363115940526);
            let (wa, wb) = (0.6521451548625461, 0.3478548451374538);
            (vec![-b, -a, a, b], vec![wb, wa, wa, wb])
        }
        5 => {
            let (a, b) = (0.5384693101056831, 0.906179845938664);
            let (w0, wa, wb) = (0.5688888888888889, 0.4786286704993665, 0.2369268850561891);
            (vec![-b, -a, 0.0, a, b], vec![wb, wa, w0, wa, wb])
        }
        _ => return None,
    })
}

/// n^dim tensor Gauss rule (count = n^dim, n ≤ 5 in 2D, ≤ 4 in 3D); coords[..dim] = ξ (the first
/// axis fastest), weights sum to 1.
pub fn cube(dim: usize, count: usize) -> Option<Vec<QuadraturePoint>> {
    cube_placed(dim, count, Placement::Gauss)
}

/// n^dim points placed as `placement` says (same counts as [`cube`]).
pub fn cube_placed(dim: usize, count: usize, placement: Placement) -> Option<Vec<QuadraturePoint>> {
    let n = (1..=5).find(|n: &usize| n.pow(dim as u32) == count)?;
    if dim == 3 && n > 4 {
        return None;
    }
    let (x, w) = match placement {
        Placement::Gauss => gauss_legendre(n)?,
        Placement::Uniform => ((0..n).map(|i| -1.0 + (2 * i + 1) as f64 / n as f64).collect(), vec![2.0 / n as f64; n]),
    };
    let scale = (1usize << dim) as f64;
    let mut q = Vec::with_capacity(count);
    for idx in 0..count {
        let mut coords = [0.0; 4];
        let mut rest = idx;
        let mut weight = 1.0;
        for k in 0..dim {
            let i = rest % n;
            rest /= n;
            coords[k] = x[i];
            weight = if k == 0 { w[i] } else { weight * w[i] };
        }
        q.push(QuadraturePoint { coords, weight: weight / scale });
    }
    Some(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn factorial(n: usize) -> f64 {
        (1..=n).map(|k| k as f64).product()
    }

    #[test]
    fn triangle_rules_are_exact_to_their_degree() {
        // Mean over the triangle of λ₁^a λ₂^b = 2 a! b! / (a + b + 2)!.
        for (n, degree) in [(1, 1), (3, 2), (6, 4), (12, 6), (16, 8)] {
            let q = triangle(n).unwrap();
            assert_eq!(q.len(), n);
            for a in 0..=degree {
                for b in 0..=degree - a {
                    let num: f64 = q.iter().map(|p| p.weight * p.coords[1].powi(a as i32) * p.coords[2].powi(b as i32)).sum();
                    let exact = 2.0 * factorial(a) * factorial(b) / factorial(a + b + 2);
                    assert!((num - exact).abs() < 1e-13, "n={n} λ1^{a} λ2^{b}: {num} vs {exact}");
                }
            }
            assert!(q.iter().all(|p| p.coords[..3].iter().all(|&c| c > 0.0)
                && p.coords[3] == 0.0
                && (p.coords.iter().sum::<f64>() - 1.0).abs() < 1e-14));
        }
    }

    #[test]
    fn tetrahedron_rules_are_exact_to_their_degree() {
        // Mean over the tetrahedron of λ₁^a λ₂^b λ₃^c = 6 a! b! c! / (a + b + c + 3)!.
        for (n, degree) in [(1, 1), (4, 2)] {
            let q = tetrahedron(n).unwrap();
            for a in 0..=degree {
                for b in 0..=degree - a {
                    for c in 0..=degree - a - b {
                        let num: f64 = q
                            .iter()
                            .map(|p| p.weight * p.coords[1].powi(a as i32) * p.coords[2].powi(b as i32) * p.coords[3].powi(c as i32))
                            .sum();
                        let exact = 6.0 * factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 3);
                        assert!((num - exact).abs() < 1e-15, "n={n} λ^({a},{b},{c}): {num} vs {exact}");
                    }
                }
            }
            assert!(q.iter().all(|p| (p.coords.iter().sum::<f64>() - 1.0).abs() < 1e-15));
        }
    }

    #[test]
    fn cube_rules_are_tensor_gauss() {
        for (dim, count) in [(2, 1), (2, 4), (2, 9), (2, 16), (2, 25), (3, 1), (3, 8), (3, 27), (3, 64)] {
            let q = cube(dim, count).unwrap();
            assert_eq!(q.len(), count);
            assert!((q.iter().map(|p| p.weight).sum::<f64>() - 1.0).abs() < 1e-14);
            // Mean of ξ₁² ξ_dim² over [−1, 1]^dim is 1/9 (degree 2 per axis: every rule but n = 1).
            if count > 1 {
                let m: f64 = q.iter().map(|p| p.weight * p.coords[0].powi(2) * p.coords[dim - 1].powi(2)).sum();
                assert!((m - 1.0 / 9.0).abs() < 1e-14, "{dim}D {count}: {m}");
            }
        }
        assert!(cube(2, 8).is_none() && cube(3, 125).is_none() && cube(3, 4).is_none());
    }

    #[test]
    fn gauss_rules_are_exact_to_degree_2n_minus_1() {
        for n in 1..=5 {
            let (x, w) = gauss_legendre(n).unwrap();
            for k in 0..2 * n {
                let num: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
                let exact = if k % 2 == 1 { 0.0 } else { 2.0 / (k as f64 + 1.0) };
                assert!((num - exact).abs() < 1e-14, "n={n} x^{k}");
            }
        }
    }
}
