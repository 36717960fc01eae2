# The extension surfaces' inputs (issue: reliability of plugins, plant files, FMUs): every bad
# input is one line naming the key and what is allowed, exit 2, nothing written; a changed input
# stops --resume; paths in a suite are taken from the suite file's folder, so the stored copy
# means what the original meant, from any directory.
import os
import shutil
import stat
import subprocess
import zipfile
from pathlib import Path

import pytest

FMUS = Path(os.environ.get("GAINTUNE_FMUS", Path(__file__).resolve().parents[2] / "build" / "release" / "fmus")).resolve()


def refused(cli, tmp_path, *args, match):
    out = tmp_path / "out"
    p = cli(*args, "--out", str(out), check=False) if args[0] in ("tune",) else cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert match in lines[0], lines[0]
    assert not out.exists()
    return lines[0]


def simulate(cli, tmp_path, spec, *point, match):
    return refused(cli, tmp_path, "simulate", "--problem", spec, *(["--point", *point] if point else []), match=match)


@pytest.mark.parametrize("spec, match", [
    # item 7: badly scaled plants are refused, never analysed into contradictions
    ("lti:num=1,den=1+0+0+0+0+0+0+0+1e-100,kp_max=1,ki_max=1,kd_max=1", "badly scaled: its poles cannot be computed accurately"),
    ("lti:num=1e200,den=1+1", "badly scaled: its leading coefficients' ratio"),
    ("lti:num=1,den=1+1e9", "badly scaled: a pole of magnitude 1e+09"),
    # item 6: grids
    ("lti:num=1,den=1+1,dt=1e-300", "problem lti: dt: 1e-300 gives more than 2000000 steps over the automatic horizon"),
    ("lti:num=1,den=1+1,dt=4.9e-324", "problem lti: dt: 5e-324 gives more than 2000000 steps"),
    ("lti:num=1,den=1+1,dt=10,horizon=1", "problem lti: dt: 10 is longer than the horizon 1"),
    ("lti:num=1,den=1+1,dt=1e-7,horizon=1", "problem lti: dt: 1e-07 gives 1e+07 steps over the horizon 1, at most 2000000"),
    ("lti:num=1,den=1+3+3+1,u_max=1,tt=-0.5", "problem lti: tt: -0.5 not allowed (allowed: -1 = auto, 0 = none, or a time > 0)"),
    ("sphere,dim=3", "the parameters follow a ':' after the name (sphere:key=value,...)"),
    ("python:motor,require=a<1", "a Python problem's after a second ':'"),
])
def test_bad_problem_specs(cli, tmp_path, spec, match):
    text = simulate(cli, tmp_path, spec, match=match)
    assert "problem lti: horizon/problem lti" not in text  # no doubled prefixes


def test_leadlag_without_its_pole_is_refused(cli, tmp_path):
    simulate(cli, tmp_path, "lti:num=1,den=1+3+3+1,controller=leadlag", "T2=0",
             match="problem lti: controller=leadlag: T2 = 0 must be > 0")


def test_badly_scaled_state_space_is_refused_not_zero(cli, tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("A = [[-1e200, 0, 0], [0, -1e200, 0], [0, 0, -1]]\nB = [[0], [0], [1]]\nC = [[0, 0, 1]]\n")
    text = simulate(cli, tmp_path, f"lti:plant={f}", match="badly scaled: a eigenvalue of A of magnitude 1e+200")
    assert "transfer function is 0" not in text
    g = tmp_path / "z.toml"
    g.write_text("zeros = []\npoles = [[-1e200, 0], [-1, 0]]\ngain = 1e200\n")
    simulate(cli, tmp_path, f"lti:plant={g}", match="badly scaled: a pole of magnitude 1e+200")


def fmu_spec(name="oscillator", extra=""):
    return f"fmu:path={FMUS / (name + '.fmu')},tune=omega+zeta,cost=final_x{extra}"


def test_fmu_targets_that_are_not_csv_files(cli, tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    simulate(cli, tmp_path, fmu_spec(extra=f",target={fifo}"), match="is not a regular file (a FIFO, device or socket?)")
    simulate(cli, tmp_path, fmu_spec(extra=",target=/dev/urandom"), match="is not a regular file")
    simulate(cli, tmp_path, fmu_spec(extra=",target=/dev/zero"), match="is not a regular file")
    simulate(cli, tmp_path, fmu_spec(extra=f",target={tmp_path}"), match="is a directory, not a CSV file")
    big = tmp_path / "big.csv"
    with open(big, "wb") as f:
        f.truncate((64 << 20) + 1)
    simulate(cli, tmp_path, fmu_spec(extra=f",target={big}"), match="is larger than 64 MiB")


def test_fmu_target_with_a_bom_reads(cli, tmp_path):
    t = tmp_path / "bom.csv"
    t.write_bytes(b"\xef\xbb\xbftime,x\n0,1\n1,0.5\n")
    p = cli("simulate", "--problem", fmu_spec(extra=f",target={t}").replace(",cost=final_x", ""), "--json")
    assert '"mse"' in p.stdout


def test_fmu_target_overflowing_the_squared_error_is_a_failure_not_inf(cli, tmp_path):
    t = tmp_path / "huge.csv"
    t.write_text("time,x\n0,1e300\n1,1e300\n")
    out = tmp_path / "run"
    cli("tune", "--problem", fmu_spec(extra=f",target={t}").replace(",cost=final_x", ""), "--optimizer", "random",
        "--budget", "10", "--out", str(out), "--quiet")
    result = (out / "result.json").read_text()
    assert '"best_f": null' not in result and "inf" not in (out / "trace.csv").read_text()
    cli("rerun", str(out), "--out", str(tmp_path / "again"), "--quiet")
    assert (tmp_path / "again" / "result.json").read_bytes() == (out / "result.json").read_bytes()


@pytest.mark.parametrize("extra, match", [
    (",controller=pi,input=u,output=u,kp_max=1,ki_max=1", "output: 'u' is an input of"),
    (",set=x0:0.1+x0:0.2", "set: 'x0' is given twice"),
    (",record=v+v", "record: 'v' is given twice"),
    (",controller=pi,input=u,output=x,kp_max=1,ki_max=1,tt=2", "parameter 'tt' does not apply here (it applies to u_max > 0 or rate_max > 0)"),
    (",timeout=-1", "timeout"),
])
def test_fmu_spec_errors(cli, tmp_path, extra, match):
    name = "dc_motor" if "input=u" in extra else "oscillator"
    spec = fmu_spec(name, extra)
    if name == "dc_motor":
        spec = f"fmu:path={FMUS / 'dc_motor.fmu'}{extra}"
    simulate(cli, tmp_path, spec, match=match)


def repacked(tmp_path, name, xml_edit=None, extra_entry=None):
    """A copy of a test FMU with its modelDescription.xml edited or an entry added."""
    src = FMUS / f"{name}.fmu"
    dst = tmp_path / f"{name}-edited.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml" and xml_edit:
                data = xml_edit(data.decode()).encode()
            zout.writestr(item, data)
        if extra_entry:
            extra_entry(zout)
    return dst


def test_fmu_archives_that_lie(cli, tmp_path):
    neg = repacked(tmp_path, "oscillator", lambda x: x.replace("<fmiModelDescription", '<fmiModelDescription numberOfEventIndicators="-5"', 1))
    simulate(cli, tmp_path, f"fmu:path={neg},tune=omega,cost=final_x", match="numberOfEventIndicators is -5, not a count")

    def link(z):
        info = zipfile.ZipInfo("resources/link")
        info.create_system = 3
        info.external_attr = (stat.S_IFLNK | 0o777) << 16
        z.writestr(info, "/etc/passwd")
    lnk = repacked(tmp_path, "oscillator", extra_entry=link)
    simulate(cli, tmp_path, f"fmu:path={lnk},tune=omega,cost=final_x", match="entry 'resources/link' is a symbolic link")

    ints = repacked(tmp_path, "oscillator", lambda x: x.replace("<Real/>", "<Integer/>"))
    simulate(cli, tmp_path, f"fmu:path={ints},cost=final_x", match="Real variables only")


def test_resume_refuses_a_changed_plant_file(cli, tmp_path):
    plant = tmp_path / "motor.toml"
    plant.write_text("num = [1]\nden = [1, 3, 3, 1]\n")
    suite = tmp_path / "s.toml"
    suite.write_text('name = "s"\noutput = "out"\nbudget = 30\nseeds = 2\n[[problems]]\nspec = "lti:plant=motor.toml"\n'
                     '[[optimizers]]\nname = "random"\n')
    cli("run", str(suite), "--quiet")
    run = next((tmp_path / "out").rglob("result.json")).parent
    shutil.rmtree(run)  # one run to do again ...
    plant.write_text("num = [2]\nden = [1, 3, 3, 1]\n")  # ... of another plant now
    p = cli("run", str(suite), "--resume", "--quiet", check=False)
    assert p.returncode == 2, p.stderr
    assert "motor.toml' has changed since the run" in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_suite_paths_are_taken_from_the_suite_folder(cli, tmp_path, de_plugin):
    where = tmp_path / "project" / "suites"
    where.mkdir(parents=True)
    shutil.copy(de_plugin, where / "de.so")
    (where / "motor.toml").write_text("num = [1]\nden = [1, 3, 3, 1]\n")
    (where / "s.toml").write_text('name = "s"\noutput = "../results/s"\nbudget = 30\nseeds = 1\nplugins = ["de.so"]\n'
                                  '[[problems]]\nspec = "lti:plant=motor.toml"\n[[optimizers]]\nname = "de"\n')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    binary = os.path.abspath(os.environ["GAINTUNE"])

    def run(*args):
        return subprocess.run([binary, *args], capture_output=True, text=True, cwd=elsewhere)
    p = run("run", str(where / "s.toml"), "--quiet")
    assert p.returncode == 0, p.stderr
    out = tmp_path / "project" / "results" / "s"
    assert (out / "suite.toml").is_file()
    for args in (("report", str(out)), ("results", str(out), "--format", "csv")):  # from another folder, no --plugin
        p = run(*args)
        assert p.returncode == 0, p.stderr
    rerun = run("rerun", str(next(out.rglob("result.json")).parent), "--out", str(tmp_path / "again"), "--quiet")
    assert rerun.returncode == 0, rerun.stderr
    assert "/../" not in p.stdout
    # A suite not finished yet (no manifest.json) is read with the original's folder too.
    assert (out / "suite.origin").read_text().strip() == str(where / "s.toml")
    (out / "manifest.json").unlink()
    p = run("results", str(out), "--format", "csv")
    assert p.returncode == 0, p.stderr


def test_a_simulate_study_whose_series_exceed_a_cell_file_is_refused_not_written(cli, tmp_path):
    # 3 seeds x 2 plants, each point's set-point series 1e6 samples x 3 channels: 1.8e7 values,
    # more than a cell file may hold (docs/experiments.md, "Input files", limits): refused while the
    # points are simulated, naming the values; the runs stay; every=100 fits and is written.
    suite = tmp_path / "s.toml"
    text = ('name = "s"\noutput = "out"\nbudget = 20\nseeds = 3\n[[problems]]\nlabel = "p"\n'
            'spec = "lti:num=1,den=1+3+3+1,dt=0.001,horizon=1000"\n[[optimizers]]\nname = "random"\n'
            '[[studies]]\nlabel = "long"\nkind = "simulate"\nproblems = ["p"]\nseries = "setpoint"\nEVERY'
            'channels = ["t", "y", "u"]\nvary.settle_band = [0.02, 0.05]\n')
    suite.write_text(text.replace("EVERY", ""))
    p = cli("run", str(suite), "--quiet", check=False)
    assert p.returncode == 2, p.stderr
    assert "study 'long': its series hold more than" in p.stderr and "raise every=" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    assert not list((tmp_path / "out").rglob("cell.json"))
    assert len(list((tmp_path / "out").rglob("result.json"))) == 3  # the runs are kept
    suite.write_text(text.replace("EVERY", "every = 100\n"))
    cli("run", str(suite), "--resume", "--quiet")
    assert len(list((tmp_path / "out").rglob("cell.json"))) == 2


def test_friction_a_new_user_met(cli, tmp_path):
    # list takes a whole spec, as docs/fmu.md's first command does
    p = cli("list", "--problem", "lti:num=1,den=1+3+3+1")
    assert "decision variables of lti:" in p.stdout and "den=1+3+3+1" in p.stdout
    p = cli("list", "--problem", f"fmu:path={FMUS / 'oscillator.fmu'},cost=final_x,tune=omega+zeta")
    assert "omega" in p.stdout
    # a benchmark function simulated gives its value
    p = cli("simulate", "--problem", "bbob:f=1,dim=2,instance=1", "--point", "x0=0", "x1=0")
    assert "f = 80.88209408" in p.stdout and "f - f* = " in p.stdout
    # an FMU without cost= is simulated (its outputs), and tune refuses it with one line
    spec = f"fmu:path={FMUS / 'oscillator.fmu'},tune=omega"
    p = cli("simulate", "--problem", spec)
    assert "final_x" in p.stdout
    p = cli("tune", "--problem", spec, "--optimizer", "random", "--budget", "5", "--out", str(tmp_path / "r"), check=False)
    assert p.returncode == 2 and "cost: give the metric to minimise" in p.stderr and not (tmp_path / "r").exists()
    # simulate --run replays a run's best point with its metrics and figures
    run = tmp_path / "pid"
    cli("tune", "--problem", "pid", "--optimizer", "random", "--budget", "30", "--out", str(run), "--quiet")
    p = cli("simulate", "--run", str(run / "result.json"))
    assert p.stdout.startswith("best point of ") and "ms" in p.stdout
    p = cli("simulate", "--run", str(run), "--problem", "pid", check=False)
    assert p.returncode == 2 and "the problem and the point come from the run" in p.stderr
    # lti reports its grid; step metrics say they are the sampled loop's
    d = __import__("json").loads(cli("simulate", "--problem", "lti:num=1,den=1+3+3+1", "--json").stdout)
    assert {"dt", "horizon"} <= set(d["parameters"])
    p = cli("simulate", "--problem", "lti:num=1,den=1+3+3+1")
    assert "(sampled loop)" in p.stdout


def test_a_bound_met_exactly_has_margin_0_not_minus_0(cli):
    import json
    ms = json.loads(cli("simulate", "--problem", "pid", "--json").stdout)["metrics"]["ms"]
    p = cli("simulate", "--problem", f"pid:require=ms<{ms!r}", "--json")
    margin = json.loads(p.stdout)["metrics"][f"margin:ms<{ms!r}"]
    assert margin == 0.0 and str(margin) == "0.0"  # not -0.0
    assert "-0 " not in cli("simulate", "--problem", f"pid:require=ms<{ms!r}").stdout


def test_a_problem_may_have_its_own_budget(cli, tmp_path):
    suite = tmp_path / "s.toml"
    suite.write_text('name = "b"\noutput = "out"\nbudget = 50\nseeds = 1\n'
                     '[[problems]]\nlabel = "d2"\nspec = "bbob:f=1,dim=2"\nbudget = 20\n'
                     '[[problems]]\nlabel = "d3"\nspec = "bbob:f=1,dim=3"\n[[optimizers]]\nname = "random"\n')
    cli("run", str(suite), "--quiet")
    assert (tmp_path / "out/runs/d2/random/b20/s1/COMPLETE").is_file()
    assert (tmp_path / "out/runs/d3/random/b50/s1/COMPLETE").is_file()
    suite.write_text(suite.read_text().replace("budget = 20", "budget = 0"))
    p = cli("run", str(suite), "--out", str(tmp_path / "o2"), "--quiet", check=False)
    assert p.returncode == 2 and "key 'problems[0].budget'" in p.stderr and not (tmp_path / "o2").exists()
