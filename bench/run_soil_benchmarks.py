#!/usr/bin/python3
"""Benchmark of the SPH soil module on the Bui et al. (2008) collapse, against water.

Runs `geohazard run pipelines/scenes/bui-collapse.prm` (Drucker-Prager soil) at about 40k and
160k particles and `geohazard run bench/dambreak-val2d.prm` (water, the CaseDambreakVal2D of
bench/run_benchmarks.py) at the same particle counts, each for a fixed number of steps on 1 and
2 threads, and compares the particle-steps per second: the issue's target is soil at least half
of water at the same particle count and thread count. Writes its section of docs/performance.md
(between the soil-benchmark markers; the water section of run_benchmarks.py is left as it is)
and bench/soil_results.csv (one row per run, the columns of bench/results.csv).

The slide into water (`pipelines/scenes/slide-into-water.prm`, dp = 0.01 m, from release to
0.7 s, past its impact) is timed on its own after them.

The two-body case is `pipelines/scenes/water-on-soil.prm`: a water body over a soil body in
contact along the whole interface (the water:soil interaction's cross lists and pair terms in
every step), at the same particle counts; its rate is set beside the water and soil rates.

Particle spacings: dp must divide the Bui tank (0.5 m x 0.16 m) and column (0.2 m x 0.1 m), so
dp = 0.02 m / n; n = 27 gives 39,789 particles and n = 55 gives 158,033. The water tank (4 m x
3 m) takes dp = 1 m / m; m = 134 gives 39,950 and m = 276 gives 160,650. The two-body tank
(0.4 m x 1.2 m, the interface at 0.5 m) takes dp = 0.1 m / k; k = 30 gives about 41,000
particles (each body with its own copy of the walls) and k = 60 about 154,000.

Examples:
  bench/run_soil_benchmarks.py                    # the benchmark (a few minutes, idle machine)
  bench/run_soil_benchmarks.py --quick            # 40k only, 50 steps, 1 thread: the harness
  bench/run_soil_benchmarks.py --threads 1 --binary build-c/pipelines/geohazard
  bench/run_soil_benchmarks.py --repeat 1         # each pair once (faster, noisier)

Each soil run is followed by its water run, and the pair is repeated (--repeat, default 3); the
fastest run of each is kept. On a shared virtual machine a single run of either varies by 20 %
and more from one minute to the next, and the interleaving puts the two halves of a ratio
under the same conditions.

Wall times are only meaningful on an otherwise idle machine: each row records the CPU load of
other processes during the run ('other load'), as run_benchmarks.py does.
"""

import argparse
import datetime
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_benchmarks as rb  # noqa: E402  (the runner, CSV columns and formatting)
from doc_section import write_doc_section  # noqa: E402

REPO = rb.REPO
SOIL_SCENE = os.path.join(REPO, "pipelines", "scenes", "bui-collapse.prm")
WATER_SCENE = rb.SCENE
TWO_BODY_SCENE = os.path.join(REPO, "pipelines", "scenes", "water-on-soil.prm")
SLIDE_SCENE = os.path.join(REPO, "pipelines", "scenes", "slide-into-water.prm")
# The slide into water at dp = 0.01 m (12,582 particles) from release to 0.7 s, past its impact
# at 0.52 s: the rate over a run in which the bodies meet, part of it without contact.
SLIDE = (0.01, ("sph.end_time=0.7", "output.visual_interval=0"))
DEFAULT_CSV = os.path.join(REPO, "bench", "soil_results.csv")
BEGIN = "<!-- soil-benchmark:begin (written by bench/run_soil_benchmarks.py) -->"
END = "<!-- soil-benchmark:end -->"
# (label, soil dp, water dp, two-body dp, steps)
LEVELS = [("40k", 0.02 / 27, 1.0 / 134, 0.1 / 30, 400),
          ("160k", 0.02 / 55, 1.0 / 276, 0.1 / 60, 100)]
TARGET_RATIO = 0.5  # soil particle-steps/s >= half of water's


def run(binary, workdir, scene, material, dp, steps, threads, extra=()):
    rb.SCENE = scene
    row = rb.run_one(binary, workdir, material, dp, steps, threads, extra)
    row["run"] = material
    return row


def comparison_arguments(description, default_csv, repeat=2):
    """The command line of a benchmark that compares a module's rate with water's: the binary,
    the thread counts, --quick (50 steps, 1 thread, once), the markdown and CSV files, the
    repeats. Returns the arguments and the thread counts."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--binary", default=rb.DEFAULT_BINARY)
    p.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    p.add_argument("--quick", action="store_true", help="50 steps, 1 thread, once")
    p.add_argument("--markdown", default=rb.DEFAULT_MARKDOWN)
    p.add_argument("--csv", default=default_csv)
    p.add_argument("--repeat", type=int, default=repeat)
    args = p.parse_args()
    threads = [int(t) for t in args.threads.split(",")]
    if args.quick:
        threads, args.repeat = [1], 1
    return args, threads


def interleaved(args, threads, steps, prefix, cases):
    """Runs cases, (label, scene, dp, extra settings) each, for steps steps on each thread
    count, one after the other, args.repeat times; returns the fastest run of each (rows) and
    per thread count the tuple (threads, the fastest of each case or None where it failed)."""
    rows, groups = [], []
    with tempfile.TemporaryDirectory(prefix=prefix) as work:
        for T in threads:
            tries = {label: [] for label, _, _, _ in cases}
            for _ in range(args.repeat):
                for label, scene, dp, extra in cases:
                    tries[label].append(run(args.binary, work, scene, label, dp, steps, T, extra))
            best = [fastest(tries[label]) for label, _, _, _ in cases]
            rows += best
            groups.append((T,) + tuple(b if rb.succeeded(b) else None for b in best))
    return rows, groups


def fastest(tries):
    """The run with the highest rate among those that succeeded (else the first), with the
    number of runs it was chosen from."""
    done = [r for r in tries if rb.succeeded(r)]
    best = max(done, key=lambda r: r["particle-steps per second"]) if done else tries[0]
    best["repeats"] = len(tries)
    return best


def runs_table(rows, first="run"):
    """Markdown lines of a table of runs: one row per run, the rate and its cost."""
    out = ["| %s | dp [m] | particles | threads | steps | loop [s] | particle-steps/s | "
           "cost per particle-step [ns] | other load [cores] |" % first,
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if not rb.succeeded(r):
            out.append("| %s | %.6g | – | %d | – | – | run failed (%s) | – | – |"
                       % (r["run"], r["dp [m]"], r["threads"], r["termination"]))
            continue
        out.append("| %s | %.6g | {:,} | %d | %d | %.2f | %s | %.0f | %s |".format(r["particles"])
                   % (r["run"], r["dp [m]"], r["threads"], r["steps"], r["wall time loop [s]"],
                      rb.mega(r["particle-steps per second"]), r["cost per particle-step [ns]"],
                      rb.fmt(r["other processes' CPU load [cores]"], "%.2f")))
    return out


def section(rows, args, started, pairs):
    out = [BEGIN, "", "## SPH soil: the Bui et al. (2008) collapse against water", ""]
    out.append("Written by `bench/run_soil_benchmarks.py` on %s; binary `%s`, git revision %s; "
               "machine: %s." % (started.strftime("%Y-%m-%d %H:%M"), rb.shown_path(args.binary),
                                  next((r["git revision"] for r in rows if r["git revision"]),
                                       "unknown"), rb.machine()))
    out.append("")
    out.append(
        "Soil: `pipelines/scenes/bui-collapse.prm` (Drucker-Prager, plane-strain match, artificial "
        "viscosity and stress, no-slip dummy walls, Wendland C2 with h = 1.5 dp) from its K0 "
        "state, for a fixed number of steps from release. Water: `bench/dambreak-val2d.prm`, the "
        "scene of the section above, at the spacing that gives the same particle count. Both "
        "write no files inside the loop. The rate is particles (moving and wall) times steps over "
        "the time loop's wall time less its output time, as in the water section; on 2 threads "
        "it is wall-clock time. Each soil run was followed by its water run, %d times over; "
        "the fastest run of each is shown. 'Other load' is the CPU other processes took during "
        "the run, in "
        "cores: figures with more than %.1f core of other load were measured on a shared "
        "machine and are slower than an idle one would give." % (args.repeat, rb.BUSY_WARNING))
    out.append("")
    out += runs_table(rows, "material")
    out.append("")
    out.append("| particles (soil / water) | threads | soil particle-steps/s | water "
               "particle-steps/s | soil / water | target ≥ %.1f |" % TARGET_RATIO)
    out.append("|---|---:|---:|---:|---:|---|")
    for label, threads, soil, water, _ in pairs:
        if soil is None or water is None:
            out.append("| %s | %d | – | – | – | not measured |" % (label, threads))
            continue
        ratio = soil["particle-steps per second"] / water["particle-steps per second"]
        out.append("| {:,} / {:,} | %d | %s | %s | %.2f | %s |".format(
            soil["particles"], water["particles"]) % (
            threads, rb.mega(soil["particle-steps per second"]),
            rb.mega(water["particle-steps per second"]), ratio,
            rb.status(ratio >= TARGET_RATIO)))
    out.append("")
    out.append("Two bodies: `pipelines/scenes/water-on-soil.prm`, a water body over a soil body "
               "(elastic), in contact along the whole interface, so that every step builds the "
               "cross lists and evaluates the water:soil pair terms; run after the soil and water "
               "runs of the same case.")
    out.append("")
    out.append("| particles (two bodies / water) | threads | two-body particle-steps/s | water "
               "particle-steps/s | soil particle-steps/s | two bodies / water |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for label, threads, soil, water, both in pairs:
        if both is None or water is None or soil is None:
            out.append("| %s | %d | – | – | – | not measured |" % (label, threads))
            continue
        out.append("| {:,} / {:,} | %d | %s | %s | %s | %.2f |".format(
            both["particles"], water["particles"]) % (
            threads, rb.mega(both["particle-steps per second"]),
            rb.mega(water["particle-steps per second"]),
            rb.mega(soil["particle-steps per second"]),
            both["particle-steps per second"] / water["particle-steps per second"]))
    slides = [r for r in rows if r["run"] == "slide"]
    if slides:
        out.append("")
        out.append("Soil into water: `pipelines/scenes/slide-into-water.prm` at dp = %g m from "
                   "release to 0.7 s, past the slide's impact at 0.52 s (the fastest of the "
                   "repeats on each thread count)." % SLIDE[0])
        out.append("")
        out.append("| particles | threads | steps | loop [s] | particle-steps/s | "
                   "cost per particle-step [ns] | other load [cores] |")
        out.append("|---:|---:|---:|---:|---:|---:|---:|")
        for r in slides:
            if not rb.succeeded(r):
                out.append("| – | %d | – | – | run failed (%s) | – | – |"
                           % (r["threads"], r["termination"]))
                continue
            out.append("| {:,} | %d | %d | %.2f | %s | %.0f | %s |".format(r["particles"])
                       % (r["threads"], r["steps"], r["wall time loop [s]"],
                          rb.mega(r["particle-steps per second"]),
                          r["cost per particle-step [ns]"],
                          rb.fmt(r["other processes' CPU load [cores]"], "%.2f")))
    out.append("")
    out.append("Raw figures of every run: `bench/soil_results.csv`.")
    out.append("")
    out.append(END)
    return "\n".join(out) + "\n"


def write_section(path, text):
    """Replaces the soil section of path (or appends it), leaving the rest as it is."""
    write_doc_section(path, BEGIN, END, text)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--binary", default=rb.DEFAULT_BINARY)
    p.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    p.add_argument("--quick", action="store_true", help="40k only, 50 steps, 1 thread")
    p.add_argument("--markdown", default=rb.DEFAULT_MARKDOWN)
    p.add_argument("--csv", default=DEFAULT_CSV)
    p.add_argument("--repeat", type=int, default=3,
                   help="soil/water pairs per case, interleaved; the fastest of each is kept")
    args = p.parse_args()
    if args.repeat < 1:
        p.error("--repeat must be at least 1")
    threads = [int(t) for t in args.threads.split(",")]
    levels = LEVELS
    if args.quick:
        levels, threads = [LEVELS[0][:4] + (50,)], [1]
    started = datetime.datetime.now()
    rows, pairs = [], []
    with tempfile.TemporaryDirectory(prefix="geohazard-soil-bench-") as work:
        for label, dp_soil, dp_water, dp_both, steps in levels:
            for T in threads:
                tries = {"soil": [], "water": [], "water+soil": []}
                for _ in range(args.repeat):
                    tries["soil"].append(run(args.binary, work, SOIL_SCENE, "soil", dp_soil,
                                             steps, T))
                    tries["water"].append(run(args.binary, work, WATER_SCENE, "water", dp_water,
                                              steps, T))
                    tries["water+soil"].append(run(args.binary, work, TWO_BODY_SCENE,
                                                   "water+soil", dp_both, steps, T))
                soil, water, both = (fastest(tries[m]) for m in ("soil", "water", "water+soil"))
                rows += [soil, water, both]
                pairs.append((label, T, soil if rb.succeeded(soil) else None,
                              water if rb.succeeded(water) else None,
                              both if rb.succeeded(both) else None))
        if not args.quick:
            for T in threads:
                rows.append(fastest([run(args.binary, work, SLIDE_SCENE, "slide", SLIDE[0], 0, T,
                                         SLIDE[1]) for _ in range(args.repeat)]))
    rb.write_csv(args.csv, rows)
    write_section(args.markdown, section(rows, args, started, pairs))
    print("wrote %s and the soil section of %s" % (args.csv, args.markdown))
    return 0 if all(s and w and b for _, _, s, w, b in pairs) else 1


if __name__ == "__main__":
    sys.exit(main())
