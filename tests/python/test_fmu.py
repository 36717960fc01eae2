# FMI 2.0 FMUs as problems (docs/fmu.md) with the FMUs written here (tests/fmu/, built and zipped
# by CMake into the build's fmus/): co-simulation and model exchange against closed forms, a
# time event, a gaintune PID around a plant FMU against the same loop in lti:, calibration to a
# target CSV, the PID inside a closed-loop FMU tuned, threads, error statuses, and every bad input
# as one line with exit status 2 and nothing written.
import csv
import json
import math
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm

FMUS = Path(os.environ.get("GAINTUNE_FMUS", Path(__file__).resolve().parents[2] / "build" / "release" / "fmus")).resolve()
DATA = Path(__file__).resolve().parents[1] / "data" / "lti"


def fmu(name):
    p = FMUS / f"{name}.fmu"
    assert p.is_file(), f"{p}: the test FMUs are built with the tree (tests/fmu/CMakeLists.txt)"
    return p


def series(cli, tmp_path, spec, *point):
    out = tmp_path / "run.csv"
    cli("simulate", "--problem", spec, *(["--point", *point] if point else []), "--out", str(out))
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def metrics(cli, spec, *point):
    return json.loads(cli("simulate", "--problem", spec, *(["--point", *point] if point else []), "--json").stdout)


def oscillator(t, omega, zeta, x0=1.0, v0=0.0):
    """x'' + 2 zeta omega x' + omega^2 x = 0, exactly (the matrix exponential)."""
    A = np.array([[0.0, 1.0], [-omega * omega, -2.0 * zeta * omega]])
    return np.array([(expm(A * ti) @ np.array([x0, v0]))[0] for ti in t])


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_the_oscillator_is_its_closed_form(interface, cli, tmp_path):
    s = series(cli, tmp_path, f"fmu:path={fmu('oscillator')},interface={interface},cost=final_x,tune=omega+zeta", "omega=2", "zeta=0.3")
    assert len(s["t"]) == 1001 and s["t"][-1] == pytest.approx(10.0)
    ref = oscillator(s["t"], 2.0, 0.3)
    assert np.abs(s["x"] - ref).max() < 1e-7  # RK4 at 10 ms (co-simulation: 4 substeps inside the FMU)


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_a_time_event_is_hit_exactly(interface, cli, tmp_path):
    # At t = 3.005 (between two steps) the velocity jumps by 0.5: the integrator stops there.
    spec = f"fmu:path={fmu('oscillator')},interface={interface},cost=final_x,set=t_kick:3.005+kick:0.5"
    s = series(cli, tmp_path, spec)
    A = np.array([[0.0, 1.0], [-1.0, -0.2]])
    after = expm(A * 3.005) @ np.array([1.0, 0.0]) + np.array([0.0, 0.5])
    ref = np.array([(expm(A * t) @ np.array([1.0, 0.0]))[0] if t < 3.005 else (expm(A * (t - 3.005)) @ after)[0] for t in s["t"]])
    assert np.abs(s["x"] - ref).max() < 1e-7


@pytest.mark.parametrize("interface", ["cs", "me"])
def test_a_gaintune_pid_around_a_plant_fmu_is_the_same_loop_as_lti(interface, cli):
    # The DC motor as an FMU (its voltage the input, the angle the output) under the linear loop's
    # PID, against the motor's state space in lti: (the exact zero-order hold) at the same step.
    point = ("kp=60", "ki=1", "kd=15")
    a = metrics(cli, f"fmu:path={fmu('dc_motor')},interface={interface},controller=pid,input=u,output=theta,kp_max=500,ki_max=200,kd_max=100",
                *point)["metrics"]
    b = metrics(cli, f"lti:plant={DATA / 'motor_ss.toml'},controller=pid,kp_max=500,ki_max=200,kd_max=100,dt=0.01,horizon=5",
                *point)["metrics"]
    for k in ("overshoot", "rise_time", "settling_time", "iae_setpoint", "itae_setpoint", "peak_u", "iae_load", "peak_load"):
        # measured: 9.6e-10 (cs) and 2.6e-7 (me) relative at worst (docs/fmu.md)
        assert a[k] == pytest.approx(b[k], rel=1e-8 if interface == "cs" else 1e-6), k


def test_calibration_to_a_target_recovers_the_parameters(cli, tmp_path):
    t = np.linspace(0.0, 10.0, 51)
    target = tmp_path / "measured.csv"
    with open(target, "w") as f:
        f.write("time,x\n" + "".join(f"{ti!r},{xi!r}\n" for ti, xi in zip(t, oscillator(t, 2.0, 0.3))))
    spec = f"fmu:path={fmu('oscillator')},tune=omega:0.5:5+zeta:0:1,target={target}"
    out = tmp_path / "r"
    cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "600", "--seed", "1", "--out", str(out), "--quiet")
    d = json.loads((out / "result.json").read_text())
    omega, zeta = d["best_x"]
    assert omega == pytest.approx(2.0, abs=1e-3) and zeta == pytest.approx(0.3, abs=1e-3)
    m = d["closed_loop"]["best"]["metrics"]
    assert m["mse"] < 1e-9 and m["rms_error_x"] < 3e-5
    assert [i["file"] for i in d["inputs"]] == [str(fmu("oscillator").resolve()), str(target.resolve())]


def test_the_pid_inside_a_closed_loop_fmu_is_tuned(cli, tmp_path):
    spec = f"fmu:path={fmu('pid_loop')},tune=kp:0:10+ki:0:5+kd:0:5,cost=final_iae,require=max_y<1.1"
    out = tmp_path / "r"
    cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "300", "--seed", "1", "--out", str(out), "--quiet")
    d = json.loads((out / "result.json").read_text())
    start = metrics(cli, spec)["metrics"]  # the FMU's own start values kp = 1, ki = 0.5, kd = 0.2
    best = d["closed_loop"]["best"]["metrics"]
    assert d["best_violation"] == 0.0 and best["max_y"] < 1.1
    assert best["final_iae"] < 0.5 * start["final_iae"]


def test_runs_are_identical_for_any_thread_count(cli, tmp_path):
    spec = f"fmu:path={fmu('dc_motor')},controller=pi,input=u,output=theta,kp_max=200,ki_max=50,require=overshoot<5"
    files = {}
    for threads in ("1", "2"):
        out = tmp_path / f"t{threads}"
        cli("tune", "--problem", spec, "--optimizer", "pso", "--budget", "120", "--seed", "3", "--threads", threads, "--out", str(out), "--quiet")
        files[threads] = {n: (out / n).read_bytes() for n in ("result.json", "trace.csv")}
    assert files["1"] == files["2"]


def test_an_fmu_error_is_the_documented_penalty_and_fatal_a_clear_error(cli, tmp_path):
    m = metrics(cli, f"fmu:path={fmu('oscillator_error')},cost=final_x")
    assert m["status"].startswith("fmu error: fmi2DoStep at t = 5") and "model failure at t = 5" in m["status"]
    assert m["metrics"]["cost"] == pytest.approx(1e6 + 1e4 * 0.5)  # the layer's failure cost at half the run
    p = cli("simulate", "--problem", f"fmu:path={fmu('oscillator_fatal')},cost=final_x", check=False)
    assert p.returncode == 2 and "fmi2DoStep returned fmi2Fatal at t = 5" in p.stderr and p.stderr.count("\n") == 1


def repack(src, dst, drop=(), xml=None):
    """A copy of an FMU without some entries, or with its modelDescription.xml rewritten."""
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dst, "w") as out:
        for item in z.infolist():
            if item.filename in drop:
                continue
            data = z.read(item.filename)
            if item.filename == "modelDescription.xml" and xml:
                data = xml(data.decode()).encode()
            out.writestr(item, data)
    return dst


def bad_fmus(tmp_path):
    osc = fmu("oscillator")
    text = tmp_path / "text.fmu"
    text.write_text("not a zip archive\n")
    truncated = tmp_path / "truncated.fmu"
    truncated.write_bytes(osc.read_bytes()[: osc.stat().st_size // 2])
    integer = '<ScalarVariable name="n" valueReference="99" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>'
    return {
        "not a zip": (text, "", "not a zip archive"),
        "truncated": (truncated, "", "not a zip archive, or a damaged or truncated one"),
        "no xml": (repack(osc, tmp_path / "noxml.fmu", drop=("modelDescription.xml",)), "", "has no modelDescription.xml"),
        "version": (repack(osc, tmp_path / "v1.fmu", xml=lambda s: s.replace('fmiVersion="2.0"', 'fmiVersion="1.0"')), "",
                    "fmiVersion is '1.0'; gaintune reads FMI 2.0 FMUs"),
        "no binary": (repack(osc, tmp_path / "nobin.fmu", drop=("binaries/linux64/oscillator.so",)), "",
                      "has no binary for this platform (binaries/linux64/oscillator.so)"),
        "symbol": (fmu("dc_motor_no_dostep"), ",interface=cs,cost=final_theta", "no symbol 'fmi2DoStep' (required for interface=cs)"),
        "instantiate": (fmu("oscillator_no_instance"), "", "fmi2Instantiate failed: this FMU refuses to be instantiated"),
        "unknown tune": (osc, ",tune=omegaa", "tune: 'omegaa' is not a Real parameter"),
        "integer tune": (repack(osc, tmp_path / "int.fmu", xml=lambda s: s.replace("</ModelVariables>", integer + "</ModelVariables>")),
                         ",tune=n:0:5", "tune: 'n' is not a Real parameter"),
        "state events": (repack(osc, tmp_path / "ev.fmu", xml=lambda s: s.replace('numberOfEventIndicators="0"', 'numberOfEventIndicators="2"')),
                         ",interface=me", "declares 2 event indicators (state events)"),
    }


@pytest.mark.parametrize("case", ["not a zip", "truncated", "no xml", "version", "no binary", "symbol", "instantiate", "unknown tune",
                                  "integer tune", "state events"])
def test_bad_fmus_are_one_line_errors_and_nothing_is_written(case, cli, tmp_path):
    path, extra, message = bad_fmus(tmp_path)[case]
    spec = f"fmu:path={path}" + (extra if "cost=" in extra else extra + ",cost=final_x")
    out = tmp_path / "out"
    p = cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "10", "--out", str(out), check=False)
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1, p.stderr
    assert not out.exists()


@pytest.mark.parametrize("rows,message", [
    ("time,x,y\n0,1,0\n1,0.5,0\n", "column 'y' is not a variable"),
    ("time,x\n0,1\n2,0.5\n1,0.2\n", ":4: time 1 does not increase"),
    ("time,x\n0,1\n1,abc\n", ":3: 'abc' is not a finite number"),
    ("time,x\n0,1\n20,0.5\n", "lie outside the run 0..10"),
    ("time,x\n0,1\n1\n", ":3: 1 values, 2 expected"),
])
def test_bad_targets_are_one_line_errors(rows, message, cli, tmp_path):
    target = tmp_path / "target.csv"
    target.write_text(rows)
    p = cli("simulate", "--problem", f"fmu:path={fmu('oscillator')},tune=omega,target={target}", check=False)
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1, p.stderr


def test_rerun_refuses_a_changed_fmu(cli, tmp_path):
    copy = tmp_path / "osc.fmu"
    copy.write_bytes(fmu("oscillator").read_bytes())
    out = tmp_path / "r"
    cli("tune", "--problem", f"fmu:path={copy},tune=omega,cost=final_x", "--optimizer", "cmaes", "--budget", "20", "--out", str(out), "--quiet")
    cli("rerun", str(out), "--out", str(tmp_path / "again"), "--quiet")
    copy.write_bytes(fmu("dc_motor").read_bytes())
    p = cli("rerun", str(out), "--out", str(tmp_path / "again2"), check=False)
    assert p.returncode == 2 and "changed" in p.stderr


def test_the_shipped_fmu_suite_runs(cli, tmp_path):
    # experiments/fmu.toml at 1 seed, the FMUs from this build: every CMA-ES run feasible and far
    # below the start point; the fit recovers omega = 2, zeta = 0.3 to the noise.
    src = Path(__file__).resolve().parents[2] / "experiments" / "fmu.toml"
    text = src.read_text().replace("seeds = 3", "seeds = 1").replace("../build/release/fmus", str(FMUS))
    text = text.replace("../tests/data/fmu", str(Path(__file__).resolve().parents[1] / "data" / "fmu"))
    suite = tmp_path / "fmu.toml"
    suite.write_text(text)
    cli("run", str(suite), "--out", str(tmp_path / "out"), "--quiet")
    rows = json.loads(cli("results", str(tmp_path / "out"), "--format", "json").stdout)["rows"]
    assert len(rows) == 3 * 4
    best = {(r["problem"], r["optimizer"]): r for r in rows}
    for problem in ("pid-inside-fmu", "pid-around-motor", "oscillator-fit"):
        cma = best[(problem, "CMA-ES")]
        assert (cma.get("best_violation") or 0.0) == 0.0, problem
        assert cma["best_f"] < 0.5 * best[(problem, "start")]["best_f"] or (best[(problem, "start")].get("best_violation") or 0) > 0, problem
    fit = best[("oscillator-fit", "CMA-ES")]
    assert fit["x.omega"] == pytest.approx(2.0, abs=0.01) and fit["x.zeta"] == pytest.approx(0.3, abs=0.01)
    cli("report", str(tmp_path / "out"), "--quiet")
    assert (tmp_path / "out" / "report" / "report.html").stat().st_size > 10000
    # The same suite on 1 thread and a pool of 1, against 2 threads and a pool of 4: the same files.
    cli("run", str(suite), "--out", str(tmp_path / "serial"), "--threads", "1", "--pool", "1", "--quiet")
    cli("run", str(suite), "--out", str(tmp_path / "pooled"), "--threads", "2", "--pool", "4", "--quiet")
    names = sorted(p.relative_to(tmp_path / "serial") for p in (tmp_path / "serial" / "runs").rglob("*") if p.name in ("result.json", "trace.csv"))
    assert len(names) == 2 * 12
    for n in names:
        assert (tmp_path / "serial" / n).read_bytes() == (tmp_path / "pooled" / n).read_bytes(), n


def test_fmu_problems_from_python(cli):
    import gaintune
    spec = f"fmu:path={fmu('oscillator')},tune=omega+zeta,cost=final_x"
    p = gaintune.Problem(spec)
    f = p.evaluate([2.0, 0.3])
    assert f == metrics(cli, spec, "omega=2", "zeta=0.3")["metrics"]["cost"]
    X = np.array([[2.0, 0.3], [1.0, 0.1], [3.0, 0.5]])  # one point per row
    assert list(p.evaluate_batch(X, threads=2)) == [p.evaluate(x) for x in X]
    with pytest.raises(ValueError, match="not a zip archive"):
        gaintune.Problem(f"fmu:path={__file__},cost=final_x")


def test_a_front_of_an_fmu_s_metrics(cli, tmp_path):
    # The PID inside pid_loop: its integral of |e| against its peak control, by NSGA-II.
    spec = f"fmu:path={fmu('pid_loop')},tune=kp:0:10+ki:0:5+kd:0:5,cost=final_iae,objectives=final_iae+max_u,reference=3+100"
    out = tmp_path / "front"
    cli("tune", "--problem", spec, "--optimizer", "nsga2", "--budget", "400", "--seed", "1", "--out", str(out), "--quiet")
    d = json.loads((out / "result.json").read_text())
    front = sorted(p["f"] for p in d["archive"])
    assert len(front) >= 10 and d["hypervolume"] > 200.0
    assert all(b[1] < a[1] for a, b in zip(front, front[1:]))  # less iae costs more control: a trade-off


def test_only_what_a_run_needs_is_unpacked(cli, tmp_path):
    # Sources, documentation and other platforms' binaries, which many FMUs carry, are skipped when
    # unpacking: the FMU runs as without them.
    fat = tmp_path / "fat.fmu"
    repack(fmu("oscillator"), fat)
    with zipfile.ZipFile(fat, "a") as z:
        z.writestr("sources/model.c", "int x;\n")
        z.writestr("binaries/win64/oscillator.dll", b"MZ" + bytes(1000))
        z.writestr("documentation/index.html", "<html></html>")
    spec = "cost=final_x,tune=omega+zeta"
    assert metrics(cli, f"fmu:path={fat},{spec}")["metrics"] == metrics(cli, f"fmu:path={fmu('oscillator')},{spec}")["metrics"]
