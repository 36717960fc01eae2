#!/bin/bash
# The quadrotor plugin through the installed CLI (run by this project's ctest):
#   check.sh GAINTUNE PLUGIN OUT
# 1. the paper's gains track case 1 (every metric finite, the error small), and without the
#    commanded attitude's rates the loop diverges;
# 2. tuning is bit-identical on the scalar path and in SIMD lanes, for 1 and 2 threads; robust
#    scenarios (robust=) give the worst case over five plants, in lanes as on the scalar path;
#    the residuals let Ceres refine the paper's gains (reference+ceres);
# 3. requirements on the plugin's metrics work (require=settling_time<..+rotor_max<..);
# 4. rerun repeats a run byte for byte (the plugin is recorded in result.json, with its sha256);
#    a run whose plugin changed is refused with one line;
# 5. a suite naming the plugin (plugins = [...]) runs, reports and resumes.
set -euo pipefail
gaintune=$1 plugin=$2 out=$3
py=/usr/bin/python3
rm -rf "$out" && mkdir -p "$out"
g() { "$gaintune" --plugin "$plugin" "$@"; }
field() { $py -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {"d": d}))' "$@"; }

# 1. the reference point, and the rates that matter
g simulate --problem quadrotor --json > "$out/lee2010.json"
$py - "$out/lee2010.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
m = d["metrics"]
assert d["status"] == "ok", d["status"]
assert all(math.isfinite(v) for v in m.values()), m
assert m["rms_error"] < 0.05 and m["settling_time"] < 5.0, m
assert m["rotor_max"] >= m["rotor_min"], m
print("lee2010: rms_error %.4g m, settling %.3g s, rotor thrusts %.3g..%.3g N" % (m["rms_error"], m["settling_time"], m["rotor_min"], m["rotor_max"]))
PY
g simulate --problem quadrotor:command_rates=false --json > "$out/norates.json"
test "$(field "$out/norates.json" 'd["status"]')" = diverged || { echo "FAIL: without Wc, Wc' the loop should diverge"; exit 1; }

# 2. scalar and lanes, one and two threads: the same files
for simd in scalar auto; do
  for th in 1 2; do
    GAINTUNE_SIMD=$simd g tune --problem quadrotor:horizon=4 --optimizer cmaes --budget 160 --seed 3 --threads $th \
      --out "$out/tune-$simd-$th" --quiet > /dev/null
  done
done
for d in scalar-2 auto-1 auto-2; do
  cmp "$out/tune-scalar-1/result.json" "$out/tune-$d/result.json" || { echo "FAIL: $d differs from scalar-1"; exit 1; }
done
best=$(field "$out/tune-auto-1/result.json" 'd["best_f"]')
ref=$(field "$out/tune-auto-1/result.json" 'd["closed_loop"]["references"]["lee2010"]["metrics"]["cost"]')
$py -c "import sys; b, r = float(sys.argv[1]), float(sys.argv[2]); assert b < r, (b, r); print('cmaes: J %.5g < lee2010 %.5g' % (b, r))" "$best" "$ref"
test "$(field "$out/tune-auto-1/result.json" 'len(d["plugins"][0]["sha256"])')" = 64

# 2b. robust scenarios: the metrics are the worst case over the five plants, in lanes as on the scalar path
for simd in scalar auto; do
  GAINTUNE_SIMD=$simd g tune --problem quadrotor:horizon=3,robust=0.3 --optimizer cmaes --budget 64 --seed 2 \
    --out "$out/robust-$simd" --quiet > /dev/null
done
cmp "$out/robust-scalar/result.json" "$out/robust-auto/result.json" || { echo "FAIL: robust: lanes differ from scalar"; exit 1; }
for spec in horizon=3 horizon=3,robust=0.3 horizon=3,mass_error=0.3,inertia_error=0.3; do
  g simulate --problem "quadrotor:$spec" --json > "$out/sim-$spec.json"
done
$py - "$out/sim-horizon=3.json" "$out/sim-horizon=3,robust=0.3.json" "$out/sim-horizon=3,mass_error=0.3,inertia_error=0.3.json" <<'PY'
import json, sys
nominal, robust, corner = (json.load(open(f))["metrics"] for f in sys.argv[1:])
for k in ("cost", "rms_error", "settling_time", "rotor_max", "peak_moment"):
    assert robust[k] >= max(nominal[k], corner[k]), (k, nominal[k], corner[k], robust[k])
assert robust["rotor_min"] <= min(nominal["rotor_min"], corner["rotor_min"])
assert robust["rms_error"] > nominal["rms_error"]  # the corners do differ
print("robust: rms_error %.3g m over 5 plants (nominal %.3g, heavy corner %.3g)" % (robust["rms_error"], nominal["rms_error"], corner["rms_error"]))
PY

# 2c. residuals for Ceres: refining the paper's gains lowers the cost; robust (a worst case) offers none
g tune --problem quadrotor:horizon=2 --optimizer reference+ceres --budget 200 --seed 1 --out "$out/ceres" --quiet > /dev/null
$py - "$out/ceres/result.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
ref = d["closed_loop"]["references"]["lee2010"]["metrics"]["cost"]
assert int(d["notes"]["ceres_iterations"]) > 0 and d["best_f"] < 0.5 * ref, (d["best_f"], ref, d["notes"])
print("ceres: J %.4g from lee2010's %.4g in %s iterations" % (d["best_f"], ref, d["notes"]["ceres_iterations"]))
PY
set +e
msg=$(g tune --problem quadrotor:horizon=2,robust=0.1 --optimizer reference+ceres --budget 50 --out "$out/ceres-robust" --quiet 2>&1); rc=$?
set -e
test $rc = 2 && grep -q "offers no residual vector" <<< "$msg" && test ! -e "$out/ceres-robust" || { echo "FAIL: robust + ceres: $rc $msg"; exit 1; }

# 3. requirements on the plugin's metrics
g tune --problem 'quadrotor:horizon=4,w_e=0,w_u=1,require=settling_time<3+rotor_max<1400' --optimizer pso --budget 200 \
  --seed 1 --out "$out/req" --quiet > /dev/null
test "$(field "$out/req/result.json" 'd["best_violation"]')" = 0.0 || { echo "FAIL: no point met the requirements"; exit 1; }

# 4. rerun: byte-identical, and refused once the plugin changed
"$gaintune" rerun "$out/tune-auto-1" --out "$out/rerun" --quiet > /dev/null  # no --plugin: the record finds it
cmp "$out/tune-auto-1/result.json" "$out/rerun/result.json"
cp "$plugin" "$out/moved.so"  # a moved copy of the library, given with --plugin: the same bytes again
"$gaintune" --plugin "$out/moved.so" rerun "$out/tune-auto-1" --out "$out/rerun-moved" --quiet > /dev/null
cmp "$out/tune-auto-1/result.json" "$out/rerun-moved/result.json"
$py - "$out/tune-auto-1/result.json" "$out/changed.json" "$out/moved.so" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["plugins"][0]["file"] = sys.argv[3]
d["plugins"][0]["sha256"] = "0" * 64
json.dump(d, open(sys.argv[2], "w"), indent=1)
PY
set +e
msg=$("$gaintune" rerun "$out/changed.json" --out "$out/rerun2" --quiet 2>&1); rc=$?
set -e
test $rc = 2 || { echo "FAIL: a changed plugin: exit $rc"; exit 1; }
grep -q "has changed since the run" <<< "$msg" || { echo "FAIL: message: $msg"; exit 1; }
test ! -e "$out/rerun2"

# 5. a suite naming the plugin
cat > "$out/suite.toml" <<TOML
name = "quadrotor-check"
output = "$out/suite"
budget = 80
seeds = 2
plugins = ["$plugin"]
[[problems]]
label = "quad"
spec = "quadrotor:horizon=3"
[[optimizers]]
name = "cmaes"
[[optimizers]]
name = "pso"
TOML
"$gaintune" run "$out/suite.toml" --quiet > /dev/null
"$gaintune" run "$out/suite.toml" --resume --quiet > /dev/null
"$gaintune" report "$out/suite" --quiet > /dev/null
test -s "$out/suite/report/report.html"
echo "quadrotor: all checks passed"
