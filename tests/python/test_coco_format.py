# COCO's data format (docs/bbob.md): `gaintune report DIR --coco COCO_DIR` writes the folder COCO's
# bbob logger writes (bbob-new2). cocopp is not packaged, so this reader of our own checks every
# field cocopp reads (src/cocopp/pproc.py: the .info lines, the data files, their rows), and the
# rows against the run's own recorded evaluations: COCO's targets (20 per decade down to 1e-8)
# and evaluation triggers (10^(k/20) and D {1, 2, 5} 10^i).
import json
import math
import os
import re
from pathlib import Path

import pytest

INFO_HEAD = re.compile(r"^suite = 'bbob', funcId = (\d+), DIM = (\d+), Precision = 1\.000e-08, algId = '([^']+)', "
                       r"coco_version = '([^']+)', logger = 'bbob', data_format = 'bbob-new2'$")


def evaluations(run_dir):
    rows = (run_dir / "evaluations.csv").read_text().splitlines()
    assert rows[0].startswith("evaluation,f")
    return [float(r.split(",")[1]) for r in rows[1:]]


def parse_info(path):
    lines = path.read_text().split("\n")
    blocks = []
    i = 0
    while i < len(lines):
        if not lines[i]:
            i += 1
            continue
        m = INFO_HEAD.match(lines[i])
        assert m, lines[i]
        assert lines[i + 1].startswith("% ")
        data, *entries = lines[i + 2].split(", ")
        runs = [re.fullmatch(r"(\d+):(\d+)\|([-+0-9.e]+)", e).groups() for e in entries]
        blocks.append({"f": int(m.group(1)), "dim": int(m.group(2)), "alg": m.group(3), "data": data, "runs": runs})
        i += 3
    return blocks


def parse_data(path, dim):
    """The runs of a .dat/.tdat file: each a header and rows of 5 (+ dim below 7) columns."""
    runs = []
    for line in path.read_text().splitlines():
        if line.startswith("%"):
            assert "best noise-free fitness - Fopt (" in line
            runs.append({"fopt": float(re.search(r"Fopt \(([^)]+)\)", line).group(1)), "rows": []})
            continue
        cols = line.split()
        assert len(cols) == 5 + (dim if dim < 7 else 0), line
        runs[-1]["rows"].append((int(cols[0]), int(cols[1]), float(cols[2]), float(cols[3]), float(cols[4])))
    return runs


def expected_triggers(n, dim):
    out, e = set(), 0
    while True:  # floor(10^(k/20))
        v = math.floor(10 ** (e / 20))
        if v > n:
            break
        out.add(v)
        e += 1
    i = 0
    while True:
        done = True
        for b in (1, 2, 5):
            v = round(10 ** i * dim * b)
            if v <= n:
                out.add(v)
                done = False
        if done:
            break
        i += 1
    return out


def test_report_coco_writes_bbob_new2_that_our_reader_checks(cli, tmp_path):
    suite = tmp_path / "s.toml"
    text = 'name = "c"\noutput = "out"\nbudget = 300\nseeds = 2\nrecord_evaluations = true\n'
    for f, d, i in ((1, 2, 1), (1, 2, 101), (12, 10, 1), (12, 10, 2)):
        text += f'[[problems]]\nlabel = "f{f}-d{d}-i{i}"\nspec = "bbob:f={f},dim={d},instance={i}"\n'
    text += '[[optimizers]]\nname = "cmaes"\n[[optimizers]]\nname = "random"\n'
    suite.write_text(text)
    cli("run", str(suite), "--quiet")
    coco = tmp_path / "coco"
    p = cli("report", str(tmp_path / "out"), "--coco", str(coco), "--quiet")
    assert "COCO data (bbob-new2" in p.stdout
    # --coco-only writes the same folders and no report
    only = tmp_path / "only"
    cli("report", str(tmp_path / "out"), "--coco", str(only), "--coco-only", "--out", str(tmp_path / "r2"), check=False)
    cli("report", str(tmp_path / "out"), "--coco", str(only), "--coco-only", "--quiet")
    assert not (tmp_path / "r2").exists()
    for f in coco.rglob("*"):
        if f.is_file():
            assert (only / f.relative_to(coco)).read_bytes() == f.read_bytes()
    for alg in ("cmaes", "random"):
        infos = sorted((coco / alg).glob("bbobexp_f*.info"))
        assert [x.name for x in infos] == ["bbobexp_f1.info", "bbobexp_f12.info"]
        for info in infos:
            for block in parse_info(info):
                assert block["alg"] == alg
                assert len(block["runs"]) == 4  # 2 instances x 2 seeds
                data = coco / alg / block["data"]
                dim = block["dim"]
                dat = parse_data(data, dim)
                tdat = parse_data(data.with_suffix(".tdat"), dim)
                assert len(dat) == len(tdat) == 4
                for stem in (".rdat", ".mdat"):
                    assert data.with_suffix(stem).read_text().count("% f evaluations") == 4
                # The rows against the runs' own evaluations, in the .info's order (instance, seed).
                insts = [int(r[0]) for r in block["runs"]]
                assert insts == sorted(insts)
                for k, (inst, n, delta) in enumerate(block["runs"]):
                    seed = 1 + k % 2
                    run_dir = next((tmp_path / "out" / "runs").glob(f"f{block['f']}-d{dim}-i{inst}/{alg}/*/s{seed}"))
                    f = evaluations(run_dir)
                    assert int(n) == len(f) == 300
                    fopt = dat[k]["fopt"]
                    best = [min(max(v, fopt) for v in f[:j + 1]) for j in range(len(f))]
                    rows = dat[k]["rows"]
                    assert rows[0][0] == 1 and rows[-1][0] == 300
                    for e, g, dfx, current, best_v in rows:
                        assert g == 0
                        assert dfx == pytest.approx(best[e - 1] - fopt, rel=1e-9, abs=1e-9)
                    # the .dat rows: where best - fopt first drops below a new target 10^(-j/20)
                    deltas = [r[2] for r in rows[1:-1]]
                    assert deltas == sorted(deltas, reverse=True)
                    assert float(delta) == pytest.approx(best[-1] - fopt, rel=0.06)
                    assert {r[0] for r in tdat[k]["rows"]} == expected_triggers(300, dim) | {300}


def test_report_coco_refuses_suites_it_cannot_export(cli, tmp_path):
    suite = tmp_path / "s.toml"
    suite.write_text('name = "c"\noutput = "out"\nbudget = 30\nseeds = 1\n[[problems]]\nspec = "bbob:f=3,dim=2"\n'
                     '[[optimizers]]\nname = "random"\n')
    cli("run", str(suite), "--quiet")
    p = cli("report", str(tmp_path / "out"), "--coco", str(tmp_path / "coco"), "--quiet", check=False)
    assert p.returncode == 2 and "recorded no evaluations (run it with record_evaluations = true" in p.stderr
    assert not (tmp_path / "coco").exists() and not (tmp_path / "out" / "report").exists()
    other = tmp_path / "o.toml"
    other.write_text('name = "o"\noutput = "o"\nbudget = 30\nseeds = 1\nrecord_evaluations = true\n[[problems]]\nspec = "sphere:dim=2"\n'
                     '[[optimizers]]\nname = "random"\n')
    cli("run", str(other), "--quiet")
    p = cli("report", str(tmp_path / "o"), "--coco", str(tmp_path / "coco"), "--quiet", check=False)
    assert p.returncode == 2 and "--coco: the suite has no run on a bbob or bbob-biobj problem" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def reference_erts(archive, function, dim):
    """COCO's reference ERT per target from cocopp's refalgs archive (tests/data/coco), read here
    independently of gaintune: rows "ERT target target algorithm successes trials"."""
    import tarfile
    with tarfile.open(archive) as tar:
        name = next(m for m in tar.getnames() if m.endswith(f"_f{function:02d}_d{dim:02d}.dat"))
        rows = [line.split() for line in tar.extractfile(name).read().decode().splitlines() if not line.startswith("%")]
    return [(int(r[0]), float(r[1])) for r in rows]


def test_report_places_the_runs_next_to_best_2009_and_best_2016(cli, tmp_path):
    data = Path(__file__).resolve().parents[1] / "data" / "coco"
    suite = tmp_path / "s.toml"
    text = 'name = "c"\noutput = "out"\nbudget = 40\nseeds = 1\n'
    bbob = [(f, i) for f in (1, 2, 6, 10, 15, 21) for i in range(1, 6)]  # 30 problems + 2 bi-objective
    for f, i in bbob:
        text += f'[[problems]]\nlabel = "f{f}-i{i}"\nspec = "bbob:f={f},dim=3,instance={i}"\n'
    for i in (1, 2):
        text += f'[[problems]]\nlabel = "b12-i{i}"\nspec = "bbob-biobj:f=12,dim=2,instance={i}"\nbudget = 200\n'
    labels = "[" + ", ".join(f'"f{f}-i{i}"' for f, i in bbob) + "]"
    text += f'[[optimizers]]\nname = "cmaes"\nproblems = {labels}\n[[optimizers]]\nname = "random"\nproblems = {labels}\n'
    text += '[[optimizers]]\nname = "nsga2"\noptions = { population = 20 }\nproblems = ["b12-i1", "b12-i2"]\n'
    suite.write_text(text)
    cli("run", str(suite), "--quiet")
    cli("report", str(tmp_path / "out"), "--quiet")
    rep = tmp_path / "out" / "report"
    report = json.loads((rep / "report.json").read_text())
    suites = {s["suite"]: s for s in report["coco"]["suites"]}
    assert suites["bbob"]["reference"] == "best 2009" and suites["bbob-biobj"]["reference"] == "best 2016"
    d3 = suites["bbob"]["dimensions"][0]
    assert d3["dimension"] == 3 and [f["function"] for f in d3["functions"]] == [1, 2, 6, 10, 15, 21]
    assert [g["name"] for g in d3["groups"]] == ["separ", "lcond", "hcond", "multi", "mult2", "all"]
    for f in d3["functions"]:
        rows = reference_erts(data / "best2009-bbob.tar.gz", f["function"], 3)
        for k, t in enumerate(suites["bbob"]["table_targets"]):
            reached = [e for e, target in rows if target <= t * (1 + 1e-9)]
            assert f["reference"]["ert"][k] == (reached[0] if reached else None)
            for o in f["optimizers"]:
                # ERT from the runs' own result files: sum of runtimes (or all evaluations) / successes
                total, hits = 0, 0
                for i in range(1, 6):
                    res = json.loads(next((tmp_path / "out" / "runs").glob(f"f{f['function']}-i{i}/{o['label']}/*/s1/result.json")).read_text())
                    fopt = res["best_f"] - res["f_minus_fopt"]
                    hit = next((p[0] for p in res["trace"] if p[1] - fopt <= t), None)
                    total += hit if hit is not None else res["evaluations"]
                    hits += hit is not None
                assert o["ert"][k] == (pytest.approx(total / hits) if hits else None)
                if hits and reached:
                    assert o["ratio"][k] == pytest.approx(total / hits / reached[0])
    biobj = suites["bbob-biobj"]["dimensions"][0]["functions"][0]
    assert biobj["function"] == 12 and biobj["pair"] == [2, 6] and biobj["group"] == "separ-lcond"
    rows = reference_erts(data / "best2016-bbob-biobj.tar.gz", 12, 2)
    assert biobj["reference"]["ert"][0] == next(e for e, target in rows if target <= 1.0)
    # More than 30 problems on COCO's functions: the COCO section summarises them, no per-problem figures.
    assert all(p["figures"] is False for p in report["problems"])
    figures = sorted(x.name for x in rep.glob("*.png"))
    assert figures == ["coco_bbob-biobj_d2_ecdf.png", "coco_bbob_d3_ecdf.png"]
    md = (rep / "report.md").read_text()
    assert "## Against the field: bbob and COCO's best 2009" in md and "## Against the field: bbob-biobj and COCO's best 2016" in md
    assert "32 problems on COCO's functions have no section of their own" in md


BIOBJ_INFO_HEAD = re.compile(r"^suite = 'bbob-biobj', algorithm = '([^']+)', indicator = 'hyp', folder = '([^']+)', "
                             r"coco_version = '([^']+)' $")


def test_report_coco_writes_the_biobj_loggers_folder_that_our_reader_checks(cli, tmp_path):
    suite = tmp_path / "s.toml"
    text = 'name = "c"\noutput = "out"\nbudget = 300\nseeds = 2\nrecord_evaluations = true\n'
    problems = [(1, 2, 1), (1, 2, 2), (12, 3, 1), (12, 10, 1)]
    for f, d, i in problems:
        text += f'[[problems]]\nlabel = "b{f}-d{d}-i{i}"\nspec = "bbob-biobj:f={f},dim={d},instance={i}"\n'
    text += '[[optimizers]]\nname = "nsga2"\noptions = { population = 20 }\n'
    suite.write_text(text)
    cli("run", str(suite), "--quiet")
    # A front's recorded evaluations are the same for 1 and 2 threads.
    for t in ("1", "2"):
        cli("tune", "--problem", "bbob-biobj:f=12,dim=3", "--optimizer", "moead", "--budget", "400", "--threads", t,
            "--record-evaluations", "--quiet", "--out", str(tmp_path / f"t{t}"))
    assert (tmp_path / "t1" / "evaluations.csv").read_bytes() == (tmp_path / "t2" / "evaluations.csv").read_bytes()
    coco = tmp_path / "coco" / "nsga2"
    p = cli("report", str(tmp_path / "out"), "--coco", str(tmp_path / "coco"), "--coco-only")
    assert "bbob-biobj" in p.stdout
    folders = {1: "1-separable_1-separable", 12: "1-separable_2-moderate"}  # f12 pairs f2 (separable) and f6 (moderate)
    assert sorted(x.name for x in coco.glob("*.info")) == sorted(f"{v}_hyp.info" for v in folders.values())
    for f, folder in folders.items():
        lines = (coco / f"{folder}_hyp.info").read_text().split("\n")
        m = BIOBJ_INFO_HEAD.match(lines[0])
        assert m and m.group(1) == "nsga2" and m.group(2) == folder
        assert lines[1].startswith("% gaintune nsga2")
        entries = lines[2:]
        dims = sorted({d for ff, d, _ in problems if ff == f})
        assert len(entries) == len(dims)  # one line per (function, dimension)
        for line, d in zip(entries, dims):
            head = f"function = {f:2d}, dim = {d:2d}, bbob-biobj_f{f:02d}_d{d:02d}_hyp.dat, "
            assert line.startswith(head)
            runs = [r.split(":") for r in line[len(head):].split(", ")]
            insts = sorted(i for ff, dd, i in problems if ff == f and dd == d)
            assert [int(i) for i, _ in runs] == [i for i in insts for _ in (1, 2)]  # two seeds each
            blocks = (coco / folder / f"bbob-biobj_f{f:02d}_d{d:02d}_hyp.dat").read_text().split("%\n% index = ")[1:]
            tblocks = (coco / folder / f"bbob-biobj_f{f:02d}_d{d:02d}_hyp.tdat").read_text().split("%\n% index = ")[1:]
            assert len(blocks) == len(tblocks) == len(runs)
            for k, (block, tblock) in enumerate(zip(blocks, tblocks)):
                inst, seed = int(runs[k][0]), 1 + k % 2
                run_dir = next((tmp_path / "out" / "runs").glob(f"b{f}-d{d}-i{inst}/nsga2/*/s{seed}"))
                res = json.loads((run_dir / "result.json").read_text())
                hv_ref = res["f_minus_fopt"] - res["best_f"]  # best_f = -HV, f - f* = HV_ref - HV
                header = block.split("\n")[:3]
                assert header[1] == f"% instance = {inst}, reference value = {hv_ref:.15e}"
                rows = [[float(v) for v in r.split("\t")] for r in block.split("\n")[3:] if r]
                evals = [int(r[0]) for r in rows]
                assert evals[0] == 1 and evals[-1] == 300 and evals == sorted(evals)
                values = [r[1] for r in rows]
                assert values == sorted(values, reverse=True)  # the indicator never grows
                # COCO's indicator at the end against gaintune's own hypervolume of the run (two
                # implementations; COCO rounds objectives to 5e-13): equal where the front reached
                # the region of interest.
                if res["best_f"] < 0:
                    assert values[-1] == pytest.approx(hv_ref + res["best_f"], abs=1e-9)
                assert float(runs[k][1].split("|")[1]) == pytest.approx(values[-1], rel=0.06, abs=1e-12)
                trows = [int(r.split("\t")[0]) for r in tblock.split("\n")[3:] if r]
                assert set(trows) == expected_triggers(300, d) | {300}
                # The final archive: the nondominated recorded evaluations, in the order of evaluation.
                adat = (coco / "archive" / f"bbob-biobj_f{f:02d}_i{inst:02d}_d{d:02d}_nondom_final.adat").read_text()
                archive_blocks = adat.split("% instance = ")[1:]
                lines_a = archive_blocks[k % 2].split("\n")
                assert lines_a[1] == (f"% function evaluation | 2 objectives | {d} variables" if d <= 5 else
                                      "% function evaluation | 2 objectives ")
                assert lines_a[-2] == "% evaluations = 300"
                rows_e = (run_dir / "evaluations.csv").read_text().splitlines()[1:]
                ys = [tuple(float(v) for v in r.split(",")[1:3]) for r in rows_e]
                front = [j + 1 for j, y in enumerate(ys)
                         if not any((z[0] <= y[0] and z[1] <= y[1] and z != y) or (z == y and jj < j) for jj, z in enumerate(ys))]
                assert [int(r.split("\t")[0]) for r in lines_a[2:-2]] == front
