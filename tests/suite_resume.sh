#!/usr/bin/env bash
# suite_resume.sh GAINTUNE SUITE WORKDIR: the runner's results do not depend on threads,
# completion order or interruptions.
#  1. 1 thread and 2 threads: every result.json and trace.csv byte-identical.
#  2. SIGKILL after k completed runs, then --resume: byte-identical to the uninterrupted run.
#  3. A second run into the same directory without --resume, and --resume with a changed suite,
#     are refused with exit 2.
set -u
g=$1 suite=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
same_results() {  # same_results DIR_A DIR_B
  local n=0
  while IFS= read -r f; do
    cmp -s "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
    n=$((n + 1))
  done < <(cd "$1" && find runs -name result.json -o -name trace.csv | sort)
  [ "$n" -gt 0 ] || fail "no result files in $1"
  [ "$(cd "$1" && find runs -name result.json | wc -l)" = "$(cd "$2" && find runs -name result.json | wc -l)" ] ||
    fail "different numbers of runs in $1 and $2"
  echo "$n"
}
"$g" run "$suite" --out "$work/one" --threads 1 --quiet > /dev/null || fail "1-thread run"
"$g" run "$suite" --out "$work/two" --threads 2 --quiet > /dev/null || fail "2-thread run"
n=$(same_results "$work/one" "$work/two") || { echo "$n"; exit 1; }
echo "ok: 1 and 2 threads give byte-identical result files ($n files)"

"$g" run "$suite" --out "$work/killed" --threads 2 --quiet > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 500); do
  [ "$(find "$work/killed/runs" -name COMPLETE 2> /dev/null | wc -l)" -ge 5 ] && break
  sleep 0.01
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
done_before=$(find "$work/killed/runs" -name COMPLETE | wc -l)
total=$(find "$work/one/runs" -name COMPLETE | wc -l)
[ "$done_before" -lt "$total" ] || fail "the runner finished before the kill ($done_before runs)"
[ -e "$work/killed/manifest.json" ] && fail "a killed suite has a manifest"
"$g" run "$suite" --out "$work/killed" --threads 2 --quiet > /dev/null 2>&1 && fail "a second run without --resume was accepted"
"$g" run "$suite" --out "$work/killed" --threads 2 --resume --quiet > "$work/resume.txt" || fail "--resume"
grep -q "($done_before already complete)" "$work/resume.txt" || fail "resume did not skip the $done_before complete runs: $(cat "$work/resume.txt")"
n=$(same_results "$work/one" "$work/killed") || { echo "$n"; exit 1; }
[ -e "$work/killed/manifest.json" ] || fail "no manifest after --resume"
echo "ok: killed after $done_before of $total runs, --resume completed it byte-identical ($n files)"

sed 's/^seeds = 4/seeds = 5/' "$suite" > "$work/changed.toml"
err=$("$g" run "$work/changed.toml" --out "$work/killed" --resume 2>&1 > /dev/null)
[ $? = 2 ] || fail "--resume with a changed suite: expected exit 2"
echo "$err" | grep -q "the suite changed since the runs" || fail "message: $err"
echo "ok: --resume with a changed suite refused: $err"
