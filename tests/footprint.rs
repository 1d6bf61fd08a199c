//! The memory estimate that `talus check` prints and `build` enforces, against the peak heap of
//! real runs (this test binary counts its allocations), and the refusal of a case too large.

use std::path::Path;
use talus::bench::{CountingAllocator, peak, reset_peak};
use talus::case::{Case, build};
use talus::simulation::Simulation;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// The heap count is global: the tests of this binary take turns.
static TURN: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn measured<const D: usize>(case: &Case, steps: usize) -> (f64, f64) {
    let before = reset_peak().expect("this binary counts its heap");
    let b = build::<D>(case).unwrap();
    let estimate = b.memory_estimate();
    let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
    let dt = b.control.dt;
    sim.advance_to(steps as f64 * dt, &mut ()).unwrap();
    ((peak() - before) as f64, estimate)
}

#[test]
fn the_estimate_is_within_a_factor_of_two_of_the_peak_heap() {
    // Three per-item constants against seven runs that vary points per element, grid size,
    // formulation, element kind and dimension: a factor of two is what a linear model of a
    // working set that also holds sparse-matrix fill can promise; an estimate of the order of
    // magnitude is what refusing an impossible case needs.
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let cases: [(&str, &[&str]); 7] = [
        ("cases/column_collapse_quick.toml", &[]),
        ("cases/column_collapse_quick.toml", &["bodies.0.points_per_cell=3"]),
        ("cases/column_collapse_quick.toml", &["solver.formulation=mixed"]),
        ("cases/column_collapse_quick.toml", &["grid.max=[0.45,0.6]", "bodies.0.max=[0.1,0.59]"]),
        ("cases/cantilever.toml", &[]),
        ("cases/column_collapse_3d_quick.toml", &[]),
        ("cases/column_collapse_3d_quick.toml", &["grid.element=\"tetrahedron\"", "bodies.0.points_per_cell=8"]),
    ];
    for (file, set) in cases {
        let o: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let case = Case::load(Path::new(file), &o).unwrap();
        let (heap, estimate) = if file.contains("3d") { measured::<3>(&case, 3) } else { measured::<2>(&case, 3) };
        let ratio = estimate / heap;
        println!("{file} {set:?}: peak heap {:.1} MB, estimate {:.1} MB ({ratio:.2}×)", heap / 1e6, estimate / 1e6);
        assert!((0.5..=2.0).contains(&ratio), "{file}: estimate {estimate:.3e} B against a peak of {heap:.3e} B");
    }
}

#[test]
fn a_case_too_large_for_the_machine_is_refused_before_it_allocates() {
    // 2e6 hexahedra (a small mesh) filled with 64 points each: 1.3e8 points, some 400 GB.
    let text = r#"
[grid]
min = [0.0, 0.0, 0.0]
max = [1.26, 1.26, 1.26]
cell_size = 0.01
element = "hexahedron"
[materials.sand]
model = "drucker_prager"
density = 2200.0
youngs_modulus = 200e3
poisson_ratio = 0.29
friction_coefficient = 0.633
[[bodies]]
shape = "rectangle"
material = "sand"
min = [0.0, 0.0, 0.0]
max = [1.26, 1.26, 1.26]
points_per_cell = 64
[solver]
dt = 1e-4
end_time = 0.01
"#;
    let case = Case::from_str(text, Path::new("huge.toml"), &[]).unwrap();
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let before = reset_peak().unwrap();
    let e = build::<3>(&case).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("huge.toml") && e.contains("points_per_cell") && e.contains("needs about") && e.contains("GB"), "{e}");
    // Refused after the mesh (≈ 0.3 GB) and before any point: far below what the points need.
    assert!(((peak() - before) as f64) < 1e9, "peak {} B", peak() - before);
}
