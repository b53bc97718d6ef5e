#!/usr/bin/python3
"""Plots the runout of a `geohazard run` (called by the run unless --no-plots).

Usage: plot_run.py DIR

Reads DIR/sph/summary.csv and DIR/sph/deposit_profile.csv and writes beside them:

  sph/runout.png   runout from the toe in +x and -x, the furthest particle and the kinetic
                   energy against time
  sph/deposit.png  the ground, the body before and the deposit after, against x

Needs numpy and matplotlib (on Debian: apt-get install python3-matplotlib); exits with status 1
and a message when they are missing or the files are not there.
"""

import csv
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    sys.exit(f"plot_run.py: {e} (apt-get install python3-matplotlib python3-numpy)")


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]

    def value(text):
        return float(text) if text not in ("", "nan") else np.nan

    return {name: np.array([value(r[k]) for r in body]) for k, name in enumerate(header)}


def column(table, start):
    for name in table:
        if name.startswith(start):
            return table[name]
    raise KeyError(start)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sph = os.path.join(sys.argv[1], "sph")
    try:
        summary = read(os.path.join(sph, "summary.csv"))
        profile = read(os.path.join(sph, "deposit_profile.csv"))
    except OSError as e:
        sys.exit(f"plot_run.py: {e}")
    t = summary["time [s]"]

    fig, (ax, ke) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax.plot(t, column(summary, "runout +x"), label="deposit, +x")
    ax.plot(t, column(summary, "runout -x"), label="deposit, -x")
    front = summary["front position [m]"]
    ax.plot(t, front - front[0], "--", label="furthest particle, +x")
    ax.set_ylabel("runout from the toe [m]")
    ax.legend()
    ax.grid(alpha=0.3)
    ke.plot(t, column(summary, "kinetic energy ["), color="k", label="all bodies")
    runout_ke = [name for name in summary if name.startswith("kinetic energy of the runout")]
    if runout_ke:
        ke.plot(t, summary[runout_ke[0]], "--", color="tab:brown", label="runout bodies (soil)")
        ke.legend()
    ke.set_xlabel("time [s]")
    ke.set_ylabel("kinetic energy [J/m]")
    ke.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(sph, "runout.png"), dpi=120)
    plt.close(fig)

    x = profile["x [m]"]
    fig, ax = plt.subplots(figsize=(9, 4))
    ground = profile["ground [m]"]
    before = profile["surface before [m]"]
    after = profile["surface after [m]"]
    ax.plot(x, ground, color="0.3", label="ground (top of the wall particles)")
    ax.plot(x, before, color="tab:blue", label="surface before")
    ax.plot(x, after, color="tab:red", label="surface after")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("elevation [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(sph, "deposit.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
