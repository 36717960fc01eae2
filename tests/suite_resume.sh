#!/usr/bin/env bash
# suite_resume.sh GAINTUNE SUITE WORKDIR: the runner's results do not depend on threads,
# completion order or interruptions.
#  1. 1 thread and 2 threads, each run alone or pooled (--pool): every result.json and trace.csv
#     byte-identical.
#  2. SIGKILL after k completed runs, then --resume: byte-identical to the uninterrupted run.
#  3. A second run into the same directory without --resume, and --resume with a changed suite,
#     are refused with exit 2.
set -u
g=$1 suite=$2 work=$3
. "$(dirname "$0")/suite_lib.sh"
rm -rf "$work" && mkdir -p "$work" || exit 1
"$g" run "$suite" --out "$work/one" --threads 1 --pool 1 --quiet > /dev/null || fail "1-thread run, each run alone"
"$g" run "$suite" --out "$work/two" --threads 2 --quiet > /dev/null || fail "2-thread run (pooled, the default)"
n=$(same_results "$work/one" "$work/two") || { echo "$n"; exit 1; }
"$g" run "$suite" --out "$work/pool3" --threads 2 --pool 3 --quiet > /dev/null || fail "2 threads, pools of 3 runs"
n=$(same_results "$work/one" "$work/pool3") || { echo "$n"; exit 1; }
"$g" run "$suite" --out "$work/alone2" --threads 2 --pool 1 --quiet > /dev/null || fail "2 threads, each run alone"
n=$(same_results "$work/one" "$work/alone2") || { echo "$n"; exit 1; }
grep -q '"pool": 3' "$work/pool3/manifest.json" || fail "the manifest does not record the pool width"
echo "ok: 1 and 2 threads, runs alone or pooled 3 or 16 per thread: byte-identical result files ($n files)"

kill_after_runs "$work/killed" 5 "$g" run "$suite" --out "$work/killed" --threads 2 --quiet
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
