#!/usr/bin/python3
"""Benchmark of flow and solute transport (sph.modules = transport, flow = darcy) against water.

Runs the Henry problem of `pipelines/scenes/henry.prm` (the 2 m x 1 m coastal aquifer, the
density-dependent Darcy flow solved implicitly once per step and the solute in explicit
sub-steps) at dp = 1/140 m (39,200 medium particles) and the water case of
bench/run_benchmarks.py (`bench/dambreak-val2d.prm`, dp = 1/134 m: 39,950 particles), each for a
fixed number of steps on 1 and 2 threads, interleaved (transport, water, repeated --repeat
times; the fastest run of each is kept). Issue 21's target: flow-and-transport particle-steps per
second at least 0.5 of water's at the same particle and thread count. Writes its section of
docs/performance.md (between the transport markers) and bench/transport_results.csv (the
columns of bench/results.csv).

Examples:
  bench/run_transport_benchmark.py                 # the benchmark (a few minutes, idle machine)
  bench/run_transport_benchmark.py --quick         # 50 steps, 1 thread, once: the harness
"""

import datetime
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_benchmarks as rb  # noqa: E402  (the runner, CSV columns and formatting)
from doc_section import write_doc_section  # noqa: E402
from run_soil_benchmarks import comparison_arguments, interleaved, runs_table  # noqa: E402

REPO = rb.REPO
TRANSPORT_SCENE = os.path.join(REPO, "pipelines", "scenes", "henry.prm")
WATER_SCENE = rb.SCENE
DEFAULT_CSV = os.path.join(REPO, "bench", "transport_results.csv")
BEGIN = "<!-- transport-benchmark:begin (written by bench/run_transport_benchmark.py) -->"
END = "<!-- transport-benchmark:end -->"
TRANSPORT_DP, WATER_DP, STEPS = 1.0 / 140, 1.0 / 134, 400
QUIET = ("output.visual_interval=0",)
TARGET_RATIO = 0.5


def section(rows, args, started, pairs):
    out = [BEGIN, "", "## Flow and solute transport against water", ""]
    out.append("Written by `bench/run_transport_benchmark.py` on %s; binary `%s`, git revision "
               "%s; machine: %s." % (started.strftime("%Y-%m-%d %H:%M"),
                                     rb.shown_path(args.binary),
                                     next((r["git revision"] for r in rows if r["git revision"]),
                                          "unknown"), rb.machine()))
    out.append("")
    out.append("Transport: the Henry problem (`pipelines/scenes/henry.prm`) at dp = 1/140 m, "
               "the freshwater head of the density-dependent Darcy flow solved once per step "
               "(sparse LU; its factors kept while the viscosity is constant), the solute in "
               "SSP Runge-Kutta sub-steps at the positivity limit of its own. Water: "
               "`bench/dambreak-val2d.prm` at the spacing with the same particle count. %d steps "
               "each, no output in the loop; the rate is particles (medium and wall) times steps "
               "over the loop's wall time less its output time. Interleaved %d times; the "
               "fastest run of each is shown." % (STEPS if not args.quick else 50, args.repeat))
    out.append("")
    out += runs_table(rows)
    out.append("")
    out.append("| threads | transport / water | target transport / water ≥ %.1f |"
               % TARGET_RATIO)
    out.append("|---:|---:|---|")
    for threads, transport, water in pairs:
        if transport is None or water is None:
            out.append("| %d | – | not measured |" % threads)
            continue
        r = transport["particle-steps per second"] / water["particle-steps per second"]
        out.append("| %d | %.2f | %s |" % (threads, r, rb.status(r >= TARGET_RATIO)))
    out.append("")
    out.append("Raw figures of every run: `bench/transport_results.csv`.")
    out.append("")
    out.append(END)
    return "\n".join(out) + "\n"


def main():
    args, threads = comparison_arguments(__doc__.split("\n")[0], DEFAULT_CSV)
    steps = 50 if args.quick else STEPS
    started = datetime.datetime.now()
    rows, pairs = interleaved(args, threads, steps, "geohazard-transport-bench-",
                              [("transport", TRANSPORT_SCENE, TRANSPORT_DP, QUIET),
                               ("water", WATER_SCENE, WATER_DP, ())])
    rb.write_csv(args.csv, rows)
    write_doc_section(args.markdown, BEGIN, END, section(rows, args, started, pairs))
    print("wrote %s and the transport section of %s" % (args.csv, args.markdown))
    return 0 if all(all(x is not None for x in t[1:]) for t in pairs) else 1


if __name__ == "__main__":
    sys.exit(main())
