"""Structural limits of the code (issue 29; docs/architecture.md):

- core/problem.hpp has at most 6 lines starting with `virtual` (the public problem interface: 5 and
  the destructor);
- no function outside tests/ is longer than 150 lines (a definition that opens at column 0 and
  closes at column 0: every function at namespace scope, PYBIND11_MODULE included; and every
  member function defined inside its class, by its indentation);
- every file of the command line (cli/) is at most 150 lines;
- the libraries include one way (docs/architecture.md): core nothing of ours but core/; util
  core/ and util/; problems, optimizers, resultstore and analysis core/, util/ and themselves
  (resultstore and analysis not problems/ or optimizers/); no library includes suites/ but
  the suite library, and none includes cli/ or python/.

    /usr/bin/python3 tests/check_structure.py SOURCE_DIR
"""
import pathlib
import re
import sys

MAX_VIRTUALS, MAX_FUNCTION, MAX_CLI_FILE = 6, 150, 150
CODE_DIRS = ["core", "util", "problems", "optimizers", "resultstore", "analysis", "suites", "cli", "python", "bench"]
START = re.compile(r"^[A-Za-z_][^;()]*\(.*\)?[^;]*\{\s*$|^[A-Za-z_][\w:<>,\s*&]*\([^;]*$")


def functions(path):
    """(name line, first line number, length) of each definition that opens and closes at column 0."""
    lines = path.read_text().split("\n")
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and not line.startswith(("#", "//", "namespace", "}", "class ", "struct ", "enum ",
                                                                      "using ", "template", "extern", "static_assert")) \
                and "(" in line:
            # the signature may span lines; the body opens with a '{' at the end of a line
            j = i
            while j < len(lines) and not lines[j].rstrip().endswith("{") and not lines[j].rstrip().endswith(";"):
                j += 1
            if j < len(lines) and lines[j].rstrip().endswith("{"):
                k = j + 1
                while k < len(lines) and not lines[k].startswith("}"):
                    k += 1
                out.append((line.strip(), i + 1, k - i + 1))
                i = k + 1
                continue
        i += 1
    return out


# Which folders of ours a library's files may include.
ALLOWED = {
    "core": {"core"},
    "util": {"core", "util"},
    "problems": {"core", "util", "problems"},
    "optimizers": {"core", "util", "optimizers"},
    "resultstore": {"core", "util", "resultstore"},
    "analysis": {"core", "util", "analysis"},
    "suites": {"core", "util", "problems", "optimizers", "resultstore", "analysis", "suites"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')


def layering(root):
    out = []
    for lib, allowed in ALLOWED.items():
        for path in sorted((root / lib).rglob("*.[ch]pp")):
            for n, line in enumerate(path.read_text().split("\n"), 1):
                m = INCLUDE.match(line)
                if m and m.group(1) in CODE_DIRS and m.group(1) not in allowed:
                    out.append(f"{path.relative_to(root)}:{n}: {lib}/ includes {m.group(1)}/ (allowed: {', '.join(sorted(allowed))})")
    return out


MEMBER = re.compile(r"^(\s+)(?!(?:if|for|while|switch|catch|else|do|return|try)\b)[A-Za-z_~][\w:<>,\s*&~\[\]]*\([^;]*\)[\w\s&]*\{\s*$")


def member_functions(path):
    """(name line, first line number, length) of each member function defined inside a class body
    (an indented signature that opens its body at the end of the line and closes at the same
    indentation)."""
    lines = path.read_text().split("\n")
    out = []
    for i, line in enumerate(lines):
        m = MEMBER.match(line)
        if not m or "=" in line.split("(")[0] or "](" in line or line.strip().startswith(("[", "}")):
            continue
        close = m.group(1) + "}"
        for k in range(i + 1, len(lines)):
            if lines[k].rstrip() == close or lines[k].startswith(close + ";"):
                out.append((line.strip(), i + 1, k - i + 1))
                break
    return out


def main(root):
    root = pathlib.Path(root)
    problems = []
    virtuals = sum(1 for l in (root / "core/problem.hpp").read_text().split("\n") if re.match(r"^\s*virtual ", l))
    if virtuals > MAX_VIRTUALS:
        problems.append(f"core/problem.hpp: {virtuals} virtual functions (at most {MAX_VIRTUALS})")
    longest = []
    for d in CODE_DIRS:
        for path in sorted((root / d).rglob("*.[ch]pp")):
            for name, at, length in functions(path) + member_functions(path):
                longest.append((length, f"{path.relative_to(root)}:{at}: {name[:70]}"))
                if length > MAX_FUNCTION:
                    problems.append(f"{path.relative_to(root)}:{at}: a function of {length} lines (at most {MAX_FUNCTION}): {name[:70]}")
    for path in sorted((root / "cli").glob("*.[ch]pp")):
        n = len(path.read_text().rstrip("\n").split("\n"))
        if n > MAX_CLI_FILE:
            problems.append(f"{path.relative_to(root)}: {n} lines (a command-line file has at most {MAX_CLI_FILE})")
    problems += layering(root)
    longest.sort(reverse=True)
    print(f"core/problem.hpp: {virtuals} virtual functions; longest functions:")
    for length, where in longest[:5]:
        print(f"  {length:4d} {where}")
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
