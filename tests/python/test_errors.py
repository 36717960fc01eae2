# Bad input through Python: one-line ValueErrors with the CLI's text, nothing written; Python
# exceptions in callbacks surface with their traceback; Ctrl-C stops a run; the GIL is released.
import os
import signal
import threading
import time
import traceback

import numpy as np
import pytest

import gaintune

PVTOL = "pvtol:controller=hob,trajectory=spiral_eight,gains=paper"


def one_line(e):
    text = str(e.value)
    assert "\n" not in text, text
    return text


def test_unknown_names_and_bad_options(cli, tmp_path):
    with pytest.raises(ValueError) as e:
        gaintune.Problem("pvtol:controller=pid")
    cli_err = cli("tune", "--problem", "pvtol:controller=pid", "--optimizer", "fofa", "--out", str(tmp_path / "x"),
                  check=False).stderr.strip()
    assert cli_err == "gaintune: error: " + one_line(e)
    with pytest.raises(ValueError) as e:
        gaintune.Optimizer("fofa", population=0)
    assert "population" in one_line(e)
    with pytest.raises(ValueError, match="allowed: "):
        gaintune.Optimizer("nope")
    with pytest.raises(ValueError, match="unknown metric|not a metric|allowed"):
        gaintune.Problem("pvtol:require=rms_err<0.1")


def test_nothing_is_written_on_bad_input(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ValueError, match="budget"):
        gaintune.tune("sphere", gaintune.Optimizer("cmaes"), budget=0, out=out, quiet=True)
    with pytest.raises(ValueError) as e:  # a single-objective algorithm on a front problem
        gaintune.tune("zdt1", "cmaes", budget=100, out=out, quiet=True)
    one_line(e)
    with pytest.raises(ValueError):
        gaintune.tune("sphere:dim=0", "cmaes", budget=100, out=out, quiet=True)
    assert not out.exists()


def test_arrays_of_the_wrong_shape_dtype_or_values():
    p = gaintune.Problem("sphere:dim=3")
    for bad in ([1, 2], [[1, 2, 3]], [1, np.nan, 3], [1, np.inf, 3]):
        with pytest.raises(ValueError) as e:
            p.evaluate(bad)
        one_line(e)
    for bad in (np.ones((4, 2)), np.ones(3), np.full((2, 3), np.nan)):
        with pytest.raises(ValueError) as e:
            p.evaluate_batch(bad)
        one_line(e)
    with pytest.raises((ValueError, TypeError)):
        p.evaluate(["a", "b", "c"])
    with pytest.raises(ValueError, match="threads"):
        p.evaluate_batch(np.ones((2, 3)), threads=-1)


class Broken:
    bounds = ([0.0, 0.0], [1.0, 1.0])

    def __init__(self, after):
        self.after, self.calls = after, 0

    def fitness(self, x):
        self.calls += 1
        if self.calls > self.after:
            raise ZeroDivisionError("the user's bug")
        return float(x.sum())


class NanProblem(Broken):
    def fitness(self, x):
        return float("nan")


def test_a_callback_exception_surfaces_with_its_traceback(tmp_path):
    out = tmp_path / "run"
    for threads in (1, 2):
        with pytest.raises(ZeroDivisionError, match="the user's bug") as e:
            gaintune.tune(Broken(after=120), "cmaes", budget=500, threads=threads, out=out, quiet=True)
        assert "fitness" in "".join(traceback.format_tb(e.tb))
        assert not out.exists()  # a failed run leaves nothing behind (no folder, no .lock)
    with pytest.raises(ValueError, match="nan"):
        gaintune.tune(NanProblem(0), "random", budget=10, quiet=True)


class BadProblems:
    def test_missing_bounds(self):
        class P:
            def fitness(self, x):
                return 0.0
        with pytest.raises(ValueError, match="bounds"):
            gaintune.Problem(P())


def test_bad_python_problems():
    BadProblems().test_missing_bounds()

    class Inverted:
        bounds = ([1.0], [0.0])

        def fitness(self, x):
            return 0.0
    with pytest.raises(ValueError, match="bounds"):
        gaintune.Problem(Inverted())

    class WrongBatch(Inverted):
        bounds = ([0.0], [1.0])

        def batch_fitness(self, X):
            return np.zeros(len(X) + 1)
    with pytest.raises(ValueError, match="batch_fitness returned shape"):
        gaintune.tune(WrongBatch(), "random", budget=10, quiet=True)


def test_ctrl_c_stops_a_long_run(tmp_path):
    out = tmp_path / "run"
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        gaintune.tune(PVTOL, "pso", budget=10 ** 6, threads=2, out=out, quiet=True)
    assert time.monotonic() - start < 20
    assert not (out / "COMPLETE").exists()
    # The next call runs normally (the interrupt was cleared).
    assert gaintune.tune("sphere", "random", budget=10, quiet=True).evaluations == 10


def test_evaluate_batch_releases_the_gil():
    p = gaintune.Problem(PVTOL)
    X = np.tile(p.reference_points["table1"], (16, 1))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)
    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.01)
    before = len(ticks)
    p.evaluate_batch(X)  # ~16 closed-loop simulations with the GIL released
    during = len(ticks) - before
    done.set()
    t.join()
    assert during >= 5, during


def test_ctrl_c_stops_a_suite_and_it_resumes(tmp_path):
    suite = tmp_path / "long.toml"
    suite.write_text('name = "long"\nbudget = 30000000\nseeds = 2\n'
                     '[[problems]]\nlabel = "sph"\nspec = "sphere:dim=20"\n'
                     '[[optimizers]]\nlabel = "random"\nname = "random"\n')
    out = tmp_path / "out"
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        gaintune.run_suite(suite, out=out, threads=2, quiet=True)
    assert time.monotonic() - start < 10
    assert len(gaintune.results(out)) == 0  # no run finished, none is half-written
    short = tmp_path / "short.toml"  # the same runs would resume; a smaller suite shows the runner is usable again
    short.write_text(suite.read_text().replace("30000000", "1000"))
    assert len(gaintune.results(gaintune.run_suite(short, out=tmp_path / "out2", quiet=True))) == 2
