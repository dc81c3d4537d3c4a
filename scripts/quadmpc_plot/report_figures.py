"""Figures of `quadmpc report` from its report.json: min clearance and time-to-goal histograms
(one outline per variant, at most 8 variants drawn, else all runs together) and, for each
numeric swept key, the goal rate (and the share of runs with a collision) against the key's
value, the other keys' variants pooled. File names: min_clearance.png, time_to_goal.png,
goal_rate_<key>.png with every character of the key outside [A-Za-z0-9] as '_'."""
import json
import re

import numpy as np

from . import style
from .readers import PlotError

MAX_VARIANTS_DRAWN = 8
style.SIZES.setdefault("report_histogram", (10.0, 5.5))
style.SIZES.setdefault("report_rate", (10.0, 5.5))


def figure_key(key):
    return re.sub(r"[^A-Za-z0-9]", "_", key)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            r = json.load(f)
    except OSError as e:
        raise PlotError(path, f"cannot read ({e.strerror})")
    except ValueError as e:
        raise PlotError(path, f"not JSON ({e})")
    if r.get("format") != "quadmpc report 1":
        raise PlotError(path, "not a report.json of quadmpc report (expected format 'quadmpc report 1')")
    return r


def _groups(report):
    variants = report["variants"]
    if 1 < len(variants) <= MAX_VARIANTS_DRAWN:
        return [(v["label"], v) for v in variants], ""
    note = "" if len(variants) <= 1 else f" ({len(variants)} variants pooled)"
    return [("all runs", report["all"])], note


def histogram(report, outdir, sample, name, xlabel, title):
    fig = style.figure("report_histogram")
    ax = fig.subplots()
    groups, note = _groups(report)
    values = [np.asarray(g["samples"][sample], dtype=float) for _, g in groups]
    pooled = np.concatenate(values) if values else np.zeros(0)
    if pooled.size == 0:
        ax.text(0.5, 0.5, "no runs with a value", ha="center", va="center", transform=ax.transAxes)
    else:
        lo, hi = float(pooled.min()), float(pooled.max())
        if hi <= lo:
            lo, hi = lo - 0.5, hi + 0.5
        bins = np.linspace(lo, hi, 31)
        for (label, g), v in zip(groups, values):
            if v.size:
                ax.hist(v, bins=bins, histtype="step" if len(groups) > 1 else "stepfilled", lw=1.6,
                        alpha=1.0 if len(groups) > 1 else 0.7, label=f"{label} ({v.size} runs)")
        if sample == "min_clearance_m" and lo <= 0.0:
            ax.axvline(0.0, color="tab:red", ls="--", lw=1.2, label="contact (collision below)")
        ax.legend(loc="best")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("runs")
    ax.set_title(title + note)
    return style.save(fig, outdir, name, "png")


def goal_rate(report, outdir, axis):
    key = axis["key"]
    xs = [float(v) for v in axis["values"]]
    reached = {x: 0 for x in xs}
    runs = {x: 0 for x in xs}
    collided = {x: 0 for x in xs}
    for v in report["variants"]:
        x = float(v["values"][key])
        reached[x] += v["reached_goal"]
        runs[x] += v["runs"]
        collided[x] += v["collision_runs"]
    xs = sorted(x for x in xs if runs[x] > 0)
    fig = style.figure("report_rate")
    ax = fig.subplots()
    rate = [100.0 * reached[x] / runs[x] for x in xs]
    coll = [100.0 * collided[x] / runs[x] for x in xs]
    ax.plot(xs, rate, "o-", color="tab:green", lw=1.8, label="goal reached")
    ax.plot(xs, coll, "s--", color="tab:red", lw=1.4, label="runs with a collision")
    for x, r in zip(xs, rate):
        ax.annotate(f"{runs[x]} runs", (x, r), textcoords="offset points", xytext=(0, 6), ha="center", fontsize=8)
    ax.set_ylim(-5, 105)
    ax.set_xlabel(key)
    ax.set_ylabel("share of runs [%]")
    others = [a["key"] for a in report["axes"] if a["key"] != key]
    ax.set_title(f"goal rate against {key}" + (f" (pooled over {', '.join(others)})" if others else ""))
    ax.legend(loc="best")
    return style.save(fig, outdir, f"goal_rate_{figure_key(key)}", "png")


def draw(path, outdir):
    report = load(path)
    written = [
        histogram(report, outdir, "min_clearance_m", "min_clearance", "min clearance [m] (to the inflated obstacle)",
                  "min clearance per run"),
        histogram(report, outdir, "time_to_goal_s", "time_to_goal", "time to goal [s]", "time to goal per run (runs that reached it)"),
    ]
    for axis in report["axes"]:
        if axis["numeric"]:
            written.append(goal_rate(report, outdir, axis))
    return written
