#!/usr/bin/python3
"""`quadmpc schema` through a real JSON Schema validator (python3-jsonschema, draft 2020-12).

Usage: test_schema.py QUADMPC_BINARY SOURCE_DIR

Checks that the schema is a valid draft 2020-12 schema, that it accepts every shipped scenario
and the fully resolved YAML the loader writes, and that it rejects what the loader rejects one
key at a time: an unknown key (at the top level and nested), a wrong type, an obstacle without a
radius, an out-of-range number and an unknown enum value. Also that every scenario key the
loader accepts has a schema entry (the resolved YAML names every key). Prints one line per check.
"""
import copy
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema
import yaml


class Yaml12Loader(yaml.SafeLoader):
    """PyYAML reads YAML 1.1; the scenario format is YAML 1.2's core schema, where `1e-3` is a
    float (1.1 wants a dot) and `yes`/`on` are strings. This loader resolves scalars as 1.2 does."""


Yaml12Loader.yaml_implicit_resolvers = {
    k: [(tag, regexp) for tag, regexp in v if tag not in ("tag:yaml.org,2002:float", "tag:yaml.org,2002:bool",
                                                         "tag:yaml.org,2002:int")]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:int", re.compile(r"^[-+]?[0-9]+$"), list("-+0123456789"))
Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))


def construct_float(loader, node):
    return float(loader.construct_scalar(node))


Yaml12Loader.add_constructor("tag:yaml.org,2002:float", construct_float)


def load_yaml(text):
    return yaml.load(text, Loader=Yaml12Loader)


failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures += 1


def main():
    binary, source = sys.argv[1], sys.argv[2]
    schema = json.loads(subprocess.run([binary, "schema"], check=True, capture_output=True, text=True).stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    check(schema.get("$schema") == "https://json-schema.org/draft/2020-12/schema", "declares draft 2020-12")
    validator = jsonschema.Draft202012Validator(schema)

    def valid(doc):
        return not list(validator.iter_errors(doc))

    scenarios = sorted(glob.glob(os.path.join(source, "scenarios", "*.yaml")))
    check(len(scenarios) >= 5, f"found {len(scenarios)} shipped scenarios")
    for path in scenarios:
        with open(path, encoding="utf-8") as f:
            doc = load_yaml(f.read())
        errors = [e.message for e in validator.iter_errors(doc)]
        check(not errors, f"{os.path.basename(path)} is valid" + (f": {errors[:2]}" if errors else ""))

    # The resolved YAML names every key the loader knows: the schema must accept all of them.
    paper = os.path.join(source, "scenarios", "paper.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        subprocess.run([binary, "run", paper, "--set", "duration=0.2", "--quiet", "--out", out],
                       check=True, capture_output=True, text=True)
        with open(os.path.join(out, "scenario.resolved.yaml"), encoding="utf-8") as f:
            full = load_yaml(f.read())
    errors = [e.message for e in validator.iter_errors(full)]
    check(not errors, "the fully resolved paper scenario (every key) is valid" + (f": {errors[:2]}" if errors else ""))

    def rejected(mutate, what):
        doc = copy.deepcopy(full)
        mutate(doc)
        check(not valid(doc), f"rejects {what}")

    rejected(lambda d: d.update({"colour": "red"}), "an unknown top-level key")
    rejected(lambda d: d["controller"]["stage1"].update({"horizn": 10}), "an unknown nested key")
    rejected(lambda d: d["vehicle"].update({"mass": "heavy"}), "a string for a number")
    rejected(lambda d: d["controller"]["stage1"].update({"horizon": 1.5}), "a decimal for an integer")
    rejected(lambda d: d.update({"obstacles": [{"center": [1.0, 2.0]}]}), "an obstacle without a radius")
    rejected(lambda d: d.update({"obstacles": [{"center": [1.0], "radius": 0.5}]}), "a centre of one number")
    rejected(lambda d: d["vehicle"].update({"mass": -1.0}), "a negative mass")
    rejected(lambda d: d["controller"].update({"dt": 0.0}), "a zero control period")
    rejected(lambda d: d["controller"].update({"solver": "osqp"}), "an unknown solver name")
    rejected(lambda d: d["controller"].update({"tilt_compensation": "yes"}), "'yes' for a boolean")
    rejected(lambda d: d["observer"].update({"eigenvalues": [0.1] * 12}), "12 observer eigenvalues")
    rejected(lambda d: d.update({"obstacles": [{"center": [0.0, 0.0], "radius": 0.5}] * 41}), "41 obstacles")
    ok = copy.deepcopy(full)
    ok["observer"]["eigenvalues"][0] = [0.2, 0.1]
    ok["observer"]["eigenvalues"][1] = [0.2, -0.1]
    check(valid(ok), "accepts a complex pole pair as [re, im] lists")

    print(f"{failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
