#!/usr/bin/env bash
# run_unit.sh GAINTUNE WORKDIR: a run's files form one unit.
#  0. A run into a directory holding a finished run is refused (exit 2, nothing changed).
#  1. SIGKILL injected at the 2nd rename of a run (strace) leaves files of two runs side by side
#     but no COMPLETE marker; the next run into the same directory cleans the temporaries and
#     writes a unit byte-identical to an uninterrupted run's.
#  2. Two concurrent processes into one --out: the second refuses with exit 2, the first
#     finishes with a complete unit.
set -u
g=$1 work=$2
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
tune() { "$g" tune --problem sphere:dim=3,shift=1 --optimizer fa --opt population=10 --budget 200 --quiet "$@" > /dev/null; }

# 1. Kill between the renames.
tune --seed 2 --out "$work/clean" || fail "clean run"
tune --seed 1 --out "$work/r" || fail "first run"
# A finished run is never replaced: a second run into it is refused, nothing changes.
before=$(cat "$work/r/COMPLETE")
err=$(tune --seed 2 --out "$work/r" 2>&1); rc=$?
[ $rc = 2 ] || fail "a run into a finished run's directory: exit $rc, expected 2"
echo "$err" | grep -q "holds a finished run" || fail "refusal message: $err"
[ "$(cat "$work/r/COMPLETE")" = "$before" ] || fail "the finished run's COMPLETE changed"
echo "ok: a run into a finished run's directory is refused (exit 2)"
# Without its marker the directory holds no finished run (as after a kill): files of two runs
# then stand side by side.
rm "$work/r/COMPLETE"
for k in 1 2 3 4; do
  # (the subshell keeps bash's "Killed" notice off the log)
  rc=$( (strace -f -o /dev/null -e trace=rename,renameat,renameat2 \
    -e inject=rename,renameat,renameat2:signal=SIGKILL:when=$k \
    "$g" tune --problem sphere:dim=3,shift=1 --optimizer fa --opt population=10 --budget 200 --quiet --seed 2 \
    --out "$work/r" > /dev/null 2>&1; echo $?) 2> /dev/null)
  [ $rc = 137 ] || fail "rename $k: expected the SIGKILL (137), got $rc"
  [ -e "$work/r/COMPLETE" ] && fail "rename $k: COMPLETE marker present after a kill"
  if [ $k -lt 4 ]; then  # killed before its own last rename: its temporaries are left behind
    ls -A "$work/r" | grep -q '\.tmp\.' || fail "rename $k: expected a leftover temporary"
  fi
  echo "ok: killed at rename $k: no COMPLETE marker"
done
tune --seed 2 --out "$work/r" || fail "rerun after the kill"
[ -e "$work/r/COMPLETE" ] || fail "no COMPLETE marker after the rerun"
ls -A "$work/r" | grep -q '\.tmp\.' && fail "temporaries left after the rerun"
for f in result.json trace.csv; do  # (manifest.json holds timings)
  cmp -s "$work/clean/$f" "$work/r/$f" || fail "$f differs from the uninterrupted run's"
done
echo "ok: rerun after the kills equals the uninterrupted run, temporaries removed"

# 2. Two concurrent runs into one directory (the first is slow: PVTOL, 1 thread, one point at a time,
#    no capping: about 3 s, so it still holds the lock when the second starts).
"$g" --simd scalar --capping off tune --problem pvtol:horizon=30 --optimizer random --budget 300 --threads 1 --quiet --out "$work/c" > /dev/null &
first=$!
for _ in $(seq 1 200); do  # wait until the first run holds the lock
  [ -e "$work/c/.lock" ] && ! flock -n "$work/c/.lock" true && break
  sleep 0.05
done
err=$("$g" tune --problem sphere --budget 10 --quiet --out "$work/c" 2>&1 > /dev/null)
rc=$?
[ $rc = 2 ] || fail "second concurrent run: exit $rc, expected 2"
echo "$err" | grep -q "another gaintune run is writing into this directory" || fail "second run's message: $err"
wait $first || fail "first run failed"
[ -e "$work/c/COMPLETE" ] || fail "first run left no complete unit"
grep -q '"pvtol:' "$work/c/result.json" || fail "result.json is not the first run's"
echo "ok: concurrent run refused with exit 2 ($err); the first run's unit is complete"

# 3. The COMPLETE marker is checkable with a standard tool (sha256sum), and a changed byte fails it.
(cd "$work/clean" && head -1 COMPLETE | grep -qx 'gaintune-run-complete/2' && tail -n +2 COMPLETE | sha256sum -c --quiet --strict) ||
  fail "COMPLETE does not verify with sha256sum -c"
cp -r "$work/clean" "$work/damaged"
printf ' ' >> "$work/damaged/trace.csv"
(cd "$work/damaged" && tail -n +2 COMPLETE | sha256sum -c --quiet --strict > /dev/null 2>&1) && fail "sha256sum accepted a damaged trace.csv"
echo "ok: COMPLETE verifies with sha256sum -c; a damaged file fails it"
