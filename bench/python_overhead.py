#!/usr/bin/env python3
"""What the Python module costs over the command line (issue 24): the same points converted by
`cloud2cad convert FILE -o OUT.brep` and by cloud2cad.convert(numpy array) + write(OUT.brep),
alternating, median of --runs each. The CLI's time is given whole (process, file read) and
without its read (its report's "read" timing), which is what the array route skips. Usage
(after ./scripts/build):

    PYTHONPATH=build/release/python python3 bench/python_overhead.py SCAN [--runs 3]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import cloud2cad

root = pathlib.Path(__file__).resolve().parents[1]
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("scan", type=pathlib.Path)
parser.add_argument("--runs", type=int, default=3)
parser.add_argument("--cli", default=str(root / "build/release/apps/cloud2cad/cloud2cad"))
args = parser.parse_args()

scan = cloud2cad.read(args.scan)
points = np.array(scan.points)  # a user's own array, not the reader's
normals = None if scan.normals is None else np.array(scan.normals)
cli_s, cli_no_read_s, py_s, py_convert_s, labels = [], [], [], [], []
with tempfile.TemporaryDirectory() as tmp:
    for run in range(args.runs):
        out = pathlib.Path(tmp) / ("cli%d.brep" % run)
        t = time.perf_counter()
        subprocess.run([args.cli, "--quiet", "convert", str(args.scan), "-o", str(out),
                        "--labels", str(out.with_suffix(".txt")),
                        "--report", str(out.with_suffix(".json"))], check=True)
        cli_s.append(time.perf_counter() - t)
        timings = json.loads(out.with_suffix(".json").read_text())["timings"]
        cli_no_read_s.append(cli_s[-1] - timings["read"])
        t = time.perf_counter()
        result = cloud2cad.convert(points, normals=normals)
        py_convert_s.append(time.perf_counter() - t)
        result.write(pathlib.Path(tmp) / ("py%d.brep" % run), pathlib.Path(tmp) / ("py%d.txt" % run),
                     pathlib.Path(tmp) / ("py%d.json" % run))
        py_s.append(time.perf_counter() - t)
        same = np.array_equal(result.labels, np.loadtxt(out.with_suffix(".txt"), dtype=np.int32))
        labels.append(same)
cli, py = statistics.median(cli_no_read_s), statistics.median(py_s)
print("%s: %d points, %d runs" % (args.scan.name, len(points), args.runs))
print("  CLI file -> BREP, labels, report  median %.2f s  (%s)" % (
    statistics.median(cli_s), ", ".join("%.2f" % s for s in cli_s)))
print("  the same less the CLI's read      median %.2f s" % cli)
print("  Python array -> the same files   median %.2f s  (%s)" % (
    py, ", ".join("%.2f" % s for s in py_s)))
print("  Python convert alone              median %.2f s" % statistics.median(py_convert_s))
print("  Python / CLI less its read %.3f; labels identical in %d of %d runs" % (
    py / cli, sum(labels), len(labels)))
sys.exit(0 if all(labels) else 1)
