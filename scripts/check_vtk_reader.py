#!/usr/bin/env python3
"""Read every VTU file of talus run folders with the VTK library (what ParaView uses) and check
it: every array has one tuple per point, the points are finite, and a particle file's TimeValue
equals its time in particles.pvd.

    python3 -m venv /tmp/vtkenv && /tmp/vtkenv/bin/pip install vtk
    /tmp/vtkenv/bin/python scripts/check_vtk_reader.py out/column_collapse_quick [more folders]

Prints one line per folder and exits non-zero on the first file VTK cannot read.
"""
import math
import os
import re
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    errors = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(errors)
    r.Update()
    text = errors.GetOutput()
    if r.GetErrorCode() != 0 or "ERROR" in text:
        sys.exit(f"{path}: VTK could not read it: {text.strip()[:400]}")
    return r.GetOutput()


def check(folder):
    times = {}
    pvd = os.path.join(folder, "particles.pvd")
    if os.path.exists(pvd):
        for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', open(pvd).read()):
            times[f] = float(t)
    files = sorted(f for f in os.listdir(folder) if f.endswith(".vtu"))
    points = 0
    for f in files:
        g = read(os.path.join(folder, f))
        n = g.GetNumberOfPoints()
        xs = vtk_to_numpy(g.GetPoints().GetData())
        if not all(math.isfinite(v) for v in xs.ravel()):
            sys.exit(f"{folder}/{f}: non-finite points")
        pd = g.GetPointData()
        for k in range(pd.GetNumberOfArrays()):
            a = pd.GetArray(k)
            if a.GetNumberOfTuples() != n:
                sys.exit(f"{folder}/{f}: {a.GetName()} has {a.GetNumberOfTuples()} tuples for {n} points")
        if f in times:
            tv = g.GetFieldData().GetArray("TimeValue")
            if tv is None or abs(tv.GetValue(0) - times[f]) > 1e-9 * max(1.0, abs(times[f])):
                sys.exit(f"{folder}/{f}: TimeValue {None if tv is None else tv.GetValue(0)} != {times[f]}")
        points += n
    print(f"{folder}: VTK {vtk.vtkVersion.GetVTKVersion()} read {len(files)} VTU files ({points} points in all), "
          f"{len(times)} with TimeValue = PVD time")


for d in sys.argv[1:]:
    check(d)
