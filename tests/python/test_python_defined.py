# Problems and algorithms defined in Python, through the framework's evaluation context,
# budgets and seeds.
import numpy as np
import pytest

import gaintune


class Sphere:
    """A pure-Python problem (pygmo style)."""
    bounds = ([-3.0] * 4, [3.0] * 4)
    name = "sphere4"

    def fitness(self, x):
        return float(np.dot(x, x))


class BatchSphere(Sphere):
    def batch_fitness(self, X):
        return (X * X).sum(axis=1)


class PyRandom:
    """Random search with the run's stream: the same draws as the built-in 'random'."""

    def __init__(self, batch=50):
        self.batch = batch

    def initialize(self, lower, upper, budget, rng):
        self.lower, self.upper, self.rng = lower, upper, rng

    def ask(self):
        return self.rng.uniform_rows(self.lower, self.upper, self.batch)

    def tell(self, X, f, v):
        pass


class PyHillClimber:
    """A (1+1) strategy in Python: every draw from the run's stream."""

    def __init__(self, step=0.5, shrink=0.9):
        self.step, self.shrink = step, shrink

    def initialize(self, lower, upper, budget, rng):
        self.lower, self.upper, self.rng = lower, upper, rng
        self.x = np.array([rng.uniform(a, b) for a, b in zip(lower, upper)])
        self.fx = np.inf
        self.first = True

    def ask(self):
        if self.first:
            return self.x[None, :]
        width = (self.upper - self.lower) * self.step
        y = self.x + width * np.array([self.rng.normal() for _ in self.x])
        return np.clip(y, self.lower, self.upper)[None, :]

    def tell(self, X, f, v):
        if self.first or f[0] < self.fx:
            self.x, self.fx = X[0].copy(), f[0]
        else:
            self.step *= self.shrink
        self.first = False


gaintune.register_algorithm("pyrandom", PyRandom, "random search written in Python", constraints=True)
gaintune.register_algorithm("pyhill", PyHillClimber)


def test_python_problem_with_builtin_optimizers():
    for opt in ("cmaes", "pso", "fofa", "nlopt:LN_BOBYQA", "random"):
        r = gaintune.tune(Sphere(), opt, budget=300, seed=3, quiet=True)
        assert r.evaluations == 300 or r.stop == "converged"
        assert r.problem == "python:sphere4"
        assert r.best_f < 3.0, opt


def test_batch_fitness_gives_the_same_run():
    a = gaintune.tune(Sphere(), "cmaes", budget=400, seed=5, threads=2, quiet=True)
    b = gaintune.tune(BatchSphere(), "cmaes", budget=400, seed=5, quiet=True)
    assert a.best_f == b.best_f and list(a.trace["best_f"]) == list(b.trace["best_f"])


def test_python_random_reproduces_the_builtin_trajectory():
    for problem in ("sphere:dim=3", "pid:plant=fotd"):
        a = gaintune.tune(problem, "pyrandom", budget=500, seed=11, quiet=True)
        b = gaintune.tune(problem, "random", budget=500, seed=11, quiet=True)
        assert a.trace_csv_text == b.trace_csv_text
        assert list(a.best_x) == list(b.best_x)
        assert a.json["optimizer"] == "pyrandom:batch=50"


def test_python_algorithm_is_seeded_and_budgeted():
    runs = [gaintune.tune("rosenbrock:dim=2", gaintune.Optimizer("pyhill", step=0.3), budget=250, seed=s,
                          threads=t, quiet=True) for s, t in ((1, 1), (1, 2), (2, 1))]
    assert runs[0].result_json_text == runs[1].result_json_text
    assert runs[0].best_f != runs[2].best_f
    assert all(r.evaluations == 250 for r in runs)
    assert runs[0].json["options"] == {"shrink": "0.9", "step": "0.3"}


def test_python_algorithm_in_a_suite(tmp_path):
    suite = tmp_path / "py.toml"
    suite.write_text(
        'name = "py"\nbudget = 200\nseeds = 2\n'
        '[[problems]]\nlabel = "sph"\nspec = "sphere:dim=3"\n'
        '[[optimizers]]\nlabel = "pyrandom"\nname = "pyrandom"\n'
        '[[optimizers]]\nlabel = "random"\nname = "random"\n')
    out = gaintune.run_suite(suite, out=tmp_path / "out", threads=2, quiet=True)
    rows = gaintune.results(out)
    assert len(rows) == 4
    a = rows[rows.optimizer == "pyrandom"].sort_values("seed").best_f.tolist()
    b = rows[rows.optimizer == "random"].sort_values("seed").best_f.tolist()
    assert a == b
    tr = gaintune.traces(out)
    assert set(tr.columns) >= {"problem", "optimizer", "seed", "evals", "best_f"}
    assert (tr.groupby(["optimizer", "seed"]).evals.max() <= 200).all()


def test_option_errors_name_the_allowed_keys():
    with pytest.raises(ValueError, match=r"optimizer pyhill: unknown option 'steps' \(allowed: step, shrink\)"):
        gaintune.Optimizer("pyhill", steps=1)
    with pytest.raises(ValueError, match="optimizer pyhill: option 'step'"):
        gaintune.Optimizer("pyhill:step=abc")
    with pytest.raises(ValueError, match="already registered"):
        gaintune.register_algorithm("pyrandom", PyRandom)


class Disc:
    """min x^2 + y^2 subject to x + y >= 1 (pygmo's convention: get_nic, fitness -> [f, c])."""
    bounds = ([-2.0, -2.0], [2.0, 2.0])

    def get_nic(self):
        return 1

    def fitness(self, x):
        return [x[0] ** 2 + x[1] ** 2, 1.0 - x[0] - x[1]]


class BatchDisc(Disc):
    def batch_fitness(self, X):
        return np.column_stack([(X ** 2).sum(axis=1), 1.0 - X.sum(axis=1)])


def test_python_problem_with_constraints():
    p = gaintune.Problem(Disc())
    assert p.constraint_count == 1
    a = gaintune.tune(Disc(), "cmaes", budget=1500, seed=2, quiet=True)
    b = gaintune.tune(BatchDisc(), "cmaes", budget=1500, seed=2, quiet=True)
    assert a.result_json_text.replace("BatchDisc", "Disc") == b.result_json_text.replace("BatchDisc", "Disc")
    assert a.best_violation == 0.0 and a.best_f == pytest.approx(0.5, abs=1e-3)
    with pytest.raises(ValueError, match="does not handle constraints"):
        gaintune.tune(Disc(), "nlopt:LN_BOBYQA", budget=100, quiet=True)

    class Wrong(Disc):
        def fitness(self, x):
            return [1.0]
    with pytest.raises(ValueError, match=r"expected \[f, c_1, ..., c_1\]"):
        gaintune.tune(Wrong(), "cmaes", budget=50, quiet=True)
