"""scripts/plot DIR [--out OUTDIR] [--format png|svg] [--steps K1,K2,...] [--quadmpc PATH]
   scripts/plot DIR --animate [--fps F] [--animate-format mp4|gif] [--out OUTDIR]

Exit status: 0 images written; 2 bad input or arguments (one line on stderr:
`plot: <path>: <what is wrong>`, or `plot: <path>:<line>: ...`); 1 an unexpected internal error
(also one line).
"""
import argparse
import os
import sys

USAGE_EPILOG = """\
A run folder (quadmpc run --out DIR) holds log.csv, summary.json and scenario.resolved.yaml;
it gives trajectory, states, disturbance, position_estimate, solve_times and terminal_set
images (the terminal set runs `quadmpc analyze DIR/scenario.resolved.yaml --json`: the
binary is --quadmpc, else $QUADMPC, else quadmpc on PATH, else the newest build*/quadmpc of
this repository; without one, that image is skipped with a warning).
When the run folder has obstacles.csv (moving obstacles), the trajectory image draws their
tracks; with halfplanes.csv it draws the QP's logged (tilted) halfplanes at --steps, else
untilted ones rebuilt from the estimated position.
A sweep folder (quadmpc sweep) holds sweep.csv and runs/<run_id>/; it gives sweep_states and
sweep_wall_time images. Images are written into DIR, or into OUTDIR.

--animate writes only an animation of a run folder, top-down, one frame per control step (at
--fps 10 and dt 0.1 s, real time): the vehicle and its trail, the estimate, the obstacles at
that instant (obstacles.csv), the QP's halfplanes and free region (halfplanes.csv), the
intermediate and final goals. It is animation.mp4 when ffmpeg is on PATH (apt-get install
ffmpeg), else animation.gif (Pillow, which matplotlib already needs); --animate-format picks
one (mp4 without ffmpeg is an error)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        sys.stderr.write(f"plot: {message} (see scripts/plot --help)\n")
        sys.exit(2)


def _parser():
    p = _Parser(prog="scripts/plot", description="Pictures of a quadmpc run folder or sweep folder (matplotlib).",
                epilog=USAGE_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", help="a run folder or a sweep folder")
    p.add_argument("--out", metavar="OUTDIR", help="write the images here instead of into DIR")
    p.add_argument("--format", choices=("png", "svg"), help="image format (default png)")
    p.add_argument("--steps", metavar="K1,K2,...",
                   help="run folder: control steps (log rows, from 0) whose halfplanes the top-down view draws "
                        "(default: the first step, the middle of stage 1 and the stage-2 switch)")
    p.add_argument("--quadmpc", metavar="PATH", help="quadmpc binary for the terminal set (quadmpc analyze)")
    p.add_argument("--animate", action="store_true",
                   help="run folder: write only the animation (animation.mp4 or animation.gif), no images")
    p.add_argument("--fps", type=_fps, metavar="F", help="--animate: frames (control steps) per second (default 10)")
    p.add_argument("--animate-format", choices=("mp4", "gif"),
                   help="--animate: mp4 (needs ffmpeg on PATH) or gif (default: mp4 when ffmpeg is on PATH, "
                        "else gif)")
    return p


def _fps(text):
    try:
        v = float(text)
    except ValueError:
        v = None
    if v is None or not (0 < v < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a positive number of frames per second, got '{text}'")
    return v


def _check_args(p, args):
    if not args.animate:
        given = [o for o, v in (("--fps", args.fps), ("--animate-format", args.animate_format)) if v is not None]
        if given:
            p.error(f"{' and '.join(given)} need{'s' if len(given) == 1 else ''} --animate")
    else:
        given = [o for o, v in (("--format", args.format), ("--steps", args.steps)) if v is not None]
        if given:
            p.error(f"{', '.join(given)}: for the images, not --animate (which writes only the animation)")
    if args.format is None:
        args.format = "png"
    if args.fps is None:
        args.fps = 10.0


def _outdir(args):
    out = args.out or args.dir
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        from .readers import PlotError
        raise PlotError(out, f"cannot create the output folder ({e.strerror})")
    if not os.access(out, os.W_OK):
        from .readers import PlotError
        raise PlotError(out, "output folder is not writable")
    return out


def plot_run(args):
    from . import run_figures as rf
    from . import terminal
    from .readers import Log, PlotError, Scenario, read_summary

    d = args.dir
    log = Log(os.path.join(d, "log.csv"), rf.REQUIRED_COLUMNS)
    summary = read_summary(os.path.join(d, "summary.json"))
    scn = Scenario(os.path.join(d, "scenario.resolved.yaml"))
    if args.animate:
        return animate_run(args, log, summary, scn)
    steps = rf.parse_steps(args.steps, log.n) if args.steps else rf.default_steps(log)
    tracks = rf.obstacle_tracks(d, log, scn)
    logged = rf.logged_halfplanes(d, log, scn)
    out = _outdir(args)
    written = [
        rf.trajectory(log, summary, scn, out, args.format, steps, tracks, logged),
        rf.states(log, summary, scn, out, args.format),
        rf.disturbance(log, summary, scn, out, args.format),
        rf.position_estimate(log, summary, scn, out, args.format),
        rf.solve_times(log, summary, scn, out, args.format),
    ]
    for p in written:
        print(p, flush=True)
    binary = terminal.find_quadmpc(args.quadmpc, os.path.dirname(os.path.abspath(__file__)))
    if binary is None:
        sys.stderr.write("plot: warning: terminal_set skipped: no quadmpc binary found "
                         "(give --quadmpc PATH or set QUADMPC)\n")
        return 0
    try:
        print(terminal.terminal_set(summary, scn, out, args.format, binary, log), flush=True)
    except PlotError:
        if args.quadmpc or os.environ.get("QUADMPC"):
            raise
        # a binary found by searching may be stale: warn, the other images are written
        e = sys.exc_info()[1]
        sys.stderr.write(f"plot: warning: terminal_set skipped: {e.path}: {e.what}\n")
    return 0


def animate_run(args, log, summary, scn):
    from . import animation
    from . import run_figures as rf

    d = args.dir
    fmt = animation.choose_format(args.animate_format)
    tracks = rf.obstacle_tracks(d, log, scn)
    logged = rf.logged_halfplanes(d, log, scn)  # every input is read before anything is written
    if logged is None and scn.obstacles:
        rf.warn(f"{os.path.join(d, 'halfplanes.csv')}: no such file (a run folder of an older quadmpc): "
                "the animation draws no halfplanes")
    out = _outdir(args)
    print(animation.animate(log, summary, scn, tracks, logged, out, fmt, args.fps), flush=True)
    return 0


def plot_sweep(args):
    from . import sweep_figures as sf
    from .readers import PlotError

    if args.animate:
        raise PlotError(args.dir, "--animate draws a run folder (log.csv), and this is a sweep folder")
    sweep, variants = sf.load(args.dir)
    out = _outdir(args)
    for p in (sf.sweep_states(sweep, variants, out, args.format),
              sf.sweep_wall_time(sweep, variants, out, args.format)):
        print(p, flush=True)
    return 0


def main(argv=None):
    p = _parser()
    args = p.parse_args(argv)
    _check_args(p, args)
    try:
        from .readers import PlotError
    except Exception as e:  # pragma: no cover - a broken installation
        sys.stderr.write(f"plot: cannot load the plotting modules ({type(e).__name__}: {e})\n")
        return 1
    try:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            sys.stderr.write("plot: matplotlib is missing: install Debian's python3-matplotlib and run "
                             "with /usr/bin/python3\n")
            return 1
        d = args.dir
        if not os.path.exists(d):
            raise PlotError(d, "no such directory")
        if not os.path.isdir(d):
            raise PlotError(d, "not a directory (expected a run folder or a sweep folder)")
        if os.path.exists(os.path.join(d, "sweep.csv")):
            return plot_sweep(args)
        if any(os.path.exists(os.path.join(d, f)) for f in ("log.csv", "summary.json", "scenario.resolved.yaml")):
            return plot_run(args)
        raise PlotError(d, "neither a run folder (no log.csv) nor a sweep folder (no sweep.csv)")
    except PlotError as e:
        sys.stderr.write(f"plot: {e.path}: {e.what}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("plot: interrupted\n")
        return 130
    except Exception as e:  # never a traceback (unless QUADMPC_PLOT_DEBUG=1, for debugging the tool)
        if os.environ.get("QUADMPC_PLOT_DEBUG") == "1":
            raise
        sys.stderr.write(f"plot: {args.dir}: internal error ({type(e).__name__}: {e})\n")
        return 1
