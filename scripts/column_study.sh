#!/usr/bin/env bash
# The granular column collapse study (issue #5, docs/column-study.md): every run, figure and table.
#   scripts/column_study.sh            # all parts (about 3 hours on 2 cores)
#   scripts/column_study.sh seed mesh  # some parts: seed08 (seed runs to T = 0.8 only) mesh ratios beads beads-walls beads-k0 beads-edge mixed-apex dt
#                                      # locking seed perf figures quad16 smoothed
#   THREADS=1 scripts/column_study.sh ratios & THREADS=1 scripts/column_study.sh seed   # two at once
# Runs that already finished (summary.json says so) are not repeated. Output: out/study/,
# figures and tables: docs/study/.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
OUT=out/study
DOC=docs/study
mkdir -p "$OUT" "$DOC"
# A private copy of the binary: rebuilding during a long study does not change its runs (one
# per invocation, so that two can run at once).
T=$(mktemp "$OUT/talus.XXXXXX")
trap 'rm -f "$T"' EXIT
cp target/release/talus "$T" && chmod +x "$T"
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(seed08 mesh ratios beads beads-walls beads-k0 beads-edge mixed-apex dt locking seed perf figures)
want() { for p in "${parts[@]}"; do [ "$p" = "$1" ] && return 0; done; return 1; }

# run NAME CASE [--set ...]: run unless already finished; continue an interrupted run from its checkpoint
run() {
  local name=$1 case=$2; shift 2
  if [ -f "$OUT/$name/summary.json" ] && grep -q '"finished": true' "$OUT/$name/summary.json"; then
    echo "== $name: done"; return
  fi
  local resume=()
  [ -f "$OUT/$name/checkpoint.bin" ] && resume=(--resume) || resume=(--overwrite)
  echo "== $name ${resume[*]}"
  # A failed run is reported and the study goes on (its summary.json says why; rerunning resumes it).
  if ! $T run "$case" --out "$OUT/$name" --quiet ${THREADS:+--threads $THREADS} "${resume[@]}" "$@" | tail -n 8; then
    echo "== $name FAILED"
  fi
}

if want seed08; then
  # Seed resolution to T = 0.8 only (t = 0.066 s): the corner comparison of the seed's Fig. 2.
  for f in irreducible mixed; do
    if [ -f "$OUT/seed_$f/summary.json" ] && awk -F'[:,]' '/"simulated_time"/ { exit !($2 >= 0.07) }' "$OUT/seed_$f/summary.json"; then
      echo "== seed_$f: past T = 0.8"; continue
    fi
    run "seed_$f" cases/column_collapse.toml --set solver.formulation=$f --until 0.07
  done
fi

if want mesh; then
  # Mesh convergence at the seed's dt: 0.016 and 0.008 m (0.004 m is the seed run).
  for h in 0.016 0.008; do
    for f in irreducible mixed; do
      run "mesh_${h}_$f" cases/column_collapse.toml --set grid.cell_size=$h --set solver.formulation=$f \
        --set grid.min=[-0.448,0.0] --set grid.max=[0.448,0.208]
    done
  done
fi

if want ratios; then
  # Wall case at aspect ratios a = h0/l0 (l0 = 0.1 m), 0.008 m cells, dt = 1e-4 s.
  for a in 0.5 1 1.5 2 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    for f in irreducible mixed; do
      run "ratio_${a}_$f" cases/column_collapse_wall.toml --set solver.formulation=$f \
        --set grid.cell_size=0.008 --set grid.max=[1.0,0.32] --set bodies.0.max=[0.1,$h0] \
        --set scales.height=$h0 --set solver.dt=1e-4 --set solver.end_time=1.2 --set output.every=0.008
    done
  done
fi

# The glass beads' runs of the parts below: the wall case's `beads`, on a grid long enough for their
# runout, to rest.
beads=(--set 'bodies.0.material="beads"' --set grid.max=[1.4,0.32] --set solver.end_time=2.0 --set output.every=0.008)

if want beads; then
  # The wall case at the same aspect ratios with glass beads' μ(I) (Jop et al. 2006, the case's
  # `beads` material: no parameter fitted to the collapses), adaptive steps, to rest, on 0.008 and
  # 0.004 m cells: the laws' runout against the deposit edge as well as the extreme front.
  for a in 0.5 1 1.5 2 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    for h in 0.008 0.004; do
      for f in irreducible mixed; do
        run "beads_${h}_${a}_$f" cases/column_collapse_wall.toml "${beads[@]}" \
          --set solver.formulation=$f --set grid.cell_size=$h \
          --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
      done
    done
  done
fi

if want beads-walls; then
  # The same beads between the side walls of a channel of width W (boundary.side_walls), the walls'
  # Coulomb friction taken as the grains' static friction μ_s = 0.38 (none measured in our
  # references): irreducible, 0.008 m cells.
  for a in 0.5 1 1.5 2 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    for w in 0.2 0.1; do
      run "beadswalls_${w}_${a}_irreducible" cases/column_collapse_wall.toml "${beads[@]}" \
        --set grid.cell_size=0.008 --set "boundary.side_walls={width=$w,friction=0.3819}" \
        --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
    done
  done
fi

if want beads-k0; then
  # The beads at a = 1 released from a geostatic state (initial_stress.k0) instead of from rest
  # with gravity switched on: does the start take the column's top? (docs/column-study.md §4)
  for k in 0.62 1.0; do
    run "beadsk0_${k}_1_irreducible" cases/column_collapse_wall.toml "${beads[@]}" \
      --set grid.cell_size=0.008 --set initial_stress.k0=$k \
      --set bodies.0.max=[0.1,0.1] --set scales.height=0.1
  done
fi

if want beads-edge; then
  # The beads' deposit edge read at one threshold for every a, 0.01 m (10 % of l0) instead of the
  # default 10 % of h0 (5 mm at a = 0.5, 3 cm at a = 3): how much the edge depends on it.
  # The seed's sand too (sandedge_*), on the ratios part's keys.
  for a in 0.5 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    run "beadsedge_0.008_${a}_irreducible" cases/column_collapse_wall.toml "${beads[@]}" \
      --set grid.cell_size=0.008 --set column.edge_thickness=0.01 \
      --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
    run "sandedge_${a}_irreducible" cases/column_collapse_wall.toml --set column.edge_thickness=0.01 \
      --set grid.cell_size=0.008 --set grid.max=[1.0,0.32] --set bodies.0.max=[0.1,$h0] \
      --set scales.height=$h0 --set solver.dt=1e-4 --set solver.end_time=1.2 --set output.every=0.008
  done
fi

if want mixed-apex; then
  # Newton's apex stiffness on the mixed runs' step cuts (docs/column-study.md §4): the beads on
  # 0.008 m cells, and at a = 1.5 on 0.004 m too (their rows without it are the beads part's), and the seed's sand,
  # mixed, on the wall case (0.008 m cells) and the quick column, with and without it.
  for a in 0.5 1 1.5 2 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    hs=(0.008)
    if [ "$a" = 1.5 ]; then hs=(0.008 0.004); fi
    for h in "${hs[@]}"; do
      run "beadsapex_${h}_${a}_mixed" cases/column_collapse_wall.toml "${beads[@]}" \
        --set solver.formulation=mixed --set grid.cell_size=$h \
        --set bodies.0.max=[0.1,$h0] --set scales.height=$h0 \
        --set solver.apex_stiffness=0.1
    done
  done
  for e in 0 0.1; do
    run "sandapex_wall_${e}_mixed" cases/column_collapse_wall.toml --set solver.formulation=mixed \
      --set grid.cell_size=0.008 --set solver.apex_stiffness=$e
    run "sandapex_quick_${e}_mixed" cases/column_collapse_quick.toml --set solver.formulation=mixed \
      --set solver.apex_stiffness=$e
  done
  for r in beads{,apex}_0.008_{0.5,1,1.5,2,3}_mixed beads{,apex}_0.004_1.5_mixed \
           sandapex_wall_{0,0.1}_mixed sandapex_quick_{0,0.1}_mixed; do
    [ -f "$OUT/$r/summary.json" ] || continue
    python3 - "$OUT/$r/summary.json" "$r" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); c = s.get("column") or {}
print(f"{sys.argv[2]:<28} steps {s['steps']:5d} cuts {s['step_cuts']:5d} wall {s['wall_seconds']:7.1f} s "
      f"edge {c.get('edge_runout_right', float('nan')):.3f} H/l0 {c.get('height_ratio', float('nan')):.3f}")
PY
  done
fi

if want dt; then
  # Time step study on the wall case at the seed resolution (22,800 points).
  for dt in 1e-5 1e-4 5e-4 1e-3 2e-3; do
    for f in irreducible mixed; do
      run "dt_${dt}_$f" cases/column_collapse_wall.toml --set solver.formulation=$f --set solver.dt=$dt \
        --set output.every=0.008
    done
  done
fi

if want locking; then
  # Locking diagnostic on the quick grid with one-way ("right") diagonals, the pattern that locks
  # most, to T = 1.2: does a near-incompressible elasticity (nu = 0.45, 0.49) make the
  # formulations differ where nu = 0.29 does not?
  for nu in 0.29 0.45 0.49; do
    for f in irreducible mixed; do
      run "locking_nu${nu}_$f" cases/column_collapse_quick.toml --set grid.diagonal=right \
        --set materials.sand.poisson_ratio=$nu --set solver.formulation=$f --set solver.end_time=0.1 --set solver.dt=1e-4
    done
  done
fi

if want seed; then
  # Seed resolution (Tables 1-2), both formulations, to rest (last: the longest runs).
  for f in irreducible mixed; do
    run "seed_$f" cases/column_collapse.toml --set solver.formulation=$f
  done
fi

if want perf; then
  # Timings to T = 0.8 (t = 0.066 s) at the seed's resolution, on both cores with nothing else
  # running (issue #5's targets: wall case < 2 min, free column < 4 min).
  for f in irreducible mixed; do
    run "perf_wall_$f" cases/column_collapse_wall.toml --set solver.formulation=$f --set solver.dt=1e-5 --until 0.066
    run "perf_free_$f" cases/column_collapse.toml --set solver.formulation=$f --until 0.066
  done
fi

if want quad16; then
  # The ratios' sand (0.008 m) and the beads (0.008 and 0.004 m), irreducible, on quadrilaterals
  # with 16 points per cell, where the deposit converges with the points per element (§13,
  # docs/study/diagonal.md). Its own comparison, so that it regenerates alone:
  # docs/study/quad16/ (table) and docs/study/quad16_beads/.
  q16=(--set 'grid.element="quad"' --set bodies.0.points_per_cell=16)
  for a in 0.5 1 1.5 2 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    run "quad16_ratio_${a}_irreducible" cases/column_collapse_wall.toml "${q16[@]}" \
      --set grid.cell_size=0.008 --set grid.max=[1.0,0.32] --set bodies.0.max=[0.1,$h0] \
      --set scales.height=$h0 --set solver.dt=1e-4 --set solver.end_time=1.2 --set output.every=0.008
    for h in 0.008 0.004; do
      run "quad16_beads_${h}_${a}_irreducible" cases/column_collapse_wall.toml "${beads[@]}" "${q16[@]}" \
        --set grid.cell_size=$h --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
    done
  done
  $T compare "$OUT"/quad16_ratio_*_irreducible --out "$DOC/quad16" --table-only --laws
  $T compare "$OUT"/quad16_beads_0.008_*_irreducible "$OUT"/quad16_beads_0.004_*_irreducible \
             --out "$DOC/quad16_beads" --table-only --laws
  rm -f "$DOC"/quad16*/{corner_angle,energy,runout,heights}.{png,svg} "$DOC"/quad16*/*_vs_a.svg
fi

if want smoothed; then
  # The sand of §4 (checkerboard, both formulations; quadrilaterals with 16 points, irreducible)
  # and the beads (0.008 and 0.004 m, irreducible) with the volume smoothing (§14,
  # solver.volume_smoothing): docs/study/smoothed/, smoothed_quad16/, smoothed_beads/.
  vs=(--set solver.volume_smoothing=true)
  q16=(--set 'grid.element="quad"' --set bodies.0.points_per_cell=16)
  sand=(--set grid.cell_size=0.008 --set grid.max=[1.0,0.32] --set solver.dt=1e-4 --set solver.end_time=1.2 --set output.every=0.008)
  for a in 0.5 1 1.5 2 3; do
    h0=$(awk "BEGIN { print $a * 0.1 }")
    for f in irreducible mixed; do
      run "smoothed_ratio_${a}_$f" cases/column_collapse_wall.toml "${vs[@]}" "${sand[@]}" --set solver.formulation=$f \
        --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
    done
    run "smoothed_quad16_ratio_${a}_irreducible" cases/column_collapse_wall.toml "${vs[@]}" "${q16[@]}" "${sand[@]}" \
      --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
    for h in 0.008 0.004; do
      run "smoothed_beads_${h}_${a}_irreducible" cases/column_collapse_wall.toml "${beads[@]}" "${vs[@]}" \
        --set grid.cell_size=$h --set bodies.0.max=[0.1,$h0] --set scales.height=$h0
    done
  done
  $T compare "$OUT"/smoothed_ratio_*_irreducible "$OUT"/smoothed_ratio_*_mixed --out "$DOC/smoothed" --table-only --laws
  $T compare "$OUT"/smoothed_quad16_ratio_*_irreducible --out "$DOC/smoothed_quad16" --table-only --laws
  $T compare "$OUT"/smoothed_beads_0.008_*_irreducible "$OUT"/smoothed_beads_0.004_*_irreducible \
             --out "$DOC/smoothed_beads" --table-only --laws
  rm -f "$DOC"/smoothed*/{corner_angle,energy,runout,heights}.{png,svg} "$DOC"/smoothed*/*_vs_a.svg
fi

if want figures; then
  $T plot "$OUT/seed_irreducible" > /dev/null
  $T plot "$OUT/seed_mixed" > /dev/null
  $T compare "$OUT/seed_irreducible" "$OUT/seed_mixed" --out "$DOC/seed" --at 0,0.2,0.4,0.6,0.8,1.6,3.2
  $T compare "$OUT"/mesh_0.016_irreducible "$OUT"/mesh_0.008_irreducible "$OUT"/seed_irreducible \
             "$OUT"/mesh_0.016_mixed "$OUT"/mesh_0.008_mixed "$OUT"/seed_mixed --out "$DOC/mesh" --table-only
  $T compare "$OUT"/ratio_*_irreducible "$OUT"/ratio_*_mixed --out "$DOC/ratios" --table-only --laws
  $T compare "$OUT"/beads_0.008_*_irreducible "$OUT"/beads_0.008_*_mixed --out "$DOC/beads" --table-only --laws
  $T compare "$OUT"/beads_0.004_*_irreducible "$OUT"/beads_0.004_*_mixed --out "$DOC/beads_0.004" --table-only --laws
  $T compare "$OUT"/beads_0.008_*_irreducible "$OUT"/beadswalls_0.2_*_irreducible "$OUT"/beadswalls_0.1_*_irreducible \
             --out "$DOC/beads_walls" --table-only --laws
  # Of the beads' comparisons the docs show the two figures against a and the table.
  rm -f "$DOC"/beads*/{corner_angle,energy,runout,heights}.{png,svg} "$DOC"/beads*/*_vs_a.svg
  $T compare "$OUT"/dt_{1e-5,1e-4,5e-4,1e-3,2e-3}_irreducible "$OUT"/dt_{1e-5,1e-4,5e-4,1e-3,2e-3}_mixed \
             --out "$DOC/dt" --table-only
  $T compare "$OUT"/locking_*_irreducible "$OUT"/locking_*_mixed --out "$DOC/locking" --table-only
  $T compare "$OUT"/perf_* --out "$DOC/perf" --table-only
fi
