# The report's statistics on user samples, against values scipy 1.10.1 gives (as the C++ tests).
import numpy as np
import pytest

import gaintune


def test_mann_whitney_exact():
    u, p, exact = gaintune.mann_whitney_u([1, 2, 3], [4, 5, 6])
    assert (u, exact) == (0.0, True)
    assert p == pytest.approx(0.1, rel=1e-12)


def test_wilcoxon_exact():
    stat, p, exact = gaintune.wilcoxon([1.0, 2.0, 3.0, 4.0, 5.0])
    assert (stat, exact) == (0.0, True)
    assert p == pytest.approx(0.0625, rel=1e-12)


def test_a12_holm_and_compare():
    assert gaintune.a12([1, 2], [3, 4]) == 0.0
    assert gaintune.a12_magnitude(0.5) == "negligible"
    assert list(gaintune.holm([0.01, 0.04, 0.03])) == pytest.approx([0.03, 0.06, 0.06])
    x = np.arange(10.0)
    c = gaintune.compare(x, x + 0.5, paired=True)
    assert c["test"] == "wilcoxon" and c["p"] < 0.01 and c["p_a_better"] > 0.5
    assert (c["n_a"], c["median_a"], c["median_b"]) == (10, 4.5, 5.0)
    c = gaintune.compare(x, x + 20)
    assert c["test"] == "mann-whitney" and c["magnitude"] == "large" and c["p_a_better"] == 1.0
    # The report's keys and values: the C++ comparison itself, two failed runs (+inf) tie.
    assert set(c) == {"test", "statistic", "p", "exact", "p_a_better", "magnitude", "n_a", "n_b", "median_a", "median_b"}
    c = gaintune.compare([1.0, np.inf, np.inf], [2.0, np.inf, np.inf], paired=True)
    assert c["p"] == 1.0 or c["p"] > 0.2
    with pytest.raises(ValueError, match="same length"):
        gaintune.compare([1, 2], [1, 2, 3], paired=True)
    with pytest.raises(ValueError, match="entry 1 is nan"):
        gaintune.compare([1, np.nan], [1, 2])
    with pytest.raises(ValueError, match="alternative"):
        gaintune.mann_whitney_u([1], [2], alternative="both")
    f = gaintune.friedman([[1, 2, 3], [1, 3, 2], [1, 2, 3], [1, 2, 3]])
    assert f["mean_ranks"][0] == 1.0
