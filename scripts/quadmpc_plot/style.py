"""Shared matplotlib set-up: Agg backend (no display), sizes, colours, saving."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 120
# Figure sizes [in]; at DPI the PNGs are exactly these times 120 pixels (no bbox cropping).
SIZES = {
    "trajectory": (12.0, 6.0),
    "states": (12.0, 8.0),
    "disturbance": (10.0, 6.0),
    "position_estimate": (10.0, 6.0),
    "solve_times": (10.0, 6.0),
    "terminal_set": (12.0, 7.5),
    "sweep_states": (10.0, 8.0),
    "sweep_wall_time": (10.0, 6.0),
    "animation": (9.6, 5.4),
}
# The animation's frames are drawn at this DPI: SIZES["animation"] times 100 = 960 x 540 pixels
# (even numbers, as H.264's yuv420p wants).
ANIMATION_DPI = 100
AXIS_COLORS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}
STAGE2_SHADE = dict(color="0.85", alpha=0.5, lw=0)

plt.rcParams.update({
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "svg.fonttype": "none",
})


def figure(name, **kwargs):
    return plt.figure(figsize=SIZES[name], **kwargs)


def save(fig, outdir, name, fmt):
    path = os.path.join(outdir, f"{name}.{fmt}")
    try:
        fig.savefig(path, format=fmt, dpi=DPI)
    except OSError as e:
        from .readers import PlotError
        raise PlotError(path, f"cannot write the image ({e.strerror})")
    finally:
        plt.close(fig)
    return path


def close(fig):
    plt.close(fig)


def shade_stage2(ax, t, stage, label=False):
    """Grey band over the stage-2 part of the run."""
    idx = [i for i, s in enumerate(stage) if s == 2]
    if not idx:
        return
    t0 = t[idx[0]]
    t1 = t[-1] + (t[1] - t[0] if len(t) > 1 else 0.0)
    ax.axvspan(t0, t1, label="stage 2" if label else None, **STAGE2_SHADE)
