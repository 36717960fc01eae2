#!/bin/bash
# A suite's plugins = [...] (docs/extending.md): a missing file and a refused plugin stop the
# suite at load with one line naming FILE:LINE and the key, exit 2, and nothing is written.
#   suite_plugins.sh GAINTUNE REFUSED_PLUGIN OUT
set -uo pipefail
gaintune=$1 refused=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
write_suite() {
  cat > "$out/s.toml" <<TOML
name = "s"
output = "$out/results"
budget = 10
seeds = 1
plugins = ["$1"]
[[problems]]
spec = "sphere:dim=2"
[[optimizers]]
name = "random"
TOML
}
write_suite no_such.so
msg=$("$gaintune" run "$out/s.toml" 2>&1); rc=$?
[ $rc = 2 ] || fail "a missing plugin: exit $rc ($msg)"
[ "$(echo "$msg" | wc -l)" = 1 ] || fail "more than one line: $msg"
grep -q "s.toml:5: key 'plugins\[0\]': no such file 'no_such.so'" <<< "$msg" || fail "message: $msg"
[ ! -e "$out/results" ] || fail "a refused suite wrote $out/results"
write_suite "$refused"
msg=$("$gaintune" run "$out/s.toml" 2>&1); rc=$?
[ $rc = 2 ] || fail "a refused plugin: exit $rc ($msg)"
grep -q "problem 'pvtol' is already registered (by builtin)" <<< "$msg" || fail "message: $msg"
[ ! -e "$out/results" ] || fail "a refused suite wrote $out/results"
# Nothing of the refused plugin was added (its optimizer neither).
"$gaintune" --plugin "$refused" optimizers > /dev/null 2>&1 && fail "the refused plugin loaded"
echo "suite plugins: refused as documented"
