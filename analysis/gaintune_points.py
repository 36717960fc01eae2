"""Helpers shared by the scripts that re-simulate tuned gains (scripts/generalisation,
analysis/paper_reproduction.py): editing a canonical problem spec, and `gaintune simulate
--points` (many points of one problem in one call, one JSON report per point)."""
import json
import os
import re
import subprocess
import sys
import tempfile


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
