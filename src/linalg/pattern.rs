//! Compressed-sparse-column pattern of the global tangent and the element scatter maps.
//!
//! Every active element contributes a dense block over its free equations. The pattern is the
//! union of those blocks; [`Scatter`] records, for each element-local entry, where it lands in
//! the CSC value array (and each local residual entry, its equation), so that assembly is a
//! gather-free loop of additions with no search and no allocation.

use super::{DofMap, NONE};
use std::sync::atomic::{AtomicU64, Ordering};

static GENERATION: AtomicU64 = AtomicU64::new(1);

/// CSC pattern of a square matrix; `generation` identifies it for symbolic-factorisation reuse.
#[derive(Clone, Debug)]
pub struct Pattern {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
    /// Position of the diagonal entry of each column.
    pub diag: Vec<usize>,
    pub generation: u64,
}

/// Element-local → global maps for the active elements, in the order of `elements`.
#[derive(Clone, Debug)]
pub struct Scatter {
    /// Local equations per element (nodes × components).
    pub ndof_e: usize,
    /// Global equation of each local entry, or NONE: `rdof[e * ndof_e + a]`.
    pub rdof: Vec<u32>,
    /// CSC value position of each local entry (row a, column b), or NONE:
    /// `kpos[(e * ndof_e + a) * ndof_e + b]`.
    pub kpos: Vec<u32>,
}

impl Pattern {
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Build the pattern and scatter maps for `elements` (each a list of node ids).
    pub fn build<'a>(elements: impl Iterator<Item = &'a [u32]> + Clone, nn: usize, dofs: &DofMap) -> (Pattern, Scatter) {
        let ndn = dofs.ndn;
        let ndof_e = nn * ndn;
        let mut rdof = Vec::new();
        for nodes in elements.clone() {
            for &node in nodes {
                for c in 0..ndn {
                    rdof.push(dofs.get(node, c));
                }
            }
        }
        let n_elem = rdof.len() / ndof_e;
        // (column, row) pairs of every element block, sorted and deduplicated.
        let mut pairs: Vec<u64> = Vec::with_capacity(n_elem * ndof_e * ndof_e);
        for e in 0..n_elem {
            let loc = &rdof[e * ndof_e..(e + 1) * ndof_e];
            for &c in loc.iter().filter(|&&c| c != NONE) {
                for &r in loc.iter().filter(|&&r| r != NONE) {
                    pairs.push(((c as u64) << 32) | r as u64);
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let n = dofs.n_free;
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(pairs.len());
        for &p in &pairs {
            col_ptr[(p >> 32) as usize + 1] += 1;
            row_idx.push((p & 0xffff_ffff) as usize);
        }
        for j in 0..n {
            col_ptr[j + 1] += col_ptr[j];
        }
        let find = |col: usize, row: usize| -> usize {
            let s = &row_idx[col_ptr[col]..col_ptr[col + 1]];
            col_ptr[col] + s.binary_search(&row).expect("entry in pattern")
        };
        let diag = (0..n).map(|j| find(j, j)).collect();
        let mut kpos = vec![NONE; n_elem * ndof_e * ndof_e];
        for e in 0..n_elem {
            let loc = &rdof[e * ndof_e..(e + 1) * ndof_e];
            for (a, &r) in loc.iter().enumerate() {
                for (b, &c) in loc.iter().enumerate() {
                    if r != NONE && c != NONE {
                        kpos[(e * ndof_e + a) * ndof_e + b] = find(c as usize, r as usize) as u32;
                    }
                }
            }
        }
        let generation = GENERATION.fetch_add(1, Ordering::Relaxed);
        (Pattern { n, col_ptr, row_idx, diag, generation }, Scatter { ndof_e, rdof, kpos })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_share_an_edge() {
        // Nodes 0..4, triangles (0,1,2) and (1,3,2); node 0 fixed in x.
        let conn: [&[u32]; 2] = [&[0, 1, 2], &[1, 3, 2]];
        let dofs = DofMap::new(2, &[true; 4], &[[true, false], [false; 2], [false; 2], [false; 2]]);
        assert_eq!(dofs.n_free, 7);
        let (p, s) = Pattern::build(conn.iter().copied(), 3, &dofs);
        // Nodes 0 and 3 are not coupled; every other pair is: 7² − 2·(1·2) = 45 entries.
        assert_eq!(p.nnz(), 45);
        assert_eq!(s.kpos.iter().filter(|&&k| k != NONE).count(), 2 * 6 * 6 - 11);
        for j in 0..p.n {
            assert_eq!(p.row_idx[p.diag[j]], j);
        }
    }
}
