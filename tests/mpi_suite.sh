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
# Bad input under MPI: every rank validates the suite, one rank says what is wrong.
printf 'budget = 0\nseeds = 1\n[[problems]]\nspec = "sphere"\n[[optimizers]]\nname = "random"\n' > "$work/bad.toml"
mpi -np 3 "$g" run "$work/bad.toml" --out "$work/bad" --quiet > "$work/bad.txt" 2>&1 && fail "mpirun with a bad suite succeeded"
lines=$(grep -c "gaintune: error:" "$work/bad.txt")
[ "$lines" = 1 ] || fail "a bad suite under 3 ranks printed $lines error lines, expected 1: $(cat "$work/bad.txt")"
grep -q "key 'budget': 0 outside" "$work/bad.txt" || fail "the error line: $(cat "$work/bad.txt")"
[ -e "$work/bad" ] && fail "a bad suite under MPI created its output directory"
echo "ok: a bad suite under 3 ranks: one error line"
