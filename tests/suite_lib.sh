# Shared by the suite tests (sourced): comparing result sets and killing a runner part-way.

fail() { echo "FAIL: $*"; exit 1; }

# same_results DIR_A DIR_B: every result.json and trace.csv under DIR_A/runs equals DIR_B's, and
# both hold as many complete runs; prints the number of files compared.
same_results() {
  local n=0
  while IFS= read -r f; do
    cmp -s "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
    n=$((n + 1))
  done < <(cd "$1" && find runs -name result.json -o -name trace.csv | sort)
  [ "$n" -gt 0 ] || fail "no result files in $1"
  [ "$(cd "$1" && find runs -name COMPLETE | wc -l)" = "$(cd "$2" && find runs -name COMPLETE | wc -l)" ] ||
    fail "different numbers of complete runs in $1 and $2"
  echo "$n"
}

# kill_after_runs OUT K COMMAND...: starts COMMAND in the background and SIGKILLs it once OUT
# holds K complete runs (or after 5 s).
kill_after_runs() {
  local out=$1
  shift
  kill_after_units "$out/runs" "$@"
}

# kill_after_units DIR K COMMAND...: the same for K complete units (COMPLETE files) under DIR.
kill_after_units() {
  local dir=$1 k=$2
  shift 2
  "$@" > /dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 1 500); do
    [ "$(find "$dir" -name COMPLETE 2> /dev/null | wc -l)" -ge "$k" ] && break
    sleep 0.01
  done
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null
  return 0
}
