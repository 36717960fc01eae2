# Problems defined in Python as first-class problems (issue 30 item 4; docs/python.md):
# metrics(x) under require= and objectives=, vector objectives, register_problem's python:NAME
# specs with parameters in tune, AskTell and suites, the CLI's refusal, and the error rules.
import json
import math
import pathlib

import numpy as np
import pytest

import gaintune


class PiLoop:
    """A PI loop around the plant k / (s + 1)^2, exact zero-order hold at dt, a unit set-point
    step at t = 0: the point (kp, ki). Point by point; PiLoopBatch adds the batch forms, which
    run the same arithmetic."""

    def __init__(self, plant_gain=1.0, horizon=8.0, dt=0.02):
        self.k, self.n, self.dt = plant_gain, int(round(horizon / dt)), dt
        self.bounds = ([0.05, 0.05], [6.0, 4.0])
        self.variable_names = ["kp", "ki"]
        self.reference_points = {"slow": [0.5, 0.3], "brisk": [2.0, 1.0]}
        # x1' = -x1 + k u, x2' = x1 - x2 (y = x2): the exact ZOH step of this chain.
        e = math.exp(-dt)
        self.a11, self.a21, self.a22 = e, dt * e, e
        self.b1, self.b2 = plant_gain * (1.0 - e), plant_gain * (1.0 - e - dt * e)

    def _simulate(self, kp, ki):
        # Works on scalars and on arrays of points alike (elementwise, the same order of operations).
        x1 = kp * 0.0
        x2 = kp * 0.0
        integral = kp * 0.0
        iae = kp * 0.0
        peak_y = kp * 0.0
        peak_u = kp * 0.0
        settle = kp * 0.0
        for i in range(self.n):
            err = 1.0 - x2
            u = kp * err + ki * integral
            peak_u = np.maximum(peak_u, np.abs(u))
            integral = integral + self.dt * err
            iae = iae + self.dt * np.abs(err)
            x1, x2 = self.a11 * x1 + self.b1 * u, self.a21 * x1 + self.a22 * x2 + self.b2 * u
            peak_y = np.maximum(peak_y, x2)
            settle = np.where(np.abs(1.0 - x2) > 0.02, (i + 1) * self.dt, settle)
        overshoot = 100.0 * np.maximum(peak_y - 1.0, 0.0)
        return {"iae": iae, "overshoot": overshoot, "settling_time": settle, "peak_u": peak_u}

    def fitness(self, x):
        return float(self._simulate(x[0], x[1])["iae"])

    def metrics(self, x):
        return {k: float(v) for k, v in self._simulate(x[0], x[1]).items()}


class PiLoopBatch(PiLoop):
    def batch_fitness(self, X):
        return self._simulate(X[:, 0], X[:, 1])["iae"]

    def batch_metrics(self, X):
        return self._simulate(X[:, 0], X[:, 1])


def piloop(plant_gain=1.0, horizon=8.0, dt=0.02, batch=True):
    return (PiLoopBatch if batch else PiLoop)(plant_gain, horizon, dt)


gaintune.register_problem("piloop", piloop, "a PI loop on k/(s+1)^2, simulated in numpy")


class Twin:
    """Two objectives (pygmo's get_nobj) and a constraint: f = (x^2, (x-2)^2) on [-1, 3]^2 with
    c = x0 + x1 - 3 <= 0."""
    bounds = ([-1.0, -1.0], [3.0, 3.0])
    reference_objectives = [20.0, 20.0]

    def get_nobj(self):
        return 2

    def get_nic(self):
        return 1

    def fitness(self, x):
        return [float(x @ x), float((x - 2.0) @ (x - 2.0)), float(x[0] + x[1] - 3.0)]


gaintune.register_problem("twin", Twin)


def test_registered_problem_has_parameters_metrics_and_reference_points():
    p = gaintune.Problem("python:piloop:plant_gain=2")
    assert p.spec == "python:piloop:plant_gain=2,horizon=8,dt=0.02,batch=true"
    assert p.name == "python:piloop"
    assert p.metric_names == ["cost", "iae", "overshoot", "settling_time", "peak_u"]
    assert p.variable_names == ["kp", "ki"]
    assert set(p.reference_points) == {"slow", "brisk"}
    x = np.array([1.5, 0.8])
    r = p.report(x)
    direct = PiLoop(plant_gain=2.0).metrics(x)
    assert r["metrics"]["cost"] == direct["iae"]
    for k, v in direct.items():
        assert r["metrics"][k] == v
    assert gaintune.canonical_problem("python:piloop:dt=0.020") == "python:piloop:plant_gain=1,horizon=8,dt=0.02,batch=true"
    assert dict(gaintune.problems())["python:piloop"].startswith("a PI loop")


def test_require_on_python_metrics_is_met_and_objectives_give_a_front():
    spec = "python:piloop:require=overshoot<2+settling_time<4"
    # PSO: the settling time is piecewise constant in the gains (plateaus CMA-ES stalls on).
    r = gaintune.tune(spec, "pso", budget=600, seed=2, quiet=True)
    assert r.best_violation == 0.0
    m = PiLoop().metrics(np.asarray(r.best_x))
    assert m["overshoot"] < 2.0 and m["settling_time"] < 4.0
    assert r.best_f == m["iae"]
    # The unconstrained optimum overshoots more than 2 %: the requirement is active.
    free = gaintune.tune("python:piloop", "cmaes", budget=300, seed=2, quiet=True)
    assert PiLoop().metrics(np.asarray(free.best_x))["overshoot"] > 2.0 and free.best_f < r.best_f

    front = gaintune.tune("python:piloop:objectives=iae+peak_u", "nsga2", budget=400, seed=1, quiet=True)
    assert front.hypervolume > 0.0 and len(front.archive_f) >= 5
    fs = np.array(front.archive_f)
    assert np.all(np.diff(fs[np.argsort(fs[:, 0]), 1]) <= 0)  # a front: less iae costs more peak u
    # The default reference point: 1.1 x the worst objective over the reference points.
    p = gaintune.Problem("python:piloop:objectives=iae+peak_u")
    worst = np.max([[PiLoop().metrics(np.array(x))[k] for k in ("iae", "peak_u")] for x in ([0.5, 0.3], [2.0, 1.0])], axis=0)
    assert p.reference_objectives == pytest.approx(1.1 * worst, rel=1e-15)


def test_batch_forms_give_the_same_run_as_point_by_point():
    spec = "python:piloop:require=overshoot<2,batch={}"
    a = gaintune.tune(spec.format("true"), "pso", budget=200, seed=4, threads=2, quiet=True)
    b = gaintune.tune(spec.format("false"), "pso", budget=200, seed=4, threads=1, quiet=True)
    assert list(a.best_x) == list(b.best_x) and a.best_f == b.best_f
    assert list(a.trace["best_f"]) == list(b.trace["best_f"])


def test_vector_objectives_and_constraints():
    p = gaintune.Problem("python:twin")
    assert p.objective_count == 2 and p.constraint_count == 1
    assert list(p.evaluate_objectives([1.0, 1.0])) == [2.0, 2.0]
    r = gaintune.tune("python:twin", "nsga2", budget=600, seed=3, quiet=True)
    assert r.hypervolume > 0.0
    for f in r.archive_f:  # the front of x^2 vs (x-2)^2 on the line x0 = x1 lies near f1 = (sqrt(f0/2) - 2)^2 * 2
        assert f[1] >= 2.0 * (math.sqrt(f[0] / 2.0) - 2.0) ** 2 - 1e-9


def test_ask_tell_on_a_python_spec():
    at = gaintune.AskTell("python:piloop:require=overshoot<2", "cmaes", budget=60, seed=1)
    p = gaintune.Problem("python:piloop:require=overshoot<2")
    X = at.ask()
    f = np.array([p.evaluate(x) for x in X])
    v = np.array([max(0.0, p.constraints(x)[0]) for x in X])
    at.tell(X, f, v)
    assert at.ask().shape[1] == 2


SUITE = """
name = "python-problems"
budgets = [60]
seeds = 3

[[problems]]
label = "pi"
spec = "python:piloop:require=overshoot<2"

[[problems]]
label = "pi-gain2"
spec = "python:piloop:plant_gain=2,require=overshoot<2"

[[optimizers]]
label = "CMA-ES"
name = "cmaes"

[[optimizers]]
label = "PSO"
name = "pso"
"""


def files(root):
    root = pathlib.Path(root)
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name in ("result.json", "trace.csv")}


def test_suite_of_python_problems_runs_reports_and_is_deterministic(tmp_path, cli):
    suite = tmp_path / "suite.toml"
    suite.write_text(SUITE)
    one = gaintune.run_suite(suite, out=tmp_path / "one", threads=1, quiet=True)
    two = gaintune.run_suite(suite, out=tmp_path / "two", threads=2, pool=4, quiet=True)
    a, b = files(one), files(two)
    assert len(a) == 2 * 2 * 3 * 2 and a == b
    rows = gaintune.results(one)
    assert sorted(set(rows["problem"])) == ["pi", "pi-gain2"] and (rows["best_violation"] == 0.0).all()
    html = gaintune.report(one)
    assert pathlib.Path(html).is_file()
    # The command line refuses the suite with one line, before writing anything.
    p = cli("run", str(suite), "--out", str(tmp_path / "cli"), check=False)
    assert p.returncode == 2 and not (tmp_path / "cli").exists()
    line = p.stderr.strip()
    assert "\n" not in line and "'python:piloop' is defined in Python" in line and "gaintune.run_suite" in line
    p = cli("tune", "--problem", "python:piloop", "--optimizer", "cmaes", "--budget", "10", "--out", str(tmp_path / "t"), check=False)
    assert p.returncode == 2 and "defined in Python" in p.stderr and not (tmp_path / "t").exists()


class Metrics:
    """metrics(x) as the test below makes it misbehave."""
    bounds = ([0.0], [1.0])

    def __init__(self, mode="ok"):
        self.mode = mode

    def fitness(self, x):
        return float(x[0])

    def metrics(self, x):
        if self.mode == "ok" or x[0] == 0.5:  # the centre, where the names are read
            return {"a": float(x[0]), "b": 1.0}
        return {"nan": {"a": float("nan"), "b": 1.0}, "renamed": {"a": 1.0, "c": 1.0}, "fewer": {"a": 1.0},
                "text": {"a": "1", "b": 1.0}, "bool": {"a": True, "b": 1.0}, "list": [1.0, 2.0]}[self.mode]


gaintune.register_problem("metrics", Metrics)


@pytest.mark.parametrize("mode,message", [
    ("nan", "python:metrics: metrics(x) returned a = nan at point 0; metrics must be finite"),
    ("renamed", "python:metrics: metrics(x) returned the metrics a, c at point 0, not a, b (a problem's metrics keep their names"),
    ("fewer", "returned the metrics a at point 0, not a, b"),
    ("text", "python:metrics: metrics(x) returned a = '1' at point 0 (metrics are floats)"),
    ("bool", "returned a = True at point 0 (metrics are floats)"),
    ("list", "python:metrics: metrics(x) returned [1.0, 2.0] (expected a dict: metric name -> float)"),
])
def test_bad_metrics_are_value_errors(mode, message):
    p = gaintune.Problem(f"python:metrics:mode={mode},require=a<0.5")
    with pytest.raises(ValueError) as e:
        p.evaluate([0.25])
    assert message in str(e.value) and "\n" not in str(e.value)
    with pytest.raises(ValueError) as e:
        gaintune.tune(f"python:metrics:mode={mode},require=a<0.5", "random", budget=20, seed=1, quiet=True)
    assert message in str(e.value)


class Named:
    bounds = ([0.0], [1.0])

    def __init__(self, names=("x",), nobj=1, reference=True):
        self.metric_names = list(names)
        self.nobj = nobj
        if reference:
            self.reference_objectives = [1.0] * nobj

    def fitness(self, x):
        return [float(x[0])] * self.nobj

    def metrics(self, x):
        return {n: 0.0 for n in self.metric_names}


@pytest.mark.parametrize("kwargs,message", [
    ({"names": ("cost",)}, "metric name 'cost' is taken by the objectives (cost); rename it"),
    ({"names": ("a<b",)}, "metric name 'a<b' is not letters, digits, '_' and '.'"),
    ({"names": ("a", "a")}, "metric name 'a' is listed twice"),
    ({"names": ()}, "metrics: no names"),
    ({"nobj": 2, "reference": False}, "2 objectives need reference_objectives"),
    ({"nobj": 0}, "python:Named: nobj: 0 outside [1, 100]"),
])
def test_bad_problem_definitions_are_value_errors(kwargs, message):
    with pytest.raises(ValueError) as e:
        gaintune.Problem(Named(**kwargs))
    assert message in str(e.value)


def test_register_problem_errors():
    with pytest.raises(ValueError, match="problem 'python:piloop' is already registered"):
        gaintune.register_problem("piloop", piloop)
    with pytest.raises(ValueError, match="name 'a:b' must be letters"):
        gaintune.register_problem("a:b", PiLoop)

    def reserved(require=""):
        return PiLoop()
    with pytest.raises(ValueError, match="parameter name 'require' is reserved"):
        gaintune.register_problem("reserved", reserved)
    with pytest.raises(ValueError, match=r"problem python:piloop: unknown parameter 'gain' \(allowed: plant_gain, horizon, dt, batch, require"):
        gaintune.Problem("python:piloop:gain=2")
    with pytest.raises(ValueError, match="problem python:piloop: require: unknown metric 'rise' \\(allowed: cost, iae"):
        gaintune.Problem("python:piloop:require=rise<1")
    with pytest.raises(ValueError, match="'python:nothing' is defined in Python: register it with gaintune.register_problem"):
        gaintune.Problem("python:nothing")
    with pytest.raises(ValueError, match="option 'dt': 'fast' is not a finite number"):
        gaintune.Problem("python:piloop:dt=fast")


def test_result_json_of_a_python_problem_records_its_metrics(tmp_path):
    r = gaintune.tune("python:piloop:require=overshoot<2", "cmaes", budget=60, seed=1, out=tmp_path / "run", quiet=True)
    d = json.loads((tmp_path / "run" / "result.json").read_text())
    assert d["problem"] == "python:piloop:plant_gain=1,horizon=8,dt=0.02,batch=true,require=overshoot<2"
    assert "plugins" not in d
    cl = d["closed_loop"]
    assert set(cl["references"]) == {"slow", "brisk"}
    assert cl["best"]["metrics"]["iae"] == r.best_f
