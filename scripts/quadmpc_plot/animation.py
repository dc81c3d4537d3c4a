"""scripts/plot DIR --animate: the flight top-down, one frame per control step.

The artists are made once and updated per frame (set_data, set_center, set_xy, set_segments).
What does not change (axes, ticks, grid, legend) is drawn once; each frame restores that
background and draws only the artists in the plot area and the title (blitting), then hands
the canvas's pixels to the writer, so a frame costs a few milliseconds instead of a full
figure draw. The movie goes to a temporary file in the output folder, renamed when complete,
so a failed or interrupted run leaves no half-written animation.
"""
import logging
import os
import shutil
import signal
import subprocess
import tempfile
import threading

import numpy as np
from PIL import Image
from matplotlib import animation as manimation
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from . import style
from .readers import PlotError
from .run_figures import free_region, plot_box, run_title

def choose_format(requested):
    """--animate-format, else mp4 when ffmpeg is on PATH, else gif."""
    have_ffmpeg = shutil.which("ffmpeg") is not None
    if requested == "mp4" and not have_ffmpeg:
        raise PlotError("--animate-format mp4", "ffmpeg is not on PATH (apt-get install ffmpeg), "
                                                "or use --animate-format gif")
    if requested:
        return requested
    return "mp4" if have_ffmpeg else "gif"


def _segment(n, off, x0, x1, y0, y1):
    """The part of the line n'q = off inside the box, as two points, or None."""
    nn = float(n @ n)
    if nn == 0.0:
        return None
    p = n * (off / nn)
    d = np.array([-n[1], n[0]])
    lo, hi = -np.inf, np.inf
    for pi, di, a, b in ((p[0], d[0], x0, x1), (p[1], d[1], y0, y1)):
        if abs(di) < 1e-15:
            if not a <= pi <= b:
                return None
            continue
        s0, s1 = sorted(((a - pi) / di, (b - pi) / di))
        lo, hi = max(lo, s0), min(hi, s1)
    if lo >= hi:
        return None
    return [p + lo * d, p + hi * d]


class _Scene:
    """The figure and its artists; frame(k) moves them to control step k."""

    def __init__(self, log, summary, scn, tracks, logged):
        self.log, self.scn, self.tracks, self.logged = log, scn, tracks, logged
        self.fig = style.figure("animation", dpi=style.ANIMATION_DPI)
        ax = self.ax = self.fig.add_subplot(111)
        self.box = plot_box(log, scn, tracks)
        x0, x1, y0, y1 = self.box
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_anchor("W")  # a tall box (moving obstacles) sits by its legend, not mid-figure
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        self.corners = [np.array(v, float) for v in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]
        handles = []

        # The QP's halfplanes of the step: the free region (their intersection within the box)
        # and each boundary line.
        if logged is not None:
            self.region = Polygon(np.zeros((3, 2)), closed=True, facecolor="tab:purple", alpha=0.10,
                                  edgecolor="none", zorder=1)
            self.region_edge = Polygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="tab:purple",
                                       lw=1.5, zorder=2)
            ax.add_patch(self.region)
            ax.add_patch(self.region_edge)
            self.hp_lines = LineCollection([], colors="tab:purple", linewidths=0.8, linestyles=":", alpha=0.8,
                                           zorder=2)
            ax.add_collection(self.hp_lines)
            handles.append(Patch(facecolor=(0.58, 0.40, 0.74, 0.25), edgecolor="tab:purple",
                                 label="free region of the QP (halfplanes.csv)"))
            handles.append(Line2D([], [], color="tab:purple", lw=0.8, ls=":", label="its halfplanes' lines"))

        # Obstacles: true radius filled, inflated radius dashed, the id in the middle.
        self.moving = [j for j in range(tracks.n) if tracks.moving(j)]
        self.true, self.inflated, self.labels = [], [], []
        for j, (cx, cy, r) in enumerate(tracks.at(0)):
            c1 = Circle((cx, cy), r, facecolor="0.45", edgecolor="0.2", zorder=3)
            c2 = Circle((cx, cy), r + scn.inflation, fill=False, ls="--", edgecolor="0.35", lw=1, zorder=3)
            ax.add_patch(c1)
            ax.add_patch(c2)
            self.true.append(c1)
            self.inflated.append(c2)
            # The id as a marker: a path made once, cheaper to draw per frame than a text.
            self.labels.append(ax.plot([cx], [cy], ls="none", marker=f"${j}$", ms=4 + 2 * len(str(j)),
                                       mew=0, color="white", zorder=4)[0])
        for j in self.moving:  # the whole track, faint
            ax.plot(tracks.x[:, j], tracks.y[:, j], color="0.6", lw=0.8, zorder=2)
        if tracks.n:
            handles.append(Patch(facecolor="0.45", edgecolor="0.2", label="obstacle (true radius)"))
            handles.append(Line2D([], [], ls="--", color="0.35",
                                  label=f"inflated: + vehicle {scn.vehicle_radius:g} + margin {scn.margin:g} m"))
        if self.moving:
            handles.append(Line2D([], [], color="0.6", lw=0.8, label="moving obstacle's track"))

        handles.append(ax.plot(scn.start[0], scn.start[1], "^", ms=9, color="tab:green", mec="k", zorder=8,
                               label="start")[0])
        handles.append(ax.plot(scn.goal[0], scn.goal[1], "X", ms=11, color="tab:red", mec="k", zorder=8,
                               label="goal")[0])
        self.goal, = ax.plot([], [], "*", ms=13, color="tab:green", mec="k", mew=0.6, zorder=7,
                             label="intermediate goal (log.csv)")
        self.trail, = ax.plot([], [], color="tab:blue", lw=1.8, zorder=5, label="flown path so far (true)")
        self.vehicle, = ax.plot([], [], "o", ms=8, color="tab:blue", mec="k", zorder=9, label="vehicle (true)")
        self.estimate, = ax.plot([], [], "o", ms=10, mfc="none", mec="tab:orange", mew=2, zorder=9,
                                 label="estimated position")
        handles += [self.goal, self.trail, self.vehicle, self.estimate]
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, framealpha=0.9)

        self.fig.suptitle(run_title(scn, summary), fontsize=11)
        self.title = ax.set_title(" ", fontsize=10)  # per frame: t, step, stage
        self.fig.tight_layout()

        # Blitting: everything in the plot area and the title is drawn per frame, in z-order,
        # over a background of the rest drawn once (after the legend, which copies its
        # handles' properties, "animated" among them).
        self.dynamic = sorted([*ax.patches, *ax.lines, *ax.collections, *ax.texts, self.title],
                              key=lambda a: a.get_zorder())
        for a in self.dynamic:
            a.set_animated(True)
        canvas = self.fig.canvas
        canvas.draw()
        self.background = canvas.copy_from_bbox(self.fig.bbox)

    def rgba(self):
        """The current frame's pixels (RGBA bytes, frame_size)."""
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for a in self.dynamic:
            self.fig.draw_artist(a)
        return bytes(canvas.buffer_rgba())

    def frame(self, k):
        log, tracks = self.log, self.tracks
        x, y = log["x"], log["y"]
        self.trail.set_data(x[:k + 1], y[:k + 1])
        self.vehicle.set_data([x[k]], [y[k]])
        self.estimate.set_data([log["est_x"][k]], [log["est_y"][k]])
        self.goal.set_data([log["goal_x"][k]], [log["goal_y"][k]])
        for j in self.moving:
            c = (tracks.x[k, j], tracks.y[k, j])
            r = tracks.radius[k, j]
            self.true[j].set_center(c)
            self.true[j].set_radius(r)
            self.inflated[j].set_center(c)
            self.inflated[j].set_radius(r + self.scn.inflation)
            self.labels[j].set_data([c[0]], [c[1]])
        extra = ""
        if self.logged is not None:
            hp = [(n, off) for _, n, off in self.logged.by_step[k]]
            poly = free_region(self.corners, hp)
            for p in (self.region, self.region_edge):
                p.set_visible(bool(poly))
                if poly:
                    p.set_xy(np.array(poly))
            self.hp_lines.set_segments([s for s in (_segment(n, off, *self.box) for n, off in hp) if s is not None])
            extra = f", {len(hp)} halfplane{'' if len(hp) == 1 else 's'}" + ("" if poly or not hp else
                                                                             " (no free region in view)")
        stage = log["stage"][k]
        stage_txt = f"stage {int(stage)}" if np.isfinite(stage) else "stage ?"
        self.title.set_text(f"t = {log['t'][k]:.1f} s, step {k}, {stage_txt}{extra}")


UNCHANGED = 255  # the GIF's transparent palette index: "as in the previous frame"


def _palette(im, exact=64, size=UNCHANGED):
    """`size` colours (a (size, 3) uint8 array) for the frames of im: the `exact` most frequent
    colours as they are (white stays white, the flat fills stay flat), the rest from a median
    cut (the antialiased edges, the small markers)."""
    counts = sorted(im.getcolors(im.size[0] * im.size[1]), reverse=True)
    colours = [c for _, c in counts[:exact]]
    cut = im.quantize(size - len(colours), method=Image.Quantize.MEDIANCUT).getpalette()[:3 * (size - len(colours))]
    seen = set(colours)
    for i in range(0, len(cut), 3):
        c = tuple(cut[i:i + 3])
        if c not in seen:
            seen.add(c)
            colours.append(c)
    colours += [colours[-1]] * (size - len(colours))
    return np.array(colours, np.uint8)


class _GifWriter(manimation.PillowWriter):
    """PillowWriter fed with the scene's blitted pixels. Every frame is mapped as it comes onto
    one palette of 255 colours, made up front from the first, middle and last frames (their
    legend has every colour), each pixel to its nearest palette colour (a lookup table filled as
    new colours appear: Image.quantize(palette=...) rounds colours first and turns white grey).
    A pixel as in the previous frame gets the transparent index 255 (disposal 1: the previous
    frame stays), which LZW packs into almost nothing. One global palette and these deltas make
    the GIF several times smaller and faster to write than PillowWriter's palette per frame,
    and a frame held as palette indices is a quarter of an RGBA one."""

    def __init__(self, scene, fps):
        super().__init__(fps=fps)
        self.scene = scene
        n = scene.log.n
        samples = []
        for k in sorted({0, n // 2, n - 1}):
            scene.frame(k)
            samples.append(self._rgb(scene.rgba()))
        w, h = samples[0].size
        mosaic = Image.new("RGB", (w, h * len(samples)))
        for i, im in enumerate(samples):
            mosaic.paste(im, (0, h * i))
        self.colours = _palette(mosaic)
        self.flat = self.colours.ravel().tolist() + [255, 255, 255]  # + the transparent index
        self.lut = np.full(1 << 24, -1, np.int16)  # 0xBBGGRR -> palette index, -1: not seen yet
        self.previous = None

    def _rgb(self, rgba):
        w, h = self.scene.fig.canvas.get_width_height()
        return Image.frombuffer("RGBA", (w, h), rgba, "raw", "RGBA", 0, 1).convert("RGB")

    def _indices(self, rgba):
        key = np.frombuffer(rgba, "<u4") & 0xFFFFFF  # the figure is opaque: the alpha byte is left out
        idx = self.lut[key]
        if (idx < 0).any():
            new = np.unique(key[idx < 0])
            rgb = np.stack([new & 255, (new >> 8) & 255, (new >> 16) & 255], axis=1).astype(np.int32)
            d = ((rgb[:, None, :] - self.colours[None, :, :].astype(np.int32)) ** 2).sum(axis=2)
            self.lut[new] = d.argmin(axis=1)
            idx = self.lut[key]
        return idx.astype(np.uint8)

    def grab_frame(self, **savefig_kwargs):
        w, h = self.scene.fig.canvas.get_width_height()
        idx = self._indices(self.scene.rgba())
        enc = idx
        if self.previous is not None:
            enc = idx.copy()
            enc[idx == self.previous] = UNCHANGED
        self.previous = idx
        im = Image.fromarray(enc.reshape(h, w))  # mode L, made P by putpalette
        im.putpalette(self.flat)
        self._frames.append(im)

    def finish(self):
        self._frames[0].save(self.outfile, save_all=True, append_images=self._frames[1:],
                             duration=int(round(1000 / self.fps)), loop=0, optimize=False,
                             transparency=UNCHANGED, disposal=1)


class _Mp4Writer(manimation.FFMpegWriter):
    """FFMpegWriter (H.264, yuv420p) fed with the scene's blitted pixels."""

    def __init__(self, scene, fps):
        super().__init__(fps=fps, codec="h264")
        self.scene = scene

    def grab_frame(self, **savefig_kwargs):
        self._proc.stdin.write(self.scene.rgba())


def _writer(fmt, scene, fps):
    return (_Mp4Writer if fmt == "mp4" else _GifWriter)(scene, fps)


def _terminated(signum, frame):
    raise SystemExit(128 + signum)


def _main_thread():
    return threading.current_thread() is threading.main_thread()


def animate(log, summary, scn, tracks, logged, outdir, fmt, fps):
    """Writes OUTDIR/animation.<fmt> and returns its path."""
    final = os.path.join(outdir, f"animation.{fmt}")
    scene = _Scene(log, summary, scn, tracks, logged)
    try:
        fd, tmp = tempfile.mkstemp(prefix=".animation.", suffix=f".{fmt}", dir=outdir)
        os.close(fd)
    except OSError as e:
        style.close(scene.fig)
        raise PlotError(outdir, f"cannot write the animation ({e.strerror})")
    done = False
    # SIGTERM (a killed job) ends like Ctrl-C: through the finally below, which removes the
    # temporary file.
    old_term = signal.signal(signal.SIGTERM, _terminated) if _main_thread() else None
    # ffmpeg's complaint comes in the one error line below, not also as matplotlib's warning.
    mlog = logging.getLogger("matplotlib.animation")
    old_level = mlog.level
    mlog.setLevel(logging.ERROR)
    try:
        writer = _writer(fmt, scene, fps)
        with writer.saving(scene.fig, tmp, dpi=style.ANIMATION_DPI):
            for k in range(log.n):
                scene.frame(k)
                writer.grab_frame()
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # as an ordinary file, not mkstemp's 0600
        os.replace(tmp, final)
        done = True
    except OSError as e:
        raise PlotError(final, f"cannot write the animation ({e.strerror or e})")
    except subprocess.CalledProcessError as e:
        first = ((e.stderr or "").strip().splitlines() or ["no message"])[-1]
        raise PlotError(final, f"ffmpeg failed (exit {e.returncode}): {first}")
    finally:
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)
        mlog.setLevel(old_level)
        style.close(scene.fig)
        if not done:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return final
