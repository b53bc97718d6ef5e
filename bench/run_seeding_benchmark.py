#!/usr/bin/python3
"""Benchmark of the coupling stage: seeding and mapping about 1e6 SPH particles from a mesh of
about 1e5 cells.

Runs `geohazard run bench/seeding.prm` (the MSW dumpsite section, gmsh size factor 1.05 and two
global refinements: about 1e5 degree-2 cells, elastic gravity loading; then about 1e6 particles
seeded in the waste at dp = 0.099 m with the effective stress of the quadrature points of the
cell that holds each) on 1 and 2 OpenMP threads, and reports the coupling stage's wall time from
run.json: reading the FEM state, seeding and mapping, writing the particle file (HDF5 and VTP).
The issue's target: seeding and mapping of 1e6 particles from 1e5 cells in under 20 s on 2 cores.
Writes bench/seeding_results.csv and its section of docs/performance.md (between the
seeding-benchmark markers).

Examples:
  bench/run_seeding_benchmark.py             # the benchmark (about 2 minutes, idle machine)
  bench/run_seeding_benchmark.py --quick     # one run on one thread: the harness
"""

import argparse
import csv
import datetime
import json
import os
import subprocess
import sys
import tempfile

from doc_section import write_doc_section

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(REPO, "bench", "seeding.prm")
CSV = os.path.join(REPO, "bench", "seeding_results.csv")
DOC = os.path.join(REPO, "docs", "performance.md")
BEGIN = "<!-- seeding-benchmark:begin (written by bench/run_seeding_benchmark.py) -->"
END = "<!-- seeding-benchmark:end -->"
PARTS = [("read_s", "wall time reading the FEM state [s]"),
         ("seed_map_s", "wall time seeding and mapping [s]"),
         ("write_s", "wall time writing the particles [s]"),
         ("coupling_s", "wall time [s]")]


def run(binary, threads, out):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    subprocess.run([binary, "run", SCENE, "--quiet", "--overwrite", "--output", out], env=env,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with open(os.path.join(out, "run.json")) as f:
        stages = json.load(f)["stages"]
    fem, coupling = stages["fem"], stages["coupling"]
    row = {"threads": threads, "cells": fem["cells"], "particles": coupling["particles"]}
    for key, name in PARTS:
        row[key] = coupling[name]
    return row


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--binary", default=os.path.join(REPO, "build", "pipelines", "geohazard"))
    p.add_argument("--repeat", type=int, default=3, help="runs per thread count (shortest kept)")
    p.add_argument("--quick", action="store_true", help="one run on one thread, no doc update")
    a = p.parse_args()
    threads_list = [1] if a.quick else [1, 2]
    repeat = 1 if a.quick else a.repeat
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        # Rounds over the thread counts, so that each count meets the machine in each state.
        best = {}
        for _ in range(repeat):
            for t in threads_list:
                r = run(a.binary, t, os.path.join(tmp, "seeding"))
                if t not in best or r["seed_map_s"] < best[t]["seed_map_s"]:
                    best[t] = r
        rows = [best[t] for t in threads_list]
    with open(CSV, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print("%d thread(s): %d cells, %d particles, seeding and mapping %.3f s, coupling stage "
              "%.3f s" % (r["threads"], r["cells"], r["particles"], r["seed_map_s"],
                          r["coupling_s"]))
    if a.quick:
        return 0
    lines = [BEGIN, "", "## Coupling: seeding and mapping 1e6 particles", "",
             "Written by `bench/run_seeding_benchmark.py` on %s (`bench/seeding_results.csv`)." %
             datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), "",
             "`bench/seeding.prm`: the dumpsite section (`meshes/sites/msw_dumpsite.geo`, gmsh "
             "size factor 1.05, two global refinements, degree-2 cells), elastic gravity loading, "
             "then the waste seeded at dp = 0.099 m, each particle taking the effective stress of "
             "the quadrature points of the cell that holds it (point location through a cell "
             "grid). Wall times of the coupling stage from run.json, the shortest of %d runs per "
             "thread count, taken in rounds. Target: seeding and mapping under 20 s on 2 cores."
             % repeat, "",
             "| threads | cells | particles | read FEM state [s] | seed and map [s] | "
             "write particles [s] | coupling stage [s] |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append("| %d | %s | %s | %.3f | %.3f | %.3f | %.3f |" % (
            r["threads"], format(r["cells"], ","), format(r["particles"], ","), r["read_s"],
            r["seed_map_s"], r["write_s"], r["coupling_s"]))
    lines += ["", END]
    write_doc_section(DOC, BEGIN, END, "\n".join(lines))
    print("wrote %s and %s" % (CSV, DOC))
    return 0


if __name__ == "__main__":
    sys.exit(main())
