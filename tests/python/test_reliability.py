# Reliability of the Python package (issue 28): no crash, no hang, one-line ValueErrors with the
# CLI's text, nothing left behind after an error, no non-finite number written.
import json
import os

import numpy as np
import pytest

import gaintune


def one_line(e):
    text = str(e.value)
    assert "\n" not in text, text
    return text


def cli_line(cli, *args):
    return cli(*args, check=False).stderr.strip().removeprefix("gaintune: error: ")


def test_thread_counts_are_bounded_as_on_the_cli(tmp_path, cli):
    p = gaintune.Problem("sphere:dim=2")
    with pytest.raises(ValueError) as e:
        p.evaluate_batch(np.zeros((3, 2)), threads=10**5)
    assert one_line(e) == "evaluate_batch: threads: 100000 outside [0, 1024]"
    out = tmp_path / "run"
    with pytest.raises(ValueError) as e:
        gaintune.tune(p, "random", budget=10, threads=10**6, out=out, quiet=True)
    assert one_line(e) == "threads: 1000000 outside [0, 1024]"
    assert cli_line(cli, "tune", "--problem", "sphere", "--threads", "1000000", "--out", str(out)).endswith(
        "1000000 outside [0, 1024]")
    suite = tmp_path / "s.toml"
    suite.write_text('name = "s"\nbudget = 20\nseeds = 1\n[[problems]]\nspec = "sphere"\n[[optimizers]]\nname = "random"\n')
    with pytest.raises(ValueError, match=r"run_suite: threads: 1000000 outside \[0, 1024\]"):
        gaintune.run_suite(suite, out=tmp_path / "suite", threads=10**6)
    with pytest.raises(ValueError, match=r"run_suite: pool: 0 outside \[1, 256\]"):
        gaintune.run_suite(suite, out=tmp_path / "suite", pool=0)
    assert not out.exists() and not (tmp_path / "suite").exists()


@pytest.mark.parametrize("kwargs, text", [
    ({"budget": -1}, "budget: '-1' is not an integer in [1, 1000000000000]"),
    ({"budget": 10**13}, "budget: 10000000000000 outside [1, 1000000000000]"),
    ({"budget": 2.5}, "budget: 2.5 is not an integer in [1, 1000000000000]"),
    ({"budget": "ten"}, "budget: 'ten' is not an integer in [1, 1000000000000]"),
    ({"seed": -3}, "seed: '-3' is not an integer in [0, 18446744073709551615]"),
    ({"seed": 2**64}, "seed: '18446744073709551616' outside [0, 18446744073709551615]"),
    ({"run": -1}, "run: '-1' is not an integer in [0, 18446744073709551615]"),
])
def test_integer_arguments_are_value_errors_with_the_cli_text(kwargs, text, tmp_path):
    args = {"budget": 10, **kwargs}
    with pytest.raises(ValueError) as e:
        gaintune.tune("sphere", "random", out=tmp_path / "r", quiet=True, **args)
    assert one_line(e) == text
    assert not (tmp_path / "r").exists()


def test_batches_reports_and_ask_tell_refuse_bad_arguments():
    p = gaintune.Problem("sphere:dim=2")
    for bad in ([[1, 2], [3]], None, "1,2", [["a", "b"]]):
        with pytest.raises(ValueError) as e:
            p.evaluate_batch(bad)
        assert one_line(e).startswith("evaluate_batch: X: expected ")
    pid = gaintune.Problem("pid")
    x = pid.report(np.full(pid.dimension, 0.5), every=1)
    assert "metrics" in x
    with pytest.raises(ValueError) as e:
        pid.report(np.full(pid.dimension, 0.5), every=-1)
    assert one_line(e) == "report: every: '-1' is not an integer in [1, 1000000000]"
    with pytest.raises(ValueError) as e:  # an unknown keyword is an unknown option of the optimizer
        gaintune.AskTell(p, "cmaes", 100, bogus=1)
    assert one_line(e).startswith("optimizer cmaes: unknown option 'bogus' (allowed: ")
    at = gaintune.AskTell(p, "cmaes", 100, seed=3, **{"lambda": 6})
    X = at.ask()
    assert X.shape == (6, 2)
    with pytest.raises(ValueError, match="tell: f: expected numbers"):
        at.tell(X, [[1, 2], [3]])
    with pytest.raises(ValueError, match="AskTell: budget: '-5' is not an integer"):
        gaintune.AskTell(p, "cmaes", -5)


class Algo:
    """An ask/tell algorithm whose ask() is given: the cases below break it in one way each."""
    answer = None

    def __init__(self):
        pass

    def ask(self):
        return type(self).answer

    def tell(self, X, f, v):
        pass


def register(name, answer, converged=None):
    cls = type(name, (Algo,), {"answer": answer})
    if converged is not None:
        cls.converged = lambda self: converged
    gaintune.register_algorithm(name, cls)


register("ask_none", None)
register("ask_empty", np.zeros((0, 2)))
register("ask_outside", np.full((2, 2), 1e9))
register("ask_converged_str", np.zeros((2, 2)), converged="yes")
register("ask_converged_np", np.zeros((2, 2)), converged=np.bool_(True))


@pytest.mark.parametrize("name, text", [
    ("ask_none", "algorithm ask_none: ask() returned None"),
    ("ask_empty", "algorithm ask_empty: ask() returned no points"),
    ("ask_outside", "algorithm ask_outside: ask(): row 0, column 0 is 1e+09, outside the box [-5, 5]"),
    ("ask_converged_str", "algorithm ask_converged_str: converged() returned 'yes' (expected True or False)"),
])
def test_python_algorithms_that_misbehave_are_named(name, text, tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ValueError) as e:
        gaintune.tune("sphere:dim=2", name, budget=20, out=out, quiet=True)
    assert one_line(e).startswith(text)
    assert not out.exists()  # no folder, no .lock


def test_a_numpy_bool_from_converged_is_fine():
    r = gaintune.tune("sphere:dim=2", "ask_converged_np", budget=20, quiet=True)
    assert r.evaluations == 2 and r.stop == "converged"  # the first batch is always asked


class Fitness:
    bounds = ([0.0, 0.0], [1.0, 1.0])

    def __init__(self, value, **attrs):
        self.value = value
        for k, v in attrs.items():
            setattr(self, k, v)

    def fitness(self, x):
        return self.value


@pytest.mark.parametrize("value, text", [
    (None, "python:Fitness: fitness returned None (expected a float)"),
    ("a", "python:Fitness: fitness returned 'a' (expected a float)"),
    (float("inf"), "python:Fitness: fitness returned inf (point 0); return a finite penalty instead"),
    (float("-inf"), "python:Fitness: fitness returned -inf (point 0); return a finite penalty instead"),
    ([1.0, 2.0], "python:Fitness: fitness returned 2 values (expected one number)"),
])
def test_fitness_of_the_wrong_type_or_not_finite(value, text, tmp_path):
    with pytest.raises(ValueError) as e:
        gaintune.tune(gaintune.Problem(Fitness(value)), "random", budget=5, out=tmp_path / "r", quiet=True)
    assert one_line(e) == text
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("nic, text", [
    (None, "python:Fitness: nic: None is not an integer in [0, 100000]"),
    ("x", "python:Fitness: nic: 'x' is not an integer in [0, 100000]"),
    (10**12, "python:Fitness: nic: 1000000000000 outside [0, 100000]"),
    (-1, "python:Fitness: nic: '-1' is not an integer in [0, 100000]"),
])
def test_nic_of_the_wrong_type_or_size(nic, text):
    with pytest.raises(ValueError) as e:
        gaintune.Problem(Fitness(1.0, nic=nic))
    assert one_line(e) == text


@pytest.mark.parametrize("out", ["/tmp/gaintune\0nul", "", "x" * 5000])
def test_impossible_output_paths_are_refused_before_anything_is_made(out):
    with pytest.raises(ValueError) as e:
        gaintune.tune("sphere", "random", budget=5, out=out, quiet=True)
    one_line(e)
    assert not os.path.exists("/tmp/gaintune")


def test_a_spec_with_an_exponent_parses_back(tmp_path):
    spec = "pvtol:horizon=2,gains=paper,objectives=rms_error+effort,reference=100000+1e+05,require=rms_error<100000"
    r = gaintune.tune(spec, gaintune.Optimizer("nsga2", population=8), budget=24, out=tmp_path / "r", quiet=True)
    assert "reference=1e+05+1e+05" in r.problem
    assert gaintune.Problem(r.problem).spec == r.problem
    # The written files hold no non-finite number: JSON has none, and the trace parses finite.
    text = (tmp_path / "r" / "result.json").read_text()
    assert "null" not in text.replace('"target": null', "").replace('"max_seconds": null', "").replace(
        '"igd_plus": null', "").replace('"epsilon": null', "")
    for line in (tmp_path / "r" / "trace.csv").read_text().splitlines()[1:]:
        assert all(np.isfinite(float(v)) for v in line.split(","))


def test_more_of_the_same_kind_found_by_probing():
    # Every native entry point with an integer argument checks it as the CLI would.
    for call, text in [
        (lambda: gaintune.Rng(-1), "Rng: seed: '-1' is not an integer"),
        (lambda: gaintune.Rng(1).below(0), "below: n: 0 outside [1, "),
        (lambda: gaintune.derive_seed(-1, 0, 0), "derive_seed: master: '-1' is not an integer"),
        (lambda: gaintune.Rng(1).uniform_rows([0], [1], 10**12), "uniform_rows: n: 1000000000000 outside [0, 100000000]"),
        (lambda: gaintune.bootstrap_median_interval([1, 2, 3], resamples=-1), "resamples: '-1' is not an integer"),
    ]:
        with pytest.raises(ValueError) as e:
            call()
        assert one_line(e).startswith(text)
    # A Python problem's bounds, names and name; an algorithm's options: never a raw cast error,
    # never spec syntax in the run's files.
    def problem(**attrs):
        return type("P", (object,), {"fitness": lambda self, x: 1.0, **attrs})()
    for p, text in [
        (problem(bounds=("ab", "cd")), "python problem: bounds: lower: expected numbers"),
        (problem(bounds=5), "python problem: bounds: 5 is not a pair (lower, upper)"),
        (problem(bounds=([0], [1]), variable_names=5), "python:P: variable_names: 5 is not a list of strings"),
        (problem(bounds=([0], [1]), name="a,b=c"), "python problem: name 'a,b=c' may not be empty or hold ','"),
    ]:
        with pytest.raises(ValueError) as e:
            gaintune.Problem(p)
        assert one_line(e).startswith(text)

    class WithComma:
        def __init__(self, mode="a,b"):
            self.mode = mode

        def ask(self):
            return np.zeros((1, 2))

        def tell(self, X, f, v):
            pass
    with pytest.raises(ValueError) as e:
        gaintune.register_algorithm("with_comma", WithComma)
    assert one_line(e).startswith("register_algorithm: option 'mode': default 'a,b' may not hold ',', ':' or '='")
    gaintune.register_algorithm("with_comma_ok", WithComma, options={"mode": "a"})
    with pytest.raises(ValueError, match="may not hold ',' or '='"):
        gaintune.tune("sphere:dim=2", gaintune.Optimizer("with_comma_ok", mode="x=1"), budget=2, quiet=True)
