//! Quadrature rules used to place material points: symmetric Dunavant rules on triangles and
//! tensor Gauss-Legendre rules on quadrilaterals.
//!
//! A body is meshed into cells and a material point is put at each quadrature point of each cell
//! with volume = weight × cell area, so the points integrate polynomials of the rule's degree
//! exactly over the body and the total volume (hence mass) is exact.
//!
//! Triangle rules (weights normalised to sum 1, points in barycentric coordinates):
//! 1 point (degree 1), 3 (2), 6 (4), 12 (6), 16 (8) — D. A. Dunavant, "High degree efficient
//! symmetrical Gaussian quadrature rules for the triangle", IJNME 21 (1985) 1129-1148.

/// One quadrature point: barycentric (triangle) or natural (quad, in [−1, 1]²) coordinates and
/// the weight normalised to the cell's area.
#[derive(Clone, Copy, Debug)]
pub struct QuadraturePoint {
    pub coords: [f64; 3],
    pub weight: f64,
}

/// Point counts with a triangle rule.
pub const TRIANGLE_COUNTS: [usize; 5] = [1, 3, 6, 12, 16];
/// Point counts with a quadrilateral (n × n) rule.
pub const QUAD_COUNTS: [usize; 5] = [1, 4, 9, 16, 25];

fn orbit3(a: f64, b: f64, w: f64, out: &mut Vec<QuadraturePoint>) {
    for c in [[a, b, b], [b, a, b], [b, b, a]] {
        out.push(QuadraturePoint { coords: c, weight: w });
    }
}

fn orbit6(a: f64, b: f64, c: f64, w: f64, out: &mut Vec<QuadraturePoint>) {
    for p in [[a, b, c], [a, c, b], [b, a, c], [b, c, a], [c, a, b], [c, b, a]] {
        out.push(QuadraturePoint { coords: p, weight: w });
    }
}

/// Dunavant rule with n points (n ∈ TRIANGLE_COUNTS).
pub fn triangle(n: usize) -> Option<Vec<QuadraturePoint>> {
    let mut q = Vec::with_capacity(n);
    let third = 1.0 / 3.0;
    match n {
        1 => q.push(QuadraturePoint { coords: [third; 3], weight: 1.0 }),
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
            q.push(QuadraturePoint { coords: [third; 3], weight: 0.144315607677787 });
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

/// n×n tensor Gauss rule (n² ∈ QUAD_COUNTS); coords[0..2] = (ξ, η), weights sum to 1.
pub fn quad(count: usize) -> Option<Vec<QuadraturePoint>> {
    let n = (count as f64).sqrt().round() as usize;
    if n * n != count {
        return None;
    }
    let (x, w) = gauss_legendre(n)?;
    let mut q = Vec::with_capacity(count);
    for j in 0..n {
        for i in 0..n {
            q.push(QuadraturePoint { coords: [x[i], x[j], 0.0], weight: w[i] * w[j] / 4.0 });
        }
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
            assert!(q.iter().all(|p| p.coords.iter().all(|&c| c > 0.0) && (p.coords.iter().sum::<f64>() - 1.0).abs() < 1e-14));
        }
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
