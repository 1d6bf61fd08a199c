#!/usr/bin/env bash
# Adaptive time steps (issue 13, docs/verification.md "Adaptive time steps"): the seed wall case
# and the quick column run with solver.dt = "auto" at two tolerances beside fixed steps, one after
# another on all cores, and the table of steps, rejections, Newton effort, wall time and answers.
#   scripts/adaptive_study.sh          # about 12 minutes on 2 cores
# Output: out/adaptive/, table: docs/study/adaptive.md. The Δt = 1e-5 s reference of the wall case
# is docs/column-study.md §6 (scripts/column_study.sh dt).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
OUT=out/adaptive
DOC=docs/study
mkdir -p "$OUT" "$DOC"

run() {
  local name=$1 case=$2; shift 2
  echo "== $name"
  ./target/release/talus run "$case" --out "$OUT/$name" --overwrite --quiet "$@" | tail -n 3 || echo "== $name FAILED"
}

run wall_auto cases/column_collapse_wall.toml --set 'solver.dt="auto"'
run wall_auto_1e-3 cases/column_collapse_wall.toml --set 'solver.dt="auto"' --set solver.adaptive.tolerance=1e-3
run wall_2e-3 cases/column_collapse_wall.toml --set solver.dt=2e-3
run quick_auto cases/column_collapse_quick.toml --set 'solver.dt="auto"'
run quick_auto_1e-3 cases/column_collapse_quick.toml --set 'solver.dt="auto"' --set solver.adaptive.tolerance=1e-3
run quick_1e-3 cases/column_collapse_quick.toml --set solver.dt=1e-3
run quick_1e-4 cases/column_collapse_quick.toml --set solver.dt=1e-4

python3 - "$OUT" "$DOC/adaptive.md" <<'PY'
import csv, json, sys, collections
out, doc = sys.argv[1], sys.argv[2]
# Wall case at Δt = 1e-5 s (docs/column-study.md §6): runout, H_f/l0, front and height at T = 0.8.
REF = {"wall": (2.831, 1.060, 0.1110, 0.1418)}
rows = ["| run | steps | rejected | cuts | Newton it/step | Δt taken (s) | step limits (error/cells/newton/growth/max) | wall s | runout | H_f/l₀ | front at T = 0.8 (m) | height at T = 0.8 (m) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|"]
names = ["wall_auto", "wall_auto_1e-3", "wall_2e-3", "quick_auto", "quick_auto_1e-3", "quick_1e-3", "quick_1e-4"]
for n in names:
    try:
        s = json.load(open(f"{out}/{n}/summary.json"))
        log = list(csv.DictReader(open(f"{out}/{n}/steps.csv")))
        ts = list(csv.DictReader(open(f"{out}/{n}/time_series.csv")))
    except FileNotFoundError:
        continue
    c = s["column"]
    at = min(ts, key=lambda r: abs(float(r["T"]) - 0.8))
    why = collections.Counter(r["reason"] for r in log if r["accepted"] == "1")
    limits = "/".join(str(why.get(k, 0)) for k in ["error", "cells", "newton", "growth", "max"])
    lo, hi = s["dt_taken"]
    cells = [f"{c['runout_right']:.3f}", f"{c['height_ratio']:.3f}", f"{float(at['front_right']):.4f}", f"{float(at['max_height']):.4f}"]
    ref = REF.get(n.split("_")[0])
    if ref:
        cells = [f"{v} ({(float(v) / r - 1) * 100:+.1f}%)" for v, r in zip(cells, ref)]
    rows.append(f"| {n} | {s['steps']} | {s['rejected_steps']} | {s['step_cuts']} | {s['mean_iterations_per_step']:.2f} | {lo:.2e} – {hi:.2e} | {limits} | {s['wall_seconds']:.1f} | " + " | ".join(cells) + " |")
open(doc, "w").write("# Adaptive time steps (`scripts/adaptive_study.sh`)\n\n"
    "Release build, all cores of the machine, runs one after another. Wall case: percentages against the "
    "Δt = 1e-5 s run of docs/column-study.md §6 (runout 2.831, H_f/l₀ 1.060, front 0.1110 m and "
    "height 0.1418 m at T = 0.8). `auto` is the default tolerance 1e-2.\n\n" + "\n".join(rows) + "\n")
print("\n".join(rows))
PY
