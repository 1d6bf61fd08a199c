//! The memory a case needs, estimated before anything is allocated, so that a case too large
//! for the machine is refused with a clear error instead of aborting half-way (a 4.9e7-cell
//! grid once asked for 4.7 GB and was killed).
//!
//! bytes ≈ points × P_D + nodes × N_D + elements × E_D: the points with their history; per node
//! the coordinates, fixity, nodal fields, equations and sparse-matrix columns; per element the
//! connectivity, location bins and scatter offsets. The constants are fitted to the peak heap of
//! the quick column (7,200 and 1,800 points, a grid three times taller), the cantilever, the 3D
//! quarter column on hexahedra and tetrahedra (counted by `tests/footprint.rs`, which holds the
//! estimate within a factor of two of those peaks) and the bench's fully active 3D grid of 10⁶
//! points (935 B per point), and rounded up by a fifth: 2D 470 B per point, 290 per node, 180
//! per element; 3D 1,000, 560, 100. Not covered: `solver.linear_solver = "iterative"`, whose
//! Krylov scratch (5,000 iterations allowed) took 77 MB on the 1,920-point cantilever where the
//! default `auto` took 2.4 MB.

/// Peak heap bytes per material point, mesh node and element.
const fn per_point(dim: usize) -> f64 {
    if dim == 2 { 470.0 } else { 1000.0 }
}
const fn per_node(dim: usize) -> f64 {
    if dim == 2 { 290.0 } else { 560.0 }
}
const fn per_element(dim: usize) -> f64 {
    if dim == 2 { 180.0 } else { 100.0 }
}

/// What faer's conjugate gradient sets aside on its first use in a thread: the dense kernels'
/// workspace, twice the L3 cache (75 MB on a Xeon with a 37.5 MB L3, 17 MB on an EPYC with
/// 8 MB), whatever the problem's size; only symmetric systems take that path. Where the cache
/// size cannot be read (Linux's sysfs), 80 MB.
fn cg_scratch() -> f64 {
    l3_cache().map_or(80e6, |b| 2.0 * b)
}

/// The largest level-3 cache of CPU 0 (bytes), from /sys/devices/system/cpu/cpu0/cache.
fn l3_cache() -> Option<f64> {
    let dir = std::fs::read_dir("/sys/devices/system/cpu/cpu0/cache").ok()?;
    let mut best: Option<f64> = None;
    for entry in dir.flatten() {
        let read = |name: &str| std::fs::read_to_string(entry.path().join(name)).ok();
        if read("level").as_deref().map(str::trim) != Some("3") {
            continue;
        }
        let size = read("size")?;
        let size = size.trim();
        let (digits, unit) = size.split_at(size.find(|c: char| !c.is_ascii_digit()).unwrap_or(size.len()));
        let scale = match unit {
            "" => 1.0,
            "K" => 1024.0,
            "M" => 1024.0 * 1024.0,
            _ => return None,
        };
        let bytes = digits.parse::<f64>().ok()? * scale;
        best = Some(best.map_or(bytes, |b: f64| b.max(bytes)));
    }
    best
}

/// Estimated peak heap bytes of a run; `symmetric`: its systems are symmetric (irreducible, every
/// law with a symmetric tangent), so the Krylov path is CG.
pub fn bytes(dim: usize, nodes: f64, elements: f64, points: f64, symmetric: bool) -> f64 {
    points * per_point(dim) + nodes * per_node(dim) + elements * per_element(dim) + if symmetric { cg_scratch() } else { 0.0 }
}

/// Whether a model's systems are symmetric (see [`bytes`]).
pub fn symmetric<const D: usize>(model: &crate::model::Model<D>, settings: &crate::step::StepSettings) -> bool {
    use crate::material::ConstitutiveLaw;
    settings.formulation == crate::step::Formulation::Irreducible && model.materials.iter().all(|m| m.law.symmetric_tangent())
}

/// Memory this process may still take (bytes): Linux's MemAvailable; None where unknown.
pub fn available() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// "1.2 GB", "340 MB".
pub fn human(bytes: f64) -> String {
    if bytes >= 1e9 { format!("{:.1} GB", bytes / 1e9) } else { format!("{:.0} MB", (bytes / 1e6).max(1.0)) }
}
