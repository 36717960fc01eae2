# Warm starts (docs/optimizers.md, "Warm starts"): `--opt start=NAME` (a reference point of the
# problem) or `start=v0+v1+...` for the optimizers that take one, through the CLI and suites.
import json
import os
from pathlib import Path

FMUS = Path(os.environ.get("GAINTUNE_FMUS", Path(__file__).resolve().parents[2] / "build" / "release" / "fmus")).resolve()
DATA = Path(__file__).resolve().parents[1] / "data"


def test_calibration_from_the_fmus_own_start_keeps_what_the_box_centre_loses(cli, tmp_path):
    # The oscillator fitted to its measured samples (omega = 2, zeta = 0.3): the FMU's start values
    # are a reference point `start`; CMA-ES started there never ends worse than it.
    spec = f"fmu:path={FMUS / 'oscillator.fmu'},tune=omega:0.5:5+zeta:0:1,target={DATA / 'fmu' / 'oscillator_measured.csv'}"
    out = tmp_path / "warm"
    cli("tune", "--problem", spec, "--optimizer", "cmaes", "--opt", "start=start", "--budget", "60", "--seed", "1",
        "--quiet", "--out", str(out))
    r = json.loads((out / "result.json").read_text())
    notes = r["notes"]
    assert notes["start"] == "start" and r["optimizer"].endswith(",start=start")
    assert float(notes["start_f"]) >= r["best_f"]
    assert notes["beat_start"] == ("true" if r["best_f"] < float(notes["start_f"]) else "false")
    assert r["trace"][0][0] == 1 and r["trace"][0][1] == float(notes["start_f"])  # the first evaluation


def test_bad_starts_exit_2_and_write_nothing(cli, tmp_path):
    for start, part in (("nope", "neither a reference point nor a list of numbers"),
                        ("0.1+0.2", "2 values, the problem has 12 variables"),
                        ("", "option 'start': empty")):
        out = tmp_path / "o"
        p = cli("tune", "--problem", "pvtol", "--optimizer", "pso", "--opt", f"start={start}", "--budget", "60",
                "--quiet", "--out", str(out), check=False)
        assert p.returncode == 2 and part in p.stderr and p.stderr.count("\n") == 1
        assert not out.exists()
    p = cli("tune", "--problem", "bbob:f=1,dim=2", "--optimizer", "nsga2", "--opt", "start=xopt", "--budget", "60",
            "--quiet", "--out", str(tmp_path / "o"), check=False)
    assert p.returncode == 2 and "takes no warm start" in p.stderr
    # A suite is checked before anything is written.
    suite = tmp_path / "s.toml"
    suite.write_text('name = "w"\noutput = "out"\nbudget = 40\nseeds = 1\n[[problems]]\nspec = "bbob:f=1,dim=2"\n'
                     '[[optimizers]]\nname = "cmaes"\noptions = { start = "table1" }\n')
    p = cli("run", str(suite), "--quiet", check=False)
    assert p.returncode == 2 and "option 'start'" in p.stderr and "(xopt)" in p.stderr
    assert not (tmp_path / "out").exists()
    suite.write_text(suite.read_text().replace('"table1"', '"xopt"'))
    cli("run", str(suite), "--quiet")
    res = next((tmp_path / "out" / "runs").rglob("result.json"))
    assert json.loads(res.read_text())["notes"]["beat_start"] == "false"  # nothing beats the optimum
