#!/usr/bin/python3
"""Plots the tables that `geohazard verify` writes.

Usage: plot_verification.py DIR

Reads the CSV tables in DIR and writes PNG plots next to them:

  dam-break.csv                      -> dam-break-error.png   (error against wall time)
  dam-break-fronts.csv (+ dam-break-experiments.csv)
                                     -> dam-break-fronts.png  (front Z(T) against experiment)
  dam-break-residual.csv             -> dam-break-residual.png (back-wall height H(tau))
  hydrostatic.csv                    -> hydrostatic-error.png (error against wall time)
  bui-collapse-profile.csv           -> bui-collapse-profile.png (final free surface per dp)
  bui-collapse-failure-line.csv      -> bui-collapse-failure-line.png (failure line against time)
  vertical-cut.csv                   -> vertical-cut.png (crest displacement at 0.8, 1.2 H_c)
  k0-column-profile.csv              -> k0-column-profile.png (stress errors against depth)
  column-collapse.csv                -> column-collapse.png (run-out two ways and wall height
                                        against a, with Lube et al. 2005) and
                                        column-collapse-error.png (error against wall time per a)
  column-collapse-rough-separation.csv  the same for the rough base with separation
  column-collapse-mu-i.csv           the same with the mu(I) rheology
  terzaghi.csv                       -> terzaghi.png (U(T_v) from the pore pressure and the
                                        settlement, and the isochrones, against the series)
  ogata-banks-profile.csv            -> ogata-banks-profile.png (c(x) at the finest level of
                                        each variant against the closed form)
  henry-isochlors.csv, henry-open-sea-isochlors.csv
                                     -> the same .png (the 0.25, 0.5, 0.75 isochlors of the finest
                                        level against the Fourier-Galerkin solution)
  convection-onset.csv               -> convection-onset-error.png (the growth and the decay
                                        rate's error against run time)
  unsaturated-column.csv             -> unsaturated-column-error.png (the steady and the
                                        transient heads' and the solute front's error against
                                        run time)
  any other *.csv with a 'wall [s]' column and a column whose name contains 'error'
                                     -> <name>-error.png

Tables that are absent are skipped silently. Needs numpy and matplotlib (on Debian:
apt-get install python3-matplotlib); exits with status 1 and a message when they are missing.
"""

import csv
import glob
import os
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker
except ImportError as e:  # pragma: no cover - depends on the interpreter
    sys.stderr.write(
        "plot_verification.py: matplotlib missing (or numpy): %s\n"
        "  interpreter: %s\n"
        "  install python3-matplotlib, or run the script with a python3 that has it, e.g.\n"
        "  /usr/bin/python3 %s DIR\n" % (e, sys.executable, sys.argv[0])
    )
    sys.exit(1)

# Targets stated in pipelines/verify/*.cc.
DAM_BREAK_TARGET = 0.05
HYDROSTATIC_TARGET = 0.01
SETUP_NAMES = {0: "Martin & Moyce (1952)", 1: "Koshizuka & Oka (1996)"}
KNOWN_TABLES = {"dam-break.csv", "dam-break-fronts.csv", "dam-break-experiments.csv",
                "dam-break-residual.csv",
                "hydrostatic.csv", "fem-slope.csv", "bui-collapse-profile.csv",
                "bui-collapse-failure-line.csv",
                "fem-charny.csv", "fem-kozeny.csv", "k0-column-profile.csv",
                "column-collapse.csv", "column-collapse-rough-separation.csv",
                "column-collapse-mu-i.csv",
                "ogata-banks-profile.csv", "henry-isochlors.csv", "henry-open-sea-isochlors.csv",
                "convection-onset.csv", "unsaturated-column.csv"}
# Bui et al. (2008) (verification_cases.md): the quoted experimental toe and phi.
BUI_TOE_BAND = (0.30, 0.35)
BUI_PHI = 19.8
VERTICAL_CUT_STANDS, VERTICAL_CUT_FAILS = 0.05, 0.10
# K0 column (pipelines/verify/k0_column.cc): 2 % below the top three particle layers.
K0_TARGET, K0_TOP_LAYERS = 0.02, 3
# Errors this large are the C++ drivers' stand-in for "undefined" (NaN front, failed run).
UNDEFINED_ERROR = 1e100


def split_header(line):
    """Splits a header line on commas outside parentheses.

    The C++ writer does not quote its header, and some names hold commas inside parentheses,
    e.g. 'setup (0 Martin-Moyce, 1 Koshizuka-Oka)'. A quoted header (RFC 4180) is read as CSV."""
    if '"' in line:
        return [n.strip() for n in next(csv.reader([line]))]
    names, depth, cur = [], 0, ""
    for ch in line:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth = max(depth - 1, 0)
        if ch == "," and depth == 0:
            names.append(cur.strip())
            cur = ""
        else:
            cur += ch
    names.append(cur.strip())
    return names


class Table:
    def __init__(self, path):
        self.path = path
        with open(path) as f:
            header = f.readline().rstrip("\r\n")
            rows = []
            for line in f:
                line = line.strip()
                if not line:
                    continue
                rows.append([float(v) for v in line.split(",")])
        self.data = np.array(rows, dtype=float) if rows else np.zeros((0, 0))
        ncol = self.data.shape[1] if rows else len(split_header(header))
        names = split_header(header)
        if len(names) != ncol:
            # Fall back to positional names; the known tables are read by position anyway.
            names = (names + ["column %d" % k for k in range(len(names), ncol)])[:ncol]
        self.names = names

    def __len__(self):
        return self.data.shape[0]

    def col(self, k):
        return self.data[:, k]

    def find(self, *fragments):
        """Index of the first column whose name contains all fragments, or None."""
        for k, n in enumerate(self.names):
            if all(f in n for f in fragments):
                return k
        return None


def read(directory, name):
    path = os.path.join(directory, name)
    if not os.path.isfile(path):
        return None
    t = Table(path)
    return t if len(t) else None


def dp_label(dp):
    if dp >= 0.1:
        return "%.3g m" % dp
    return "%.3g mm" % (1000 * dp)


def usable(x, y):
    """Mask of points that can go on a log-log plot."""
    return np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0) & (y < UNDEFINED_ERROR)


def plain(v, _):
    return "%g" % v


def percent(v, _):
    return "%g %%" % float("%.3g" % (100 * v))


def error_axes(title, ylabel, relative=True):
    """Log-log axes of error against wall time; relative errors are labelled in percent."""
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    for axis, fmt in ((ax.xaxis, plain), (ax.yaxis, percent if relative else plain)):
        set_log_ticks(axis, 1.0, 1e3, fmt)
    ax.grid(True, which="major", alpha=0.4)
    ax.grid(True, which="minor", alpha=0.12)
    return fig, ax


def label_points(ax, x, y, dps, color):
    for xi, yi, d in zip(x, y, dps):
        ax.annotate("dp = " + dp_label(d), (xi, yi), textcoords="offset points", xytext=(6, 5),
                    fontsize=8, color=color)


def set_log_ticks(axis, lo, hi, fmt):
    """Labelled ticks at 1, 2, 5 per decade, or at every integer multiple when the range spans
    less than a decade (the default log ticks then leave an axis nearly unlabelled)."""
    subs = np.arange(1.0, 10.0) if hi / lo < 10 else (1.0, 2.0, 5.0)
    axis.set_major_locator(ticker.LogLocator(base=10, subs=subs))
    axis.set_minor_locator(ticker.LogLocator(base=10, subs=np.arange(1, 10)))
    axis.set_minor_formatter(ticker.NullFormatter())
    axis.set_major_formatter(ticker.FuncFormatter(fmt))


def pad_limits(ax, xs, ys, target=None, relative=True):
    """Log-axis limits that leave room for the point labels and include the target line."""
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    if target is not None:
        ys = np.append(ys, target)
    if xs.size:
        lo, hi = xs.min() / 1.6, xs.max() * 3.0
        ax.set_xlim(lo, hi)
        set_log_ticks(ax.xaxis, lo, hi, plain)
    if ys.size:
        lo, hi = ys.min() / 2.0, ys.max() * 2.0
        ax.set_ylim(lo, hi)
        set_log_ticks(ax.yaxis, lo, hi, percent if relative else plain)


def note_unplotted(ax, n):
    if n:
        ax.text(0.02, 0.02, "%d run(s) without a defined error not shown" % n,
                transform=ax.transAxes, fontsize=8, color="0.4")


def save(fig, directory, name):
    fig.tight_layout()
    path = os.path.join(directory, name)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("wrote " + path)


def plot_dam_break_error(directory):
    t = read(directory, "dam-break.csv")
    if t is None:
        return
    # Columns (pipelines/verify/dam_break.cc): setup, level, dp, particles, steps, wall, error,
    # mean rel. error, passed.
    setup, dp, wall, err = t.col(0), t.col(2), t.col(5), t.col(6)
    fig, ax = error_axes("Dam break: front position error against run time",
                         "max relative front error, 1 <= T <= 3")
    xs, ys, hidden = [], [], 0
    for s in sorted(set(setup.astype(int))):
        sel = setup.astype(int) == s
        ok = usable(wall[sel], err[sel])
        hidden += int((~ok).sum())
        x, y, d = wall[sel][ok], err[sel][ok], dp[sel][ok]
        order = np.argsort(x)
        line, = ax.plot(x[order], y[order], "o-", label=SETUP_NAMES.get(s, "setup %d" % s))
        label_points(ax, x, y, d, line.get_color())
        xs.extend(x)
        ys.extend(y)
    ax.axhline(DAM_BREAK_TARGET, color="k", ls="--", lw=1,
               label="target %g %%" % (100 * DAM_BREAK_TARGET))
    pad_limits(ax, xs, ys, DAM_BREAK_TARGET)
    note_unplotted(ax, hidden)
    ax.legend()
    save(fig, directory, "dam-break-error.png")


def plot_dam_break_fronts(directory):
    fronts = read(directory, "dam-break-fronts.csv")
    experiments = read(directory, "dam-break-experiments.csv")
    if fronts is None and experiments is None:
        return
    summary = read(directory, "dam-break.csv")
    dps = {}
    if summary is not None:
        for s, lev, d in zip(summary.col(0), summary.col(1), summary.col(2)):
            dps[(int(s), int(lev))] = d
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=False)
    for s, ax in enumerate(axes):
        ax.axvspan(1, 3, color="0.9", zorder=0, label="compared window 1 <= T <= 3")
        if fronts is not None:
            setup, level, T, Z = fronts.col(0), fronts.col(1), fronts.col(2), fronts.col(3)
            levels = sorted(set(level[setup.astype(int) == s].astype(int)))
            cmap = plt.get_cmap("viridis")
            for k, lev in enumerate(levels):
                sel = (setup.astype(int) == s) & (level.astype(int) == lev)
                name = "level %d" % lev
                if (s, lev) in dps:
                    name += ", dp = " + dp_label(dps[(s, lev)])
                frac = 0.15 + 0.7 * k / max(len(levels) - 1, 1)
                ax.plot(T[sel], Z[sel], "-", color=cmap(frac), lw=1.6, label=name)
        if experiments is not None:
            sel = experiments.col(0).astype(int) == s
            ax.plot(experiments.col(1)[sel], experiments.col(2)[sel], "ks", mfc="none", ms=6,
                    label="experiment")
        ax.set_title(SETUP_NAMES.get(s, "setup %d" % s))
        ax.set_xlabel("T = t sqrt(2g/a)")
        ax.set_ylabel("Z = x_front / a")
        ax.set_xlim(left=0)
        ax.grid(True, alpha=0.4)
        ax.legend(loc="upper left", fontsize=9)
    fig.suptitle("Dam break: surge front position")
    save(fig, directory, "dam-break-fronts.png")


def plot_dam_break_residual(directory):
    t = read(directory, "dam-break-residual.csv")
    if t is None:
        return
    level, tau, H = t.col(0).astype(int), t.col(1), t.col(2)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    levels = sorted(set(level[level >= 0]))
    cmap = plt.get_cmap("viridis")
    for k, lev in enumerate(levels):
        sel = level == lev
        frac = 0.15 + 0.7 * k / max(len(levels) - 1, 1)
        ax.plot(tau[sel], H[sel], "-", color=cmap(frac), lw=1.6, label="level %d" % lev)
    sel = level == -1
    ax.plot(tau[sel], H[sel], "ks", mfc="none", ms=6, label="Martin & Moyce (1952)")
    if levels:
        ax.set_xlim(0, 1.15 * tau[level >= 0].max())
    ax.set_xlabel("tau = t sqrt(g/a)")
    ax.set_ylabel("H = h / (2a) at the back wall")
    ax.set_title("Dam break: residual column height")
    ax.grid(True, alpha=0.4)
    ax.legend()
    save(fig, directory, "dam-break-residual.png")


def plot_hydrostatic(directory):
    t = read(directory, "hydrostatic.csv")
    if t is None:
        return
    # Columns (pipelines/verify/hydrostatic.cc): level, dp, particles, steps, wall, error
    # (local), error / (rho g H), max speed, passed.
    dp, wall, err = t.col(1), t.col(4), t.col(5)
    fig, ax = error_axes("Hydrostatic tank: pressure error against run time",
                         "relative pressure error")
    xs, ys = [], []
    ok = usable(wall, err)
    order = np.argsort(wall[ok])
    line, = ax.plot(wall[ok][order], err[ok][order], "o-",
                    label="max |p - rho g d| / (rho g d), d >= 2 dp")
    label_points(ax, wall[ok], err[ok], dp[ok], line.get_color())
    xs.extend(wall[ok])
    ys.extend(err[ok])
    if t.data.shape[1] > 6:
        err_h = t.col(6)
        ok_h = usable(wall, err_h)
        order = np.argsort(wall[ok_h])
        ax.plot(wall[ok_h][order], err_h[ok_h][order], "^:", alpha=0.7,
                label="max |p - rho g d| / (rho g H)")
        ys.extend(err_h[ok_h])
    ax.axhline(HYDROSTATIC_TARGET, color="k", ls="--", lw=1,
               label="target %g %% (local error)" % (100 * HYDROSTATIC_TARGET))
    pad_limits(ax, xs, ys, HYDROSTATIC_TARGET)
    note_unplotted(ax, int((~ok).sum()))
    ax.legend()
    save(fig, directory, "hydrostatic-error.png")


def plot_fem_slope(directory):
    t = read(directory, "fem-slope.csv")
    if t is None:
        return
    # Columns (pipelines/verify/slope_stability.cc): level, element size, cells, dofs, wall,
    # FoS, stable F, failed F, error, passed.
    size, cells, wall = t.col(1), t.col(2), t.col(4)
    fos, lo, hi = t.col(5), t.col(6), t.col(7)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.set_xscale("log")
    ax.errorbar(wall, fos, yerr=[fos - lo, hi - fos], fmt="o-", capsize=3,
                label="strength reduction: stable / failed bracket")
    for w, f, h, n in zip(wall, fos, size, cells):
        ax.annotate("%.2g m, %d cells" % (h, n), (w, f), textcoords="offset points",
                    xytext=(6, 6), fontsize=8)
    ax.axhspan(1.37, 1.43, color="0.9", label="target 1.4 +- 0.03")
    ax.axhline(1.4, color="k", ls="--", lw=1, label="Griffiths & Lane (1999): 1.4")
    ax.axhline(1.38, color="k", ls=":", lw=1, label="Bishop & Morgenstern: 1.38")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("factor of safety")
    ax.set_title("Griffiths & Lane Example 1: FoS against run time")
    ax.legend(fontsize=8)
    save(fig, directory, "fem-slope.png")


def plot_seepage_series(directory, table, title, series, target, png):
    """Error against wall time of the seepage cases (pipelines/verify/seepage_cases.cc); series:
    (label, row mask or None, error column, size column)."""
    t = read(directory, table)
    if t is None:
        return
    fig, ax = error_axes(title, "relative error")
    xs, ys = [], []
    for label, mask, k_err, k_size in series:
        rows = np.ones(len(t), dtype=bool) if mask is None else mask(t)
        wall, err = t.col(t.find("wall [s]"))[rows], t.col(k_err)[rows]
        ok = usable(wall, err)
        if not ok.any():
            continue
        line, = ax.plot(wall[ok], err[ok], "o-", label=label)
        for w, e, h in zip(wall[ok], err[ok], t.col(k_size)[rows][ok]):
            ax.annotate("%.3g m" % h, (w, e), textcoords="offset points", xytext=(6, 5),
                        fontsize=8, color=line.get_color())
        xs.extend(wall[ok])
        ys.extend(err[ok])
    ax.axhline(target, color="k", ls="--", lw=1, label="target %g %%" % (100 * target))
    if xs:
        pad_limits(ax, xs, ys, target=target)
    ax.legend(fontsize=8)
    save(fig, directory, png)


def plot_fem_seepage(directory):
    # fem-charny.csv: L, level, cell size, cells, dofs, wall, q, q Charny, error, ...
    plot_seepage_series(
        directory, "fem-charny.csv", "Rectangular dam: discharge against Charny",
        [("L = 50 m (L/h1 = 5)", lambda t: t.col(0) == 50, 8, 2),
         ("L = 10 m (L/h1 = 1, seepage face)", lambda t: t.col(0) == 10, 8, 2)],
        0.01, "fem-charny.png")
    # fem-kozeny.csv: level, cell size, cells, dofs, wall, q, q Kozeny, q error, line error, ...
    plot_seepage_series(
        directory, "fem-kozeny.csv", "Dam with toe drain against Kozeny",
        [("discharge |q/q_K - 1|", None, 7, 1), ("phreatic line max|dy|/H", None, 8, 1)],
        0.02, "fem-kozeny.png")


def plot_bui_profile(directory):
    t = read(directory, "bui-collapse-profile.csv")
    if t is None:
        return
    # Columns (pipelines/verify/bui_collapse.cc): x, then the final surface height per level.
    x = t.col(0)
    fig, ax = plt.subplots(figsize=(8, 3.6))
    ax.plot([0, 0.2, 0.2], [0.1, 0.1, 0], "k-", lw=1, label="initial column")
    for k in range(1, len(t.names)):
        h = t.col(k)
        ax.step(x, np.where(h > 0, h, np.nan), where="mid", label=t.names[k].replace(" [m]", ""))
    ax.axvspan(*BUI_TOE_BAND, color="0.85", label="quoted experimental toe 0.30-0.35 m")
    beta = np.radians(45 + BUI_PHI / 2)
    x_top = 0.2 - 0.1 / np.tan(beta)
    ax.plot([x_top, 0.2], [0.1, 0], "k:", lw=1,
            label="45 + phi/2 = %.1f deg from the column toe" % np.degrees(beta))
    # The steepest surface at rest (c = 0: slope phi) from the top of that line: it holds
    # 0.027 m^2 against the column's 0.02 m^2 (docs/verification.md).
    ax.plot([x_top, x_top + 0.1 / np.tan(np.radians(BUI_PHI))], [0.1, 0], "k--", lw=0.8,
            label="slope phi = %.1f deg from there (steepest at rest)" % BUI_PHI)
    ax.set_xlabel("distance from the wall x [m]")
    ax.set_ylabel("final surface [m]")
    ax.set_title("Bui et al. (2008) collapse: final free surface at t = 1 s")
    ax.set_xlim(0, 0.5)
    ax.set_ylim(0, 0.12)
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    save(fig, directory, "bui-collapse-profile.png")


def plot_bui_failure_line(directory):
    t = read(directory, "bui-collapse-failure-line.csv")
    if t is None:
        return
    # Columns (pipelines/verify/bui_collapse.cc): time, then the failure line per level.
    time = t.col(0)
    fig, ax = plt.subplots(figsize=(6, 4))
    for k in range(1, len(t.names)):
        a = t.col(k)
        ok = np.isfinite(a)
        ax.plot(time[ok], a[ok], "o-", ms=4, label=t.names[k].replace(" [deg]", ""))
    ax.axhline(45 + BUI_PHI / 2, color="k", ls=":", lw=1,
               label="45 + phi/2 = %.1f deg (Rankine)" % (45 + BUI_PHI / 2))
    ax.axhline(BUI_PHI, color="0.5", ls="--", lw=1, label="phi = %.1f deg" % BUI_PHI)
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(ticker.FuncFormatter(plain))
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("failure line from horizontal [deg]")
    ax.set_title("Bui et al. (2008) collapse: boundary of the soil moved < 5 mm")
    ax.set_ylim(0, 90)
    ax.legend(fontsize=8)
    save(fig, directory, "bui-collapse-failure-line.png")


def plot_vertical_cut(directory):
    t = read(directory, "vertical-cut.csv")
    if t is None:
        return
    # Columns (pipelines/verify/vertical_cut.cc): level, dp, particles, steps, wall, error,
    # c_u(0.8), crest(0.8), max(0.8), KE(0.8), c_u(1.2), crest(1.2), max(1.2), KE(1.2), passed.
    dp = t.col(1)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(dp, t.col(7), "o-", label="H = 0.8 H_c")
    ax.semilogx(dp, t.col(11), "s-", label="H = 1.2 H_c")
    ax.axhline(VERTICAL_CUT_STANDS, color="g", ls="--", lw=1, label="stands below 5 % of H")
    ax.axhline(VERTICAL_CUT_FAILS, color="r", ls="--", lw=1, label="fails above 10 % of H")
    ax.set_xlabel("dp [m]")
    ax.set_ylabel("crest displacement / H after 1.5 s")
    ax.yaxis.set_major_formatter(ticker.FuncFormatter(percent))
    ax.set_title("Vertical cut in undrained clay, H_c = 3.83 c_u / gamma")
    ax.invert_xaxis()
    ax.legend()
    save(fig, directory, "vertical-cut.png")


def plot_k0_profile(directory):
    t = read(directory, "k0-column-profile.csv")
    if t is None:
        return
    # Columns (pipelines/verify/k0_column.cc): level, dp, depth / dp, sigma_h error at the walls
    # and between, sigma_v error at the walls and between.
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), sharey=True)
    for ax, k_wall, name in ((axes[0], 3, "sigma_h"), (axes[1], 5, "sigma_v")):
        for level in np.unique(t.col(0)):
            rows = t.col(0) == level
            depth = t.col(2)[rows]
            label = "dp = " + dp_label(t.col(1)[rows][0])
            line, = ax.plot(t.col(k_wall + 1)[rows], depth, "-", lw=1, label=label + ", between")
            ax.plot(t.col(k_wall)[rows], depth, "--", lw=1, color=line.get_color(),
                    label=label + ", next to the walls")
        ax.axvline(K0_TARGET, color="r", ls=":", lw=1, label="target 2 %")
        ax.axhspan(0, K0_TOP_LAYERS, color="0.9", label="top three layers (excluded)")
        ax.set_xscale("log")
        ax.set_xlim(1e-4, 1)
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(percent))
        ax.set_xlabel("largest |relative error| of " + name + " in the layer")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylim(30, 0)
    axes[0].set_ylabel("depth / dp")
    axes[1].legend(fontsize=7, loc="lower left")
    fig.suptitle("K0 column at rest: stress errors against depth (upper 30 layers)")
    save(fig, directory, "k0-column-profile.png")


def lube_runout(a):
    """Lube et al. (2005), quasi-2D: (L_inf - L0) / L0 (pipelines/verify/column_collapse.cc)."""
    a = np.asarray(a, dtype=float)
    return np.where(a < 2.3, 1.2 * a, 1.9 * a ** (2.0 / 3.0))


def lube_height(a):
    """Lube et al. (2005), quasi-2D: H_inf / L0."""
    a = np.asarray(a, dtype=float)
    return np.where(a < 1.15, a, a ** 0.4)


def plot_column_collapse(directory, stem="column-collapse", variant=""):
    t = read(directory, stem + ".csv")
    if t is None:
        return
    k_a, k_level, k_dp, k_wall = t.find("a"), t.find("level"), t.find("dp"), t.find("wall [s]")
    k_run, k_far = t.find("run-out (L_inf"), t.find("furthest particle")
    k_h, k_err = t.find("wall height H_inf"), t.find("error (larger")
    a, level = t.col(k_a), t.col(k_level)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    grid = np.linspace(0.4, 4.5, 200)
    axes[0].plot(grid, lube_runout(grid), "k-", lw=1, label="Lube et al. (2005) fit")
    axes[0].fill_between(grid, 0.8 * lube_runout(grid), 1.2 * lube_runout(grid), color="0.9",
                         label="target +-20 %")
    axes[1].plot(grid, lube_height(grid), "k-", lw=1, label="Lube et al. (2005) fit")
    axes[1].fill_between(grid, 0.9 * lube_height(grid), 1.1 * lube_height(grid), color="0.9",
                         label="target +-10 %")
    for lv in np.unique(level):
        rows = level == lv
        label = "dp = L0/%d" % round(0.1 / t.col(k_dp)[rows][0])
        line, = axes[0].plot(a[rows], t.col(k_run)[rows], "o-", label=label + ", deposit front")
        axes[0].plot(a[rows], t.col(k_far)[rows], "^--", mfc="none", color=line.get_color(),
                     label=label + ", furthest particle")
        axes[1].plot(a[rows], t.col(k_h)[rows], "o-", color=line.get_color(), label=label)
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("aspect ratio a = H0 / L0")
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(plain))
        ax.yaxis.set_major_formatter(ticker.FuncFormatter(plain))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("run-out (L_inf - L0) / L0")
    axes[1].set_ylabel("final height at the wall H_inf / L0")
    fig.suptitle("Granular column collapse (phi = 30 deg, psi = 0%s) against Lube et al. (2005)"
                 % variant)
    save(fig, directory, stem + ".png")
    fig, ax = error_axes("column collapse%s: error against run time" % variant,
                         "larger of the run-out and wall-height errors")
    xs, ys = [], []
    for av in np.unique(a):
        rows = (a == av) & usable(t.col(k_wall), t.col(k_err))
        if rows.any():
            ax.plot(t.col(k_wall)[rows], t.col(k_err)[rows], "o-", label="a = %g" % av)
            xs.extend(t.col(k_wall)[rows])
            ys.extend(t.col(k_err)[rows])
    ax.axhline(0.2, color="r", ls=":", lw=1, label="run-out target 20 %")
    pad_limits(ax, xs, ys, target=0.2)
    ax.legend(fontsize=8)
    save(fig, directory, stem + "-error.png")


def terzaghi_series(zeta, tv):
    m = np.arange(0, 200)
    M = np.pi * (2 * m + 1) / 2
    return np.sum(2 / M[:, None] * np.sin(np.outer(M, zeta)) * np.exp(-(M * M)[:, None] * tv), axis=0)


def plot_terzaghi(directory):
    t = read(directory, "terzaghi.csv")
    if t is None:
        return
    level, dp, tv = t.col(t.find("level")), t.col(t.find("dp")), t.col(t.find("T_v"))
    up, us = t.col(t.find("U from u_e")), t.col(t.find("U from settlement"))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    grid = np.linspace(1e-3, 1.2, 200)
    m = np.arange(0, 200)
    M = np.pi * (2 * m + 1) / 2
    exact = 1 - np.sum(2 / (M * M)[:, None] * np.exp(-np.outer(M * M, grid)), axis=0)
    a1.plot(grid, exact, "k-", lw=1, label="Terzaghi")
    zeta = np.linspace(0, 1, 101)
    for k in sorted(set(level)):
        rows = level == k
        lab = dp_label(dp[rows][0])
        a1.plot(tv[rows], up[rows], "o", mfc="none", label="u_e, " + lab)
        a1.plot(tv[rows], us[rows], "s", mfc="none", label="settlement, " + lab)
    a1.set_xlabel("T_v")
    a1.set_ylabel("U")
    a1.set_title("degree of consolidation")
    a1.legend(fontsize=7)
    finest = level == max(level)
    for r in np.nonzero(finest)[0]:
        line, = a2.plot(terzaghi_series(zeta, tv[r]), zeta, "-", lw=1,
                        label="T_v = %g" % tv[r])
        vals = [t.col(t.find("u_e/u0 z/H=%s" % z))[r] for z in ("0.25", "0.5", "0.75", "1")]
        a2.plot(vals, [0.25, 0.5, 0.75, 1.0], "o", color=line.get_color(), mfc="none")
    a2.invert_yaxis()
    a2.set_xlabel("u_e / u0")
    a2.set_ylabel("z / H (depth below the drained top)")
    a2.set_title("isochrones, " + dp_label(dp[finest][0]) + " (points) and the series")
    a2.legend(fontsize=7)
    save(fig, directory, "terzaghi.png")


def plot_generic(directory, path):
    try:
        t = Table(path)
    except (ValueError, OSError):
        return  # not a numeric table of ours
    if not len(t):
        return
    k_wall = t.find("wall [s]")
    k_err = t.find("error")
    if k_wall is None or k_err is None:
        return
    k_dp = t.find("dp")
    wall, err = t.col(k_wall), t.col(k_err)
    name = os.path.splitext(os.path.basename(path))[0]
    ok = usable(wall, err)
    fig, ax = error_axes(name + ": error against run time", t.names[k_err], relative=False)
    if ok.any():
        order = np.argsort(wall[ok])
        line, = ax.plot(wall[ok][order], err[ok][order], "o-")
        if k_dp is not None:
            label_points(ax, wall[ok], err[ok], t.col(k_dp)[ok], line.get_color())
        pad_limits(ax, wall[ok], err[ok], relative=False)
    note_unplotted(ax, int((~ok).sum()))
    save(fig, directory, name + "-error.png")


def add_error_series(ax, wall, err, dps, label, walls, errs):
    """One line of error against wall time, its points labelled with dp; collects the points."""
    ok = usable(wall, err)
    if not ok.any():
        return
    order = np.argsort(wall[ok])
    line, = ax.plot(wall[ok][order], err[ok][order], "o-", label=label)
    label_points(ax, wall[ok], err[ok], dps[ok], line.get_color())
    walls.extend(wall[ok])
    errs.extend(err[ok])


def finish_error_series(fig, ax, walls, errs, directory, png):
    if walls:
        pad_limits(ax, np.array(walls), np.array(errs), relative=False)
    ax.legend(fontsize=8)
    save(fig, directory, png)


def plot_convection_onset(directory):
    t = read(directory, "convection-onset.csv")
    if t is None:
        return
    # Columns (pipelines/verify/convection_onset.cc): Ra / Ra_c, level, dp, ..., wall [s], ...,
    # the error relative to the rate's scale 2 pi^2 D / H^2.
    k_ra, k_dp, k_wall = 0, t.find("dp"), t.find("wall [s]")
    k_err = t.find("error (")
    fig, ax = error_axes("Onset of convection: growth rate of the first mode",
                         "|sigma - sigma_exact| / (2 pi^2 D / H^2)", relative=False)
    walls, errs = [], []
    for factor, label in ((2.0, "Ra = 2 Ra_c (grows)"), (0.5, "Ra = Ra_c / 2 (decays)")):
        rows = np.isclose(t.col(k_ra), factor)
        add_error_series(ax, t.col(k_wall)[rows], t.col(k_err)[rows], t.col(k_dp)[rows], label,
                         walls, errs)
    finish_error_series(fig, ax, walls, errs, directory, "convection-onset-error.png")


def plot_unsaturated_column(directory):
    t = read(directory, "unsaturated-column.csv")
    if t is None:
        return
    # Columns (pipelines/verify/unsaturated_column.cc): a wall time and an error for each of the
    # three runs of a level.
    k_dp = t.find("dp")
    fig, ax = error_axes("Unsaturated column under rain (Gardner's soil)",
                         "error (relative)", relative=False)
    walls, errs = [], []
    for wall_name, err_name, label in (
            ("steady wall", "steady head error", "steady head, max / max suction"),
            ("transient wall", "transient head error", "wetting head at t* = 1/2"),
            ("solute wall", "solute front L2 error", "solute front, L2")):
        add_error_series(ax, t.col(t.find(wall_name)), t.col(t.find(err_name)), t.col(k_dp),
                         label, walls, errs)
    finish_error_series(fig, ax, walls, errs, directory, "unsaturated-column-error.png")


def plot_ogata_banks_profile(directory):
    t = read(directory, "ogata-banks-profile.csv")
    if t is None:
        return
    # Columns (pipelines/verify/ogata_banks.cc): variant, x, c / c0, c / c0 exact.
    names = {0: "plain", 1: "sorption, R_d = 2", 2: "decay, lambda = 1e-4 1/s"}
    fig, ax = plt.subplots(figsize=(6, 4))
    for v, marker in zip(range(3), "os^"):
        rows = t.col(0) == v
        if not rows.any():
            continue
        x, c, exact = t.col(1)[rows], t.col(2)[rows], t.col(3)[rows]
        line, = ax.plot(x, exact, "-", lw=1, label=names[v] + ", closed form")
        ax.plot(x[::3], c[::3], marker, ms=3, mfc="none", color=line.get_color(),
                label=names[v] + ", SPH")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("c / c0 at t = 1e4 s")
    ax.set_title("Ogata & Banks: v = 1e-5 m/s, D = 1e-7 m2/s (finest level)")
    ax.legend(fontsize=7)
    save(fig, directory, "ogata-banks-profile.png")


def plot_henry_isochlors(directory, stem, title):
    t = read(directory, stem + ".csv")
    if t is None:
        return
    # Columns (pipelines/verify/henry.cc): y, then x and reference x of c = 0.25, 0.5, 0.75.
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for k, level in enumerate((0.25, 0.5, 0.75)):
        y, xs, xr = t.col(0), t.col(1 + 2 * k), t.col(2 + 2 * k)
        line, = ax.plot(xr, y, "-", lw=1, label="c = %g, Fourier-Galerkin" % level)
        ax.plot(xs, y, "o", ms=3, mfc="none", color=line.get_color(), label="c = %g, SPH" % level)
    ax.set_xlim(0.8, 2.0)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (sea at 2 m)")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(fontsize=6, loc="upper left")
    save(fig, directory, stem + ".png")


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        sys.stderr.write(__doc__)
        return 2 if len(argv) != 2 else 0
    directory = argv[1]
    if not os.path.isdir(directory):
        sys.stderr.write("plot_verification.py: no directory %s\n" % directory)
        return 1
    plot_dam_break_error(directory)
    plot_dam_break_fronts(directory)
    plot_dam_break_residual(directory)
    plot_hydrostatic(directory)
    plot_fem_slope(directory)
    plot_fem_seepage(directory)
    plot_bui_profile(directory)
    plot_bui_failure_line(directory)
    plot_vertical_cut(directory)
    plot_k0_profile(directory)
    plot_column_collapse(directory)
    plot_column_collapse(directory, "column-collapse-rough-separation", ", rough base, separation")
    plot_column_collapse(directory, "column-collapse-mu-i", ", mu(I) rheology")
    plot_terzaghi(directory)
    plot_ogata_banks_profile(directory)
    plot_convection_onset(directory)
    plot_unsaturated_column(directory)
    plot_henry_isochlors(directory, "henry-isochlors",
                         "Henry problem (b = 0.1), finest level")
    plot_henry_isochlors(directory, "henry-open-sea-isochlors",
                         "Henry problem, sea face open (outflow at the resident c)")
    for path in sorted(glob.glob(os.path.join(directory, "*.csv"))):
        if os.path.basename(path) not in KNOWN_TABLES:
            plot_generic(directory, path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
