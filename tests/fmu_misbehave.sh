#!/bin/bash
# An FMU that crashes, calls exit() or hangs (docs/fmu.md, "An FMU that crashes, exits or
# hangs"): the last line names the FMU and the FMI function, the status is not 0, no run folder
# is complete, and the unpacked copies are gone (at once, or at the next start after a crash).
# Ctrl-C (SIGINT) during a run stops it at the next batch: the run's folder and its .lock are
# removed, status 130.
#   fmu_misbehave.sh GAINTUNE FMU_DIR OUT
set -uo pipefail
gaintune=$1 fmus=$2 out=$3
rm -rf "$out" && mkdir -p "$out/tmp"
export TMPDIR=$out/tmp
fail() { echo "FAIL: $*"; exit 1; }
sanitized=0
grep -q libasan <<< "$(ldd "$gaintune" 2>/dev/null)" && sanitized=1  # (no pipe into grep -q: see expect)
copies() { find "$TMPDIR" -maxdepth 1 -name 'gaintune-fmu-*' | wc -l; }
# expect STATUS REGEX FMU [SPEC...]: the last stderr line matches, nothing complete is left.
expect() {
  local status=$1 regex=$2 fmu=$3 extra=${4:-}
  local msg rc
  msg=$(timeout 60 "$gaintune" tune --problem "fmu:path=$fmus/$fmu.fmu,tune=omega+zeta,cost=final_x$extra" --optimizer random --budget 20 \
        --out "$out/r" --quiet 2>&1 >/dev/null); rc=$?
  [ "$rc" = 124 ] && fail "$fmu: gaintune hung"
  [[ "$rc" =~ $status ]] || fail "$fmu: exit $rc, expected $status ($msg)"
  # The last line (under ASan its own report of the crash follows ours: any line then). No
  # pipe into grep -q: with pipefail, the writer's SIGPIPE after grep's early exit failed the test.
  local lines=$msg
  [ "$sanitized" = 1 ] || lines=$(printf '%s\n' "$msg" | tail -1)
  grep -Eq -- "$regex" <<< "$lines" || fail "$fmu: last line /$regex/: $msg"
  [ ! -e "$out/r/COMPLETE" ] || fail "$fmu: a complete run"
  echo "ok: $fmu: status $rc: $(printf '%s\n' "$msg" | tail -1)"
}
where="^gaintune: error: the FMU '.*"
expect '^2$' "${where}oscillator_exit.fmu' called exit\(\) in fmi2DoStep; gaintune stops with status 2" oscillator_exit
[ "$(copies)" = 0 ] || fail "exit(): $(copies) unpacked copies left"
expect '^2$' "${where}oscillator_hang.fmu' did not return within timeout=0.5 s in fmi2DoStep" oscillator_hang ",timeout=0.5"
[ "$(copies)" = 0 ] || fail "a hang: $(copies) unpacked copies left"
rm -rf "$out/r"
expect '^(139|134|1)$' "${where}oscillator_crash.fmu' crashed \(SIGSEGV\) in fmi2DoStep" oscillator_crash
[ "$(copies)" = 1 ] || fail "a crash: $(copies) unpacked copies, expected the crashed one"
# The next start removes the crashed process's copy (its pid is gone) and keeps its own until it exits.
rm -rf "$out/r"
"$gaintune" tune --problem "fmu:path=$fmus/oscillator.fmu,tune=omega+zeta,cost=final_x" --optimizer random --budget 5 --out "$out/ok" --quiet > /dev/null \
  || fail "a good FMU after the crash"
[ "$(copies)" = 0 ] || fail "after the next run: $(copies) unpacked copies left"
# One unpacked copy per FMU and process: a suite of 6 runs of one FMU (2 threads) holds one at a time.
cat > "$out/s.toml" <<TOML
name = "s"
output = "suite"
budget = 200
seeds = 3
[[problems]]
spec = "fmu:path=$fmus/oscillator.fmu,tune=omega+zeta,cost=final_x"
[[optimizers]]
name = "random"
[[optimizers]]
name = "cmaes"
TOML
"$gaintune" run "$out/s.toml" --threads 2 --quiet > /dev/null 2>&1 &
pid=$!
most=0
while kill -0 $pid 2>/dev/null; do
  n=$(copies); [ "$n" -gt "$most" ] && most=$n
  sleep 0.02
done
wait $pid || fail "the suite failed"
[ "$most" -le 1 ] || fail "$most unpacked copies at once for one FMU"
[ "$(copies)" = 0 ] || fail "the suite left $(copies) unpacked copies"
# Ctrl-C: a long run stopped, its folder and .lock removed, status 130.
"$gaintune" tune --problem "fmu:path=$fmus/oscillator.fmu,tune=omega+zeta,cost=final_x" --optimizer random --budget 100000000 --out "$out/int" --quiet \
  > /dev/null 2> "$out/int.err" &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid; rc=$?
[ "$rc" = 130 ] || fail "Ctrl-C: exit $rc ($(cat "$out/int.err"))"
grep -q "interrupted" "$out/int.err" || fail "Ctrl-C: $(cat "$out/int.err")"
[ ! -e "$out/int" ] || fail "Ctrl-C left $(ls -A "$out/int")"
[ "$(copies)" = 0 ] || fail "Ctrl-C left $(copies) unpacked copies"
echo "fmu misbehave: every case as documented"
