#!/usr/bin/python3
"""Benchmark of the two-phase soil (sph.soil.pore_pressure = consolidating) against water.

Runs the Terzaghi column of `pipelines/scenes/terzaghi.prm` widened to a saturated block of
4 m x 1 m (dp = 0.01 m: 40,000 soil particles, its water table at the top, the Darcy flow in
explicit sub-steps), the same block dry (`pore_pressure = none`: the soil module alone), and
the water case of bench/run_benchmarks.py (`bench/dambreak-val2d.prm`, dp = 1/134 m: 39,950
particles), each for a fixed number of steps on 1 and 2 threads, interleaved (two-phase, dry,
water, repeated --repeat times; the fastest run of each is kept). Issue 20's target: two-phase
particle-steps per second at least 0.4 of water's at the same particle and thread count.
Writes its section of docs/performance.md (between the two-phase markers) and
bench/two_phase_results.csv (the columns of bench/results.csv).

Examples:
  bench/run_two_phase_benchmark.py                 # the benchmark (a few minutes, idle machine)
  bench/run_two_phase_benchmark.py --quick         # 50 steps, 1 thread, once: the harness
"""

import argparse
import datetime
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_benchmarks as rb  # noqa: E402  (the runner, CSV columns and formatting)
from doc_section import write_doc_section  # noqa: E402
from run_soil_benchmarks import fastest, run, runs_table  # noqa: E402

REPO = rb.REPO
SOIL_SCENE = os.path.join(REPO, "pipelines", "scenes", "terzaghi.prm")
WATER_SCENE = rb.SCENE
DEFAULT_CSV = os.path.join(REPO, "bench", "two_phase_results.csv")
BEGIN = "<!-- two-phase-benchmark:begin (written by bench/run_two_phase_benchmark.py) -->"
END = "<!-- two-phase-benchmark:end -->"
SOIL_DP, WATER_DP, STEPS = 0.01, 1.0 / 134, 400
BLOCK = ("geometry.tank=0, 0, 4, 1.2", "geometry.fluid=0, 0, 4, 1", "sph.soil.surface_pressure=0",
         "output.visual_interval=0")
TWO_PHASE = BLOCK + ("sph.soil.pore_pressure=consolidating", "sph.soil.water_table=1")
DRY = BLOCK + ("sph.soil.pore_pressure=none",)
TARGET_RATIO = 0.4


def section(rows, args, started, triples):
    out = [BEGIN, "", "## Two-phase soil (consolidating) against dry soil and water", ""]
    out.append("Written by `bench/run_two_phase_benchmark.py` on %s; binary `%s`, git revision "
               "%s; machine: %s." % (started.strftime("%Y-%m-%d %H:%M"),
                                     rb.shown_path(args.binary),
                                     next((r["git revision"] for r in rows if r["git revision"]),
                                          "unknown"), rb.machine()))
    out.append("")
    out.append("Two-phase: the Terzaghi scene's elastic soil widened to a saturated block of 4 m x "
               "1 m at dp = 0.01 m, its water table at the top (`sph.soil.water_table`), "
               "`pore_pressure = consolidating` (k = 8.3e-4 m/s, K_f = 1e8 Pa: the Darcy flow "
               "in explicit sub-steps of each step, one pair loop each), free-slip walls. Dry: "
               "the same block with `pore_pressure = none`. Water: `bench/dambreak-val2d.prm` at "
               "the spacing with the same particle count. %d steps each, no output in the loop; "
               "the rate is particles (moving and wall) times steps over the loop's wall time "
               "less its output time. Interleaved %d times; the fastest run of each is shown."
               % (STEPS if not args.quick else 50, args.repeat))
    out.append("")
    out += runs_table(rows)
    out.append("")
    out.append("| threads | two-phase / water | two-phase / dry soil | target two-phase / water "
               "≥ %.1f |" % TARGET_RATIO)
    out.append("|---:|---:|---:|---|")
    for threads, two, dry, water in triples:
        if two is None or water is None or dry is None:
            out.append("| %d | – | – | not measured |" % threads)
            continue
        r_w = two["particle-steps per second"] / water["particle-steps per second"]
        r_d = two["particle-steps per second"] / dry["particle-steps per second"]
        out.append("| %d | %.2f | %.2f | %s |" % (threads, r_w, r_d, rb.status(r_w >= TARGET_RATIO)))
    out.append("")
    out.append("Raw figures of every run: `bench/two_phase_results.csv`.")
    out.append("")
    out.append(END)
    return "\n".join(out) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--binary", default=rb.DEFAULT_BINARY)
    p.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    p.add_argument("--quick", action="store_true", help="50 steps, 1 thread, once")
    p.add_argument("--markdown", default=rb.DEFAULT_MARKDOWN)
    p.add_argument("--csv", default=DEFAULT_CSV)
    p.add_argument("--repeat", type=int, default=2)
    args = p.parse_args()
    threads = [int(t) for t in args.threads.split(",")]
    steps = STEPS
    if args.quick:
        threads, steps, args.repeat = [1], 50, 1
    started = datetime.datetime.now()
    rows, triples = [], []
    with tempfile.TemporaryDirectory(prefix="geohazard-two-phase-bench-") as work:
        for T in threads:
            tries = {"two-phase": [], "dry soil": [], "water": []}
            for _ in range(args.repeat):
                tries["two-phase"].append(run(args.binary, work, SOIL_SCENE, "two-phase", SOIL_DP,
                                              steps, T, TWO_PHASE))
                tries["dry soil"].append(run(args.binary, work, SOIL_SCENE, "dry soil", SOIL_DP,
                                             steps, T, DRY))
                tries["water"].append(run(args.binary, work, WATER_SCENE, "water", WATER_DP, steps,
                                          T))
            best = [fastest(tries[k]) for k in ("two-phase", "dry soil", "water")]
            rows += best
            triples.append((T,) + tuple(b if rb.succeeded(b) else None for b in best))
    rb.write_csv(args.csv, rows)
    write_doc_section(args.markdown, BEGIN, END, section(rows, args, started, triples))
    print("wrote %s and the two-phase section of %s" % (args.csv, args.markdown))
    return 0 if all(all(x is not None for x in t[1:]) for t in triples) else 1


if __name__ == "__main__":
    sys.exit(main())
