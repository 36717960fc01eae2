#!/usr/bin/env bash
# mpi_suite.sh GAINTUNE SUITE WORKDIR: `mpirun -np K gaintune run SUITE` (K = 2, 3 local ranks)
# gives result files byte-identical to a single process whoever computed them, spreads the
# runs over the ranks, and --resume works across ranks. A missing mpirun fails the test.
set -u
g=$1 suite=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
command -v mpirun > /dev/null || fail "mpirun not found (scripts/setup installs openmpi-bin)"
mpi() { mpirun --allow-run-as-root --oversubscribe "$@"; }
rm -rf "$work" && mkdir -p "$work" || exit 1
same() {
  local n=0
  while IFS= read -r f; do cmp -s "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"; n=$((n + 1)); done \
    < <(cd "$1" && find runs -name result.json -o -name trace.csv | sort)
  [ "$(cd "$2" && find runs -name COMPLETE | wc -l)" = "$(cd "$1" && find runs -name COMPLETE | wc -l)" ] || fail "run counts differ"
  echo "$n"
}
"$g" run "$suite" --out "$work/single" --threads 1 --quiet > /dev/null || fail "single process"
for k in 2 3; do
  mpi -np $k "$g" run "$suite" --out "$work/np$k" --quiet > "$work/np$k.txt" 2>&1 || fail "mpirun -np $k: $(tail -3 "$work/np$k.txt")"
  n=$(same "$work/single" "$work/np$k") || { echo "$n"; exit 1; }
  ranks=$(grep -h '"mpi_rank"' $(find "$work/np$k/runs" -name manifest.json) | sort -u | wc -l)
  [ "$ranks" -ge 2 ] || fail "-np $k: all runs were computed by one rank"
  grep -q "\"mpi_ranks\": $k" "$work/np$k/manifest.json" || fail "-np $k: the suite manifest does not record $k ranks"
  echo "ok: mpirun -np $k: $n result files identical to one process; runs computed by $ranks ranks"
done
# Resume across ranks: a single process killed part-way, continued by 3 ranks.
"$g" run "$suite" --out "$work/resumed" --threads 1 --quiet > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 500); do
  [ "$(find "$work/resumed/runs" -name COMPLETE 2> /dev/null | wc -l)" -ge 4 ] && break
  sleep 0.01
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
mpi -np 3 "$g" run "$suite" --out "$work/resumed" --resume --quiet > "$work/resumed.txt" 2>&1 || fail "mpirun --resume: $(tail -3 "$work/resumed.txt")"
n=$(same "$work/single" "$work/resumed") || { echo "$n"; exit 1; }
echo "ok: killed single process continued by 3 ranks with --resume: $n files identical"
