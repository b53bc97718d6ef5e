#!/usr/bin/python3
"""Benchmark of the FEM stage: geostatic stress and steady seepage on the MSW dumpsite section.

Runs `geohazard run bench/dumpsite-fem.prm` (meshes/sites/msw_dumpsite.geo: elastic gravity
loading with degree-2 displacement, CG + AMG; steady saturated-unsaturated seepage with Q1 head,
Picard then Newton) at four mesh sizes from about 1e4 to 1e6 displacement DoFs, on 1 and 2 MPI
ranks (one OpenMP thread per rank), and reports the wall time per DoF of each part and the
log-log slope of wall time against DoFs (the issue's target: at most 1.1 with AMG). Writes
bench/fem_results.csv and its section of docs/performance.md (between the fem-benchmark
markers).

Examples:
  bench/run_fem_benchmark.py                 # the benchmark (a few minutes, idle machine)
  bench/run_fem_benchmark.py --quick         # the two coarsest meshes on one rank: the harness
"""

import argparse
import csv
import datetime
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

from doc_section import write_doc_section

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(REPO, "bench", "dumpsite-fem.prm")
CSV = os.path.join(REPO, "bench", "fem_results.csv")
DOC = os.path.join(REPO, "docs", "performance.md")
BEGIN = "<!-- fem-benchmark:begin (written by bench/run_fem_benchmark.py) -->"
END = "<!-- fem-benchmark:end -->"
# (gmsh size factor, global refinements): the sites' 5 m cells are split into four by the
# quadrilateral recombination, so factor 2 gives about 2e4 DoFs and each refinement four times more.
# One gmsh mesh refined 0-3 times (2e4 to 1.3e6 DoFs): the sizes differ by refinement alone, as the
# issue's "refined to about 1e4, 1e5, 1e6 DoFs" says. Until 2026-12-14 the family was (2, 0),
# (1, 0), (1, 1), (1, 2), i.e. a second gmsh mesh for the upper three sizes (docs/performance.md).
LEVELS = [(2.0, 0), (2.0, 1), (2.0, 2), (2.0, 3)]


def run(binary, ranks, factor, refinements, out):
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks), binary, "run", SCENE, "--quiet",
           "--overwrite", "--output", out, "--set", "fem.mesh_size_factor=%g" % factor,
           "--set", "fem.refinements=%d" % refinements]
    t0 = time.time()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.time() - t0
    with open(os.path.join(out, "run.json")) as f:
        r = json.load(f)["stages"]["fem"]
    s = r["seepage"]
    seepage = s["wall time [s]"]
    return {
        "ranks": ranks, "size_factor": factor, "refinements": refinements,
        "cells": r["cells"], "displacement_dofs": r["displacement dofs"],
        "head_dofs": s["head dofs"], "cg_iterations": r["cg iterations"],
        "seepage_iterations": s["iterations"], "newton_steps": s["newton steps"],
        "wall_geostatic_s": r["wall time solve [s]"],
        "wall_geostatic_amg_s": r["wall time geostatic parts [s]"]["amg"],
        "wall_geostatic_cg_s": r["wall time geostatic parts [s]"]["cg"], "wall_seepage_s": seepage,
        "wall_mesh_s": r["wall time mesh [s]"], "wall_output_s": r["wall time output [s]"],
        "wall_process_s": wall,
    }


def slope(rows, dofs_key, wall_key):
    xs = [math.log(r[dofs_key]) for r in rows]
    ys = [math.log(r[wall_key]) for r in rows]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--binary", default=os.path.join(REPO, "build", "pipelines", "geohazard"))
    p.add_argument("--quick", action="store_true")
    p.add_argument("--repeat", type=int, default=3,
                   help="rounds over all sizes; the shortest wall time of each part is kept")
    a = p.parse_args()
    levels = LEVELS[:2] if a.quick else LEVELS
    ranks_list = [1] if a.quick else [1, 2]
    # The repeats go in rounds over all sizes, so that a slow spell of the machine falls on
    # every size alike instead of on the repeats of one: the slope compares sizes.
    tries = {}
    with tempfile.TemporaryDirectory(prefix="fem-bench-") as tmp:
        for round_ in range(a.repeat):
            for ranks in ranks_list:
                for factor, ref in levels:
                    out = os.path.join(tmp, "np%d-f%g-r%d" % (ranks, factor, ref))
                    row = run(a.binary, ranks, factor, ref, out)
                    tries.setdefault((ranks, factor, ref), []).append(row)
                    print("round %d, ranks %d: %d cells, %d + %d DoFs, geostatic %.2f s, seepage "
                          "%.2f s (%d iterations)" % (
                              round_ + 1, ranks, row["cells"], row["displacement_dofs"],
                              row["head_dofs"], row["wall_geostatic_s"], row["wall_seepage_s"],
                              row["seepage_iterations"]), flush=True)
    rows = []
    for ranks in ranks_list:
        for factor, ref in levels:
            runs = tries[(ranks, factor, ref)]
            row = dict(runs[0])
            # Other load on the machine only lengthens a run: keep the shortest of each part.
            for again in runs[1:]:
                for key in row:
                    if key.startswith("wall_"):
                        row[key] = min(row[key], again[key])
            rows.append(row)
    with open(CSV, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    if a.quick:
        return 0
    lines = [BEGIN, "", "## FEM stage: geostatic stress and steady seepage on the dumpsite",
             "", "Written by `bench/run_fem_benchmark.py` on %s (`bench/fem_results.csv`)." %
             datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), "",
             "`bench/dumpsite-fem.prm` on `meshes/sites/msw_dumpsite.geo` (50 m of waste on 15 m "
             "of alluvium, 415 m wide): elastic gravity loading with degree-2 displacement (CG + "
             "AMG) and steady saturated-unsaturated seepage with Q1 head (heads -1 m and -3 m at "
             "the sides; Picard then Newton, CG / GMRES + AMG). One OpenMP thread per MPI rank. "
             "Wall times from run.json: geostatic = the solve of the gravity loading, seepage = "
             "the whole nonlinear seepage solve; the shortest of %d runs of each size, taken in "
             "rounds over all sizes." % a.repeat,
             "",
             "| ranks | cells | displacement DoFs | head DoFs | CG it. | geostatic [s] | "
             "us/DoF | seepage it. | seepage [s] | us/DoF |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append("| %d | %s | %s | %s | %d | %.2f | %.1f | %d | %.2f | %.1f |" % (
            r["ranks"], format(r["cells"], ","), format(r["displacement_dofs"], ","),
            format(r["head_dofs"], ","), r["cg_iterations"], r["wall_geostatic_s"],
            1e6 * r["wall_geostatic_s"] / r["displacement_dofs"], r["seepage_iterations"],
            r["wall_seepage_s"], 1e6 * r["wall_seepage_s"] / r["head_dofs"]))
    lines += ["", "Log-log slope of wall time against DoFs (target <= 1.1):", ""]
    for ranks in ranks_list:
        sel = [r for r in rows if r["ranks"] == ranks]
        lines.append("- %d rank%s: geostatic %.3f (of it: AMG set-up %.3f, CG %.3f), seepage %.3f"
                     % (ranks, "" if ranks == 1 else "s",
                        slope(sel, "displacement_dofs", "wall_geostatic_s"),
                        slope(sel, "displacement_dofs", "wall_geostatic_amg_s"),
                        slope(sel, "displacement_dofs", "wall_geostatic_cg_s"),
                        slope(sel, "head_dofs", "wall_seepage_s")))
        if a.repeat > 1:
            # The slope of each round alone, whose sizes ran with the machine in one state.
            per_round = [slope([tries[(ranks, f, ref)][k] for f, ref in levels],
                               "displacement_dofs", "wall_geostatic_s") for k in range(a.repeat)]
            lines.append("  - geostatic slope of each round alone: %s (median %.3f)" % (
                ", ".join("%.3f" % x for x in per_round), statistics.median(per_round)))
    lines += ["", END]
    write_doc_section(DOC, BEGIN, END, "\n".join(lines))
    print("wrote %s and %s" % (CSV, DOC))
    return 0


if __name__ == "__main__":
    sys.exit(main())
