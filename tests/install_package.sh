#!/bin/bash
# The installed package, end to end (docs/extending.md):
#   install_package.sh BUILD_DIR SOURCE_DIR OUT_DIR
# cmake --install into a fresh prefix, then move the prefix (relocatable: nothing may point back
# at the build tree or the first prefix); the CLI's --version and gaintuneConfigVersion.cmake
# agree; only the public headers are installed; examples/quadrotor is configured, built and
# tested out of tree against the moved prefix (find_package(gaintune)), and examples/cartpole;
# the Python package
# imports from the prefix and loads the plugin.
set -euo pipefail
build=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
cmake --install "$build" --prefix "$out/first" > "$out/install.log"
mv "$out/first" "$out/prefix"
prefix=$out/prefix

v_cli=$("$prefix/bin/gaintune" --version | awk '{print $NF}')
v_pkg=$(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$prefix/lib/cmake/gaintune/gaintuneConfigVersion.cmake")
[ -n "$v_cli" ] && [ "$v_cli" = "$v_pkg" ] || { echo "FAIL: gaintune --version says '$v_cli', the package '$v_pkg'"; exit 1; }

for h in core/problem.hpp core/plugin.hpp core/registry.hpp problems/closed_loop/lockstep.hpp problems/closed_loop/problem.hpp gaintune_version.hpp; do
  [ -f "$prefix/include/gaintune/$h" ] || { echo "FAIL: include/gaintune/$h is not installed"; exit 1; }
done
extra=$(cd "$prefix/include/gaintune" && find . -name '*.hpp' | grep -v -E '^\./(core|problems/closed_loop)/|^\./gaintune_version\.hpp$' || true)
[ -z "$extra" ] || { echo "FAIL: headers outside the public API installed: $extra"; exit 1; }
for h in core/goals.hpp core/plugin_guard.hpp core/pooled_evaluation.hpp core/interrupt.hpp core/build_info.hpp core/toml_options.hpp; do
  [ ! -e "$prefix/include/gaintune/$h" ] || { echo "FAIL: the internal header $h is installed"; exit 1; }
done
# The public headers include each other by relative paths, never as "core/..." or "problems/...":
# a user's include path holds PREFIX/include only (no core/ or problems/ of ours on it).
bare=$(grep -rn -E '^\s*#\s*include\s+"(core|problems)/' "$prefix/include/gaintune" || true)
[ -z "$bare" ] || { echo "FAIL: an installed header includes a bare core/ or problems/ path: $bare"; exit 1; }
# Each public header compiles alone from the prefix (as <gaintune/...>, PREFIX/include on the path).
for h in $(cd "$prefix/include" && find gaintune -name '*.hpp' | sort); do
  printf '#include <%s>\nint main() { return 0; }\n' "$h" > "$out/one_header.cpp"
  g++ -std=c++20 -fsyntax-only -Wall -Wextra -I"$prefix/include" -I/usr/include/eigen3 "$out/one_header.cpp" \
    2> "$out/one_header.log" || { cat "$out/one_header.log"; echo "FAIL: $h does not compile alone"; exit 1; }
done
paper=$(cd "$prefix/share/gaintune/analysis" && ls paper_* 2> /dev/null || true)
[ -z "$paper" ] || { echo "FAIL: the paper reproduction's scripts are installed: $paper"; exit 1; }
if grep -rl "$build" "$prefix/lib/cmake" > /dev/null; then echo "FAIL: the package names the build tree"; exit 1; fi
for f in "$prefix/bin/gaintune" "$prefix"/lib/libgaintune_*.so "$prefix/lib/gaintune/plugins/de.so"; do
  rpath=$(grep -E 'R(UN)?PATH' <<< "$(readelf -d "$f")" || true)  # no pipe into grep -q under pipefail
  if grep -q -e "$build" -e "$out/first" <<< "$rpath"; then echo "FAIL: $f's run path names the build tree"; exit 1; fi
done

# The CLI from the prefix alone: a run with the installed optimizer plugin.
"$prefix/bin/gaintune" --plugin "$prefix/lib/gaintune/plugins/de.so" tune --problem sphere:dim=3 --optimizer de --budget 300 \
  --out "$out/de" --quiet > /dev/null

# The out-of-tree example against the moved prefix.
cmake -S "$src/examples/quadrotor" -B "$out/quadrotor" -DCMAKE_PREFIX_PATH="$prefix" > "$out/quadrotor-configure.log"
cmake --build "$out/quadrotor" -j2 > "$out/quadrotor-build.log" 2>&1 || { cat "$out/quadrotor-build.log"; exit 1; }
if grep -q "warning" "$out/quadrotor-build.log"; then cat "$out/quadrotor-build.log"; echo "FAIL: the example builds with warnings"; exit 1; fi
ctest --test-dir "$out/quadrotor" --output-on-failure

# The first-problem example (docs/extending.md, "Your first problem"), the same way.
cmake -S "$src/examples/cartpole" -B "$out/cartpole" -DCMAKE_PREFIX_PATH="$prefix" > "$out/cartpole-configure.log"
cmake --build "$out/cartpole" -j2 > "$out/cartpole-build.log" 2>&1 || { cat "$out/cartpole-build.log"; exit 1; }
if grep -q "warning" "$out/cartpole-build.log"; then cat "$out/cartpole-build.log"; echo "FAIL: the cart-pole example builds with warnings"; exit 1; fi
ctest --test-dir "$out/cartpole" --output-on-failure
lines=$(wc -l < "$src/examples/cartpole/cartpole.cpp")
[ "$lines" -le 250 ] || { echo "FAIL: examples/cartpole/cartpole.cpp has $lines lines (a first problem: at most 250)"; exit 1; }

# Python from the prefix: the package, the problem plugin, a requirement on its metrics.
cd /
PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 - "$prefix" "$out/quadrotor/quadrotor.so" <<'PY'
import sys
import gaintune
assert gaintune.__file__.startswith(sys.argv[1]), gaintune.__file__
assert "quadrotor" in gaintune.load_plugin(sys.argv[2])
p = gaintune.Problem("quadrotor:horizon=2,require=rotor_max<40")
x = p.reference_points["lee2010"]
assert p.constraint_count == 1 and "rotor_max" in p.metric_names
print("python: quadrotor from the prefix,", p.name, "f(lee2010) =", p.evaluate(x), "c =", list(p.constraints(x)))
PY

# The Python tutorial (docs/extending.md, "A closed loop in Python"): its command, against the
# prefix; every CMA-ES and PSO run meets both requirements; the CLI refuses the suite.
PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 "$src/examples/python_loop/run.py" "$out/python_loop" \
  > "$out/python_loop.log" 2>&1 || { cat "$out/python_loop.log"; exit 1; }
[ -f "$out/python_loop/report/report.html" ] || { echo "FAIL: the Python tutorial wrote no report"; exit 1; }
PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 - "$src/examples/python_loop" "$out/python_loop" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import gaintune
from motor import MotorPosition
gaintune.register_problem("motor", MotorPosition)
assert gaintune.Problem("python:motor:v_max=12").spec == "python:motor:horizon=3,dt=0.005,v_max=12,band=0.02"
rows = gaintune.results(sys.argv[2])
tuned = rows[rows["optimizer"].isin(["CMA-ES", "PSO"])]
assert len(tuned) == 6 and (tuned["best_violation"] == 0.0).all(), tuned
print("python tutorial: CMA-ES and PSO met the requirements on %d runs, median IAE %.4g" % (len(tuned), tuned["best_f"].median()))
PY
if "$prefix/bin/gaintune" run "$src/examples/python_loop/suite.toml" --out "$out/python_loop_cli" 2> "$out/cli.err"; then
  echo "FAIL: the CLI ran a suite of a Python problem"; exit 1
fi
grep -q "is defined in Python" "$out/cli.err" && [ ! -e "$out/python_loop_cli" ] || { cat "$out/cli.err"; echo "FAIL: the CLI's refusal"; exit 1; }
echo "installed package: all checks passed"
