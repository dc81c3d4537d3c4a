#!/usr/bin/python3
"""Writes the hostile scenario corpus: tests/hostile/NNN-<kind>-<what>.yaml.

Every file is invalid by construction (test_hostile.cpp runs `quadmpc run FILE --out DIR` on
each one and expects exit status 2, one `file:line:column: ` line on stderr, no DIR, nothing
written anywhere): truncations of the shipped scenarios at points that cannot parse into a valid
scenario, wrong types, missing and unknown keys, non-finite, huge and negative numbers, deep
nesting, anchors, aliases and alias bombs, duplicate keys, binary data, empty files, 1 MB lines,
invalid UTF-8, NUL and control bytes, several documents, tags, and bad forest.* keys.

Deterministic (no randomness but a fixed-seed generator for the binary blobs). Regenerate after
a change with:  /usr/bin/python3 tests/hostile/make_corpus.py   (or python3), then commit.
It removes the NNN-*.yaml files it wrote before; tests/hostile/fuzz/ (fuzzer findings) is kept.
"""
import glob
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHIPPED = sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.yaml")))

cases = []  # (name, bytes)


def add(kind, what, data):
    if isinstance(data, str):
        data = data.encode("utf-8")
    cases.append((kind + "-" + what, data))


# ---- Truncations of the shipped scenarios ---------------------------------------------------
# Only cut points that cannot leave a valid scenario: (a) inside a flow collection ([...] or
# {...} left open: a YAML syntax error), (b) just after a key's colon (the value is null, which
# no key accepts), (c) inside a key name (a key without a colon, or a scalar where a map is
# expected). A cut at a line end, inside a comment or inside a number could parse, so none is
# made there.
def cut_points(text):
    flow, after_colon, in_key = [], [], []
    lines = text.split("\n")
    offset = 0
    for line in lines:
        stripped = line.lstrip(" ")
        indent = len(line) - len(stripped)
        if stripped and not stripped.startswith("#") and not stripped.startswith("- "):
            colon = stripped.find(":")
            if colon > 1:
                in_key.append(offset + indent + colon // 2 + 1)
            if colon > 0:
                after_colon.append(offset + indent + colon + 1)
        depth, quote = 0, None
        for i, c in enumerate(line):
            if quote:
                if c == quote:
                    quote = None
                continue
            if c == "#" and (i == 0 or line[i - 1] == " "):
                break
            if c in "'\"" and depth > 0:
                quote = c
            elif c in "[{":
                depth += 1
            elif c in "]}":
                depth -= 1
            if depth > 0 and c not in "]}":
                flow.append(offset + i + 1)  # cut after this character, inside the flow
        offset += len(line) + 1
    return flow, after_colon, in_key


for path in SHIPPED:
    base = os.path.splitext(os.path.basename(path))[0]
    text = open(path, encoding="utf-8").read()
    flow, after_colon, in_key = cut_points(text)
    picks = []
    step = max(1, len(flow) // 8)
    picks += [("flow", p) for p in flow[::step][:8]]
    picks += [("colon", p) for p in after_colon[:10]]
    picks += [("key", p) for p in in_key[::2][:6]]
    for how, p in picks:
        add("truncated", "%s-%s-at-%d" % (base, how, p), text[:p])

# ---- Wrong types ------------------------------------------------------------------------------
NUMBER_KEYS = ["duration", "gravity", "vehicle.mass", "vehicle.arm_length", "vehicle.radius",
               "goal.tolerance", "noise.position_std", "controller.dt", "controller.max_tilt",
               "controller.weights.input", "controller.soft_penalty", "forest.spacing"]
INTEGER_KEYS = ["seed", "plant.substeps", "controller.stage1.horizon", "controller.stage2.horizon",
                "controller.max_iterations", "forest.corridor_segments"]
VECTOR_KEYS = ["start.position", "goal.position", "wind.acceleration", "vehicle.inertia"]


def nested(key, value):
    """key.path: value as block YAML."""
    parts = key.split(".")
    out = ""
    for depth, part in enumerate(parts[:-1]):
        out += "  " * depth + part + ":\n"
    return out + "  " * (len(parts) - 1) + parts[-1] + ": " + value + "\n"


def slug(key):
    return key.replace(".", "_")


for key in NUMBER_KEYS:
    for what, value in [("string", "fast"), ("list", "[1, 2]"), ("map", "{a: 1}"),
                        ("quoted", '"1.5"'), ("null", "null"), ("bool", "true")]:
        add("type", "%s-%s" % (slug(key), what), nested(key, value))
for key in INTEGER_KEYS:
    for what, value in [("fraction", "1.5"), ("string", "ten"), ("exponent", "1e3"), ("hex", "0x10")]:
        add("type", "%s-%s" % (slug(key), what), nested(key, value))
for key in VECTOR_KEYS:
    for what, value in [("scalar", "1"), ("short", "[1, 2]"), ("long", "[1, 2, 3, 4]"),
                        ("map", "{x: 1, y: 2, z: 3}"), ("strings", "[a, b, c]"), ("nested", "[[1], [2], [3]]")]:
        add("type", "%s-%s" % (slug(key), what), nested(key, value))
add("type", "name-list", "name: [a, b]\n")
add("type", "name-map", "name: {a: b}\n")
add("type", "obstacles-map", "obstacles: {center: [1, 2], radius: 1}\n")
add("type", "obstacles-scalar", "obstacles: 3\n")
add("type", "obstacle-scalar", "obstacles:\n  - 3\n")
add("type", "obstacle-list", "obstacles:\n  - [1, 2, 0.5]\n")
add("type", "enum-discretization", "controller:\n  discretization: rk4\n")
add("type", "enum-solver", "controller:\n  solver: osqp\n")
add("type", "enum-solver-case", "controller:\n  solver: Ipopt\n")
add("type", "bool-yes", "controller:\n  tilt_compensation: yes\n")
add("type", "bool-one", "controller:\n  tilt_compensation: 1\n")
add("type", "eigenvalues-map", "observer:\n  eigenvalues: {a: 1}\n")
add("type", "eigenvalue-triple", "observer:\n  eigenvalues: [[1, 2, 3], -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1]\n")
add("type", "top-level-list", "- name: a\n- seed: 1\n")
add("type", "top-level-scalar", "paper_forest\n")
add("type", "top-level-number", "42\n")
add("type", "key-is-list", "[a, b]: 1\n")
add("type", "key-is-map", "{a: 1}: 1\n")

# ---- Missing and unknown keys -----------------------------------------------------------------
add("missing", "obstacle-radius", "obstacles:\n  - {center: [5, 1]}\n")
add("missing", "obstacle-center", "obstacles:\n  - {radius: 0.5}\n")
add("missing", "obstacle-both", "obstacles:\n  - {}\n")
add("missing", "obstacle-radius-block", "obstacles:\n  - center: [5, 1]\n  - center: [6, 2]\n    radius: 0.3\n")
add("missing", "center-one-number", "obstacles:\n  - {center: [5], radius: 0.5}\n")
add("missing", "empty-value", "vehicle:\n  mass:\n")
add("missing", "empty-start", "start:\n")
for what, text in [("top", "Vehicle: {}\n"), ("typo", "vehicle:\n  mas: 1\n"),
                   ("deep", "controller:\n  stage1:\n    horizn: 5\n"),
                   ("obstacle", "obstacles:\n  - {centre: [5, 5], radius: 1}\n"),
                   ("forest", "forest:\n  enabeld: true\n"), ("weights", "controller:\n  weights:\n    q: 1\n"),
                   ("similar-none", "zzzzzzzz: 1\n"), ("empty-key", '"": 1\n'), ("null-key", "~: 1\n"),
                   ("unicode", "v\u00e9hicle: {}\n"), ("space", "vehicle :\n  mass: 1\n  wings: 2\n"),
                   ("noise", "noise:\n  velocity_std: 0.1\n"), ("subkey-of-scalar", "duration:\n  value: 3\n")]:
    add("unknown", what, text)

# ---- Non-finite, huge, negative, out of range ------------------------------------------------
for what, value in [("nan", ".nan"), ("NaN", ".NaN"), ("inf", ".inf"), ("neg-inf", "-.inf"),
                    ("overflow", "1e999"), ("underflow", "1e-999"), ("neg-overflow", "-1e400")]:
    add("nonfinite", "mass-" + what, "vehicle:\n  mass: %s\n" % value)
    add("nonfinite", "goal-" + what, "goal:\n  position: [%s, 0, 1]\n" % value)
add("nonfinite", "wind-nan", "wind:\n  acceleration: [0, .nan, 0]\n")
add("nonfinite", "obstacle-center-inf", "obstacles:\n  - {center: [.inf, 0], radius: 0.5}\n")
add("nonfinite", "eigenvalue-nan", "observer:\n  eigenvalues: [.nan, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05, -0.05]\n")
add("nonfinite", "forest-wind-inf", "forest:\n  wind: [0, .inf]\n")
for what, text in [
        ("mass-negative", "vehicle:\n  mass: -0.468\n"), ("mass-zero", "vehicle:\n  mass: 0\n"),
        ("gravity-negative", "gravity: -9.81\n"), ("duration-zero", "duration: 0\n"),
        ("duration-negative", "duration: -30\n"), ("inertia-negative", "vehicle:\n  inertia: [1e-3, -1e-3, 1e-3]\n"),
        ("radius-negative", "vehicle:\n  radius: -0.3\n"), ("tolerance-zero", "goal:\n  tolerance: 0\n"),
        ("noise-negative", "noise:\n  position_std: -0.05\n"), ("dt-zero", "controller:\n  dt: 0\n"),
        ("dt-huge", "controller:\n  dt: 1e300\n"), ("tilt-huge", "controller:\n  max_tilt: 2\n"),
        ("random-tilt-huge", "controller:\n  random_tilt: 0.6\n"),
        ("horizon-zero", "controller:\n  stage1:\n    horizon: 0\n"),
        ("horizon-negative", "controller:\n  stage2:\n    horizon: -5\n"),
        ("horizon-huge", "controller:\n  stage1:\n    horizon: 99999999999\n"),
        ("horizon-201", "controller:\n  stage1:\n    horizon: 201\n"),
        ("horizon-int64-overflow", "controller:\n  stage1:\n    horizon: 99999999999999999999999\n"),
        ("substeps-zero", "plant:\n  substeps: 0\n"), ("substeps-huge", "plant:\n  substeps: 1001\n"),
        ("iterations-zero", "controller:\n  max_iterations: 0\n"),
        ("seed-negative", "seed: -1\n"), ("seed-huge", "seed: 18446744073709551616\n"),
        ("seed-exponent", "seed: 1e30\n"), ("fraction-above-one", "controller:\n  fault_injection:\n    fraction: 1.5\n"),
        ("input-weight-zero", "controller:\n  weights:\n    input: 0\n"),
        ("weight-negative", "controller:\n  weights:\n    velocity: -1\n"),
        ("terminal-level-zero", "controller:\n  stage2:\n    terminal_level: 0\n"),
        ("terminal-level-above-cmax", "controller:\n  stage2:\n    terminal_level: 1000\n"),
        ("obstacle-radius-zero", "obstacles:\n  - {center: [5, 3], radius: 0}\n"),
        ("obstacle-radius-negative", "obstacles:\n  - {center: [5, 3], radius: -1}\n"),
        ("start-inside-obstacle", "obstacles:\n  - {center: [0.2, 0], radius: 0.5}\n"),
        ("goal-inside-obstacle", "goal:\n  position: [5, 3, 1]\nobstacles:\n  - {center: [5, 3.2], radius: 0.5}\n"),
        ("goal-inside-huge-obstacle", "obstacles:\n  - {center: [0, 0], radius: 1e300}\n"),
        ("eigenvalue-unstable", "observer:\n  eigenvalues: [1.5, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05, -0.05]\n"),
        ("eigenvalues-twelve", "observer:\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05]\n"),
        ("eigenvalue-no-conjugate", "observer:\n  eigenvalues: [[0.1, 0.2], -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05, -0.05]\n"),
        ("name-empty", 'name: ""\n'), ("name-newline", 'name: "a\\nb"\n'),
        ("forest-count-reversed", "forest:\n  count: [5, 3]\n"), ("forest-count-41", "forest:\n  count: [0, 41]\n"),
        ("forest-radius-zero", "forest:\n  radius: [0, 1]\n"), ("forest-radius-reversed", "forest:\n  radius: [0.5, 0.2]\n"),
        ("forest-segments-zero", "forest:\n  corridor_segments: 0\n"), ("forest-length-negative", "forest:\n  length: -10\n"),
        ("forest-too-dense", "forest:\n  enabled: true\n  count: [40, 40]\n  radius: [1, 1]\n  length: 4\n"),
        ("forest-enabled-yes", "forest:\n  enabled: yes\n"), ("forest-count-scalar", "forest:\n  count: 5\n"),
        ("forest-count-float", "forest:\n  count: [1.5, 3]\n"), ("forest-wind-negative", "forest:\n  wind: [-1, 1]\n")]:
    add("range", what, text)
add("range", "too-many-obstacles", "obstacles:\n" + "".join(
    "  - {center: [%d, 20], radius: 0.1}\n" % i for i in range(41)))

# ---- Nesting ------------------------------------------------------------------------------------
add("nesting", "flow-lists-100", "name: " + "[" * 100 + "]" * 100 + "\n")
add("nesting", "flow-lists-100000-open", "obstacles: " + "[" * 100000 + "\n")
add("nesting", "flow-maps-100", "vehicle: " + "{a: " * 100 + "1" + "}" * 100 + "\n")
add("nesting", "block-maps-100", "".join("  " * i + "k%d:\n" % i for i in range(100)) + "  " * 100 + "v: 1\n")
add("nesting", "block-lists-100", "obstacles:\n" + "".join("  " * (i + 1) + "-\n" for i in range(99)) + "  " * 100 + "- 1\n")
add("nesting", "mixed-70", "goal:\n  position: " + "[{a: " * 35 + "1" + "}]" * 35 + "\n")
add("nesting", "deep-known-keys", "controller:\n  weights:\n    input:\n      a:\n        b:\n          c: 1\n")

# ---- Anchors, aliases, merge keys, alias bombs --------------------------------------------------
add("alias", "simple", "vehicle: &v {mass: 1}\ncontroller: *v\n")
add("alias", "scalar", "duration: &d 30\ngravity: *d\n")
add("alias", "undefined", "duration: *nothing\n")
add("alias", "merge-key", "base: &b {mass: 1}\nvehicle:\n  <<: *b\n")
add("alias", "merge-key-known", "vehicle: &b {mass: 1}\nstart:\n  <<: *b\n")
add("alias", "in-list", "goal:\n  position: &p [1, 2, 3]\nstart:\n  position: *p\n")
add("alias", "as-key", "name: &k mass\nvehicle:\n  *k : 1\n")
add("alias", "self", "vehicle: &v\n  mass: *v\n")
bomb = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
for i in range(1, 10):
    bomb += "a%d: &a%d [%s]\n" % (i, i, ", ".join(["*a%d" % (i - 1)] * 9))
add("alias", "billion-laughs", bomb)
add("alias", "billion-laughs-in-name", "name: &a [x, x]\nseed: [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n")
add("alias", "quadratic-blowup", "k: &a " + "x" * 50000 + "\nl: [" + ", ".join(["*a"] * 1000) + "]\n")

# ---- Duplicate keys -----------------------------------------------------------------------------
add("duplicate", "top", "name: a\nname: b\n")
add("duplicate", "seed", "seed: 1\nduration: 5\nseed: 2\n")
add("duplicate", "nested", "vehicle:\n  mass: 1\n  mass: 2\n")
add("duplicate", "flow", "goal: {tolerance: 0.1, tolerance: 0.2}\n")
add("duplicate", "map-twice", "controller:\n  dt: 0.1\ncontroller:\n  dt: 0.2\n")
add("duplicate", "obstacle", "obstacles:\n  - {center: [5, 5], radius: 1, radius: 2}\n")
add("duplicate", "forest", "forest:\n  enabled: false\n  enabled: true\n")
add("duplicate", "quoted-vs-plain", "duration: 3\n\"duration\": 4\n")

# ---- Binary data, empty files, control characters, NUL, invalid UTF-8 ----------------------
rng = random.Random(7)
for i in range(6):
    add("binary", "random-%d" % i, bytes(rng.randrange(256) for _ in range(64 + 200 * i)))
add("binary", "png-header", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
add("binary", "elf-header", b"\x7fELF\x02\x01\x01\x00" + b"\x00" * 8)
add("binary", "gzip", b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03")
add("binary", "utf16-bom", "name: x\n".encode("utf-16"))
add("binary", "utf32", "name: x\n".encode("utf-32-le"))
add("empty", "file", b"")
add("empty", "newline", b"\n")
add("empty", "spaces", b"   \n\n  \n")
add("empty", "comments", b"# only a comment\n# and another\n")
add("empty", "document-marker", b"---\n")
add("empty", "document-end", b"...\n")
add("empty", "marker-and-end", b"---\n...\n")
add("empty", "null", b"null\n")
add("empty", "tilde", b"~\n")
add("empty", "empty-string", b"''\n")
for what, data in [("nul-start", b"\x00name: x\n"), ("nul-in-key", b"na\x00me: x\n"),
                   ("nul-in-comment", b"# \x00\nname: x\n"), ("nul-end", b"name: x\n\x00"),
                   ("nul-in-value", b"duration: 3\x000\n"), ("nuls", b"\x00" * 100)]:
    add("nul", what, data)
for what, data in [("bell", b"name: a\x07b\n"), ("escape", b"name: \x1b[31mred\n"),
                   ("delete", b"name: a\x7fb\n"), ("backspace", b"duration: 3\x08\n"),
                   ("form-feed", b"\x0cname: x\n"), ("vertical-tab", b"name: x\x0b\n"),
                   ("soh-in-comment", b"# \x01\nname: x\n")]:
    add("control", what, data)
for what, data in [("lone-continuation", b"name: \x80\n"), ("bad-lead", b"name: \xff\n"),
                   ("overlong-slash", b"name: \xc0\xaf\n"), ("overlong-3", b"name: \xe0\x80\xaf\n"),
                   ("surrogate", b"name: \xed\xa0\x80\n"), ("above-max", b"name: \xf4\x90\x80\x80\n"),
                   ("truncated-sequence", b"name: \xe2\x82\n"), ("truncated-at-end", b"name: x\n\xe2"),
                   ("latin1", "name: caf\u00e9\n".encode("latin-1")), ("in-comment", b"# \xfe\xfe\nname: x\n"),
                   ("in-key", b"n\xc3me: x\n"), ("cesu", b"name: \xed\xa0\xbd\xed\xb8\x80\n")]:
    add("utf8", what, data)

# ---- Long lines and large files ------------------------------------------------------------
add("long", "key-1MB", "a" * 1000000 + ": 1\n")
add("long", "number-1MB", "duration: " + "9" * 1000000 + "\n")
add("long", "file-over-1MiB", "# " + "x" * (1 << 20) + "\nname: x\n")
add("long", "list-100k-items", "goal:\n  position: [" + ", ".join(["1"] * 100000) + "]\n")
add("long", "obstacles-10k", "obstacles:\n" + "".join("  - {center: [%d, 9], radius: 0.1}\n" % i for i in range(10000)))
add("long", "unknown-key-10kB", "controller:\n  " + "horizon" * 1500 + ": 3\n")

# ---- Documents, directives, tags -------------------------------------------------------------
add("documents", "two", "name: a\n---\nname: b\n")
add("documents", "two-explicit", "---\nname: a\n---\nname: b\n")
add("documents", "end-then-more", "name: a\n...\nname: b\n")
add("documents", "trailing-empty", "name: a\n---\n")
add("documents", "many", "---\n{}\n" * 50)
add("tags", "str", "duration: !!str 30\n")
add("tags", "int", "seed: !!int 7\n")
add("tags", "float", "duration: !!float 30\n")
add("tags", "custom", "vehicle: !quad {mass: 1}\n")
add("tags", "map", "vehicle: !!map {mass: 1}\n")
add("tags", "seq", "goal:\n  position: !!seq [1, 2, 3]\n")
add("tags", "verbatim", "name: !<tag:yaml.org,2002:str> x\n")
add("tags", "python-object", "name: !!python/object:os.system rm\n")
add("tags", "directive", "%TAG !q! tag:quadmpc:\n---\nname: !q!x y\n")
add("tags", "yaml-directive-bad", "%YAML 9.9\n---\nname: x\n")
add("tags", "binary", "name: !!binary aGVsbG8=\n")

# ---- YAML syntax --------------------------------------------------------------------------------
for what, text in [("unclosed-quote", 'name: "abc\n'), ("unclosed-single", "name: 'abc\n"),
                   ("unclosed-list", "goal:\n  position: [1, 2, 3\n"), ("unclosed-map", "vehicle: {mass: 1\n"),
                   ("stray-bracket", "goal:\n  position: [1, 2, 3]]\n"), ("bad-indent", "vehicle:\n    mass: 1\n  radius: 0.3\n"),
                   ("tab-indent", "vehicle:\n\tmass: 1\n"), ("colon-only", ":\n"), ("dash-in-map", "name: a\n- b\n"),
                   ("bad-escape", 'name: "\\q"\n'), ("block-scalar-key", "? |\n  long key\n: 1\n"),
                   ("complex-key", "? [a, b]\n: 1\n"), ("flow-in-key", "{duration: 3}: x\n"),
                   ("anchor-no-node", "name: &\n"), ("reserved-at", "name: @x\n"), ("reserved-backtick", "name: `x`\n")]:
    add("syntax", what, text)

# ---- Numbers the format does not accept -----------------------------------------------------
for what, value in [("hex", "0x1e"), ("octal", "0o17"), ("underscore", "1_000"), ("comma", "1,5"),
                    ("trailing-dot-e", "1.e"), ("plus-plus", "++1"), ("sexagesimal", "1:30"),
                    ("infinity-word", "Infinity"), ("nan-word", "NaN"), ("units", "30s"), ("space", "3 0")]:
    add("number", "duration-" + what, "duration: %s\n" % value)

# ---- Write -----------------------------------------------------------------------------------
for old in glob.glob(os.path.join(HERE, "[0-9][0-9][0-9]-*.yaml")):
    os.remove(old)
names = set()
for i, (name, data) in enumerate(cases):
    assert name not in names, name
    names.add(name)
    with open(os.path.join(HERE, "%03d-%s.yaml" % (i, name)), "wb") as f:
        f.write(data)
print("wrote %d files into %s" % (len(cases), os.path.relpath(HERE, ROOT)))
