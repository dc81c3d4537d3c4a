"""Pictures of one run folder (log.csv, summary.json, scenario.resolved.yaml)."""
import math
import os
import sys

import numpy as np
from matplotlib import ticker
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from . import style
from .readers import LoggedHalfplanes, ObstacleTracks, PlotError

# Columns the run pictures read; a log without one of them is rejected up front.
REQUIRED_COLUMNS = (
    ["t", "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi"]
    + ["est_x", "est_y", "est_z", "meas_x", "meas_y", "meas_z"]
    + ["d_x", "d_y", "d_z", "dhat_x", "dhat_y", "dhat_z", "F1", "F2", "F3", "F4"]
    + ["stage", "goal_x", "goal_y", "clearance", "solver_status", "solve_time_ms"]
)


def stage2_index(log):
    idx = np.flatnonzero(log["stage"] == 2)
    return int(idx[0]) if idx.size else None


def default_steps(log):
    """Steps whose halfplanes are drawn: the start, the middle of stage 1, the stage-2 switch."""
    k2 = stage2_index(log)
    if k2 is None:
        return sorted({0, log.n // 3, (2 * log.n) // 3})
    return sorted({0, k2 // 2, k2})


def warn(text):
    sys.stderr.write(f"plot: warning: {text}\n")


def obstacle_tracks(d, log, scn):
    """The obstacles at every step: from d/obstacles.csv when it exists, else from the scenario
    (center + velocity * t; static obstacles stay put). Warns when the scenario has moving
    obstacles but the run folder has no obstacles.csv."""
    path = os.path.join(d, "obstacles.csv")
    if os.path.exists(path):
        return ObstacleTracks.read(path, log["t"], len(scn.obstacles))
    if scn.moving:
        warn(f"{path}: no such file: the moving obstacles are placed from {os.path.basename(scn.path)} "
             "(center + velocity * t)")
    return ObstacleTracks.from_scenario(scn, log["t"])


def logged_halfplanes(d, log, scn):
    """d/halfplanes.csv, or None when the run folder has none (older runs, no obstacles)."""
    path = os.path.join(d, "halfplanes.csv")
    if not os.path.exists(path):
        return None
    return LoggedHalfplanes(path, log["t"], len(scn.obstacles))


def num(summary, key):
    """summary[key] as a finite float, or None (missing, null, not a number)."""
    v = summary.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        return None
    return float(v)


def show(v, spec, unit=""):
    return "?" if v is None else f"{v:{spec}}{unit}"


def run_title(scn, summary):
    name = summary.get("name") or scn.name
    if summary.get("reached_goal") is True:
        what = f"goal reached at t = {show(num(summary, 'time_to_goal'), '.1f')} s"
    else:
        what = f"goal not reached (final error {show(num(summary, 'final_position_error'), '.3g')} m)"
    return f"{name} (seed {summary.get('seed', '?')}): {what}"


# --------------------------------------------------------------------------------------------
# (1) top-down view

def _clip(poly, n, offset):
    """Sutherland-Hodgman: the part of polygon poly with n'q >= offset."""
    out = []
    m = len(poly)
    for i in range(m):
        a, b = poly[i], poly[(i + 1) % m]
        sa, sb = n @ a - offset, n @ b - offset
        if sa >= 0:
            out.append(a)
        if (sa >= 0) != (sb >= 0):
            out.append(a + (b - a) * (sa / (sa - sb)))
    return out


def free_region(box, halfplanes):
    """The part of polygon box (a list of points) where every n'q >= offset; [] if none."""
    poly = box
    for n, off in halfplanes:
        poly = _clip(poly, n, off)
        if not poly:
            break
    return poly


def plot_box(log, scn, tracks, pad=0.5):
    """(x0, x1, y0, y1) covering the flight (true and estimated), start, goal, intermediate goals
    and every obstacle, inflated, wherever it is during the run."""
    xs = [log["x"], log["est_x"], log["goal_x"], [scn.start[0], scn.goal[0]]]
    ys = [log["y"], log["est_y"], log["goal_y"], [scn.start[1], scn.goal[1]]]
    if tracks is not None and tracks.n:
        R = tracks.radius + scn.inflation
        xs += [(tracks.x - R).ravel(), (tracks.x + R).ravel()]
        ys += [(tracks.y - R).ravel(), (tracks.y + R).ravel()]
    xv = np.concatenate([np.asarray(v, float).ravel() for v in xs])
    yv = np.concatenate([np.asarray(v, float).ravel() for v in ys])
    xv, yv = xv[np.isfinite(xv)], yv[np.isfinite(yv)]
    if not xv.size:
        xv = np.zeros(1)
    if not yv.size:
        yv = np.zeros(1)
    return float(xv.min()) - pad, float(xv.max()) + pad, float(yv.min()) - pad, float(yv.max()) + pad


def halfplanes_facing(scn, p, obstacles=None):
    """Untilted tangent halfplanes n'q >= offset facing point p, one per obstacle (the
    scenario's at t = 0 unless obstacles, a list of (cx, cy, radius), is given)."""
    hp = []
    for cx, cy, r in (scn.obstacles if obstacles is None else obstacles):
        c = np.array([cx, cy])
        v = p - c
        dist = float(np.hypot(*v))
        if dist < 1e-12:
            continue
        n = v / dist
        hp.append((n, float(n @ c) + r + scn.inflation))
    return hp


def trajectory(log, summary, scn, outdir, fmt, steps, tracks=None, logged=None):
    """The top-down view. tracks: ObstacleTracks (None: the scenario's obstacles at t = 0);
    logged: LoggedHalfplanes (None: the halfplanes are reconstructed, untilted)."""
    fig = style.figure("trajectory")
    ax = fig.add_subplot(111)
    x, y = log["x"], log["y"]
    ex, ey = log["est_x"], log["est_y"]
    stage = log["stage"]
    if tracks is None:
        tracks = ObstacleTracks.from_scenario(scn, log["t"])

    # Limits first (the free regions are clipped to them).
    x0, x1, y0, y1 = plot_box(log, scn, tracks)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")

    handles = []
    moving = [j for j in range(tracks.n) if tracks.moving(j)]
    for j in range(tracks.n):
        if j in moving:
            continue
        cx, cy, r = tracks.at(0)[j]
        ax.add_patch(Circle((cx, cy), r, facecolor="0.45", edgecolor="0.2", zorder=3))
        ax.add_patch(Circle((cx, cy), r + scn.inflation, fill=False, ls="--", edgecolor="0.35", lw=1, zorder=3))
        ax.annotate(str(j), (cx, cy), color="white", ha="center", va="center", fontsize=8, zorder=4)
    for j in moving:  # the track of its centre, the obstacle at t = 0 and at the end (lighter)
        ax.plot(tracks.x[:, j], tracks.y[:, j], color="0.25", lw=1.0, zorder=3)
        for k, alpha, what in ((0, 0.45, f"{j}"), (-1, 0.25, f"{j}'")):
            cx, cy, r = tracks.x[k, j], tracks.y[k, j], tracks.radius[k, j]
            ax.add_patch(Circle((cx, cy), r, facecolor="0.45", edgecolor="0.2", alpha=alpha, zorder=3))
            ax.add_patch(Circle((cx, cy), r + scn.inflation, fill=False, ls="--", edgecolor="0.35", lw=1,
                                alpha=alpha + 0.2, zorder=3))
            ax.annotate(what, (cx, cy), color="k", ha="center", va="center", fontsize=8, zorder=7)
        if tracks.x.shape[0] > 1:
            m = tracks.x.shape[0] // 2  # an arrow half way: the direction of travel
            ax.annotate("", xy=(tracks.x[m, j], tracks.y[m, j]), xytext=(tracks.x[m - 1, j], tracks.y[m - 1, j]),
                        arrowprops=dict(arrowstyle="-|>", color="0.25", lw=1.0, mutation_scale=14), zorder=4)
    if tracks.n:
        handles.append(Patch(facecolor="0.45", edgecolor="0.2", label="obstacle (true radius)"))
        handles.append(Line2D([], [], ls="--", color="0.35",
                              label=f"inflated: + vehicle {scn.vehicle_radius:g} + margin {scn.margin:g} m"))
    if moving:
        handles.append(Line2D([], [], color="0.25", lw=1.0, marker=">", ms=5,
                              label=f"moving obstacle's track: k at t = 0, k' at t = {log['t'][-1]:.1f} s"))

    # Free regions at the chosen steps: the logged (tilted) halfplanes of that step, else the
    # untilted ones facing the estimated position (frozen at the switch in stage 2).
    k2 = stage2_index(log)
    box = [np.array(v, float) for v in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]
    colors = ["tab:purple", "tab:cyan", "tab:olive", "tab:pink", "tab:brown", "tab:red"]
    for j, k in enumerate(steps):
        col = colors[j % len(colors)]
        if logged is not None:
            kk = k
            frozen = stage[k] == 2
            hp = [(n, off) for _, n, off in logged.by_step[k]]
        else:
            frozen = stage[k] == 2 and k2 is not None
            kk = k2 if frozen else k
            hp = halfplanes_facing(scn, np.array([ex[kk], ey[kk]]), tracks.at(kk))
        p = np.array([ex[kk], ey[kk]])
        poly = free_region(box, hp)
        if poly:
            ax.add_patch(Polygon(np.array(poly), closed=True, facecolor=col, alpha=0.08, edgecolor="none", zorder=1))
            ax.add_patch(Polygon(np.array(poly), closed=True, fill=False, edgecolor=col, lw=1.6, zorder=2))
        ax.plot(p[0], p[1], "o", ms=7, mfc="none", mec=col, mew=1.8, zorder=6)
        ax.plot(log["goal_x"][k], log["goal_y"][k], "*", ms=12, color=col, mec="k", mew=0.5, zorder=7)
        for m in moving:  # where the moving obstacles are at that step
            ax.plot(tracks.x[k, m], tracks.y[k, m], "o", ms=6, mfc="none", mec=col, mew=1.5, zorder=6)
        if logged is not None:
            what = (f"stage-2 free region at step {k} ({log['t'][k]:.1f} s)" if frozen
                    else f"free region at step {k} ({log['t'][k]:.1f} s)")
            if not hp:
                what += ": no halfplanes"
        else:
            what = (f"stage-2 free region, frozen at step {kk} ({log['t'][kk]:.1f} s)" if frozen
                    else f"free region at step {k} ({log['t'][k]:.1f} s)")
        handles.append(Line2D([], [], color=col, lw=1.6, marker="o", mfc="none", mec=col, label=what))
    if steps:
        handles.append(Line2D([], [], ls="none", marker="*", ms=10, color="0.5", mec="k", mew=0.5,
                              label="(o: estimated position, *: intermediate goal)"))
        if moving:
            handles.append(Line2D([], [], ls="none", marker="o", ms=6, mfc="none", mec="0.4", mew=1.5,
                                  label="(o on a track: the moving obstacle then)"))

    s1 = stage == 1
    if s1.any():
        handles.append(ax.scatter(log["goal_x"][s1], log["goal_y"][s1], s=9, color="tab:green", alpha=0.6,
                                  zorder=4, label="intermediate goals (stage 1)"))
    handles.append(ax.plot(x, y, color="tab:blue", lw=2, zorder=5, label="flown path (true)")[0])
    handles.append(ax.plot(ex, ey, color="tab:orange", lw=1, ls="--", zorder=5, label="estimated path")[0])
    handles.append(ax.plot(scn.start[0], scn.start[1], "^", ms=10, color="tab:green", mec="k", zorder=8,
                           label="start")[0])
    handles.append(ax.plot(scn.goal[0], scn.goal[1], "X", ms=11, color="tab:red", mec="k", zorder=8,
                           label="goal")[0])
    if k2 is not None:
        handles.append(ax.plot(x[k2], y[k2], "D", ms=8, color="gold", mec="k", zorder=8,
                               label=f"stage 2 begins (t = {log['t'][k2]:.1f} s)")[0])

    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if logged is not None:
        how = "halfplanes as the QP had them (halfplanes.csv: randomly tilted, first predicted stage)"
    else:
        how = "halfplanes reconstructed from the estimated position, untilted (no halfplanes.csv in the run folder)"
    ax.set_title("Top-down view: " + run_title(scn, summary) + "\n" + how, fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, framealpha=0.9)
    fig.tight_layout()
    return style.save(fig, outdir, "trajectory", fmt)


# --------------------------------------------------------------------------------------------
# (2) states and rotor forces

def states(log, summary, scn, outdir, fmt):
    fig = style.figure("states")
    axs = fig.subplots(3, 2, sharex=True)
    t, stage = log["t"], log["stage"]
    for ax in axs.flat:
        style.shade_stage2(ax, t, stage, label=(ax is axs[0, 0]))

    ax = axs[0, 0]
    for i, k in enumerate("xyz"):
        ax.plot(t, log[k], color=style.AXIS_COLORS[k], label=k)
        ax.axhline(scn.goal[i], color=style.AXIS_COLORS[k], ls=":", lw=1)
    ax.set_ylabel("position [m]")
    ax.set_title("Position (dotted: goal)")
    ax.legend(loc="best", ncol=4)

    ax = axs[0, 1]
    for k in "xyz":
        ax.plot(t, log["v" + k], color=style.AXIS_COLORS[k], label="v" + k)
    ax.set_ylabel("velocity [m/s]")
    ax.set_title("Velocity")
    ax.legend(loc="best", ncol=3)

    ax = axs[1, 0]
    ax.plot(t, log["phi"], color="tab:purple", label="roll phi")
    ax.plot(t, log["theta"], color="tab:brown", label="pitch theta")
    peak = float(np.nanmax(np.abs(np.concatenate([log["phi"], log["theta"]]))))
    for s in (1, -1):
        ax.axhline(s * scn.max_tilt, color="tab:red", ls="--", lw=1.2,
                   label=f"bound ±{scn.max_tilt:g} rad" if s == 1 else None)
    ax.set_ylim(-1.15 * max(scn.max_tilt, peak), 1.15 * max(scn.max_tilt, peak))
    ax.set_ylabel("angle [rad]")
    ax.set_title("Roll and pitch with the tilt bound")
    ax.legend(loc="lower right", bbox_to_anchor=(1.0, 0.1), ncol=3)

    ax = axs[1, 1]
    ax.plot(t, log["psi"], color="tab:gray", label="yaw psi")
    ax.set_ylabel("yaw [rad]")
    ax.set_title(f"Yaw (not in the controller model; max |psi| = {np.nanmax(np.abs(log['psi'])):.3g} rad)")
    ax.legend(loc="best")

    ax = axs[2, 0]
    for i, c in enumerate(("tab:blue", "tab:orange", "tab:green", "tab:red")):
        ax.step(t, log[f"F{i + 1}"], where="post", color=c, lw=1, label=f"F{i + 1}")
    fmax = scn.force_max
    ax.axhline(0.0, color="k", ls="--", lw=1.2, label=f"bounds 0, m g/2 = {fmax:.3g} N")
    ax.axhline(fmax, color="k", ls="--", lw=1.2)
    ax.axhline(fmax / 2, color="k", ls=":", lw=0.8, label="hover m g/4")
    ax.set_ylim(-0.08 * fmax, 1.08 * fmax)
    ax.set_ylabel("rotor force [N]")
    ax.set_xlabel("time [s]")
    ax.set_title("Rotor forces (held over each period)")
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 0.08), ncol=3)

    ax = axs[2, 1]
    ax.plot(t, log["clearance"], color="tab:blue", label="clearance (true)")
    ax.axhline(0.0, color="tab:red", ls="--", lw=1.2, label="collision below 0")
    ax.set_ylabel("clearance [m]")
    ax.set_xlabel("time [s]")
    ax.set_title(f"Clearance to the obstacles + vehicle radius (min {np.nanmin(log['clearance']):.3g} m)")
    ax.legend(loc="best")

    fig.suptitle("States over time: " + run_title(scn, summary))
    fig.tight_layout()
    return style.save(fig, outdir, "states", fmt)


# --------------------------------------------------------------------------------------------
# (3) disturbance estimate (Fig. 7) and (4) position estimate (Fig. 8)

def disturbance(log, summary, scn, outdir, fmt):
    fig = style.figure("disturbance")
    axs = fig.subplots(3, 1, sharex=True)
    t = log["t"]
    for ax, k in zip(axs, "xyz"):
        ax.plot(t, log["d_" + k], color="k", ls="--", lw=1.5, label=f"true d_{k}")
        ax.plot(t, log["dhat_" + k], color=style.AXIS_COLORS[k], lw=1.2, label=f"estimate dhat_{k}")
        ax.set_ylabel(f"d_{k} [m/s²]")
        ax.legend(loc="best", ncol=2)
    axs[-1].set_xlabel("time [s]")
    conv = num(summary, "disturbance_converged_time")
    extra = f"; converged (within 10 %) at t = {conv:.2g} s" if conv is not None else ""
    err = num(summary, "disturbance_estimate_error")
    err_txt = f"final |dhat - d| = {err:.3g} m/s²" if err is not None else ""
    fig.suptitle(f"Wind (disturbance) estimate vs truth, as an acceleration: {scn.name}\n{err_txt}{extra}")
    fig.tight_layout()
    return style.save(fig, outdir, "disturbance", fmt)


def position_estimate(log, summary, scn, outdir, fmt):
    fig = style.figure("position_estimate")
    axs = fig.subplots(3, 1, sharex=True)
    t = log["t"]
    for ax, k in zip(axs, "xyz"):
        ax.plot(t, log["est_" + k], color="tab:orange", lw=1.3, label="estimated", zorder=2)
        ax.plot(t, log["meas_" + k], ".", ms=3.5, color="0.35", label="measured", zorder=3)
        ax.plot(t, log[k], color="tab:blue", lw=1.8, label="real", zorder=4)
        ax.set_ylabel(f"{k} [m]")
        if k == "x":
            ax.legend(loc="best", ncol=3)
    axs[-1].set_xlabel("time [s]")
    rmse = num(summary, "position_estimate_rmse")
    rmse_txt = f" (position estimate RMSE {rmse:.3g} m)" if rmse is not None else ""
    fig.suptitle(f"Real, estimated and measured position: {scn.name}{rmse_txt}")
    fig.tight_layout()
    return style.save(fig, outdir, "position_estimate", fmt)


# --------------------------------------------------------------------------------------------
# (5) solve times

def solve_times(log, summary, scn, outdir, fmt):
    fig = style.figure("solve_times")
    ax = fig.add_subplot(111)
    ms = log["solve_time_ms"]
    stage = log["stage"]
    ok = np.isfinite(ms) & (ms > 0)
    if not ok.any():
        ax.text(0.5, 0.5, "no positive solve time in the log", transform=ax.transAxes, ha="center")
    else:
        v = ms[ok]
        lo, hi = float(v.min()), float(v.max())
        log_scale = hi / lo > 5  # spread over more than a factor 5: log bins
        bins = np.logspace(math.log10(lo), math.log10(hi) + 1e-9, 40) if log_scale else np.linspace(lo, hi + 1e-9, 40)
        data = [ms[ok & (stage == s)] for s in (1, 2)]
        labels = [f"stage 1 ({data[0].size} steps)", f"stage 2 ({data[1].size} steps)"]
        ax.hist(data, bins=bins, stacked=True, color=["tab:blue", "tab:orange"], label=labels, edgecolor="white", lw=0.3)
        if log_scale:
            ax.set_xscale("log")
            ax.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 3.0, 5.0)))
            ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            ax.xaxis.set_minor_formatter(ticker.NullFormatter())
        for q, lab, ls in ((np.mean(v), "mean", "-"), (np.percentile(v, 50), "p50", ":"),
                           (np.percentile(v, 95), "p95", "--"), (hi, "max", "-.")):
            ax.axvline(q, color="k", ls=ls, lw=1.1, label=f"{lab} {q:.3g} ms")
        ax.legend(loc="upper right")
    bad = sum(1 for s in log["solver_status"] if s not in ("solved", "none"))  # none: no QP (lqr)
    ax.set_xlabel("solve time per control step [ms]" + (" (log scale)" if ok.any() and log_scale else ""))
    ax.set_ylabel("steps")
    ax.set_title(f"Per-step solve time (wall clock): {scn.name}, {log.n} steps, {bad} not 'solved', "
                 f"run wall time {show(num(summary, 'wall_time_s'), '.3g')} s")
    fig.tight_layout()
    return style.save(fig, outdir, "solve_times", fmt)


def parse_steps(text, n):
    try:
        steps = [int(s) for s in text.split(",") if s.strip() != ""]
    except ValueError:
        raise PlotError("--steps", f"expected comma-separated step numbers, got '{text}'")
    for k in steps:
        if not 0 <= k < n:
            raise PlotError("--steps", f"step {k} out of range 0..{n - 1}")
    return sorted(set(steps))
