"""Pictures of a sweep folder (sweep.csv, runs/<run_id>/...): the paper's Figs. 5-6, Table I."""
import os

import matplotlib
import numpy as np

from . import style
from .readers import Log, PlotError, Scenario, Sweep, number_or_none

SWEEP_LOG_COLUMNS = ("t", "x", "y", "z", "stage")


def _sort_key(sweep, row):
    key = []
    for a in sweep.axes:
        v = number_or_none(row[a])
        key.append((0, v, "") if v is not None else (1, 0.0, row[a]))
    return key + [(0, float(row["index"]) if number_or_none(row["index"]) is not None else 0.0, "")]


class Variant:
    def __init__(self, sweep, row, color):
        self.row = row
        self.label = sweep.label(row)
        self.color = color
        self.ok = row.get("status") == "ok"
        self.log = None
        self.scn = None


def load(sweep_dir):
    sweep = Sweep(os.path.join(sweep_dir, "sweep.csv"))
    rows = sorted(sweep.rows, key=lambda r: _sort_key(sweep, r))
    cmap = matplotlib.colormaps["viridis"]
    n = len(rows)
    variants = []
    for k, row in enumerate(rows):
        color = cmap(0.85 * k / max(1, n - 1)) if n > 1 else "tab:blue"
        v = Variant(sweep, row, color)
        if v.ok:
            run = os.path.join(sweep_dir, "runs", row["run_id"])
            if not os.path.isdir(run):
                raise PlotError(run, "no such run folder (listed in sweep.csv with status ok)")
            if not os.path.exists(os.path.join(run, "log.csv")) and os.path.exists(os.path.join(run, "summary.json")):
                raise PlotError(os.path.join(run, "log.csv"), "no such file: the sweep ran with --logs none "
                                "(`quadmpc report DIR` draws the figures of its summaries)")
            v.log = Log(os.path.join(run, "log.csv"), SWEEP_LOG_COLUMNS)
            v.scn = Scenario(os.path.join(run, "scenario.resolved.yaml"))
        variants.append(v)
    return sweep, variants


def _reach_text(row):
    t = number_or_none(row.get("time_to_goal"))
    return f"goal at {t:.1f} s" if t is not None else "goal not reached"


def sweep_states(sweep, variants, outdir, fmt):
    fig = style.figure("sweep_states")
    axs = fig.subplots(3, 1, sharex=True)
    failed = []
    for v in variants:
        if not v.ok:
            failed.append(v.label)
            continue
        t = v.log["t"]
        g = v.scn.goal
        dist = np.sqrt((v.log["x"] - g[0]) ** 2 + (v.log["y"] - g[1]) ** 2 + (v.log["z"] - g[2]) ** 2)
        lab = f"{v.label} ({_reach_text(v.row)})"
        axs[0].plot(t, v.log["x"], color=v.color, lw=1.6, label=lab)
        axs[1].plot(t, v.log["y"], color=v.color, lw=1.6)
        axs[2].plot(t, dist, color=v.color, lw=1.6)
        s2 = np.flatnonzero(v.log["stage"] == 2)
        if s2.size:
            k = s2[0]
            for ax, val in zip(axs, (v.log["x"][k], v.log["y"][k], dist[k])):
                ax.plot(t[k], val, "D", ms=5, color=v.color, mec="k", mew=0.5)
    goals = {tuple(v.scn.goal) for v in variants if v.ok}
    if len(goals) == 1:
        g = next(iter(goals))
        axs[0].axhline(g[0], color="k", ls=":", lw=1, label="goal")
        axs[1].axhline(g[1], color="k", ls=":", lw=1)
    axs[0].set_ylabel("x [m]")
    axs[1].set_ylabel("y [m]")
    axs[2].set_ylabel("distance to goal [m]")
    axs[2].set_xlabel("time [s]")
    axs[0].set_title("x")
    axs[1].set_title("y")
    axs[2].set_title("distance to the final goal (diamond: stage 2 begins)")
    if failed:
        axs[0].plot([], [], " ", label="failed: " + "; ".join(failed))
    axs[0].legend(loc="best", fontsize=8)
    what = ", ".join(sweep.axes) if sweep.axes else "runs"
    fig.suptitle(f"Sweep over {what}: one line per variant")
    fig.tight_layout()
    return style.save(fig, outdir, "sweep_states", fmt)


def sweep_wall_time(sweep, variants, outdir, fmt):
    fig = style.figure("sweep_wall_time")
    ax = fig.add_subplot(111)
    xs = np.arange(len(variants))
    heights = [number_or_none(v.row.get("wall_time_s")) if v.ok else None for v in variants]
    top = max([h for h in heights if h is not None] or [1.0])
    ax.bar(xs, [h or 0.0 for h in heights], color=[v.color for v in variants], edgecolor="k", lw=0.6)
    for x, h, v in zip(xs, heights, variants):
        if not v.ok:
            text = "run failed"
        else:
            steps = number_or_none(v.row.get("steps_to_goal"))
            mean = number_or_none(v.row.get("solve_time_mean_ms"))
            total = number_or_none(v.row.get("steps"))
            of = f" of {int(total)}" if total is not None else ""
            text = (f"{int(steps)}{of} steps to goal" if steps is not None and steps >= 0 else "goal not reached")
            if h is not None:
                text = f"{h:.3g} s\n" + text
            if mean is not None:
                text += f"\nmean solve {mean:.3g} ms"
        ax.text(x, (h or 0.0) + 0.02 * top, text, ha="center", va="bottom", fontsize=9)
    ax.set_xticks(xs)
    ax.set_xticklabels([v.label for v in variants], rotation=0 if len(variants) <= 5 else 30,
                       ha="center" if len(variants) <= 5 else "right")
    ax.set_ylim(0, top * 1.3)
    ax.set_ylabel("whole-run wall time [s]")
    ax.set_xlabel(", ".join(sweep.axes) if sweep.axes else "run")
    ax.set_axisbelow(True)
    ax.set_title("Whole-run wall time per variant (the paper's Table I), steps to goal annotated\n"
                 "every run simulates the scenario's whole duration")
    fig.tight_layout()
    return style.save(fig, outdir, "sweep_wall_time", fmt)
