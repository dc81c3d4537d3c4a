"""(6) The terminal set {e : e'Pe <= c} projected on state pairs (paper's Fig. 4).

P, K, c, c_max and the binding constraint come from `quadmpc analyze <scenario> --json`
(the tool's public output). The projection of the ellipsoid on coordinates (i, j) is the
ellipse {z : z' S^-1 z <= c} with S = (P^-1)[ij, ij]. The analysis is at the final goal with
a hover target without wind (u_r = 0, s_r = goal) and the halfplanes facing the goal.
"""
import json
import os
import shutil
import subprocess

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import style
from .readers import PlotError

STATES = ["x", "y", "z", "vx", "vy", "vz", "phi", "theta", "phidot", "thetadot"]
UNITS = {"x": "m", "y": "m", "z": "m", "vx": "m/s", "vy": "m/s", "vz": "m/s",
         "phi": "rad", "theta": "rad", "phidot": "rad/s", "thetadot": "rad/s"}
PAIRS = [("x", "y"), ("x", "vx"), ("z", "vz"), ("phi", "theta"), ("theta", "thetadot"), ("phi", "phidot")]


def find_quadmpc(explicit, start_dir):
    """--quadmpc, $QUADMPC, quadmpc on PATH, or <repo>/build*/quadmpc (newest); None if none."""
    if explicit:
        return explicit
    if os.environ.get("QUADMPC"):
        return os.environ["QUADMPC"]
    on_path = shutil.which("quadmpc")
    if on_path:
        return on_path
    repo = os.path.dirname(os.path.dirname(os.path.abspath(start_dir)))
    candidates = []
    try:
        for d in os.listdir(repo):
            p = os.path.join(repo, d, "quadmpc")
            if d.startswith("build") and os.path.isfile(p) and os.access(p, os.X_OK):
                candidates.append(p)
    except OSError:
        pass
    if os.path.join(repo, "build", "quadmpc") in candidates:
        return os.path.join(repo, "build", "quadmpc")
    return max(candidates, key=os.path.getmtime) if candidates else None


def analyze(binary, scenario_path):
    try:
        proc = subprocess.run([binary, "analyze", scenario_path, "--json"], capture_output=True, text=True,
                              timeout=300)
    except OSError as e:
        raise PlotError(binary, f"cannot run quadmpc analyze ({e.strerror})")
    except subprocess.TimeoutExpired:
        raise PlotError(binary, "quadmpc analyze timed out")
    if proc.returncode != 0:
        first = (proc.stderr.strip().splitlines() or ["no message"])[0]
        raise PlotError(scenario_path, f"quadmpc analyze failed (exit {proc.returncode}): {first}")
    try:
        a = json.loads(proc.stdout)
        P = np.array(a["P"], float)
        K = np.array(a["K"], float)
        ts = a["terminal_set"]
        c, c_max, binding = float(ts["c"]), float(ts["c_max"]), str(ts.get("binding", ""))
    except (ValueError, KeyError, TypeError) as e:
        raise PlotError(binary, f"unexpected output of quadmpc analyze --json ({type(e).__name__}: {e})")
    if P.shape != (10, 10) or K.shape != (4, 10):
        raise PlotError(binary, f"quadmpc analyze --json: P is {P.shape}, K is {K.shape}; expected 10x10 and 4x10")
    return P, K, c, c_max, binding, a


def constraint_rows(scn, K):
    """(name, a, b) rows a'e <= b of the terminal set at the goal, hover target, no wind."""
    rows = []
    for name in ("phi", "theta"):
        a = np.zeros(10)
        a[STATES.index(name)] = 1.0
        rows.append((f"{name}<=max_tilt", a, scn.max_tilt))
        rows.append((f"{name}>=-max_tilt", -a, scn.max_tilt))
    du = scn.mass * scn.gravity / 4.0  # |u_i| <= m g / 4 (rotor force in [0, m g/2])
    for i in range(4):
        rows.append((f"u{i + 1}<=upper", -K[i], du))  # u = u_r - K e
        rows.append((f"u{i + 1}>=lower", K[i], du))
    g = np.array(scn.goal[:2])
    for j, (cx, cy, r) in enumerate(scn.obstacles):
        c = np.array([cx, cy])
        dist = float(np.hypot(*(g - c)))
        if dist < 1e-12:
            continue
        n = (g - c) / dist
        a = np.zeros(10)
        a[0], a[1] = -n
        rows.append((f"halfplane {j}", a, dist - (r + scn.inflation)))
    return rows


def ellipse(S, c, num=200):
    L = np.linalg.cholesky(S)
    t = np.linspace(0, 2 * np.pi, num)
    return np.sqrt(c) * (L @ np.vstack([np.cos(t), np.sin(t)]))


def _frozen_rows(log, scn):
    """Untilted reconstruction of the run's stage-2 halfplanes (frozen at the switch, facing the
    estimated position there) as rows a'e <= b around the goal; [] without a stage 2."""
    from .run_figures import halfplanes_facing, stage2_index
    k2 = stage2_index(log) if log is not None else None
    if k2 is None:
        return []
    g = np.array(scn.goal[:2])
    rows = []
    for j, (n, off) in enumerate(halfplanes_facing(scn, np.array([log["est_x"][k2], log["est_y"][k2]]))):
        a = np.zeros(10)
        a[0], a[1] = -n
        rows.append((f"halfplane {j}", a, float(n @ g) - off))
    return rows


def _in_plane_lines(rows, i, j, ext, notes):
    """Rows whose normal lies in coordinates (i, j), within 3 times ext; the others go to notes."""
    lines = []
    for name, a, b in rows:
        ai, aj = a[i], a[j]
        if np.any(np.abs(np.delete(a, [i, j])) > 1e-12) or (ai == 0 and aj == 0):
            continue
        dist = abs(b) / np.hypot(ai, aj)  # distance of the line from the centre
        foot = b * np.array([ai, aj]) / (ai * ai + aj * aj)  # its closest point
        if np.any(np.abs(foot) > 3.0 * ext) or dist > 3.0 * np.hypot(*ext):
            unit = UNITS[STATES[i]] if abs(ai) >= abs(aj) else UNITS[STATES[j]]
            notes.append((dist, f"{name} ({dist:.2g} {unit} away)"))
            continue
        lines.append((name, ai, aj, b))
        ext = np.maximum(ext, 1.15 * np.abs(foot))
    return lines, ext


def _draw_line(ax, ai, aj, b, ext, **kw):
    if abs(aj) > abs(ai):
        zs = np.array([-ext[0], ext[0]])
        ax.plot(zs, (b - ai * zs) / aj, **kw)
    else:
        zs = np.array([-ext[1], ext[1]])
        ax.plot((b - aj * zs) / ai, zs, **kw)


def terminal_set(summary, scn, outdir, fmt, binary, log=None):
    P, K, c, c_max, binding, _ = analyze(binary, scn.path)
    Pi = np.linalg.inv(P)
    Pi = 0.5 * (Pi + Pi.T)
    rows = constraint_rows(scn, K)
    by_name = {name: (a, b) for name, a, b in rows}
    touch = None
    if binding in by_name:
        a, b = by_name[binding]
        q = float(a @ Pi @ a)
        if q > 0 and b > 0:
            touch = b * (Pi @ a) / q  # the point of {e'Pe <= c_max} on a'e = b
    # This run's own stage-2 terminal set (summary.json) and its frozen halfplanes (log.csv).
    run_cmax = summary.get("terminal_c_max")
    run_bind = str(summary.get("terminal_binding") or "")
    frozen = _frozen_rows(log, scn)
    has_run = (bool(frozen) and isinstance(run_cmax, (int, float)) and not isinstance(run_cmax, bool)
               and run_cmax > 0)
    fig = style.figure("terminal_set")
    axs = fig.subplots(2, 3)
    for ax, (si, sj) in zip(axs.flat, PAIRS):
        i, j = STATES.index(si), STATES.index(sj)
        S = Pi[np.ix_([i, j], [i, j])]
        big = ellipse(S, c_max)
        small = ellipse(S, c)
        ax.fill(small[0], small[1], color="tab:blue", alpha=0.35, lw=0)
        ax.plot(small[0], small[1], color="tab:blue", lw=1.5)
        ax.plot(big[0], big[1], color="tab:red", lw=1.3, ls="--")
        if has_run:
            run = ellipse(S, run_cmax)
            ax.plot(run[0], run[1], color="tab:purple", lw=1.3, ls=":")
        ext = np.abs(big).max(axis=1) * 1.25
        # Constraints whose normal lies in this plane are lines here: draw those within reach
        # (at most 3 times the c_max ellipse's extent), list the others.
        notes = []
        lines, ext = _in_plane_lines(rows, i, j, ext, notes)
        run_notes = []
        run_lines, ext = _in_plane_lines(frozen, i, j, ext, run_notes) if has_run else ([], ext)
        for name, ai, aj, b in lines:
            _draw_line(ax, ai, aj, b, ext, color="tab:green" if name == binding else "k", lw=1.4, ls="-.")
        for name, ai, aj, b in run_lines:
            _draw_line(ax, ai, aj, b, ext, color="tab:purple", lw=2.0 if name == run_bind else 1.0, ls=":")
        if touch is not None:
            ax.plot(touch[i], touch[j], "*", ms=12, color="tab:green", mec="k", mew=0.6, zorder=5)
            ax.plot(-touch[i], -touch[j], "*", ms=9, color="none", mec="tab:green", mew=1.0, zorder=5)
        ax.set_xlim(-ext[0], ext[0])
        ax.set_ylim(-ext[1], ext[1])
        ax.set_xlabel(f"e_{si} = {si} - {si}_r [{UNITS[si]}]")
        ax.set_ylabel(f"e_{sj} = {sj} - {sj}_r [{UNITS[sj]}]")
        ax.set_title(f"{si} - {sj}")
        if UNITS[si] == UNITS[sj]:
            ax.set_aspect("equal", adjustable="box")
        if notes:
            notes.sort()
            text = (f"off the plot: {notes[0][1]}" if len(notes) == 1 else
                    f"off the plot: {len(notes)} goal-facing constraints,\nnearest {notes[0][1]}")
            ax.text(0.02, 0.02, text, transform=ax.transAxes, fontsize=8, va="bottom", color="0.25",
                    bbox=dict(facecolor="white", alpha=0.8, edgecolor="none", pad=1.5))
    handles = [
        Patch(facecolor="tab:blue", alpha=0.5, edgecolor="tab:blue", label=f"configured terminal set, c = {c:.3g}"),
        Line2D([], [], color="tab:red", ls="--", label=f"largest admissible set (analyze), c_max = {c_max:.3g}"),
        Line2D([], [], color="k", ls="-.",
               label=f"state bounds |phi|, |theta| <= {scn.max_tilt:g} rad; halfplanes facing the goal"),
        Line2D([], [], ls="none", marker="*", ms=11, color="tab:green", mec="k",
               label=f"c_max set touching the binding {binding}, projected (hollow: mirror)"),
    ]
    if has_run:
        handles.append(Line2D([], [], color="tab:purple", ls=":", lw=1.5,
                              label=f"this run at the stage-2 switch: c_max = {run_cmax:.3g}, binding {run_bind}"))
        handles.append(Line2D([], [], color="tab:purple", ls=":", lw=1.0,
                              label="this run's frozen halfplanes (untilted reconstruction; bold: binding)"))
    fig.legend(handles=handles, loc="lower center", ncol=2, frameon=False)
    fig.suptitle(f"Terminal set e'Pe <= c projected on state pairs ({scn.name}): binding constraint {binding}\n"
                 "quadmpc analyze: at the goal, hover target without wind, halfplanes facing the goal")
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    return style.save(fig, outdir, "terminal_set", fmt)
