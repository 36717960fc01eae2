#!/usr/bin/env bash
# docs/paper-reproduction.md's pipeline end to end on miniature versions of its four suites
# (the real suite files with tiny budgets and 3 seeds): run, report, analysis/paper_reproduction.py;
# the document has every section, the claims table with a verdict per claim, the figures and each
# suite's manifest hash; the renderer simulates nothing (every number from the suites' runs and
# studies, the Monte-Carlo test set cut to 8 scenarios), and regenerating gives the same bytes.
#   tests/paper_reproduction.sh GAINTUNE DE_PLUGIN SOURCE_DIR OUT_DIR
set -euo pipefail
g=$1 de=$2 src=$3 out=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out"
mkdir -p "$out"
for s in paper paper-shifted paper-robust centre-bias; do
  sed -e 's/^budget = 2500/budget = 50/' -e 's/^budgets = .*/budgets = [60, 120]/' -e 's/^seeds = .*/seeds = 3/' \
      -e "s|^plugin = .*|plugin = \"$de\"|" -e 's/^vary.scenarios = \[200\]/vary.scenarios = [8]/' \
      "$src/experiments/$s.toml" > "$out/$s.toml"
  "$g" run "$out/$s.toml" --out "$out/suite-$s" --quiet > /dev/null
  "$g" report "$out/suite-$s" --quiet > /dev/null
done
cd "$src"
doc=$out/doc/paper-reproduction.md
gen() { /usr/bin/python3 analysis/paper_reproduction.py --gaintune "$g" --results "$out" --out "$doc" 2> "$out/gen.err" ||
  fail "the renderer: $(tail -3 "$out/gen.err")"; }
gen
[ -s "$doc" ] || fail "no document"
for h in "## 1. Tuning" "## 2. Tuned HOB-DSMC" "## 3. Every tuned controller" "## 4. Robustness" "### Robust tuning" \
         "## 5. Shifted bounds" "## 6. The paper's claims" "## 7. FOFA's centre bias" "## 8. What reproduces"; do
  grep -qF "$h" "$doc" || fail "section '$h' missing"
done
for c in O1 O2 C1 C2 C3 C4 C5 C6 O3; do
  row=$(grep "^| $c " "$doc") || fail "claim $c missing from the table"
  verdict=$(echo "$row" | sed -E 's/.*\| ([^|]*[^ |]) *\|$/\1/')
  [ -n "$verdict" ] || fail "claim $c has no verdict"
  grep -qE "^- \*\*$c " "$doc" || fail "claim $c missing from the summary"
done
for f in trajectories_error montecarlo_box robust_tuning eps_bound hob-all_convergence hob-paper_convergence; do
  [ -s "$out/doc/paper-reproduction/$f.png" ] || fail "figure $f.png missing"
  grep -qF "paper-reproduction/$f.png" "$doc" || fail "figure $f.png not in the document"
done
for s in paper paper-shifted paper-robust centre-bias; do
  h=$(sha256sum "$out/suite-$s/manifest.json" | cut -c1-16)
  grep -qF "$h" "$doc" || fail "manifest hash of $s ($h) not quoted"
done
grep -qF "## 4. Robustness: 8 sampled scenarios" "$doc" || fail "the Monte-Carlo set's size is not the suites' (8)"
cp "$doc" "$out/first.md"
gen
cmp -s "$doc" "$out/first.md" || fail "the document changed when regenerated"
echo "paper-reproduction: $(wc -l < "$doc") lines, 9 claims, figures and hashes present; regenerated identically"
