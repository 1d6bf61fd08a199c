//! Is the quick column's deposit at rest (issue #11: every point slower than 1 mm/s, pressure
//! within a few times the lithostatic value)? The study of docs/column-study.md §9.

use std::path::Path;
use talus::case::{Case, build};
use talus::simulation::Simulation;

#[test]
#[ignore = "study, about 10 minutes: the deposit-at-rest table of docs/column-study.md"]
fn deposit_rest_study() {
    // cargo test --release --test deposit_rest -- --ignored --nocapture
    let variants: &[&[&str]] = &[
        &["solver.wall_momentum=\"kept\""],
        &["solver.wall_momentum=\"removed\""],
        &["solver.transfer=\"apic\""],
        &["solver.wall_momentum=\"removed\"", "solver.time_scheme=\"bossak\""],
        &["solver.transfer=\"apic\"", "solver.time_scheme=\"bossak\""],
        &["solver.formulation=\"mixed\""],
        &["solver.formulation=\"mixed\"", "solver.transfer=\"apic\"", "solver.time_scheme=\"bossak\""],
        &["solver.volume_smoothing=true"],
        &["solver.formulation=\"mixed\"", "solver.volume_smoothing=true"],
    ];
    for &variant in variants {
        let overrides: Vec<String> = variant.iter().map(|s| s.to_string()).collect();
        let variant = variant.join(", ");
        let case = Case::load(Path::new("cases/column_collapse_quick.toml"), &overrides).unwrap();
        let b = build::<2>(&case).unwrap();
        let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
        // APIC's crest creeps on after 1.0 s, beyond the quick case's end time (0.7 s), and so
        // do the smoothed deposits (docs/column-study.md §14): these variants are followed to 2.0 s.
        let late = variant.contains("apic") || variant.contains("volume_smoothing");
        let intervals: &[(f64, f64)] = if late { &[(0.5, 0.7), (0.7, 1.0), (1.0, 1.5), (1.5, 2.0)] } else { &[(0.5, 0.7), (0.7, 1.0)] };
        for &(t0, t1) in intervals {
            sim.advance_to(t0, &mut ()).unwrap();
            // Positions by point id (the steps may store the points in another order).
            let before: Vec<[f64; 2]> = sim.particles.index_by_id().iter().map(|&p| sim.particles.x[p as usize]).collect();
            sim.advance_to(t1, &mut ()).unwrap();
            let p = &sim.particles;
            // A point's motion: its mean speed over the interval (positions follow the grid);
            // its carried velocity: the FLIP state v_p, which may hold sub-grid parts.
            let motion: Vec<f64> =
                p.x.iter()
                    .zip(&p.id)
                    .map(|(a, &id)| ((a[0] - before[id as usize][0]).powi(2) + (a[1] - before[id as usize][1]).powi(2)).sqrt() / (t1 - t0))
                    .collect();
            let carried: Vec<f64> = p.v.iter().map(|v| v[0].hypot(v[1])).collect();
            let count = |v: &[f64], lim: f64| v.iter().filter(|&&s| s > lim).count();
            let fastest = (0..p.len()).max_by(|&a, &b| motion[a].total_cmp(&motion[b])).unwrap();
            let height = p.x.iter().map(|x| x[1]).fold(0.0, f64::max);
            // The surface above each point: the highest point within one cell (0.01 m) in x. Points
            // where it is below two cells are the thin sheet beyond the main deposit.
            let surface: Vec<f64> = (0..p.len())
                .map(|i| (0..p.len()).filter(|&j| (p.x[j][0] - p.x[i][0]).abs() < 0.01).map(|j| p.x[j][1]).fold(p.x[i][1], f64::max))
                .collect();
            let in_deposit = |i: usize| surface[i] >= 0.02;
            let deposit_moving = (0..p.len()).filter(|&i| in_deposit(i) && motion[i] > 1e-3).count();
            let deposit_fastest = (0..p.len()).filter(|&i| in_deposit(i)).map(|i| motion[i]).fold(0.0, f64::max);
            let sheet = (0..p.len()).filter(|&i| !in_deposit(i)).count();
            let mean_pressure = |i: usize| -(p.stress[i][(0, 0)] + p.stress[i][(1, 1)] + p.stress[i][(2, 2)]) / 3.0;
            let pressure = (0..p.len()).map(mean_pressure).fold(0.0, f64::max);
            // Pressure against the lithostatic value under the point's own column: ρ g (surface − y),
            // the surface the highest point within one cell in x (the deposit is shallow).
            let lithostatic = |i: usize| 2200.0 * 9.81 * (surface[i] - p.x[i][1] + 0.005);
            let ratio: Vec<f64> = (0..p.len()).map(|i| mean_pressure(i) / lithostatic(i)).collect();
            let worst = (0..p.len()).max_by(|&a, &b| ratio[a].total_cmp(&ratio[b])).unwrap();
            let local = format!("{:.1} at ({:.3}, {:.3})", ratio[worst], p.x[worst][0], p.x[worst][1]);
            eprintln!(
                "{variant}, {t0}–{t1} s: moving > 1 mm/s {} (fastest {:.1e} m/s at ({:.3}, {:.3})); carried v > 1 mm/s {}, > 0.1 m/s {}; peak p = {:.1} ρ g H, largest p / local lithostatic {local}; in the main deposit moving > 1 mm/s {deposit_moving} (fastest {deposit_fastest:.1e} m/s), {sheet} points in the sheet",
                count(&motion, 1e-3),
                motion[fastest],
                p.x[fastest][0],
                p.x[fastest][1],
                count(&carried, 1e-3),
                count(&carried, 0.1),
                pressure / (2200.0 * 9.81 * height)
            );
        }
    }
}
