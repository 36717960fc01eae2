#!/usr/bin/env bash
# mpi_suite.sh GAINTUNE SUITE WORKDIR: `mpirun -np K gaintune run SUITE` (K = 2, 3 local ranks)
# gives result files byte-identical to a single process whoever computed them, spreads the
# runs over the ranks, and --resume works across ranks. A missing mpirun fails the test.
set -u
g=$1 suite=$2 work=$3
. "$(dirname "$0")/suite_lib.sh"
command -v mpirun > /dev/null || fail "mpirun not found (scripts/setup installs openmpi-bin)"
mpi() { mpirun --allow-run-as-root --oversubscribe "$@"; }
rm -rf "$work" && mkdir -p "$work" || exit 1
"$g" run "$suite" --out "$work/single" --threads 1 --quiet > /dev/null || fail "single process"
for k in 2 3; do
  mpi -np $k "$g" run "$suite" --out "$work/np$k" --quiet > "$work/np$k.txt" 2>&1 || fail "mpirun -np $k: $(tail -3 "$work/np$k.txt")"
  n=$(same_results "$work/single" "$work/np$k") || { echo "$n"; exit 1; }
  ranks=$(grep -h '"mpi_rank"' $(find "$work/np$k/runs" -name manifest.json) | sort -u | wc -l)
  [ "$ranks" -ge 2 ] || fail "-np $k: all runs were computed by one rank"
  grep -q "\"mpi_ranks\": $k" "$work/np$k/manifest.json" || fail "-np $k: the suite manifest does not record $k ranks"
  echo "ok: mpirun -np $k: $n result files identical to one process; runs computed by $ranks ranks"
done
# Resume across ranks: a single process killed part-way, continued by 3 ranks.
kill_after_runs "$work/resumed" 4 "$g" run "$suite" --out "$work/resumed" --threads 1 --quiet
mpi -np 3 "$g" run "$suite" --out "$work/resumed" --resume --quiet > "$work/resumed.txt" 2>&1 || fail "mpirun --resume: $(tail -3 "$work/resumed.txt")"
n=$(same_results "$work/single" "$work/resumed") || { echo "$n"; exit 1; }
echo "ok: killed single process continued by 3 ranks with --resume: $n files identical"
