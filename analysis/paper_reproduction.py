#!/usr/bin/python3
"""docs/paper-reproduction.md from real runs (issue 10): the paper's study, its claims C1-C6 and
what the paper does not ask. Reads the suites results/suite-paper, -paper-shifted, -paper-robust
and -centre-bias (run and reported by scripts/paper-reproduction) through `gaintune results`:
their runs and their studies' rows (generalisation, the Monte-Carlo test set, the e0, eps and b1
simulations, the time series of the figures; experiments/paper.toml and paper-robust.toml).
It simulates nothing itself: it tests with `gaintune compare` (the report's Wilcoxon /
Mann-Whitney, Holm, A12) and writes the document and its figures atomically.
The stages, one module each: paper_data (runs, simulations, tests), paper_figures,
paper_doc_tuning (sections 1-4), paper_doc_claims (sections 5-8); paper_common holds what they share.
Usage: analysis/paper_reproduction.py [--gaintune BIN] [--out docs/paper-reproduction.md] [--results DIR]
"""
import argparse
import os
import sys
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_common as pc  # noqa: E402
from paper_data import gather_runs, simulate_and_test  # noqa: E402
from paper_doc_claims import write_claim_sections  # noqa: E402
from paper_doc_tuning import write_tuning_sections  # noqa: E402
from paper_figures import draw_figures  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gaintune", default=pc.G)
    ap.add_argument("--out", default="docs/paper-reproduction.md")
    ap.add_argument("--results", default="results", help="the directory holding the suites")
    a = ap.parse_args()
    pc.G = a.gaintune
    for k in pc.SUITES:
        pc.SUITES[k] = os.path.join(a.results, pc.SUITES[k])
    ctx = types.SimpleNamespace(a=a)  # each stage reads what the earlier ones computed
    for stage in (gather_runs, simulate_and_test, draw_figures, write_tuning_sections, write_claim_sections):
        stage(ctx)


if __name__ == "__main__":
    main()
