#!/usr/bin/python3
"""Writes RUN/obstacles.csv and RUN/halfplanes.csv next to a run's log.csv, in the format
quadmpc writes them (moving obstacles), for testing scripts/plot against a run folder of a
quadmpc that does not write them (yet).

    make_moving_csv.py RUN [--velocity ID=VX,VY ...] [--tilt RAD] [--seed N] [--no-halfplanes]

--velocity gives obstacle ID (0-based, in scenario.resolved.yaml's list) a velocity [m/s]; it is
written into RUN/scenario.resolved.yaml too (the obstacle's flow map gets `velocity: [vx, vy]`).
obstacles.csv (t,id,x,y,radius: every step of log.csv, every obstacle, centre = center +
velocity * t) is written only when some obstacle moves, as quadmpc does. halfplanes.csv
(t,id,normal_x,normal_y,offset) holds, per step, each obstacle's tangent halfplane facing the
estimated position (est_x, est_y), the normal turned by a seeded tilt in [-RAD, RAD] (default:
controller.random_tilt), offset = normal'centre + radius + vehicle.radius +
controller.obstacle_margin; in stage 2 the standing obstacles' halfplanes stay those of the
switch. Not the controller's own halfplanes (it predicts one stage ahead), but the same kind of
rows. Reads the scenario with scripts/quadmpc_plot's reader.
"""
import argparse
import csv
import math
import os
import random
import re
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
sys.dont_write_bytecode = True

from quadmpc_plot.readers import Scenario  # noqa: E402


def velocities(args, n):
    out = {}
    for item in args:
        m = re.fullmatch(r"(\d+)=([^,]+),([^,]+)", item)
        if not m or int(m.group(1)) >= n:
            sys.exit(f"make_moving_csv.py: --velocity {item}: expected ID=VX,VY with ID in 0..{n - 1}")
        out[int(m.group(1))] = (float(m.group(2)), float(m.group(3)))
    return out


def add_velocities(path, vel):
    """Gives the k-th `  - {center: ..., radius: ...}` line under `obstacles:` a velocity."""
    lines = open(path).read().splitlines(keepends=True)
    k, inside = 0, False
    for i, line in enumerate(lines):
        if line.startswith("obstacles:"):
            inside = True
            continue
        if inside and line.startswith("  - {"):
            if k in vel:
                vx, vy = vel[k]
                lines[i] = re.sub(r"(, velocity: \[[^]]*\])?}\s*$", f", velocity: [{vx!r}, {vy!r}]}}\n", line)
            k += 1
        elif inside and not line.startswith(" "):
            inside = False
    with open(path, "w") as f:
        f.writelines(lines)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("run")
    p.add_argument("--velocity", action="append", default=[])
    p.add_argument("--tilt", type=float)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--no-halfplanes", action="store_true")
    a = p.parse_args()

    scn_path = os.path.join(a.run, "scenario.resolved.yaml")
    scn = Scenario(scn_path)
    vel = velocities(a.velocity, len(scn.obstacles))
    if vel:
        add_velocities(scn_path, vel)
        scn = Scenario(scn_path)
    with open(os.path.join(a.run, "log.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    tilt = a.tilt if a.tilt is not None else float(scn.value("controller.random_tilt") or 0.0)
    inflation = scn.inflation

    if scn.moving:
        with open(os.path.join(a.run, "obstacles.csv"), "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["t", "id", "x", "y", "radius"])
            for r in rows:
                for j, (cx, cy, rad) in enumerate(scn.obstacles_at(float(r["t"]))):
                    w.writerow([r["t"], j, repr(cx), repr(cy), repr(rad)])

    if scn.obstacles and not a.no_halfplanes:
        rng = random.Random(a.seed)
        frozen = None
        with open(os.path.join(a.run, "halfplanes.csv"), "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["t", "id", "normal_x", "normal_y", "offset"])
            for r in rows:
                t, px, py = float(r["t"]), float(r["est_x"]), float(r["est_y"])
                hps = []
                for j, (cx, cy, rad) in enumerate(scn.obstacles_at(t)):
                    dx, dy = px - cx, py - cy
                    d = math.hypot(dx, dy)
                    nx, ny = (dx / d, dy / d) if d > 1e-9 else (1.0, 0.0)
                    a_ = rng.uniform(-tilt, tilt)
                    nx, ny = math.cos(a_) * nx - math.sin(a_) * ny, math.sin(a_) * nx + math.cos(a_) * ny
                    hps.append((j, nx, ny, nx * cx + ny * cy + rad + inflation))
                if r["stage"] == "2":
                    if frozen is None:
                        frozen = hps
                    moving = {j for j, v in enumerate(scn.velocities) if v != (0.0, 0.0)}
                    hps = [h for h in frozen if h[0] not in moving] + [h for h in hps if h[0] in moving]
                for j, nx, ny, off in hps:
                    w.writerow([r["t"], j, repr(nx), repr(ny), repr(off)])


if __name__ == "__main__":
    main()
