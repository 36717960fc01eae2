#!/usr/bin/env bash
# suite_study.sh GAINTUNE SUITE WORKDIR: a suite's studies (docs/experiments.md, "Studies").
#  1. 1 thread and 2 threads, units alone or pooled, 1 and 3 MPI ranks: every study file
#     (cell.json, result.json, trace.csv) byte-identical, and so are the rows of `results --study`.
#  2. SIGKILLed at several points (during the runs and during the studies), then --resume:
#     byte-identical to the uninterrupted suite.
#  3. Tampered cells: an edited cell.json or a missing COMPLETE makes the reader refuse with one
#     line naming the folder (--resume recomputes it, identical); a cell copied over another or
#     a symlinked cell folder is refused by the reader and by --resume.
#  4. A study added to a finished suite: --resume computes only its cells; a not-applicable
#     value (outside the parameter's range) gives rows with status not_applicable.
set -u
g=$1 suite=$2 work=$3
. "$(dirname "$0")/suite_lib.sh"
rm -rf "$work" && mkdir -p "$work" || exit 1

# same_cells DIR_A DIR_B: every file of every study cell under DIR_A equals DIR_B's (manifests
# hold timings and are left out); prints the number of files compared.
same_cells() {
  local n=0
  while IFS= read -r f; do
    cmp -s "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
    n=$((n + 1))
  done < <(cd "$1" && find studies -name cell.json -o -name result.json -o -name trace.csv | sort)
  [ "$n" -gt 0 ] || fail "no study files in $1"
  [ "$(cd "$1" && find studies -name COMPLETE | wc -l)" = "$(cd "$2" && find studies -name COMPLETE | wc -l)" ] ||
    fail "different numbers of complete cells in $1 and $2"
  echo "$n"
}
# rows DIR: the rows of every study without the timing column, as JSON lines.
rows() {
  for s in plant fixed-x0 ms-matched responses; do
    "$g" results "$1" --study "$s" --format json | /usr/bin/python3 -c '
import json, sys
for r in json.load(sys.stdin)["rows"]:
    r.pop("seconds", None)
    print(json.dumps(r, sort_keys=True))' || return 1
  done
}

"$g" run "$suite" --out "$work/one" --threads 1 --pool 1 --quiet > "$work/one.txt" || fail "1-thread suite"
grep -q "26 study cells (0 already complete)" "$work/one.txt" || fail "expected 26 study cells: $(cat "$work/one.txt")"
"$g" run "$suite" --out "$work/two" --threads 2 --quiet > /dev/null || fail "2-thread suite"
"$g" run "$suite" --out "$work/pool3" --threads 2 --pool 3 --quiet > /dev/null || fail "2 threads, pools of 3"
for d in two pool3; do
  n=$(same_cells "$work/one" "$work/$d") || { echo "$n"; exit 1; }
  m=$(same_results "$work/one" "$work/$d") || { echo "$m"; exit 1; }
done
rows "$work/one" > "$work/rows.one" || fail "results --study"
rows "$work/two" > "$work/rows.two" || fail "results --study"
cmp -s "$work/rows.one" "$work/rows.two" || fail "study rows differ between 1 and 2 threads"
[ "$(wc -l < "$work/rows.one")" -gt 40 ] || fail "too few study rows: $(wc -l < "$work/rows.one")"
grep -q '"status": "not_applicable"' "$work/rows.one" || fail "no not_applicable row (ms_max = 0)"
grep -q '"source": "reference"' "$work/rows.one" || fail "no reference-point row"
# The series study: every reference point's row holds its load-step series, 3 channels, every 50th
# sample and the last, equal to `gaintune simulate --every 50`'s CSV of the same point; CSV rows
# leave the series out.
"$g" results "$work/one" --study responses --format json > "$work/responses.json" || fail "results --study responses"
G="$g" W="$work" /usr/bin/python3 -c '
import csv, json, os, subprocess
rows = json.load(open(os.environ["W"] + "/responses.json"))["rows"]
assert len(rows) >= 4 and all(r["source"] == "reference" for r in rows), [r.get("source") for r in rows]
for r in rows:
    s = r["series"]
    assert s["channels"] == ["t", "y", "u"], s["channels"]
    out = os.environ["W"] + "/responses.csv"
    subprocess.run([os.environ["G"], "simulate", "--problem", r["problem_spec"], "--reference", r["reference"], "--every", "50", "--series", "load",
                    "--out", out], check=True, capture_output=True)
    want = [[float(v[c]) for c in ("t", "y", "u")] for v in csv.DictReader(open(out))]
    assert s["rows"] == want, (r["problem_spec"], r["reference"], len(s["rows"]), len(want))
print(len(rows))' > "$work/responses.n" || fail "the series study rows differ from gaintune simulate"
"$g" results "$work/one" --study responses | head -1 | grep -q "series" && fail "a CSV row holds the series"
echo "ok: 1 and 2 threads, pooled or alone: $n study files byte-identical, $(wc -l < "$work/rows.one") identical rows; $(cat "$work/responses.n") series equal to simulate's"

mpirun=$(command -v mpirun || true)
if [ -n "$mpirun" ]; then
  root=()
  [ "$(id -u)" = 0 ] && root=(--allow-run-as-root)
  "$mpirun" "${root[@]}" --oversubscribe -np 3 "$g" run "$suite" --out "$work/mpi3" --quiet > /dev/null 2>&1 ||
    fail "3 MPI ranks"
  n=$(same_cells "$work/one" "$work/mpi3") || { echo "$n"; exit 1; }
  grep -q '"mpi_ranks": 3' "$work/mpi3/manifest.json" || fail "the manifest does not record 3 ranks"
  echo "ok: 3 MPI ranks: $n study files identical to one process"
else
  fail "no mpirun (scripts/setup installs OpenMPI)"
fi

# Killed during the runs, then twice during the studies (after 2 and 12 complete cells).
total=$(find "$work/one/studies" -name COMPLETE | wc -l)
kill_after_runs "$work/killed" 5 "$g" run "$suite" --out "$work/killed" --threads 2 --quiet
inside=0
for k in 2 12; do
  kill_after_units "$work/killed/studies" "$k" "$g" run "$suite" --out "$work/killed" --threads 2 --resume --quiet
  c=$(find "$work/killed/studies" -name COMPLETE 2> /dev/null | wc -l)
  [ "$c" -gt 0 ] && [ "$c" -lt "$total" ] && inside=$((inside + 1))
done
[ "$inside" -gt 0 ] || fail "no kill landed inside the study stage"
"$g" run "$suite" --out "$work/killed" --threads 2 --resume --quiet > /dev/null || fail "final --resume"
n=$(same_cells "$work/one" "$work/killed") || { echo "$n"; exit 1; }
m=$(same_results "$work/one" "$work/killed") || { echo "$m"; exit 1; }
echo "ok: killed during the runs and $inside times inside the studies, resumed: $n study files identical"

# refused CMD...: exit 2 and one line on stderr naming $want.
refused() {
  local err
  err=$("$@" 2>&1 > /dev/null)
  local st=$?
  [ $st = 2 ] || fail "expected exit 2 from '$*', got $st: $err"
  [ "$(printf '%s\n' "$err" | wc -l)" = 1 ] || fail "expected one line from '$*': $err"
  printf '%s\n' "$err" | grep -qF -- "$want" || fail "expected '$want' from '$*': $err"
}
cell=studies/plant/pid-fotd/c1
tune=studies/ms-matched/pid-fotd/c0/CMA-ES/s2
cp -r "$work/one" "$work/edit" && printf ' ' >> "$work/edit/$cell/cell.json"
want="results: study cell '" refused "$g" results "$work/edit" --study plant
want="' is not complete (continue the suite with 'gaintune run SUITE --resume')" refused "$g" results "$work/edit" --study plant
"$g" run "$suite" --out "$work/edit" --resume --quiet > /dev/null || fail "--resume after an edited cell"
n=$(same_cells "$work/one" "$work/edit") || { echo "$n"; exit 1; }
cp -r "$work/one" "$work/nomark" && rm "$work/nomark/$tune/COMPLETE"
want="' is not complete (continue the suite" refused "$g" results "$work/nomark" --study ms-matched
cp -r "$work/one" "$work/copied" && rm -rf "$work/copied/$cell" && cp -r "$work/one/studies/plant/pid-fotd/c0" "$work/copied/$cell"
want="c1': cell.json holds another cell than the one the suite declares there" refused "$g" results "$work/copied" --study plant
want="c1': cell.json holds another cell than the one the suite declares there" refused "$g" run "$suite" --out "$work/copied" --resume --quiet
cp -r "$work/one" "$work/linked" && rm -rf "$work/linked/$cell" && ln -s "$work/one/$cell" "$work/linked/$cell"
want="c1': is a symbolic link" refused "$g" results "$work/linked" --study plant
want="c1': is a symbolic link" refused "$g" run "$suite" --out "$work/linked" --resume --quiet
echo "ok: edited, unmarked, copied and symlinked cells refused with one line; an edited cell is recomputed identically"

# rerun of a tune cell repeats it byte for byte (its study block included); tune and rerun never
# write into a suite's studies/.
"$g" rerun "$work/one/$tune/result.json" --out "$work/rerun" --quiet > /dev/null || fail "rerun of a tune cell"
for f in result.json trace.csv; do cmp -s "$work/one/$tune/$f" "$work/rerun/$f" || fail "rerun of a tune cell: $f differs"; done
want="lies inside the suite output" refused "$g" tune --problem sphere --optimizer random --budget 5 --out "$work/one/studies/x" --quiet
want="lies inside the suite output" refused "$g" rerun "$work/one/$tune/result.json" --out "$work/one/studies/plant/y" --quiet
echo "ok: rerun of a tune cell byte-identical; tune and rerun refuse a suite's studies/ folder"

# A study added to the finished suite: only its cells run.
cp -r "$work/one" "$work/added"
{ cat "$suite"; printf '\n[[studies]]\nlabel = "horizon"\nkind = "simulate"\nproblems = ["pid-fotd"]\noptimizers = ["AMIGO"]\nvary.horizon = [100, 200]\n'; } > "$work/added.toml"
"$g" run "$work/added.toml" --out "$work/added" --resume --quiet > "$work/added.txt" || fail "--resume with an added study"
grep -q "15 runs (15 already complete), 28 study cells (26 already complete)" "$work/added.txt" || fail "added study: $(cat "$work/added.txt")"
n=$(same_cells "$work/one" "$work/added") 2> /dev/null
[ "$("$g" results "$work/added" --study horizon --format json | grep -c '"source": "run"')" = 6 ] || fail "the added study's rows (2 cells x 3 AMIGO runs)"
sed 's/^seeds = 3/seeds = 4/' "$suite" > "$work/more-seeds.toml"
want="the suite changed since the runs" refused "$g" run "$work/more-seeds.toml" --out "$work/added" --resume --quiet
echo "ok: an added study computed alone on --resume (26 cells kept); changed runs still refused"
