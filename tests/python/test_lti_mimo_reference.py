# The 2 x 2 linear loop (docs/lti.md, "Two-by-two plants") against an independent computation in
# numpy/scipy: Johansson's quadruple tank under one PI/PID per channel, a static decoupler, and a
# full multivariable PI, with and without an input delay. The closed-loop matrix is written out
# here by hand from the loop's equations (the delay by scipy's Pade approximant), the singular
# values of S, T and K S come from numpy's SVD on a dense grid refined by bounded minimisation,
# each loop's phase margin (broken at its plant input, the other closed) by root finding, and the
# sampled steps from scipy's zero-order hold under the documented discrete law.
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy import optimize, signal
from scipy.interpolate import pade as scipy_pade

DATA = Path(__file__).resolve().parents[1] / "data" / "lti"
TANK = DATA / "quadruple_tank_ss.toml"
GRID = "dt=0.5,horizon=600"


def plant(path):
    p = tomllib.loads(Path(path).read_text())
    return np.array(p["A"], float), np.array(p["B"], float), np.array(p["C"], float), float(p.get("delay", 0.0))


def decoupler(A, B, C, mimo):
    return np.linalg.inv(C @ np.linalg.solve(-A, B)) if mimo == "decoupled" else np.eye(2)


def gains(mimo, controller, x):
    """(Kp, Ki, Kd, Tf) as 2 x 2 matrices and filter times (diagonal blocks: N = 10)."""
    if mimo == "full":
        return np.array(x[0:4]).reshape(2, 2), np.array(x[4:8]).reshape(2, 2), np.zeros(2), np.zeros(2)
    per = 3 if controller == "pid" else 2
    kp = np.array([x[0], x[per]])
    ki = np.array([x[1], x[per + 1]])
    kd = np.array([x[2], x[per + 2]]) if per == 3 else np.zeros(2)
    tf = np.where(kd > 0, kd / (kp * 10.0), 0.0)
    return np.diag(kp), np.diag(ki), kd, tf


def K_of(w, mimo, controller, x, W):
    Kp, Ki, kd, tf = gains(mimo, controller, x)
    s = 1j * w
    if mimo == "full":
        return Kp + Ki / s
    d = np.diag([Kp[i, i] + Ki[i, i] / s + (kd[i] * s / (1 + s * tf[i]) if kd[i] > 0 else 0) for i in range(2)])
    return W @ d


def G_of(w, A, B, C, delay):
    return C @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) * np.exp(-1j * w * delay)


def closed_loop_matrix(A, B, C, delay, mimo, controller, x, W, order=6):
    """States: plant x, the Pade states of each input, the integrators z (z' = e), the derivative
    filters f (f' = (e - f) / Tf: kd s / (1 + s Tf) e = kd (e - f) / Tf). u_c = W (Kp e + Ki z
    + kd (e - f) / Tf) for the blocks, Kp e + Ki z for full; e = -C x."""
    Kp, Ki, kd, tf = gains(mimo, controller, x)
    n = A.shape[0]
    if delay > 0:
        # e^{-sL} ~ Q(-sL) / Q(sL): scipy's Pade of e^{-x} in x = sL
        taylor = [(-1) ** k / math.factorial(k) for k in range(2 * order + 1)]
        pn, pd = scipy_pade(taylor, order)
        num = [c * delay ** k for k, c in enumerate(pn.coeffs[::-1])][::-1]
        den = [c * delay ** k for k, c in enumerate(pd.coeffs[::-1])][::-1]
        Ad, Bd, Cd, Dd = signal.tf2ss(num, den)
    else:
        Ad, Bd, Cd, Dd = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    m = Ad.shape[0]
    deriv = [i for i in range(2) if kd[i] > 0]
    nz = 2 if (mimo == "full" and np.any(Ki != 0)) or mimo != "full" else 0
    if mimo != "full":
        integ = [i for i in range(2) if Ki[i, i] > 0]
    else:
        integ = [0, 1] if nz else []
    N = n + 2 * m + len(integ) + len(deriv)
    # u_c = Mx x + Mz z + Mf f (e = -C x)
    ix, iq, iz, i_f = 0, n, n + 2 * m, n + 2 * m + len(integ)
    Mx = np.zeros((2, N))
    Wm = np.eye(2) if mimo == "full" else W
    kpd = Kp.copy()
    for i in deriv:
        kpd[i, i] += kd[i] / tf[i]
    Mx[:, ix:ix + n] = -(Wm @ kpd @ C) if mimo != "full" else -(Kp @ C)
    for j, i in enumerate(integ):
        Mx[:, iz + j] += (Wm @ Ki)[:, i] if mimo != "full" else Ki[:, i]
    for j, i in enumerate(deriv):
        Mx[:, i_f + j] += -(Wm[:, i] * kd[i] / tf[i])
    # the delay: u = Cd q_j + Dd u_c,j per input; q_j' = Ad q_j + Bd u_c,j
    U = np.zeros((2, N))
    M = np.zeros((N, N))
    for j in range(2):
        sl = slice(iq + j * m, iq + (j + 1) * m)
        if m:
            M[sl, :] += np.outer(Bd[:, 0], Mx[j])
            M[sl, sl] += Ad
            U[j, sl] += Cd[0]
        U[j] += Dd[0, 0] * Mx[j]
    M[ix:ix + n, :] += B @ U
    M[ix:ix + n, ix:ix + n] += A
    for j, i in enumerate(integ):
        M[iz + j, ix:ix + n] = -C[i]
    for j, i in enumerate(deriv):
        M[i_f + j, ix:ix + n] = -C[i] / tf[i]
        M[i_f + j, i_f + j] = -1.0 / tf[i]
    return M


def frequency_reference(A, B, C, delay, mimo, controller, x, W, theta):
    ws = np.logspace(math.log10(1e-3 / theta), math.log10(1e3 / theta), 20000)

    def parts(w):
        G, K = G_of(w, A, B, C, delay), K_of(w, mimo, controller, x, W)
        S = np.linalg.inv(np.eye(2) + G @ K)
        return S, np.eye(2) - S, K @ S

    def peak(j):
        v = np.array([np.linalg.svd(parts(w)[j], compute_uv=False)[0] for w in ws])
        k = int(np.argmax(v))
        lo, hi = ws[max(k - 1, 0)], ws[min(k + 1, len(ws) - 1)]
        r = optimize.minimize_scalar(lambda lw: -np.linalg.svd(parts(math.exp(lw))[j], compute_uv=False)[0],
                                     bounds=(math.log(lo), math.log(hi)), method="bounded", options={"xatol": 1e-12})
        return max(v[k], -r.fun)

    def loop(i, w):
        G, K = G_of(w, A, B, C, delay), K_of(w, mimo, controller, x, W)
        return 1.0 / np.linalg.inv(np.eye(2) + K @ G)[i, i] - 1.0

    pms = []
    for i in range(2):
        mag = np.array([abs(loop(i, w)) for w in ws]) - 1.0
        for k in np.nonzero(np.sign(mag[:-1]) != np.sign(mag[1:]))[0]:
            wc = math.exp(optimize.brentq(lambda lw: abs(loop(i, math.exp(lw))) - 1.0, math.log(ws[k]), math.log(ws[k + 1]), xtol=1e-14))
            ph = 180.0 + math.degrees(np.angle(loop(i, wc)))
            pms.append(ph - 360.0 if ph > 180.0 else ph)
    Kp, _, kd, tf = gains(mimo, controller, x)
    k_inf = Kp if mimo == "full" else W @ np.diag([Kp[i, i] + (kd[i] / tf[i] if kd[i] > 0 else 0.0) for i in range(2)])
    # S -> I and K S -> K(inf) as w -> inf (a strictly proper plant): the suprema include the limits
    return {"ms": max(peak(0), 1.0), "mt": peak(1), "cs_peak": max(peak(2), np.linalg.svd(k_inf, compute_uv=False)[0]), "pm": min(pms)}


def sampled_reference(A, B, C, delay, mimo, controller, x, W, dt, horizon):
    Kp, Ki, kd, tf = gains(mimo, controller, x)
    Ad, Bd, _, _, _ = signal.cont2discrete((A, B, C, np.zeros((2, 2))), dt, method="zoh")
    n, d = int(round(horizon / dt)), int(round(delay / dt))
    ad = np.where(kd > 0, tf / (tf + dt), 0.0)
    bd = np.where(kd > 0, kd / (tf + dt), 0.0)

    def run(r, load):
        xs = np.zeros(A.shape[0])
        line = [np.zeros(2)] * d
        z, deriv, y_prev = np.zeros(2), np.zeros(2), np.zeros(2)
        ys, us = [], []
        for k in range(n + 1):
            y = C @ xs
            e = r - y
            if mimo == "full":
                u = Kp @ e + z
                z = z + Ki @ e * dt
            else:
                if k > 0:
                    deriv = ad * deriv - bd * (y - y_prev)
                v = np.diag(Kp) * (r - y) + z + deriv  # b = 1
                z = z + np.diag(Ki) * dt * e
                u = W @ v
            y_prev = y
            ys.append(y)
            us.append(u)
            vin = u + load
            if d:
                line = line + [vin]
                vin = line.pop(0)
            xs = Ad @ xs + Bd @ vin
        return np.array(ys), np.array(us)

    t = np.arange(n + 1) * dt
    out = {"iae_setpoint": 0.0, "overshoot": 0.0, "interaction": 0.0, "peak_u": 0.0, "iae_load": 0.0, "peak_load": 0.0,
           "settling_time": 0.0}
    for i in range(2):
        y, u = run(np.eye(2)[i], np.zeros(2))
        out["iae_setpoint"] += np.abs(np.eye(2)[i] - y).sum() * dt
        out["overshoot"] = max(out["overshoot"], 100 * max(0.0, (y[:, i] - 1.0).max()))
        out["interaction"] = max(out["interaction"], np.abs(y[:, 1 - i]).max())
        out["peak_u"] = max(out["peak_u"], np.abs(u).max())
        outside = np.nonzero(np.abs(y[:, i] - 1.0) > 0.02)[0]
        out["settling_time"] = max(out["settling_time"], t[outside[-1]] if len(outside) else 0.0)
        yl, _ = run(np.zeros(2), np.eye(2)[i])
        out["iae_load"] += np.abs(yl).sum() * dt
        out["peak_load"] = max(out["peak_load"], np.abs(yl).max())
    return out


def delayed_tank(tmp_path, delay):
    f = tmp_path / "tank_delay.toml"
    f.write_text(TANK.read_text() + f"delay = {delay}\n")
    return f


CASES = [  # (mimo, controller, delay, point)
    ("diagonal", "pi", 0.0, {"kp1": 3.0, "ki1": 0.1, "kp2": 2.7, "ki2": 0.0675}),  # Johansson's decentralised PI
    ("diagonal", "pid", 0.0, {"kp1": 3.0, "ki1": 0.1, "kd1": 4.0, "kp2": 2.7, "ki2": 0.0675, "kd2": 3.0}),
    ("decoupled", "pi", 0.0, {"kp1": 1.2, "ki1": 0.05, "kp2": 1.0, "ki2": 0.03}),
    ("full", "pi", 0.0, {"kp11": 2.0, "kp12": -0.5, "kp21": -0.4, "kp22": 2.0, "ki11": 0.06, "ki12": -0.01, "ki21": -0.02, "ki22": 0.05}),
    ("diagonal", "pi", 5.0, {"kp1": 1.5, "ki1": 0.05, "kp2": 1.2, "ki2": 0.03}),
]


@pytest.mark.parametrize("mimo,controller,delay,point", CASES, ids=[f"{c[0]}-{c[1]}-L{c[2]}" for c in CASES])
def test_two_by_two_metrics_match_an_independent_computation(mimo, controller, delay, point, cli, tmp_path):
    path = delayed_tank(tmp_path, delay) if delay else TANK
    spec = f"lti:plant={path},mimo={mimo},controller={controller},kp_max=10,ki_max=1,{GRID}" + (",kd_max=10" if controller == "pid" else "")
    f = tmp_path / "points.json"
    f.write_text(json.dumps([point]))
    got = json.loads(cli("simulate", "--problem", spec, "--points", str(f)).stdout.splitlines()[0])
    m = got["metrics"]
    assert got["status"] == "ok"
    A, B, C, _ = plant(TANK)
    x = list(point.values())
    W = decoupler(A, B, C, mimo)
    theta = max(1 / abs(p) for p in np.linalg.eigvals(A)) + delay
    M = closed_loop_matrix(A, B, C, delay, mimo, controller, x, W)
    poles = np.linalg.eigvals(M)
    assert m["rhp_poles"] == 0 and poles.real.max() < 0
    assert m["spectral_abscissa"] == pytest.approx(poles.real.max(), rel=1e-6)
    assert m["damping_min"] == pytest.approx(min(-p.real / abs(p) for p in poles), rel=1e-6)
    ref = frequency_reference(A, B, C, delay, mimo, controller, x, W, theta)
    for key in ("ms", "mt", "cs_peak", "pm"):
        assert m[key] == pytest.approx(ref[key], rel=5e-3), key
    steps = sampled_reference(A, B, C, delay, mimo, controller, x, W, 0.5, 600.0)
    for key, v in steps.items():
        assert m[key] == pytest.approx(v, rel=1e-9, abs=1e-12), key


def test_a_two_by_two_suite_tunes_the_quadruple_tank(cli, tmp_path):
    # Decentralised PI by CMA-ES to least load IAE with Ms < 1.6 and coupling below 0.2: better
    # than Johansson's hand tuning, every requirement met.
    spec = f"lti:plant={TANK},mimo=diagonal,controller=pi,kp_max=10,ki_max=1,require=ms<1.6+interaction<0.2"
    out = tmp_path / "run"
    cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "600", "--seed", "1", "--out", str(out), "--quiet")
    best = json.loads((out / "result.json").read_text())
    assert best["best_violation"] == 0.0
    f = tmp_path / "points.json"
    f.write_text(json.dumps([dict(zip(["kp1", "ki1", "kp2", "ki2"], best["best_x"])), {"kp1": 3.0, "ki1": 0.1, "kp2": 2.7, "ki2": 0.0675}]))
    tuned, hand = (json.loads(line) for line in cli("simulate", "--problem", spec, "--points", str(f)).stdout.splitlines())
    assert tuned["metrics"]["ms"] < 1.6 and tuned["metrics"]["interaction"] < 0.2
    assert tuned["metrics"]["iae_load"] < 0.5 * hand["metrics"]["iae_load"]


@pytest.mark.parametrize("text,message", [
    ("A = [[-1, 0], [0, -2]]\nB = [[1, 0], [0, 1]]\nC = [[1, 0], [0, 1]]\nD = [[0, 0], [0, 1]]\n", "key 'D': direct feedthrough"),
    ("A = [[-1, 0], [0, -2]]\nB = [[1, 0], [0, 1]]\nC = [[1, 0], [0, 1]]\nD = [[0, 0]]\n", "key 'D': must be 2 x 2"),
    ("A = [[-1, 0], [0, -2]]\nB = [[1, 0, 1], [0, 1, 1]]\nC = [[1, 0], [0, 1]]\n", "a 2 x 3 plant; one input and one output, or two and two"),
    ("A = [[-1, 0], [0, -2]]\nB = [[1, 0], [0, 1]]\nC = [[1, 0], [0, -1]]\n", "channel 2 of"),
])
def test_bad_two_by_two_plants_are_one_line_errors(text, message, cli, tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    p = cli("simulate", "--problem", f"lti:plant={f},kp_max=1,ki_max=1,kd_max=1", check=False)
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1, p.stderr
