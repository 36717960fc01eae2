"""Helpers shared by the scripts that re-simulate tuned gains (scripts/generalisation,
analysis/paper_reproduction.py): a suite's runs as flat rows (`gaintune results`, the one
reader of run directories), editing a canonical problem spec, and `gaintune simulate --points`
(many points of one problem in one call, one JSON report per point)."""
import json
import os
import re
import subprocess
import sys
import tempfile


def suite_rows(binary, suite_dir):
    """The suite's complete, declared runs as `gaintune results --format json` rows (docs/experiments.md)."""
    out = subprocess.run([binary, "results", suite_dir, "--format", "json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["rows"]


def best_point(row):
    """(variables, values) of a results row's best point, in the problem's order."""
    variables = [k[2:] for k in row if k.startswith("x.")]
    return variables, [row["x." + v] for v in variables]


def with_keys(spec, prog, **keys):
    """The canonical spec with the given keys' values replaced; every key must occur once
    (else exit naming `prog`)."""
    for k, v in keys.items():
        spec, n = re.subn(rf"([:,]){k}=[^,]*", rf"\g<1>{k}={v}", spec)
        if n != 1:
            sys.exit(f"{prog}: error: problem spec has no single '{k}': {spec}")
    return spec


def simulate_points(binary, spec, points, threads, extra=(), tmpdir=None):
    """The reports (parsed JSON, in order) of `binary simulate --problem spec --points FILE`,
    FILE holding `points` (a list of {variable: value}); `extra` are further flags."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", dir=tmpdir, delete=False) as f:
        json.dump(points, f)
        name = f.name
    try:
        out = subprocess.run([binary, "simulate", "--problem", spec, "--points", name, "--threads", str(threads), *extra],
                             check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(name)
    return [json.loads(line) for line in out.splitlines()]
