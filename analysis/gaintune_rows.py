"""The helpers every renderer shares (analysis/*.py, scripts/*): a suite's runs and its studies'
cells as flat rows (`gaintune results`, the one reader of run directories), atomic writes of
files, figures and marked blocks of a document."""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile


def suite_rows(binary, suite_dir):
    """The suite's complete, declared runs as `gaintune results --format json` rows (docs/experiments.md)."""
    out = subprocess.run([binary, "results", suite_dir, "--format", "json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["rows"]


def study_rows(binary, suite_dir, study):
    """The rows of one study of the suite (`gaintune results DIR --study LABEL`; docs/experiments.md)."""
    out = subprocess.run([binary, "results", suite_dir, "--study", study, "--format", "json"], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)["rows"]


def compare(binary, comparisons):
    """`gaintune compare` on our own samples (the report's tests; non-finite values become null,
    +inf): a dict name -> result."""
    clean = []
    for c in comparisons:
        c = dict(c)
        for k in ("a", "b"):
            c[k] = [None if (v is None or not math.isfinite(v)) else v for v in c[k]]
        clean.append(c)
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump({"comparisons": clean}, f)
        name = f.name
    try:
        out = subprocess.run([binary, "compare", name], check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(name)
    return {c["name"]: c for c in json.loads(out)["comparisons"]}


def atomic_write(path, data, mode="w"):
    """Writes `data` to `path` through a temporary file in the same directory and a rename."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix=".tmp-")
    try:
        with os.fdopen(fd, mode) as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def atomic_savefig(fig, path, **kwargs):
    """fig.savefig(path) through a temporary file and a rename."""
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix=".tmp-", suffix=os.path.splitext(path)[1])
    os.close(fd)
    try:
        fig.savefig(tmp, **kwargs)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def replace_block(path, name, text, prog):
    """Replaces the block between <!-- NAME:begin --> and <!-- NAME:end --> of the document
    `path` by `text`, atomically (exit naming `prog` if the markers are missing)."""
    doc = open(path).read()
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    if begin not in doc or end not in doc:
        sys.exit(f"{prog}: error: {path} has no {begin} ... {end} block")
    doc = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: begin + "\n" + text.rstrip("\n") + "\n" + end, doc,
                 flags=re.S)
    atomic_write(path, doc)
    print(f"{prog}: wrote {path}", file=sys.stderr)


def best_point(row):
    """(variables, values) of a results row's best point, in the problem's order."""
    variables = [k[2:] for k in row if k.startswith("x.")]
    return variables, [row["x." + v] for v in variables]


def render_main(doc, block, prog, text_of):
    """The command line of a renderer of one suite's rows: SUITE_DIR [--gaintune BIN] [--write
    DOC]; text_of(args) makes the text, printed or written into DOC's marked block."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("suite")
    ap.add_argument("--gaintune", default="build/release/cli/gaintune")
    ap.add_argument("--write", metavar="DOC")
    a = ap.parse_args()
    text = text_of(a)
    if a.write:
        replace_block(a.write, block, text, prog)
    else:
        print(text, end="" if text.endswith("\n") else "\n")
