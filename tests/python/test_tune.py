# tune() from Python against `gaintune tune`: the same files byte for byte, results that do not
# depend on threads, ask/tell, batch against one-at-a-time evaluation, and the report.
import numpy as np
import pytest

import gaintune

PVTOL = "pvtol:controller=hob,trajectory=spiral_eight,gains=paper"


@pytest.mark.parametrize("problem,optimizer,opts,budget", [
    ("sphere:dim=4", "cmaes", {}, 400),
    ("rosenbrock:dim=3", "pso", {"population": 20}, 300),
    ("pid:plant=fotd", "fofa", {}, 200),
    ("g06", "nlopt:LN_COBYLA", {}, 150),
    (PVTOL, "fofa+ceres", {"population": 10}, 60),
])
def test_files_are_the_clis_byte_for_byte(tmp_path, cli, problem, optimizer, opts, budget):
    args = ["tune", "--problem", problem, "--optimizer", optimizer, "--budget", str(budget), "--seed", "7",
            "--threads", "2", "--quiet", "--out", str(tmp_path / "cli")]
    for k, v in opts.items():
        args += ["--opt", f"{k}={v}"]
    cli(*args)
    r = gaintune.tune(problem, gaintune.Optimizer(optimizer, **opts), budget=budget, seed=7, threads=1,
                      out=tmp_path / "py", quiet=True)
    m = gaintune.tune(problem, gaintune.Optimizer(optimizer, **opts), budget=budget, seed=7, threads=2, quiet=True)
    for name in ("result.json", "trace.csv"):
        a = (tmp_path / "cli" / name).read_bytes()
        assert (tmp_path / "py" / name).read_bytes() == a, name
    assert m.result_json_text.encode() == (tmp_path / "cli" / "result.json").read_bytes()
    assert m.trace_csv_text.encode() == (tmp_path / "cli" / "trace.csv").read_bytes()
    assert (tmp_path / "py" / "COMPLETE").exists()
    assert r.result_json_text.encode() == (tmp_path / "py" / "result.json").read_bytes()
    assert r.trace_csv_text.encode() == (tmp_path / "py" / "trace.csv").read_bytes()
    assert r.best_f == m.best_f and list(r.best_x) == list(m.best_x)
    assert r.json["best_f"] == r.best_f
    assert list(r.trace["evals"]) == [t[0] for t in r.json["trace"]]


def test_batch_equals_one_at_a_time_on_pvtol():
    p = gaintune.Problem(PVTOL)
    lo, hi = p.bounds
    rng = gaintune.Rng(3)
    X = rng.uniform_rows(lo, hi, 11)
    X[0] = p.reference_points["table1"]
    batch = p.evaluate_batch(X, threads=2)
    single = np.array([p.evaluate(x) for x in X])
    assert batch.tolist() == single.tolist()
    assert np.all(np.isfinite(batch))


def test_ask_tell_reproduces_tune():
    p = gaintune.Problem("sphere:dim=5")
    opt = gaintune.Optimizer("cmaes", **{"lambda": 10})
    stepper = gaintune.AskTell(p, opt, budget=300, seed=4)
    best = np.inf
    for _ in range(30):
        X = stepper.ask()
        f = p.evaluate_batch(X)
        best = min(best, f.min())
        stepper.tell(X, f)
    r = gaintune.tune(p, opt, budget=300, seed=4, quiet=True)
    assert r.best_f == best


def test_drives_its_own_loop_has_no_ask_tell():
    with pytest.raises(ValueError, match="no ask/tell"):
        gaintune.AskTell(gaintune.Problem("sphere"), gaintune.Optimizer("nlopt:LN_BOBYQA"), budget=10)


def test_report_metrics_and_series():
    p = gaintune.Problem(PVTOL)
    x = p.reference_points["table1"]
    r = p.report_frames(x, every=100)
    assert r["status"] == "ok"
    assert list(r["metrics"]) == p.metric_names
    assert r["metrics"]["cost"] == p.evaluate(x)
    assert 0 < r["metrics"]["rms_error"] < 0.01
    frame = r["series"]["run"]
    assert len(frame) == 301 and frame["t"].iloc[-1] == pytest.approx(30.0)


def test_threads_do_not_change_results():
    a = gaintune.tune(PVTOL, "pso", budget=80, seed=2, threads=1, quiet=True)
    b = gaintune.tune(PVTOL, "pso", budget=80, seed=2, threads=2, quiet=True)
    assert a.result_json_text == b.result_json_text


@pytest.mark.parametrize("spec", ["nsga2:population=12", "moead:population=12,batch=4"])
def test_front_builders_step_through_ask_tell_as_tune_runs_them(spec):
    # NSGA-II and MOEA/D are ask/tell (a vector tell): stepping them from Python evaluates the
    # points tune() evaluates, so the non-dominated set of everything told is tune()'s archive.
    p = gaintune.Problem("zdt1:dim=4")
    budget = 120
    s = gaintune.AskTell(p, spec, budget, seed=4)
    points, values = [], []
    while len(points) < budget:
        X = s.ask()
        X = X[:budget - len(points)]
        F = np.array([p.evaluate_objectives(x) for x in X])
        points += list(X)
        values += list(F)
        if len(points) < budget:  # a batch cut short by the budget is not told (as in tune)
            s.tell(X, F)
    values = np.array(values)
    front = {tuple(f) for i, f in enumerate(values)
             if not any(np.all(g <= f) and np.any(g < f) for g in values)}
    r = gaintune.tune(p, spec, budget=budget, seed=4, quiet=True)
    archive = {tuple(e["f"]) for e in r.json["archive"]}
    assert front == archive
    with pytest.raises(ValueError, match=r"tell: f must be an \(12 x 2\) array"):
        t = gaintune.AskTell(p, spec, budget, seed=4)
        X = t.ask()
        t.tell(X, np.zeros(len(X)))
