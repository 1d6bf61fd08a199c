#!/usr/bin/env bash
# Adaptive time steps (issue 13, docs/verification.md "Adaptive time steps"): the seed wall case
# and the quick column run with solver.dt = "auto" at two tolerances beside fixed steps, one after
# another on all cores, and the table of steps, rejections, Newton effort, wall time and answers.
#   scripts/adaptive_study.sh          # about 30 minutes on 2 cores (the Δt = 1e-5 s reference: 15)
# Output: out/adaptive/, table: docs/study/adaptive.md. Finished runs are not repeated.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
OUT=out/adaptive
DOC=docs/study
mkdir -p "$OUT" "$DOC"
# A private copy of the binary: rebuilding during the study does not change its runs.
T=$(mktemp "$OUT/talus.XXXXXX")
trap 'rm -f "$T"' EXIT
cp target/release/talus "$T" && chmod +x "$T"

run() {
  local name=$1 case=$2; shift 2
  if [ -f "$OUT/$name/summary.json" ] && grep -q '"finished": true' "$OUT/$name/summary.json"; then
    echo "== $name: done"; return
  fi
  echo "== $name"
  "$T" run "$case" --out "$OUT/$name" --overwrite --quiet "$@" | tail -n 3 || echo "== $name FAILED"
}

run wall_1e-5 cases/column_collapse_wall.toml --set solver.dt=1e-5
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
def answers(n):
    s = json.load(open(f"{out}/{n}/summary.json"))
    ts = list(csv.DictReader(open(f"{out}/{n}/time_series.csv")))
    c = s["column"]
    at = min(ts, key=lambda r: abs(float(r["T"]) - 0.8))
    return [c["runout_right"], c["edge_runout_right"], c["height_ratio"], float(at["front_right"]), float(at["edge_right"]), float(at["max_height"])]
# The smallest fixed step of each case is its reference.
REF = {}
for case, n in [("wall", "wall_1e-5"), ("quick", "quick_1e-4")]:
    try:
        REF[case] = answers(n)
    except FileNotFoundError:
        pass
rows = ["| run | steps | rejected | cuts | Newton it/step | Δt taken (s) | step limits (error/cells/newton/growth/max) | wall s | runout (front) | runout (deposit edge) | H_f/l₀ | front at T = 0.8 (m) | edge at T = 0.8 (m) | height at T = 0.8 (m) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
names = ["wall_1e-5", "wall_auto", "wall_auto_1e-3", "wall_2e-3", "quick_1e-4", "quick_auto", "quick_auto_1e-3", "quick_1e-3"]
for n in names:
    try:
        s = json.load(open(f"{out}/{n}/summary.json"))
        log = list(csv.DictReader(open(f"{out}/{n}/steps.csv")))
        ts = list(csv.DictReader(open(f"{out}/{n}/time_series.csv")))
    except FileNotFoundError:
        continue
    why = collections.Counter(r["reason"] for r in log if r["accepted"] == "1")
    limits = "/".join(str(why.get(k, 0)) for k in ["error", "cells", "newton", "growth", "max"])
    lo, hi = s["dt_taken"]
    a = answers(n)
    cells = [f"{v:.3f}" if k < 3 else f"{v:.4f}" for k, v in enumerate(a)]
    ref = REF.get(n.split("_")[0])
    if ref and ref != a:
        cells = [f"{c} ({(v / r - 1) * 100:+.1f}%)" for c, v, r in zip(cells, a, ref)]
    rows.append(f"| {n} | {s['steps']} | {s['rejected_steps']} | {s['step_cuts']} | {s['mean_iterations_per_step']:.2f} | {lo:.2e} – {hi:.2e} | {limits} | {s['wall_seconds']:.1f} | " + " | ".join(cells) + " |")
open(doc, "w").write("# Adaptive time steps (`scripts/adaptive_study.sh`)\n\n"
    "Release build, all cores of the machine, runs one after another. Percentages against the case's "
    "smallest fixed step (wall case, seed resolution: Δt = 1e-5 s; quick column: 1e-4 s). `auto` is the "
    "default tolerance 1e-2. The front is the 0.2% mass quantile, the deposit edge where the deposit "
    "thins to 10% of h₀ (src/measure/column.rs).\n\n" + "\n".join(rows) + "\n")
print("\n".join(rows))
PY
