#!/bin/bash
# The boundary around a plugin (docs/extending.md, "What gaintune does with a misbehaving
# plugin"): whatever its factory or evaluations do — a null problem, a throw of anything, NaN or
# inf — the command ends with one line naming the plugin and the problem, exit 2, and nothing is
# left in --out; bad names and a name registered twice are refused when it loads.
#   plugin_boundary.sh GAINTUNE MISBEHAVING_PLUGIN BAD_PLUGIN_DIR OUT
set -uo pipefail
gaintune=$1 plugin=$2 bad=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
# expect2 REGEX ARGS...: exit 2, one line matching REGEX, no $out/r left.
expect2() {
  local regex=$1; shift
  local msg rc
  msg=$("$gaintune" "$@" 2>&1 >/dev/null); rc=$?
  [ $rc = 2 ] || fail "$*: exit $rc ($msg)"
  [ "$(printf '%s\n' "$msg" | wc -l)" = 1 ] || fail "$*: more than one line: $msg"
  grep -Eq -- "$regex" <<< "$msg" || fail "$*: message /$regex/: $msg"
  [ ! -e "$out/r" ] || fail "$*: left $out/r"
  echo "ok: $msg"
}
where="^gaintune: error: plugin '.*misbehaving_plugin.so': problem 'misbehave'"
for opt in "random" "cmaes --threads 2"; do
  # shellcheck disable=SC2086
  tune() { expect2 "$1" --plugin "$plugin" tune --problem "$2" --optimizer $opt --budget 200 --out "$out/r" --quiet; }
  tune "$where: evaluate(_batch)?( \(.*\))? returned nan .*finite" "misbehave:mode=nan"
  tune "$where: evaluate(_batch)?( \(.*\))? returned nan .*finite" "misbehave:mode=nan,after=20"
  tune "$where: evaluate(_batch)?( \(.*\))? returned inf" "misbehave:mode=inf,after=20"
  tune "$where: evaluate(_batch)? threw something that is not a std::exception" "misbehave:mode=throw_int,after=20"
  tune "$where: evaluate(_batch)? failed: the simulation failed" "misbehave:mode=throw_runtime,after=20"
  tune "$where: its factory returned no problem" "misbehave:mode=factory_null"
  tune "$where: its factory failed: cannot build the model" "misbehave:mode=factory_throw"
  tune "$where: its factory threw something that is not a std::exception" "misbehave:mode=factory_int"
done
expect2 "$where: its factory returned no problem" --plugin "$plugin" simulate --problem misbehave:mode=factory_null
expect2 "$where: its factory returned no problem" --plugin "$plugin" list --problem misbehave:mode=factory_null
# A suite: refused at load (validation builds the problem), nothing written.
cat > "$out/s.toml" <<TOML
name = "s"
output = "r"
budget = 10
seeds = 1
plugins = ["$plugin"]
[[problems]]
spec = "misbehave:mode=factory_null"
[[optimizers]]
name = "random"
TOML
expect2 "misbehaving_plugin.so': problem 'misbehave': its factory returned no problem" run "$out/s.toml"
sed -i 's/mode=factory_null/mode=nan,after=3/' "$out/s.toml"
expect2 "$where: evaluate(_batch)?( \(.*\))? returned nan" run "$out/s.toml" --quiet
# The optimizer side.
ow="^gaintune: error: plugin '.*misbehaving_plugin.so': optimizer 'misbehave_opt'"
expect2 "$ow: its run failed: the optimizer failed" --plugin "$plugin" tune --problem sphere --optimizer misbehave_opt --budget 10 --out "$out/r"
expect2 "$ow: its run threw something that is not a std::exception" --plugin "$plugin" tune --problem sphere --optimizer misbehave_opt \
  --opt mode=throw_int --budget 10 --out "$out/r"
expect2 "$ow: its factory returned no optimizer" --plugin "$plugin" tune --problem sphere --optimizer misbehave_opt --opt mode=null \
  --budget 10 --out "$out/r"
# Names.
expect2 "plugin '.*bad_name_comma.so': problem name 'a,b': a name holds no ','" --plugin "$bad/bad_name_comma.so" problems
expect2 "plugin '.*bad_name_python.so': problem name 'python' is reserved" --plugin "$bad/bad_name_python.so" problems
expect2 "plugin '.*bad_name_dots.so': problem name '\.\.' is not allowed" --plugin "$bad/bad_name_dots.so" problems
expect2 "plugin '.*bad_twice.so': problem 'twin' is registered twice$" --plugin "$bad/bad_twice.so" problems
# A plugin that behaves is unaffected.
"$gaintune" --plugin "$plugin" tune --problem misbehave --optimizer cmaes --budget 200 --out "$out/ok" --quiet > /dev/null \
  || fail "a behaving plugin problem failed"
[ -f "$out/ok/COMPLETE" ] || fail "no COMPLETE"
# A plugin replaced between a suite's runs: --resume refuses it, naming the file.
mkdir -p "$out/replaced"
cp "$plugin" "$out/replaced/p.so"
cat > "$out/replaced/s.toml" <<TOML
name = "s"
output = "out"
budget = 20
seeds = 2
plugins = ["p.so"]
[[problems]]
spec = "misbehave"
[[optimizers]]
name = "random"
TOML
"$gaintune" run "$out/replaced/s.toml" --quiet > /dev/null 2>&1 || fail "the suite with a copied plugin"
run=$(dirname "$(find "$out/replaced/out" -name result.json | head -1)")
rm -rf "$run"
printf 'x' >> "$out/replaced/p.so"  # still a loadable library, another file
msg=$("$gaintune" run "$out/replaced/s.toml" --resume --quiet 2>&1); rc=$?
[ $rc = 2 ] || fail "resume with a replaced plugin: exit $rc ($msg)"
grep -q "the plugin '.*p.so' has changed since the run" <<< "$msg" || fail "resume with a replaced plugin: $msg"
[ ! -e "$run" ] || fail "resume with a replaced plugin ran the removed run again"
echo "ok: $msg"
echo "plugin boundary: every case as documented"
