"""Pictures of quadmpc runs and sweeps (issue 5).

Reads only what `quadmpc` writes into a run folder (log.csv, summary.json,
scenario.resolved.yaml) or a sweep folder (sweep.csv, runs/<run_id>/...), plus the public
output of `quadmpc analyze --json` for the terminal set. Entry point: scripts/plot.
"""
