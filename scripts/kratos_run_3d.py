#!/usr/bin/env python3
"""Run a case written by scripts/kratos_case_3d.py with Kratos MPM and record what
`scripts/kratos_speed.sh 3d` reads: steps.csv (per step: time, T, wall seconds, Newton iterations),
snap_T<T>.npz (material point coordinates, all three, and volumes at T = 0, 0.1, ..., 0.8) and
summary.json (totals). The 3D counterpart of ../shared/anchors/kratos/run_case.py, whose
snapshots keep x and y only.

Usage: kratos_run_3d.py CASEDIR [--max_wall SECONDS]
"""
import argparse, json, os, time
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("casedir")
ap.add_argument("--max_wall", type=float, default=1e9, help="stop cleanly after this many wall seconds")
args = ap.parse_args()
os.chdir(args.casedir)

import KratosMultiphysics as KM
import KratosMultiphysics.MPMApplication as MPM
import KratosMultiphysics.LinearSolversApplication  # noqa: F401  (sparse_lu)
from KratosMultiphysics.MPMApplication.mpm_analysis import MpmAnalysis

info = json.load(open("case_info.json"))
t_scale, dt, explicit = info["t_scale"], info["dt"], info["explicit"]
SNAPS = [round(0.1 * k, 1) for k in range(9)]


class Run(MpmAnalysis):
    def snapshot(self, T):
        mp = self._GetSolver().GetComputingModelPart()
        pi = mp.ProcessInfo
        x = [list(e.CalculateOnIntegrationPoints(MPM.MP_COORD, pi)[0]) for e in mp.Elements]
        v = [e.CalculateOnIntegrationPoints(MPM.MP_VOLUME, pi)[0] for e in mp.Elements]
        np.savez("snap_T%.2f.npz" % T, x=np.array(x), vol=np.array(v), time=self.time, T=self.time / t_scale)

    def RunSolutionLoop(self):
        snaps = list(SNAPS)
        self.snapshot(snaps.pop(0))
        start, self.steps, self.stopped_early = time.time(), 0, False
        with open("steps.csv", "w") as log:
            log.write("step,time,T,wall_step,nl_iter\n")
            while self.KeepAdvancingSolutionLoop():
                t0 = time.time()
                self.time = self._AdvanceTime()
                self.InitializeSolutionStep()
                self._GetSolver().SolveSolutionStep()
                it = 0 if explicit else self._GetSolver().GetComputingModelPart().ProcessInfo[KM.NL_ITERATION_NUMBER]
                self.FinalizeSolutionStep()
                self.OutputSolutionStep()
                self.steps += 1
                log.write("%d,%.8e,%.6f,%.5f,%d\n" % (self.steps, self.time, self.time / t_scale, time.time() - t0, it))
                while snaps and self.time >= snaps[0] * t_scale - 0.5 * dt:
                    self.snapshot(snaps.pop(0))
                if time.time() - start > args.max_wall:
                    self.stopped_early = True
                    break
        self.wall = time.time() - start


with open("ProjectParameters.json") as f:
    params = KM.Parameters(f.read())
KM.Logger.GetDefaultOutput().SetSeverity(KM.Logger.Severity.WARNING)
t0 = time.time()
sim = Run(KM.Model(), params)
sim.Initialize()
init = time.time() - t0
sim.RunSolutionLoop()
sim.Finalize()
summary = dict(info, init_wall_s=init, loop_wall_s=sim.wall, steps=sim.steps, s_per_step=sim.wall / max(sim.steps, 1),
               final_time=sim.time, final_T=sim.time / t_scale, stopped_early=sim.stopped_early,
               omp_threads=os.environ.get("OMP_NUM_THREADS", "default"))
json.dump(summary, open("summary.json", "w"), indent=2)
print(json.dumps(summary))
