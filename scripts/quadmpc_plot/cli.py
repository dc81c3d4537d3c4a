"""scripts/plot DIR [--out OUTDIR] [--format png|svg] [--steps K1,K2,...] [--quadmpc PATH]

Exit status: 0 images written; 2 bad input or arguments (one line on stderr:
`plot: <path>: <what is wrong>`); 1 an unexpected internal error (also one line).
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
A sweep folder (quadmpc sweep) holds sweep.csv and runs/<run_id>/; it gives sweep_states and
sweep_wall_time images. Images are written into DIR, or into OUTDIR."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        sys.stderr.write(f"plot: {message} (see scripts/plot --help)\n")
        sys.exit(2)


def _parser():
    p = _Parser(prog="scripts/plot", description="Pictures of a quadmpc run folder or sweep folder (matplotlib).",
                epilog=USAGE_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", help="a run folder or a sweep folder")
    p.add_argument("--out", metavar="OUTDIR", help="write the images here instead of into DIR")
    p.add_argument("--format", choices=("png", "svg"), default="png", help="image format (default png)")
    p.add_argument("--steps", metavar="K1,K2,...",
                   help="run folder: control steps (log rows, from 0) whose halfplanes the top-down view draws "
                        "(default: the first step, the middle of stage 1 and the stage-2 switch)")
    p.add_argument("--quadmpc", metavar="PATH", help="quadmpc binary for the terminal set (quadmpc analyze)")
    return p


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
    steps = rf.parse_steps(args.steps, log.n) if args.steps else rf.default_steps(log)
    out = _outdir(args)
    written = [
        rf.trajectory(log, summary, scn, out, args.format, steps),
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


def plot_sweep(args):
    from . import sweep_figures as sf

    sweep, variants = sf.load(args.dir)
    out = _outdir(args)
    for p in (sf.sweep_states(sweep, variants, out, args.format),
              sf.sweep_wall_time(sweep, variants, out, args.format)):
        print(p, flush=True)
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)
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
