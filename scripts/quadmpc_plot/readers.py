"""Readers for the files quadmpc writes. Every problem raises PlotError(path, what)."""
import csv
import json
import math
import os

import numpy as np


class PlotError(Exception):
    """An input problem, reported as one line: `plot: <path>: <what>`, or with a line number
    (line=N) `plot: <path>:<N>: <what>`."""

    def __init__(self, path, what, line=None):
        self.path = str(path) if line is None else f"{path}:{line}"
        self.what = what
        super().__init__(f"{self.path}: {what}")


# --------------------------------------------------------------------------------------------
# A small YAML reader for the block/flow subset quadmpc's to_yaml() writes: nested block maps
# (two-space indentation), block sequences, flow lists and flow maps, numbers, booleans, null,
# plain and quoted strings, comments. Not a general YAML parser (no anchors, tags, multi-line
# scalars): anything else is reported as malformed.

def _strip_comment(line):
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == "\\" and quote == '"':
                continue
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def _scalar(tok, where):
    tok = tok.strip()
    if tok == "":
        return None
    if tok[0] == '"':
        try:
            return json.loads(tok)
        except ValueError:
            raise where(f"bad quoted string {tok}")
    if tok[0] == "'":
        if len(tok) < 2 or tok[-1] != "'":
            raise where(f"bad quoted string {tok}")
        return tok[1:-1].replace("''", "'")
    low = tok.lower()
    if low in ("true", "false"):
        return low == "true"
    if low in ("null", "~"):
        return None
    try:
        return int(tok)
    except ValueError:
        pass
    try:
        return float(tok)
    except ValueError:
        return tok


class _Flow:
    """Recursive-descent parser of one flow value: [a, b], {k: v}, scalars."""

    def __init__(self, text, where):
        self.s, self.i, self.where = text, 0, where

    def ws(self):
        while self.i < len(self.s) and self.s[self.i] in " \t":
            self.i += 1

    def value(self):
        self.ws()
        if self.i >= len(self.s):
            raise self.where("missing value")
        ch = self.s[self.i]
        if ch == "[":
            self.i += 1
            out = []
            self.ws()
            if self.i < len(self.s) and self.s[self.i] == "]":
                self.i += 1
                return out
            while True:
                out.append(self.value())
                self.ws()
                if self.i < len(self.s) and self.s[self.i] == ",":
                    self.i += 1
                elif self.i < len(self.s) and self.s[self.i] == "]":
                    self.i += 1
                    return out
                else:
                    raise self.where("unterminated flow list")
        if ch == "{":
            self.i += 1
            out = {}
            self.ws()
            if self.i < len(self.s) and self.s[self.i] == "}":
                self.i += 1
                return out
            while True:
                self.ws()
                j = self.s.find(":", self.i)
                if j < 0:
                    raise self.where("flow map entry without ':'")
                key = self.s[self.i:j].strip()
                self.i = j + 1
                out[key] = self.value()
                self.ws()
                if self.i < len(self.s) and self.s[self.i] == ",":
                    self.i += 1
                elif self.i < len(self.s) and self.s[self.i] == "}":
                    self.i += 1
                    return out
                else:
                    raise self.where("unterminated flow map")
        if ch in "\"'":
            j = self.i + 1
            while j < len(self.s):
                if ch == '"' and self.s[j] == "\\":
                    j += 2
                    continue
                if self.s[j] == ch:
                    break
                j += 1
            tok = self.s[self.i:j + 1]
            self.i = j + 1
            return _scalar(tok, self.where)
        j = self.i
        while j < len(self.s) and self.s[j] not in ",]}":
            j += 1
        tok = self.s[self.i:j]
        self.i = j
        return _scalar(tok, self.where)


def _inline(text, where):
    text = text.strip()
    if text == "":
        return None
    f = _Flow(text, where)
    v = f.value()
    f.ws()
    if f.i != len(text):
        raise where(f"unexpected text after value: {text[f.i:]}")
    return v


def parse_yaml(text, path):
    lines = []
    for n, raw in enumerate(text.splitlines(), 1):
        if "\t" in raw[: len(raw) - len(raw.lstrip())]:
            raise PlotError(path, f"line {n}: tab in indentation")
        body = _strip_comment(raw).rstrip()
        if body.strip() in ("", "---"):
            continue
        lines.append((n, len(body) - len(body.lstrip()), body.strip()))
    if not lines:
        raise PlotError(path, "empty YAML file")

    def where_at(n):
        return lambda what: PlotError(path, f"line {n}: {what}")

    def split_key(n, content):
        j = content.find(": ")
        if content.endswith(":") and (j < 0 or j == len(content) - 1):
            return content[:-1].strip(), ""
        if j < 0:
            raise PlotError(path, f"line {n}: expected 'key: value', got '{content}'")
        return content[:j].strip(), content[j + 2:]

    def block(i, indent):
        n, ind, content = lines[i]
        if content.startswith("- ") or content == "-":
            out = []
            while i < len(lines) and lines[i][1] == indent and (lines[i][2].startswith("- ") or lines[i][2] == "-"):
                n, ind, content = lines[i]
                item = content[1:].strip()
                if item and not item.startswith(("{", "[", '"', "'")) and (": " in item or item.endswith(":")):
                    # "- key: value" starts a block map indented by two more columns
                    lines[i] = (n, indent + 2, item)
                    v, i = block(i, indent + 2)
                    out.append(v)
                else:
                    out.append(_inline(item, where_at(n)))
                    i += 1
            return out, i
        out = {}
        while i < len(lines) and lines[i][1] == indent:
            n, ind, content = lines[i]
            if content.startswith("- "):
                raise PlotError(path, f"line {n}: list item where a key was expected")
            key, rest = split_key(n, content)
            if key in out:
                raise PlotError(path, f"line {n}: duplicate key '{key}'")
            i += 1
            if rest.strip() == "":
                if i < len(lines) and (lines[i][1] > indent or (lines[i][1] == indent and lines[i][2].startswith("- "))):
                    out[key], i = block(i, lines[i][1])
                else:
                    out[key] = None
            else:
                out[key] = _inline(rest, where_at(n))
        return out, i

    value, i = block(0, lines[0][1])
    if i != len(lines):
        n = lines[i][0]
        raise PlotError(path, f"line {n}: bad indentation")
    if not isinstance(value, dict):
        raise PlotError(path, "top level is not a mapping")
    return value


# --------------------------------------------------------------------------------------------

def _read_text(path):
    if not os.path.exists(path):
        raise PlotError(path, "no such file")
    if os.path.isdir(path):
        raise PlotError(path, "is a directory, expected a file")
    try:
        with open(path, "r", encoding="utf-8") as f:
            return f.read()
    except UnicodeDecodeError:
        raise PlotError(path, "not a text file (invalid UTF-8)")
    except OSError as e:
        raise PlotError(path, f"cannot read ({e.strerror})")


def get(tree, dotted, path, kind=None):
    """tree['a']['b'] for dotted 'a.b'; PlotError if missing or not of the expected kind."""
    node = tree
    for part in dotted.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise PlotError(path, f"missing key {dotted}")
    if kind == "number":
        if isinstance(node, bool) or not isinstance(node, (int, float)) or not math.isfinite(node):
            raise PlotError(path, f"{dotted}: expected a number")
    elif kind == "vector":
        if not isinstance(node, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in node):
            raise PlotError(path, f"{dotted}: expected a list of numbers")
    return node


class Scenario:
    """The keys of scenario.resolved.yaml the pictures use."""

    def __init__(self, path):
        tree = parse_yaml(_read_text(path), path)
        self.path = path
        self.name = str(tree.get("name", ""))
        self.gravity = float(get(tree, "gravity", path, "number"))
        self.mass = float(get(tree, "vehicle.mass", path, "number"))
        self.vehicle_radius = float(get(tree, "vehicle.radius", path, "number"))
        self.margin = float(get(tree, "controller.obstacle_margin", path, "number"))
        self.max_tilt = float(get(tree, "controller.max_tilt", path, "number"))
        self.dt = float(get(tree, "controller.dt", path, "number"))
        self.start = [float(v) for v in get(tree, "start.position", path, "vector")]
        self.goal = [float(v) for v in get(tree, "goal.position", path, "vector")]
        if len(self.start) != 3 or len(self.goal) != 3:
            raise PlotError(path, "start.position and goal.position must have 3 numbers")
        obstacles = tree.get("obstacles")
        if obstacles is None:
            obstacles = []
        if not isinstance(obstacles, list):
            raise PlotError(path, "obstacles: expected a list")
        self.obstacles = []  # (cx, cy, radius): the centre at t = 0
        self.velocities = []  # (vx, vy) [m/s] of each obstacle: (0, 0) when the key is left out
        for k, o in enumerate(obstacles):
            c = o.get("center") if isinstance(o, dict) else None
            r = o.get("radius") if isinstance(o, dict) else None
            if not (isinstance(c, list) and len(c) == 2 and all(isinstance(v, (int, float)) for v in c)
                    and isinstance(r, (int, float))):
                raise PlotError(path, f"obstacles.{k}: expected {{center: [x, y], radius: r}}")
            self.obstacles.append((float(c[0]), float(c[1]), float(r)))
            v = o.get("velocity")
            if v is None:
                v = [0.0, 0.0]
            if not (isinstance(v, list) and len(v) == 2 and all(_finite(e) for e in v)):
                raise PlotError(path, f"obstacles.{k}.velocity: expected [vx, vy] (2 numbers, m/s)")
            self.velocities.append((float(v[0]), float(v[1])))
        self.tree = tree

    @property
    def moving(self):
        """Whether some obstacle has a nonzero velocity."""
        return any(vx != 0.0 or vy != 0.0 for vx, vy in self.velocities)

    def obstacles_at(self, t):
        """(cx, cy, radius) of each obstacle at time t [s]: center + velocity * t."""
        return [(cx + vx * t, cy + vy * t, r) for (cx, cy, r), (vx, vy) in zip(self.obstacles, self.velocities)]

    @property
    def inflation(self):
        return self.vehicle_radius + self.margin

    @property
    def force_max(self):
        return self.mass * self.gravity / 2.0

    def value(self, dotted):
        """A key's value as text (for labels), or None."""
        node = self.tree
        for part in dotted.split("."):
            if isinstance(node, dict) and part in node:
                node = node[part]
            elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
                node = node[int(part)]
            else:
                return None
        return node


# --------------------------------------------------------------------------------------------

TEXT_COLUMNS = {"solver_status", "input_source"}


class Log:
    """log.csv as one numpy array per numeric column (text columns kept as lists of str)."""

    def __init__(self, path, required=()):
        text = _read_text(path)
        self.path = path
        if text.strip() == "":
            raise PlotError(path, "empty file (no header)")
        rows = _csv_rows(text, path)
        header = [h.strip() for h in rows[0]]
        if len(set(header)) != len(header):
            raise PlotError(path, "line 1: duplicate column names in the header")
        missing = [c for c in required if c not in header]
        if missing:
            raise PlotError(path, f"missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
        data = [r for r in rows[1:] if r and any(cell.strip() for cell in r)]
        if not data:
            raise PlotError(path, "no data rows (empty log)")
        cols = {h: [] for h in header}
        for n, r in enumerate(rows[1:], 2):
            if not r or not any(cell.strip() for cell in r):
                continue
            if len(r) != len(header):
                raise PlotError(path, f"line {n}: {len(r)} cells, the header has {len(header)}")
            for h, cell in zip(header, r):
                cols[h].append(cell)
        self.columns = {}
        for h, cells in cols.items():
            if h in TEXT_COLUMNS:
                self.columns[h] = cells
                continue
            try:
                self.columns[h] = np.array([float(c) if c.strip() != "" else np.nan for c in cells])
            except ValueError:
                bad = next(k for k, c in enumerate(cells) if not _is_float(c))
                raise PlotError(path, f"line {bad + 2}, column {h}: not a number '{cells[bad]}'")
        self.n = len(data)

    def __getitem__(self, name):
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns


def _csv_rows(text, path):
    if "\0" in text:
        raise PlotError(path, "not a text file (contains NUL bytes)")
    try:
        return list(csv.reader(text.splitlines()))
    except csv.Error as e:
        raise PlotError(path, f"malformed CSV ({e})")


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is_float(c):
    try:
        float(c)
        return True
    except ValueError:
        return c.strip() == ""


def read_json(path):
    text = _read_text(path)
    try:
        value = json.loads(text)
    except ValueError as e:
        msg = getattr(e, "msg", str(e))
        lineno = getattr(e, "lineno", None)
        raise PlotError(path, f"not valid JSON ({msg}" + (f" at line {lineno})" if lineno else ")"))
    if not isinstance(value, dict):
        raise PlotError(path, "not a JSON object")
    return value


def read_summary(path):
    s = read_json(path)
    for key in ("steps",):
        if key not in s:
            raise PlotError(path, f"missing key {key}")
    return s


class Sweep:
    """sweep.csv: one dict per row; axis columns are those between 'index' and 'seed'."""

    FIXED_TAIL = ("seed", "status", "error")

    def __init__(self, path):
        text = _read_text(path)
        self.path = path
        if text.strip() == "":
            raise PlotError(path, "empty file (no header)")
        rows = _csv_rows(text, path)
        header = rows[0]
        for col in ("run_id", "index", "seed", "status", "wall_time_s", "steps_to_goal"):
            if col not in header:
                raise PlotError(path, f"missing column {col}")
        i0, i1 = header.index("index"), header.index("seed")
        if i1 < i0:
            raise PlotError(path, "line 1: column 'seed' before 'index'")
        self.axes = header[i0 + 1:i1]
        self.rows = []
        for n, r in enumerate(rows[1:], 2):
            if not r or not any(c.strip() for c in r):
                continue
            if len(r) != len(header):
                raise PlotError(path, f"line {n}: {len(r)} cells, the header has {len(header)}")
            self.rows.append(dict(zip(header, r)))
        if not self.rows:
            raise PlotError(path, "no data rows (empty sweep)")

    def label(self, row):
        if not self.axes:
            return row["run_id"]
        return ", ".join(f"{short_key(a)}={row[a]}" for a in self.axes)


def short_key(key):
    """controller.stage1.horizon -> stage1.horizon (the last two parts)."""
    parts = key.split(".")
    return ".".join(parts[-2:]) if len(parts) > 2 else key


def number_or_none(cell):
    if cell is None or str(cell).strip() == "":
        return None
    try:
        v = float(cell)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


# --------------------------------------------------------------------------------------------
# obstacles.csv and halfplanes.csv (moving obstacles): rows keyed by a t of log.csv and an
# obstacle id. Every problem is located: `plot: <path>:<line>: <what was expected>`.

class _StepTimes:
    """The t column of log.csv; index(t) is the step whose t it is (within a thousandth of the
    smallest step, so a t written with fewer digits still matches), or None."""

    def __init__(self, t):
        self.t = np.asarray(t, float)
        d = np.diff(self.t)
        self.tol = 1e-3 * float(d.min()) if d.size and float(d.min()) > 0 else 1e-9

    def index(self, t):
        k = int(np.searchsorted(self.t, t))
        best = None
        for j in (k - 1, k):
            if 0 <= j < self.t.size and abs(self.t[j] - t) <= self.tol:
                if best is None or abs(self.t[j] - t) < abs(self.t[best] - t):
                    best = j
        return best


def _table(path, header):
    """(line number, cells) of each non-blank data row of a CSV file whose header must be `header`."""
    text = _read_text(path)
    want = ",".join(header)
    if text.strip() == "":
        raise PlotError(path, f"expected the header {want}, got an empty file", line=1)
    if "\0" in text:
        raise PlotError(path, "expected text, got a NUL byte (not a text file)",
                        line=text[:text.index("\0")].count("\n") + 1)
    reader = csv.reader(text.splitlines())
    rows = []
    try:
        for r in reader:
            rows.append(r)
    except csv.Error as e:
        raise PlotError(path, f"expected CSV ({e})", line=reader.line_num)
    got = [h.strip() for h in rows[0]]
    if got != list(header):
        raise PlotError(path, f"expected the header {want}, got '{','.join(got)}'", line=1)
    out = []
    for n, r in enumerate(rows[1:], 2):
        if not r or not any(c.strip() for c in r):
            continue
        if len(r) != len(header):
            raise PlotError(path, f"expected {len(header)} cells ({want}), got {len(r)}", line=n)
        out.append((n, [c.strip() for c in r]))
    return out


def _cell_number(path, n, name, cell):
    try:
        v = float(cell)
    except ValueError:
        v = None
    if v is None or not math.isfinite(v):
        raise PlotError(path, f"{name}: expected a finite number, got '{cell}'", line=n)
    return v


def _cell_id(path, n, cell, n_obstacles):
    try:
        k = int(cell)
    except ValueError:
        k = None
    if k is not None and 0 <= k < n_obstacles:
        return k
    if n_obstacles == 0:
        raise PlotError(path, f"id: expected no rows (scenario.resolved.yaml has no obstacles), got id '{cell}'",
                        line=n)
    raise PlotError(path, f"id: expected an obstacle id 0..{n_obstacles - 1} (scenario.resolved.yaml has "
                          f"{n_obstacles} obstacle{'s' if n_obstacles > 1 else ''}), got '{cell}'", line=n)


def _cell_step(path, n, cell, steps):
    t = _cell_number(path, n, "t", cell)
    k = steps.index(t)
    if k is None:
        raise PlotError(path, f"t: expected a t of log.csv (a control step), got '{cell}'", line=n)
    return k


class ObstacleTracks:
    """Where every obstacle is at every control step: arrays x, y, radius of shape
    (steps, obstacles) [m], from obstacles.csv (header t,id,x,y,radius; one row per step of
    log.csv and per obstacle, ordered by t then id) or, without that file, from the scenario
    (center + velocity * t)."""

    HEADER = ("t", "id", "x", "y", "radius")

    def __init__(self, x, y, radius, source):
        self.x, self.y, self.radius, self.source = x, y, radius, source

    @classmethod
    def read(cls, path, log_t, n_obstacles):
        steps = _StepTimes(log_t)
        n_steps = steps.t.size
        x = np.zeros((n_steps, n_obstacles))
        y = np.zeros_like(x)
        r = np.zeros_like(x)
        i = 0
        last = 1
        for n, (ct, cid, cx, cy, cr) in _table(path, cls.HEADER):
            k = _cell_step(path, n, ct, steps)
            j = _cell_id(path, n, cid, n_obstacles)
            want_k, want_j = divmod(i, n_obstacles)
            if i >= n_steps * n_obstacles:
                raise PlotError(path, f"expected the end of the file after the last step's rows "
                                      f"(t = {steps.t[-1]:g}), got t = {ct}, id {cid}", line=n)
            if (k, j) != (want_k, want_j):
                raise PlotError(path, f"expected the row of t = {steps.t[want_k]:g} (log.csv line {want_k + 2}), "
                                      f"id {want_j} (one row per step and obstacle, ordered by t then id), "
                                      f"got t = {ct}, id {cid}", line=n)
            x[k, j] = _cell_number(path, n, "x", cx)
            y[k, j] = _cell_number(path, n, "y", cy)
            r[k, j] = _cell_number(path, n, "radius", cr)
            if r[k, j] <= 0:
                raise PlotError(path, f"radius: expected a positive number, got '{cr}'", line=n)
            i += 1
            last = n
        if i < n_steps * n_obstacles:
            want_k, want_j = divmod(i, n_obstacles)
            raise PlotError(path, f"expected the row of t = {steps.t[want_k]:g} (log.csv line {want_k + 2}), "
                                  f"id {want_j} (one row per step of log.csv and per obstacle), "
                                  f"got the end of the file", line=last + 1)
        return cls(x, y, r, path)

    @classmethod
    def from_scenario(cls, scn, log_t):
        t = np.asarray(log_t, float)[:, None]
        c = np.array([o[:2] for o in scn.obstacles], float).reshape(-1, 2)
        v = np.array(scn.velocities, float).reshape(-1, 2)
        r = np.array([o[2] for o in scn.obstacles], float).reshape(1, -1)
        return cls(c[:, 0] + v[:, 0] * t, c[:, 1] + v[:, 1] * t, np.repeat(r, t.shape[0], axis=0), scn.path)

    @property
    def n(self):
        return self.x.shape[1]

    def moving(self, j):
        """Whether obstacle j's centre moves during the run."""
        return bool(np.ptp(self.x[:, j]) > 0 or np.ptp(self.y[:, j]) > 0) if self.x.shape[0] else False

    def at(self, k):
        """[(cx, cy, radius)] of every obstacle at step k."""
        return list(zip(self.x[k].tolist(), self.y[k].tolist(), self.radius[k].tolist()))


class LoggedHalfplanes:
    """halfplanes.csv: the QP's halfplanes n'p >= offset of the first predicted stage, per control
    step (header t,id,normal_x,normal_y,offset; a step may have no rows). by_step[k] is a list of
    (id, normal as a numpy array, offset)."""

    HEADER = ("t", "id", "normal_x", "normal_y", "offset")

    def __init__(self, path, log_t, n_obstacles):
        steps = _StepTimes(log_t)
        self.path = path
        self.by_step = [[] for _ in range(steps.t.size)]
        for n, (ct, cid, cnx, cny, coff) in _table(path, self.HEADER):
            k = _cell_step(path, n, ct, steps)
            j = _cell_id(path, n, cid, n_obstacles)
            normal = np.array([_cell_number(path, n, "normal_x", cnx), _cell_number(path, n, "normal_y", cny)])
            self.by_step[k].append((j, normal, _cell_number(path, n, "offset", coff)))
