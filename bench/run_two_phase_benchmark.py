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

import datetime
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_benchmarks as rb  # noqa: E402  (the runner, CSV columns and formatting)
from doc_section import write_doc_section  # noqa: E402
from run_soil_benchmarks import comparison_arguments, interleaved, runs_table  # noqa: E402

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
    args, threads = comparison_arguments(__doc__.split("\n")[0], DEFAULT_CSV)
    steps = 50 if args.quick else STEPS
    started = datetime.datetime.now()
    rows, triples = interleaved(args, threads, steps, "geohazard-two-phase-bench-",
                                [("two-phase", SOIL_SCENE, SOIL_DP, TWO_PHASE),
                                 ("dry soil", SOIL_SCENE, SOIL_DP, DRY),
                                 ("water", WATER_SCENE, WATER_DP, ())])
    rb.write_csv(args.csv, rows)
    write_doc_section(args.markdown, BEGIN, END, section(rows, args, started, triples))
    print("wrote %s and the two-phase section of %s" % (args.csv, args.markdown))
    return 0 if all(all(x is not None for x in t[1:]) for t in triples) else 1


if __name__ == "__main__":
    sys.exit(main())
