#!/bin/bash
# The cart-pole plugin through the installed CLI (run by this project's ctest):
#   check.sh GAINTUNE PLUGIN OUT
# 1. the pole-placement gains balance the pole (status ok, settling finite, the pole upright);
# 2. CMA-ES from them beats them on J, bit-identical for 1 and 2 threads, and says so;
# 3. a requirement on the plugin's metrics (require=settling_time<2.5) is met by the tuned gains;
# 4. a bad option is one line and exit 2.
set -euo pipefail
gaintune=$1 plugin=$2 out=$3
py=/usr/bin/python3
rm -rf "$out" && mkdir -p "$out"
g() { "$gaintune" --plugin "$plugin" "$@"; }

g simulate --problem cartpole --json > "$out/poles.json"
$py - "$out/poles.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
m = d["metrics"]
assert d["status"] == "ok", d["status"]
assert math.isfinite(m["settling_time"]) and m["settling_time"] < 4.5, m
print("poles: J %.4g, settling %.3g s, u_peak %.3g N" % (m["J"], m["settling_time"], m["u_peak"]))
PY
for th in 1 2; do
  g tune --problem cartpole --optimizer cmaes --opt start=poles --budget 400 --seed 1 --threads $th --quiet --out "$out/cma-$th" > /dev/null
done
cmp "$out/cma-1/result.json" "$out/cma-2/result.json" || { echo "FAIL: 1 and 2 threads differ"; exit 1; }
$py - "$out/cma-1/result.json" "$out/poles.json" <<'PY'
import json, sys
r, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert r["notes"]["beat_start"] == "true" and r["best_f"] < p["metrics"]["J"], (r["best_f"], p["metrics"]["J"])
print("cmaes from the poles: J %.4g (the poles: %.4g)" % (r["best_f"], p["metrics"]["J"]))
PY
g tune --problem 'cartpole:require=settling_time<2.5' --optimizer cmaes --opt start=poles --budget 400 --seed 2 --quiet --out "$out/req" > /dev/null
$py -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r["best_violation"] == 0, r["best_violation"]' "$out/req/result.json"
set +e
msg=$(g tune --problem cartpole:dt=1 --optimizer cmaes --budget 10 --out "$out/bad" 2>&1 >/dev/null); rc=$?
set -e
[ "$rc" = 2 ] && [ "$(printf '%s\n' "$msg" | wc -l)" = 1 ] && grep -q "dt" <<< "$msg" || { echo "FAIL: bad option: $rc $msg"; exit 1; }
[ ! -e "$out/bad" ] || { echo "FAIL: a refused run wrote $out/bad"; exit 1; }
echo "ok"
