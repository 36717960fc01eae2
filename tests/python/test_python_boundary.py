# A Python problem's failures do not depend on how it is evaluated: an exception raised once by
# its fitness propagates from run_suite whatever the pool (a pooled round that fails is never
# retried into success), and batch_metrics without batch_fitness is refused, not ignored.
import numpy as np
import pytest

import gaintune


class RaisesOnce:
    calls = 0

    def get_bounds(self):
        return ([-1.0, -1.0], [1.0, 1.0])

    def fitness(self, x):
        RaisesOnce.calls += 1
        if RaisesOnce.calls == 37:
            raise RuntimeError("boom once")
        return [float(np.sum(np.asarray(x) ** 2))]


gaintune.register_problem("raises_once", lambda: RaisesOnce())


@pytest.mark.parametrize("pool", [1, 2, 4])
def test_an_exception_raised_once_propagates_whatever_the_pool(tmp_path, pool):
    RaisesOnce.calls = 0
    suite = tmp_path / "s.toml"
    suite.write_text('name = "s"\noutput = "out"\nbudget = 100\nseeds = 3\n[[problems]]\nspec = "python:raises_once"\n'
                     '[[optimizers]]\nname = "cmaes"\n[[optimizers]]\nname = "random"\n')
    with pytest.raises(RuntimeError, match="boom once"):
        gaintune.run_suite(suite, out=tmp_path / "out", pool=pool, threads=2, quiet=True, resume=False)


class MetricsInBatchOnly:
    def get_bounds(self):
        return ([-1.0], [1.0])

    def fitness(self, x):
        return [float(x[0] ** 2)]

    def metrics(self, x):
        return {"a": float(x[0])}

    def batch_metrics(self, X):
        return {"a": X[:, 0]}


def test_batch_metrics_without_batch_fitness_is_refused():
    with pytest.raises(ValueError, match="batch_metrics is defined without batch_fitness"):
        gaintune.tune(MetricsInBatchOnly(), "random", budget=10, quiet=True)
