//! The spatial dimension D (2: plane strain, 3: solid) as a const generic, and the small D-vector
//! and D×D-matrix operations the core needs.
//!
//! **Why a const generic.** The core — mesh, material points, step phases, formulations — is
//! written once over `const D: usize` and the compiler makes a 2D and a 3D copy of every hot loop,
//! with every `0..D` bound known at compile time: no runtime dimension test and no boxed vectors.
//! Vectors are plain `[f64; D]` (Copy, stack-allocated, and what the case files and VTK already
//! speak). A `Dim` trait with associated types was the alternative; on stable Rust an associated
//! const cannot size an array, so it would need a type-level-number crate for every array the
//! core holds, for no gain in what can be expressed. Per-support arrays are sized by the largest
//! support of any dimension ([`crate::grid::MAX_NODES`] = 27, the 3D GIMP stencil) and loops run over
//! the actual node count.
//!
//! Tensors stay 3×3 in both dimensions ([`crate::math::tensor`]): in plane strain the in-plane block
//! holds the kinematics and the out-of-plane stretch is 1, which is also how the laws see it.
//!
//! The 2×2 formulas below are written out exactly as the 2D code had them, so that the generic
//! core reproduces the plane-strain results of the earlier 2D-only code bit for bit.

/// A point or vector in D dimensions.
pub type Vector<const D: usize> = [f64; D];

/// A D×D matrix, row-major (`m[row][col]`).
pub type Matrix<const D: usize> = [[f64; D]; D];

/// A D-vector as a 3-vector, unused components 0 (for messages and VTK output).
#[inline]
pub fn pad<const D: usize>(x: Vector<D>) -> [f64; 3] {
    std::array::from_fn(|k| if k < D { x[k] } else { 0.0 })
}

/// a · b.
#[inline]
pub fn dot<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> f64 {
    let mut s = a[0] * b[0];
    for k in 1..D {
        s += a[k] * b[k];
    }
    s
}

/// |a − b|.
#[inline]
pub fn distance<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        s += (a[k] - b[k]).powi(2);
    }
    s.sqrt()
}

/// Determinant of a D×D matrix (D = 2 or 3).
#[inline]
pub fn det<const D: usize>(m: &Matrix<D>) -> f64 {
    match D {
        1 => m[0][0],
        2 => m[0][0] * m[1][1] - m[0][1] * m[1][0],
        3 => {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        }
        _ => unreachable!("dimension {D}"),
    }
}

/// Determinant and inverse of a D×D matrix (the inverse is meaningless when det = 0).
#[inline]
pub fn inverse<const D: usize>(m: &Matrix<D>) -> (f64, Matrix<D>) {
    let d = det(m);
    let mut inv = [[0.0; D]; D];
    match D {
        1 => inv[0][0] = 1.0 / d,
        2 => {
            inv[0][0] = m[1][1] / d;
            inv[0][1] = -m[0][1] / d;
            inv[1][0] = -m[1][0] / d;
            inv[1][1] = m[0][0] / d;
        }
        3 => {
            // Adjugate over the determinant: inv[i][j] = cofactor(j, i) / det.
            for i in 0..3 {
                for j in 0..3 {
                    let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
                    let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
                    inv[i][j] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / d;
                }
            }
        }
        _ => unreachable!("dimension {D}"),
    }
    (d, inv)
}

/// The cofactor matrix cof m = det(m) m⁻ᵀ (D = 2 or 3), defined for any m: by Nanson's formula
/// it carries an area vector, n da = cof F · N dA.
#[inline]
pub fn cofactor<const D: usize>(m: &Matrix<D>) -> Matrix<D> {
    let mut c = [[0.0; D]; D];
    match D {
        2 => {
            c[0][0] = m[1][1];
            c[0][1] = -m[1][0];
            c[1][0] = -m[0][1];
            c[1][1] = m[0][0];
        }
        3 => {
            for i in 0..3 {
                for j in 0..3 {
                    let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
                    let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
                    c[i][j] = m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
                }
            }
        }
        _ => unreachable!("dimension {D}"),
    }
    c
}

/// The derivative of the cofactor matrix at m along h, D cof(m)[h]: cof is linear in 2D (the
/// derivative is cof h) and quadratic in 3D, where cof(m + h) = cof m + D cof(m)[h] + cof h.
#[inline]
pub fn cofactor_derivative<const D: usize>(m: &Matrix<D>, h: &Matrix<D>) -> Matrix<D> {
    let ch = cofactor(h);
    if D == 2 {
        return ch;
    }
    let mh: Matrix<D> = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] + h[i][j]));
    let (c1, c0) = (cofactor(&mh), cofactor(m));
    std::array::from_fn(|i| std::array::from_fn(|j| c1[i][j] - c0[i][j] - ch[i][j]))
}

/// Solve m x = r (Cramer's rule in 2D, the adjugate in 3D); returns det m with x.
#[inline]
pub fn solve<const D: usize>(m: &Matrix<D>, r: &Vector<D>) -> (f64, Vector<D>) {
    match D {
        2 => {
            let d = det(m);
            let mut x = [0.0; D];
            x[0] = (m[1][1] * r[0] - m[0][1] * r[1]) / d;
            x[1] = (-m[1][0] * r[0] + m[0][0] * r[1]) / d;
            (d, x)
        }
        _ => {
            let (d, inv) = inverse(m);
            let mut x = [0.0; D];
            for i in 0..D {
                x[i] = dot(&inv[i], r);
            }
            (d, x)
        }
    }
}

/// Names of the two sides of the box normal to each axis: in 2D x (left, right) and y (bottom,
/// top); in 3D x (left, right), y (front, back) and z (bottom, top). The last axis points up.
pub fn side_names(dim: usize) -> &'static [(&'static str, &'static str)] {
    match dim {
        2 => &[("left", "right"), ("bottom", "top")],
        _ => &[("left", "right"), ("front", "back"), ("bottom", "top")],
    }
}

/// Every side's name, low then high on each axis in turn (left, right, bottom, top in 2D).
pub fn all_side_names(dim: usize) -> Vec<&'static str> {
    side_names(dim).iter().flat_map(|&(lo, hi)| [lo, hi]).collect()
}

/// Axis names.
pub const AXES: [&str; 3] = ["x", "y", "z"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cofactor_is_det_times_the_inverse_transpose_and_its_derivative_matches_differences() {
        fn check<const D: usize>(m: Matrix<D>, h: Matrix<D>) {
            let (d, inv) = inverse(&m);
            let c = cofactor(&m);
            for i in 0..D {
                for j in 0..D {
                    assert!((c[i][j] - d * inv[j][i]).abs() < 1e-14, "cof[{i}][{j}]");
                }
            }
            // Central differences are exact for a quadratic up to rounding (ε ~ 1e-6: error 1e-10).
            let eps = 1e-6;
            let at = |s: f64| -> Matrix<D> { cofactor(&std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] + s * h[i][j]))) };
            let (p, q) = (at(eps), at(-eps));
            let dc = cofactor_derivative(&m, &h);
            for i in 0..D {
                for j in 0..D {
                    let fd = (p[i][j] - q[i][j]) / (2.0 * eps);
                    assert!((dc[i][j] - fd).abs() < 1e-8, "D cof[{i}][{j}] {} vs {fd}", dc[i][j]);
                }
            }
        }
        check::<2>([[1.3, 0.2], [-0.4, 0.9]], [[0.3, -1.1], [0.7, 0.2]]);
        check::<3>([[1.3, 0.2, -0.1], [-0.4, 0.9, 0.3], [0.2, 0.1, 1.1]], [[0.3, -1.1, 0.4], [0.7, 0.2, -0.5], [0.1, 0.6, 0.9]]);
    }

    #[test]
    fn inverse_and_solve_agree_in_2d_and_3d() {
        let m2 = [[1.3, 0.2], [-0.4, 0.9]];
        let (d2, i2) = inverse(&m2);
        assert!((d2 - (1.3 * 0.9 + 0.2 * 0.4)).abs() < 1e-15);
        let m3 = [[1.3, 0.2, 0.1], [-0.4, 0.9, 0.3], [0.05, -0.2, 1.1]];
        let (d3, i3) = inverse(&m3);
        let n = nalgebra::Matrix3::new(1.3, 0.2, 0.1, -0.4, 0.9, 0.3, 0.05, -0.2, 1.1);
        assert!((d3 - n.determinant()).abs() < 1e-14);
        let ni = n.try_inverse().unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert!((i3[i][j] - ni[(i, j)]).abs() < 1e-14);
            }
        }
        let r2 = [0.3, -1.0];
        let (_, x2) = solve(&m2, &r2);
        for i in 0..2 {
            assert!((dot(&i2[i], &r2) - x2[i]).abs() < 1e-14);
        }
        let r3 = [0.3, -1.0, 2.0];
        let (_, x3) = solve(&m3, &r3);
        for i in 0..3 {
            assert!((dot(&m3[i], &x3) - r3[i]).abs() < 1e-14);
        }
    }
}
