#!/usr/bin/env bash
# Time to solution against Kratos MPM 10.4.4 (issue #13's table), one thread each, two runs at a
# time on this machine, to T = 0.8:
#   2d (default): the seed's wall column at the seed's resolution (Kratos' case from
#     ../shared/anchors/kratos/make_case.py --h 0.004: right triangles, 12 points each, Hencky
#     Mohr-Coulomb); Kratos explicit at Δt = 3e-4 and 3.5e-4 s (near the CFL limit h / c ≈ 3.7e-4 s);
#   3d: the quarter cylinder of cases/column_collapse_3d_quick.toml (r0 = h0 = 0.1 m) on 0.01 m
#     hexahedra, 8 points each, HenckyMCPlastic3DLaw (Kratos' case from scripts/kratos_case_3d.py,
#     run by scripts/kratos_run_3d.py); Kratos explicit at Δt = 8e-4 and 9e-4 s (h / c ≈ 9.2e-4 s),
#     and its implicit solver at 1e-4 s to T = 0.8 for its own answer.
# Kratos: its implicit solver at the seed's Δt = 1e-5 s (timed over its first MAX_WALL seconds,
# default 150, and extrapolated to T = 0.8 by its seconds per step) and its explicit solver. talus:
# the same case imported by `talus import kratos` (irreducible, Mohr-Coulomb as Kratos) at
# Δt = 1e-5 s (the reference answer), 2e-3 s and "auto". The answer: front (0.2% mass quantile,
# along x in 2D, the radius in 3D; Kratos: the 99.8th percentile of its equal-mass points) and
# height at T = 0.8 against talus' Δt = 1e-5 s run.
#   KRATOS_VENV=/path/to/venv scripts/kratos_speed.sh [2d|3d]    # about 15 / 10 min on 2 cores
# The Kratos venv is made as ../shared/anchors/kratos/README.md says. Runs already done are kept.
# Output: out/kratos_speed/ (3d: out/kratos_speed_3d/); the table docs/study/kratos_speed.md
# (3d: docs/study/kratos_speed_3d.md).
set -euo pipefail
cd "$(dirname "$0")/.."
ANCHOR=../shared/anchors/kratos
PY=${KRATOS_VENV:-/tmp/kratos}/bin/python
DIM=${1:-2d}
MAX_WALL=${MAX_WALL:-150}
case "$DIM" in
  2d) OUT=out/kratos_speed DOC=docs/study/kratos_speed.md EXPLICIT="3e-4 3.5e-4"
      make_case() { "$PY" "$ANCHOR/make_case.py" "$@" --h 0.004 --form U --tend_T 0.8; }
      run_case() { "$PY" "$OLDPWD/$ANCHOR/run_case.py" "$@"; }
      SCALES='\n[scales]\nlength = 0.1\nheight = 0.15\n\n[column]\nright_edge = 0.1\nrest_fraction = 0.0\n' ;;
  3d) OUT=out/kratos_speed_3d DOC=docs/study/kratos_speed_3d.md EXPLICIT="8e-4 9e-4"
      make_case() { "$PY" scripts/kratos_case_3d.py "$@" --h 0.01 --tend_T 0.8; }
      run_case() { "$PY" "$OLDPWD/scripts/kratos_run_3d.py" "$@"; }
      SCALES='\n[scales]\nlength = 0.1\nheight = 0.1\n\n[column]\naxis = [0.0, 0.0]\nright_edge = 0.1\nrest_fraction = 0.0\n' ;;
  *) echo "usage: scripts/kratos_speed.sh [2d|3d]" >&2; exit 2 ;;
esac
cargo build --release --quiet
mkdir -p "$OUT" docs/study
T=$(mktemp "$OUT/talus.XXXXXX")
trap 'rm -f "$T"' EXIT
cp target/release/talus "$T" && chmod +x "$T"

kratos() { # name dt [--explicit]
  local name=$1 d="$OUT/$1" dt=$2 limit=1e9; shift 2
  if [ -f "$d/summary.json" ]; then return; fi
  [ "$name" = kratos_implicit ] && limit=$MAX_WALL
  make_case "$d" --dt "$dt" "$@" > /dev/null
  (cd "$d" && OMP_NUM_THREADS=1 run_case . --max_wall "$limit" > run.log 2>&1) || echo "kratos $name: failed (see $d/run.log)"
}
talus() { # name [--set ...]
  local name=$1; shift
  local d="$OUT/$name"
  if [ -f "$d/summary.json" ]; then return; fi
  if [ ! -f "$OUT/import/case.toml" ]; then
    "$T" import kratos "$OUT/kratos_implicit/ProjectParameters.json" --out "$OUT/import" > /dev/null
    printf "$SCALES" >> "$OUT/import/case.toml"
  fi
  # A snapshot every ΔT = 0.1, in the time scale the Kratos case was written with.
  local every
  every=$("$PY" -c "import json, sys; print(json.load(open(sys.argv[1]))['t_scale'] / 10)" "$OUT/kratos_implicit/case_info.json")
  "$T" run "$OUT/import/case.toml" --out "$d" --quiet --overwrite --threads 1 \
    --set "output.every=$every" --set output.vtu=false "$@" > "$d.log" 2>&1 || echo "talus $name: stopped (see $d.log)"
}

# Kratos' implicit run at 1e-5 s is timed over MAX_WALL seconds; the others run to T = 0.8.
read -r E1 E2 <<< "$EXPLICIT"
kratos kratos_implicit 1e-5 & kratos "kratos_explicit_$E1" "$E1" --explicit & wait
kratos "kratos_explicit_$E2" "$E2" --explicit & talus talus_1e-5 --set solver.dt=1e-5 & wait
talus talus_2e-3 --set solver.dt=2e-3 & talus talus_auto --set 'solver.dt="auto"' & wait
if [ "$DIM" = 3d ]; then kratos kratos_implicit_1e-4 1e-4; fi

"$PY" - "$OUT" "$DIM" "$E1" "$E2" <<'PYEOF' | tee "$DOC"
import csv, glob, json, os, sys
import numpy as np
out, dim, explicit = sys.argv[1], sys.argv[2], sys.argv[3:]
t08 = 0.8

def answer(z):
    """Kratos' front (99.8th percentile of its equal-mass points along x, or the radius) and height."""
    if dim == "2d":
        return np.percentile(z["xy"][:, 0], 99.8), z["xy"][:, 1].max()
    x = z["x"]
    return np.percentile(np.hypot(x[:, 0], x[:, 1]), 99.8), x[:, 2].max()

def kratos(name):
    d = os.path.join(out, name)
    s = json.load(open(os.path.join(d, "summary.json"))) if os.path.exists(os.path.join(d, "summary.json")) else {}
    snaps = {round(float(np.load(f)["T"]), 2): np.load(f) for f in glob.glob(os.path.join(d, "snap_T*.npz"))}
    z = snaps.get(t08)
    return s, (answer(z) if z is not None else (np.nan, np.nan))

def talus(name):
    f = os.path.join(out, name, "time_series.csv")
    if not os.path.exists(f):
        return {}, (np.nan, np.nan)
    r = list(csv.DictReader(open(f)))
    T = np.array([float(x["T"]) for x in r])
    front = np.array([float(x["front_right"]) for x in r])
    height = np.array([float(x["max_height"]) for x in r])
    s = json.load(open(os.path.join(out, name, "summary.json")))
    ok = T[-1] >= t08 - 1e-9
    return s, ((np.interp(t08, T, front), np.interp(t08, T, height)) if ok else (np.nan, np.nan))

ref_s, ref = talus("talus_1e-5")
t_scale = json.load(open(os.path.join(out, "kratos_implicit", "case_info.json")))["t_scale"]
if dim == "2d":
    print("# Time to solution: talus against Kratos MPM 10.4.4 on the seed's wall column\n")
    print("Regenerated by `scripts/kratos_speed.sh`: Kratos' case from `../shared/anchors/kratos/make_case.py --h 0.004 --form U "
          "--tend_T 0.8` (the seed's resolution: right triangles of 4 mm, 12 points each, Hencky Mohr-Coulomb), imported by "
          "`talus import kratos` and run by talus as imported (irreducible). One thread per run, two runs at a time, this "
          "machine (2 cores). Answer at T = 0.8: front (0.2% mass quantile) and height against talus at Δt = 1e-5 s. "
          "Kratos' implicit run is timed over its first steps and its time to T = 0.8 extrapolated from its seconds per step "
          "(marked *); its answer is taken from its full run in ../shared/anchors/kratos/README.md (front 0.1113 m, H/l0 1.432). "
          "Nothing else ran on the machine.\n")
else:
    print("# Time to solution: talus against Kratos MPM 10.4.4 on the 3D column\n")
    print("Regenerated by `scripts/kratos_speed.sh 3d`: Kratos' case from `scripts/kratos_case_3d.py --h 0.01 --tend_T 0.8` "
          "(the quarter cylinder of `cases/column_collapse_3d_quick.toml`, r0 = h0 = 0.1 m, on 0.01 m hexahedra with 8 points "
          "each, the body the cells whose centre lies within r0; HenckyMCPlastic3DLaw; symmetry planes x = 0 and y = 0, "
          "no-slip floor), imported by `talus import kratos` and run by talus as imported (irreducible Mohr-Coulomb). One "
          "thread per run, two runs at a time, this machine (2 cores). Answer at T = 0.8: front (0.2% mass quantile of the "
          "radius) and height against talus at Δt = 1e-5 s. Kratos' implicit run at 1e-5 s is timed over its first steps "
          "and its time to T = 0.8 extrapolated from its seconds per step (marked *); its answer is taken from its run at "
          "Δt = 1e-4 s (`kratos_implicit_1e-4`, run alone, last).\n")
print("| run | Δt (s) | steps to T = 0.8 | wall s to T = 0.8 | s per step | front (m) | diff | height (m) | diff | within 1% |")
print("|---|---|---|---|---|---|---|---|---|---|")
rows = []
kratos_runs = [("kratos_implicit", "1e-5")] + [("kratos_explicit_" + dt, dt) for dt in explicit]
if dim == "3d":
    kratos_runs.append(("kratos_implicit_1e-4", "1e-4"))
implicit_answer = None
for name, dt in kratos_runs:
    s, (f, h) = kratos(name)
    if not s:
        continue
    per = s.get("s_per_step", np.nan)
    steps_to = round(t08 * t_scale / float(dt))
    early = s.get("stopped_early", False)
    wall = per * steps_to if early else s.get("loop_wall_s", np.nan)
    if name == "kratos_implicit_1e-4":
        implicit_answer = (f, h)
    rows.append((name, dt, steps_to, wall, per, f, h, early))
for name in ["talus_1e-5", "talus_2e-3", "talus_auto"]:
    s, (f, h) = talus(name)
    if not s:
        continue
    rows.append((name, {"talus_1e-5": "1e-5", "talus_2e-3": "2e-3", "talus_auto": "auto"}[name], s["steps"], s["wall_seconds"],
                 s["wall_seconds"] / max(s["steps"], 1), f, h, False))
best = {}
for name, dt, steps, wall, per, f, h, early in rows:
    df, dh = 100 * (f / ref[0] - 1), 100 * (h / ref[1] - 1)
    within = abs(df) <= 1 and abs(dh) <= 1
    if name == "kratos_implicit" and early:
        # Timed over its first steps only: its answer at T = 0.8 is taken from its full run — in 2D
        # ../shared/anchors/kratos/README.md (front 0.1113 m, H/l0 1.432: within 1% of talus'), in
        # 3D its run at Δt = 1e-4 s.
        if implicit_answer is None:
            within = True
        else:
            within = abs(implicit_answer[0] / ref[0] - 1) <= 0.01 and abs(implicit_answer[1] / ref[1] - 1) <= 0.01
    if within:
        best[name] = wall
    cells = f"{f:.4f} | {df:+.2f}% | {h:.4f} | {dh:+.2f}%" if np.isfinite(f) else "– | – | – | –"
    assumed = " (its full run's answer)" if early else ""
    print(f"| {name} | {dt} | {steps} | {wall:.1f}{'*' if early else ''} | {per:.4f} | {cells} | {'yes' if within else 'no'}{assumed} |")
print()
tal = min([w for n, w in best.items() if n.startswith("talus")], default=np.nan)
exp = min([w for n, w in best.items() if n.startswith("kratos_explicit")], default=np.nan)
imp = best.get("kratos_implicit", np.nan)
per_k = next((r[4] for r in rows if r[0] == "kratos_implicit"), np.nan)
per_t = next((r[4] for r in rows if r[0] == "talus_1e-5"), np.nan)
print(f"Time to the answer (within 1%): talus {tal:.1f} s; Kratos explicit {exp:.1f} s ({exp / tal:.1f}×, target ≥ 50×); "
      f"Kratos implicit {imp:.0f} s* ({imp / tal:.0f}×, target ≥ 1000×). Per step at Δt = 1e-5 s: Kratos implicit "
      f"{per_k:.3f} s, talus {per_t:.4f} s ({per_k / per_t:.1f}×, target ≥ 30×).")
PYEOF
