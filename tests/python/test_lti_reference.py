# The linear-loop problem lti: against an independent computation (issue 31 item 5; docs/lti.md):
# numpy/scipy evaluate the same loops from their definitions — the frequency response on a dense
# grid with the delay exact, the margins and peaks by root finding and bounded minimisation, the
# closed-loop poles from the characteristic polynomial with scipy's own Pade approximant, and the
# sampled responses with scipy's zero-order hold of scipy's own realisation (tf2ss) under the
# documented discrete PID law — and compare with `gaintune simulate --points`.
import json
import math

import numpy as np
import pytest
from scipy import optimize, signal
from scipy.interpolate import pade as scipy_pade

# (spec, points): plants of every kind the issue names — a delay, a right-half-plane zero, an
# integrating plant, a lightly damped plant, an unstable plant — and points of the box.
LOOPS = [
    ("lti:num=1,den=1+4+6+4+1,controller=pid,dt=0.01,horizon=30", [(2.4, 0.76, 1.9), (1.0, 0.4, 0.5)]),
    ("lti:num=1,den=10+1,delay=1,controller=pi,dt=0.01,horizon=60", [(3.0, 0.4), (6.0, 0.9)]),
    ("lti:num=-1+1,den=1+3+3+1,controller=pi,dt=0.01,horizon=40", [(0.5, 0.3), (0.2, 0.2)]),
    ("lti:num=1,den=1+1+0,controller=pid,dt=0.01,horizon=40,kp_max=10,ki_max=5,kd_max=5", [(1.0, 0.1, 0.5), (3.0, 0.5, 1.0)]),
    ("lti:num=1,den=1+0.2+1,controller=pid,dt=0.005,horizon=40,kp_max=10,ki_max=10,kd_max=10", [(0.5, 0.5, 1.0), (2.0, 1.0, 2.0)]),
    ("lti:num=1,den=1+1-2,controller=pid,dt=0.005,horizon=20,kp_max=20,ki_max=20,kd_max=10", [(5.0, 2.0, 1.0), (8.0, 4.0, 2.0)]),
    ("lti:num=1,den=1+2+1,delay=0.5,controller=pid,dt=0.005,horizon=30", [(1.2, 0.6, 0.4)]),
    ("lti:num=1+2,den=1+3+3+1,controller=pi,dt=0.01,horizon=30,kp_max=10,ki_max=10", [(1.0, 1.0), (3.0, 2.0)]),
    ("lti:num=1,den=0.015625+0.234375+0.984375+1.875+1,controller=pid,dt=0.01,horizon=30", [(3.0, 2.0, 0.5)]),
    ("lti:num=1,den=1+0,delay=0.2,controller=pi,dt=0.002,horizon=20,kp_max=10,ki_max=10", [(2.0, 0.5), (4.0, 1.0)]),
    ("lti:num=1,den=1+8+28+56+70+56+28+8+1,controller=pi,dt=0.02,horizon=100", [(0.5, 0.1)]),
    # the actuator: saturation with the automatic tracking time, and a rate limit with a given one
    ("lti:num=1,den=1+2+1,controller=pi,kp_max=10,ki_max=10,dt=0.01,horizon=30,u_max=1.2", [(2.0, 1.0), (4.0, 2.0)]),
    ("lti:num=1,den=1+4+6+4+1,controller=pid,dt=0.01,horizon=40,u_max=2,rate_max=3,tt=1.5", [(2.4, 0.76, 1.9)]),
    # two degrees of freedom: set-point weights b (proportional) and c (derivative) tuned
    ("lti:num=1,den=1+4+6+4+1,controller=pid2,dt=0.01,horizon=40", [(2.4, 0.76, 1.9, 0.5, 0.3), (1.2, 0.5, 1.3, 1.0, 1.0)]),
    # biproper plants (direct feedthrough: the sampled loop solves the algebraic loop each step):
    # (s + 2)/(s + 1), a right-half-plane zero (1 - s)/(s + 2), a second-order one under PID, and
    # one with a saturated actuator
    ("lti:num=1+2,den=1+1,controller=pi,dt=0.01,horizon=20,kp_max=5,ki_max=5", [(1.0, 1.0), (3.0, 0.5)]),
    ("lti:num=-1+1,den=1+2,controller=pi,dt=0.01,horizon=30,kp_max=5,ki_max=5", [(0.3, 0.5), (0.5, 0.8)]),
    ("lti:num=1+3+1,den=1+2+1,controller=pid,dt=0.01,horizon=20,kp_max=5,ki_max=5,kd_max=2", [(0.5, 1.0, 0.2)]),
    ("lti:num=1+2,den=1+1,controller=pi,dt=0.01,horizon=20,kp_max=5,ki_max=5,u_max=0.6", [(1.0, 1.0)]),
    # transfer-function blocks: a lead-lag and a second-order controller (with an integrator: a0 = 0)
    ("lti:num=1,den=1+4+6+4+1,controller=leadlag,dt=0.01,horizon=60", [(3.0, 2.0, 10.0), (1.0, 0.5, 0.1)]),
    ("lti:num=1,den=1+2+1,delay=0.3,controller=tf2,dt=0.01,horizon=30", [(0.2, 1.0, 0.4, 2.0, 0.0), (0.0, 0.5, 0.8, 1.5, 0.3)]),
]


def theta_of(num, den, delay):
    r = np.roots(den)
    slow = max((1 / abs(p) for p in r if abs(p) > 0), default=1.0)
    return slow + delay


def general_controller(x, kv, num, den, delay):
    """(num_c, den_c) of leadlag and tf2, or None for the PID form."""
    if kv["controller"] == "leadlag":
        k, t1, t2 = x
        return [k * t1, k], [t2, 1.0]
    if kv["controller"] == "tf2":
        t = theta_of(num, den, delay)
        b2, b1, b0, a1, a0 = x
        return list(np.trim_zeros([b2 * t * t, b1 * t, b0], "f")) or [0.0], [t * t, a1 * t, a0]
    return None


def params(spec):
    kv = dict(item.split("=", 1) for item in spec.split(":", 1)[1].split(","))
    num = [float(v) for v in kv["num"].replace("-", "+-").split("+") if v]
    den = [float(v) for v in kv["den"].replace("-", "+-").split("+") if v]
    return kv, np.array(num), np.array(den), float(kv.get("delay", 0.0))


def controller(x, kv):
    kp, ki = x[0], x[1]
    kd = x[2] if kv["controller"] in ("pid", "pid2") else 0.0
    N = float(kv.get("N", 10.0))
    tf = kd / (kp * N) if kd > 0 and kp > 0 else 0.0
    return kp, ki, (kd if kp > 0 else 0.0), tf


def loop_functions(spec, x):
    kv, num, den, delay = params(spec)
    general = general_controller(x, kv, num, den, delay)
    kp, ki, kd, tf = controller(x, kv) if general is None else (0.0, 0.0, 0.0, 0.0)

    def C(w):
        s = 1j * w
        if general is not None:
            return np.polyval(general[0], s) / np.polyval(general[1], s)
        return kp + ki / s + (kd * s / (1 + s * tf) if kd > 0 else 0.0)

    def P(w):
        s = 1j * w
        return np.polyval(num, s) / np.polyval(den, s) * np.exp(-1j * w * delay)
    return P, C, kv, num, den, delay, (kp, ki, kd, tf)


def frequency_reference(spec, x):
    P, C, kv, num, den, delay, (kp, ki, kd, tf) = loop_functions(spec, x)
    L = lambda w: P(w) * C(w)
    w = np.logspace(-5, 4, 400001)
    l = L(w)
    S, T = 1 / (1 + l), l / (1 + l)

    def peak(f):
        i = int(np.argmax(f(w)))
        r = optimize.minimize_scalar(lambda lw: -f(np.exp(lw)), bounds=(math.log(w[max(i - 1, 0)]), math.log(w[min(i + 1, len(w) - 1)])),
                                     method="bounded", options={"xatol": 1e-12})
        return max(-r.fun, f(w[i]))
    out = {"ms": peak(lambda v: np.abs(1 / (1 + L(v)))), "mt": peak(lambda v: np.abs(L(v) / (1 + L(v)))),
           "cs_peak": peak(lambda v: np.abs(C(v) / (1 + L(v))))}
    mag = np.abs(l) - 1
    pms, dms = [], []
    for i in np.nonzero(np.sign(mag[:-1]) != np.sign(mag[1:]))[0]:
        wc = optimize.brentq(lambda v: abs(L(v)) - 1, w[i], w[i + 1], xtol=1e-14, rtol=1e-14)
        pm = 180 + math.degrees(np.angle(L(wc)))
        pm = pm - 360 if pm > 180 else pm
        pms.append((pm, wc))
        dms.append(max(0.0, math.radians(pm)) / wc)
    out["pm"], out["wc"] = min(pms) if pms else (math.inf, 0.0)
    out["dm"] = min(dms) if dms else math.inf
    gms = []
    im = l.imag
    for i in np.nonzero(np.sign(im[:-1]) != np.sign(im[1:]))[0]:
        if l.real[i] + l.real[i + 1] < 0:
            wx = optimize.brentq(lambda v: L(v).imag, w[i], w[i + 1], xtol=1e-14, rtol=1e-14)
            g = -1 / L(wx).real
            if g > 0:
                gms.append(g)
    out["gm"] = min(gms, key=lambda g: abs(math.log(g))) if gms else math.inf
    # bandwidth: first w with |T| < |T(0)| / sqrt 2 (T(0) = 1 with an integrator in the loop)
    general = general_controller(x, kv, num, den, delay)
    c0 = kp if general is None else (general[0][-1] / general[1][-1] if general[1][-1] != 0 else math.inf)
    integrating = ki > 0 or den[-1] == 0 or c0 == math.inf
    g0 = np.polyval(num, 0) / np.polyval(den, 0) if den[-1] != 0 else math.inf
    t0 = 1.0 if integrating else abs(g0 * c0 / (1 + g0 * c0))
    below = np.nonzero(np.abs(T) < t0 / math.sqrt(2))[0]
    lo = 1e-3 / 1.0
    below = below[w[below] > 1e-3 * 0.01]
    if len(below):
        i = below[0]
        out["bandwidth"] = optimize.brentq(lambda v: abs(L(v) / (1 + L(v))) - t0 / math.sqrt(2), w[i - 1], w[i], xtol=1e-14)
    return out


def poles_reference(spec, x):
    P, C, kv, num, den, delay, (kp, ki, kd, tf) = loop_functions(spec, x)
    general = general_controller(x, kv, num, den, delay)
    if general is not None:
        num_c, den_c = general
    elif ki > 0 and kd > 0:
        num_c, den_c = [kd + kp * tf, kp + ki * tf, ki], [tf, 1, 0]
    elif ki > 0:
        num_c, den_c = [kp, ki], [1, 0]
    elif kd > 0:
        num_c, den_c = [kp * tf + kd, kp], [tf, 1]
    else:
        num_c, den_c = [kp], [1]
    order = int(kv.get("pade", 6))
    if delay > 0:  # scipy's Pade of e^(-x) from its Taylor series, x = s L
        p, q = scipy_pade([(-1) ** k / math.factorial(k) for k in range(2 * order + 1)], order)
        qn = [c * delay ** k for k, c in zip(range(order, -1, -1), p.coeffs)]
        qd = [c * delay ** k for k, c in zip(range(order, -1, -1), q.coeffs)]
    else:
        qn, qd = [1.0], [1.0]
    chr_ = np.polyadd(np.polymul(np.polymul(den, den_c), qd), np.polymul(np.polymul(num, num_c), qn))
    r = np.roots(chr_)
    return {"spectral_abscissa": r.real.max(), "damping_min": min(-p.real / abs(p) if abs(p) > 0 else 0.0 for p in r)}


def sampled_reference(spec, x):
    """The documented discrete law on scipy's ZOH of scipy's realisation."""
    P, C, kv, num, den, delay, (kp, ki, kd, tf) = loop_functions(spec, x)
    dt, horizon = float(kv["dt"]), float(kv["horizon"])
    b = float(kv.get("b", 1.0))
    c = 0.0
    if kv["controller"] == "pid2":
        b, c = x[3], x[4]
    A, B, Cm, D = signal.tf2ss(num, den)
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, Cm, D), dt, method="zoh")
    general = general_controller(x, kv, num, den, delay)
    if general is not None:  # the block's own realisation by scipy, held over each step
        Ac, Bc, Cc, Dc = signal.tf2ss(*general)
        Acd, Bcd, Ccd, Dcd, _ = signal.cont2discrete((Ac, Bc, Cc, Dc), dt, method="zoh")
    n, d = int(round(horizon / dt)), int(round(delay / dt))
    ad = tf / (tf + dt) if kd > 0 else 0.0
    bd = kd / (tf + dt) if kd > 0 else 0.0
    u_max = float(kv.get("u_max", 0)) or math.inf
    rate = float(kv.get("rate_max", 0)) or math.inf
    limited = u_max < math.inf or rate < math.inf
    tt = float(kv.get("tt", -1))
    if limited and tt < 0 and ki > 0:  # Astrom & Hagglund: sqrt(Ti Td), or Ti without derivative action
        ti, td = kp / ki, (kd / kp if kp > 0 else 0.0)
        tt = math.sqrt(ti * td) if td > 0 else ti
    tt = max(tt, 0.0)

    def run(r, load):
        xs = np.zeros(A.shape[0])
        line = [0.0] * d
        integral = deriv = y_prev = u_prev = 0.0
        xc = np.zeros(Acd.shape[0]) if general is not None else None
        ys, us = [], []
        for k in range(n + 1):
            y = float(Cd @ xs) + Dd[0, 0] * load  # the load enters at the plant input
            if Dd[0, 0] != 0:  # direct feedthrough: y = y0 + D u(y), solved as an equation
                y0 = y

                def u_of(yv):  # the law's output for the output yv (no state changes)
                    ev = r - yv
                    if general is not None:
                        return float(Ccd @ xc + Dcd[0, 0] * ev) if xc.size else float(Dcd[0, 0] * ev)
                    dv = ad * deriv - bd * (yv - y_prev) if k > 0 else (bd * (c * r - yv) if c != 0 else deriv)
                    uv = kp * (b * r - yv) + integral + dv
                    if limited:
                        uv = min(max(min(max(uv, u_prev - rate * dt), u_prev + rate * dt), -u_max), u_max)
                    return uv
                y = optimize.brentq(lambda yv: yv - y0 - Dd[0, 0] * u_of(yv), -1e6, 1e6, xtol=1e-15, rtol=1e-15)
            e = r - y
            if general is not None:  # the block's sampled state space
                u = float(Ccd @ xc + Dcd[0, 0] * e) if xc.size else float(Dcd[0, 0] * e)
                if xc.size:
                    xc = Acd @ xc + Bcd[:, 0] * e
            else:  # the PID form
                if k > 0:
                    deriv = ad * deriv - bd * (y - y_prev)
                elif c != 0:  # D acts on c r - y, which steps at t = 0 (from rest)
                    deriv = bd * (c * r - y)
                u = kp * (b * r - y) + integral + deriv
                if limited:
                    v0 = u
                    u = min(max(u, u_prev - rate * dt), u_prev + rate * dt)
                    u = min(max(u, -u_max), u_max)
                    integral += ki * dt * e + (dt / tt * (u - v0) if tt > 0 else 0.0)
                    u_prev = u
                else:
                    integral += ki * dt * e
            y_prev = y
            ys.append(y)
            us.append(u)
            v = u + load
            if d:
                line.append(v)
                v = line.pop(0)
            xs = Ad @ xs + Bd[:, 0] * v
        return np.array(ys), np.array(us)
    t = np.arange(n + 1) * dt
    y, u = run(1.0, 0.0)
    yl, _ = run(0.0, 1.0)
    c0 = kp if general is None else (general[0][-1] / general[1][-1] if general[1][-1] != 0 else math.inf)
    integrating = ki > 0 or den[-1] == 0 or c0 == math.inf
    g0 = num[-1] / den[-1] if den[-1] != 0 else math.inf
    final = 1.0 if integrating else g0 * c0 / (1 + g0 * c0)
    t10 = t[np.argmax(y / final >= 0.1)]
    t90 = t[np.argmax(y / final >= 0.9)]
    outside = np.nonzero(np.abs(y - final) > 0.02 * abs(final))[0]
    return {"iae_setpoint": np.abs(1 - y).sum() * dt, "itae_setpoint": (t * np.abs(1 - y)).sum() * dt,
            "overshoot": 100 * max(0.0, (y - final).max() / abs(final)), "rise_time": t90 - t10,
            "settling_time": t[outside[-1]] if len(outside) else 0.0, "peak_u": np.abs(u).max(),
            "iae_load": np.abs(yl).sum() * dt, "peak_load": np.abs(yl).max()}


def gaintune_points(cli, tmp_path, spec, points):
    kind = spec.split("controller=")[1].split(",")[0] if "controller=" in spec else "pid"
    names = {"leadlag": ["k", "T1", "T2"], "tf2": ["b2", "b1", "b0", "a1", "a0"],
             "sf": ["k1", "k2", "k3", "k4", "k5", "k6", "k7", "k8"]}.get(kind, ["kp", "ki", "kd", "b", "c"])[:len(points[0])]
    f = tmp_path / "points.json"
    f.write_text(json.dumps([dict(zip(names, p)) for p in points]))
    out = cli("simulate", "--problem", spec, "--points", str(f)).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


@pytest.mark.parametrize("spec,points", LOOPS, ids=[s.split(":", 1)[1][:40] for s, _ in LOOPS])
def test_lti_metrics_match_an_independent_computation(spec, points, cli, tmp_path):
    for x, got in zip(points, gaintune_points(cli, tmp_path, spec, points)):
        m = got["metrics"]
        assert got["status"] == "ok", (spec, x, got["status"])
        assert m["rhp_poles"] == 0
        ref = frequency_reference(spec, x)
        for key in ("ms", "mt", "cs_peak", "pm", "wc", "dm", "gm", "bandwidth"):
            if key not in ref:
                continue
            want, have = ref[key], m[key]
            if want == math.inf:
                assert have is None, (spec, x, key, have)  # +inf is written as null (docs/lti.md)
            else:
                assert have == pytest.approx(want, rel=5e-3, abs=1e-9), (spec, x, key)
        for key, want in poles_reference(spec, x).items():
            assert m[key] == pytest.approx(want, rel=1e-6, abs=1e-9), (spec, x, key)
        for key, want in sampled_reference(spec, x).items():
            assert m[key] == pytest.approx(want, rel=1e-7, abs=1e-9), (spec, x, key)


def test_the_sampled_step_is_the_continuous_one_to_the_discretisation(cli, tmp_path):
    # 1/(s+1)^4 under a PI at dt = 0.01: the sampled loop's set-point IAE within 1 % of the
    # continuous closed loop's (scipy.signal.step of P C / (1 + P C)): the discrete integral and
    # the zero-order hold are O(dt).
    spec = "lti:num=1,den=1+4+6+4+1,controller=pi,dt=0.01,horizon=40"
    x = (0.8, 0.35)
    got = gaintune_points(cli, tmp_path, spec, [x])[0]["metrics"]
    num_l = np.polymul([1.0], [x[0], x[1]])
    den_l = np.polymul([1, 4, 6, 4, 1], [1, 0])
    t = np.linspace(0, 40, 40001)
    _, y = signal.step((num_l, np.polyadd(den_l, num_l)), T=t)
    iae = np.trapz(np.abs(1 - y), t)
    assert got["iae_setpoint"] == pytest.approx(iae, rel=1e-2)


def test_unstable_loops_are_found_and_penalised(cli, tmp_path):
    # 1/(s+1)^4 with kp beyond the ultimate gain 4: unstable, by Nyquist and by the poles.
    got = gaintune_points(cli, tmp_path, "lti:controller=pi,kp_max=20,ki_max=5", [(6.0, 0.5)])[0]
    m = got["metrics"]
    assert got["status"] == "unstable" and m["rhp_poles"] == 2 and m["spectral_abscissa"] > 0
    assert 1e6 <= m["cost"] < 1.01e6
    assert m["ms"] == m["iae_setpoint"] == 1e6 and m["pm"] == -180 and m["gm"] == 0  # the documented penalty values
    # The unstable plant 1/((s-1)(s+2)) under too small a gain: its open-loop pole stays.
    got = gaintune_points(cli, tmp_path, "lti:den=1+1-2,controller=pi,kp_max=20,ki_max=20", [(1.0, 0.5)])[0]
    assert got["status"] == "unstable" and got["metrics"]["rhp_poles"] >= 1


@pytest.mark.parametrize("spec,message", [
    ("lti:num=1+2+3,den=1+1", "problem lti: num has degree 2, den 1: the plant is improper (deg num > deg den); it must be proper"),
    ("lti:num=1+1,den=1+1,delay=0.5", "problem lti: delay: a biproper plant (deg num = deg den, direct feedthrough) with a delay is not supported"),
    ("lti:num=2,den=1", "problem lti: den: a static gain (deg den = 0) has no dynamics to control"),
    ("lti:num=0+1,den=1+1", "problem lti: num: the leading coefficient is 0"),
    ("lti:num=1,den=1+nan", "problem lti: den: 'nan' is not a finite number"),
    ("lti:num=1,den=1+x", "problem lti: den: 'x' is not a finite number"),
    ("lti:num=1,den=", "problem lti: den: empty"),
    ("lti:num=1+0,den=1+1+1", "problem lti: num: a zero at s = 0"),
    ("lti:num=1,den=1+1,controller=pi", "has no ultimate point (its phase never reaches -180 degrees): give the bounds kp_max, ki_max"),
    ("lti:num=1,den=1-1,controller=pi", "has no ultimate point (it is unstable)"),
    ("lti:num=1,den=1+0,delay=0.15,dt=0.1,horizon=10,controller=pi,kp_max=1,ki_max=1", "problem lti: delay with dt"),
    ("lti:num=1,den=1+1,controller=pi,N=5,kp_max=1,ki_max=1", "parameter 'N' does not apply here (it applies to controller=pid, pid2)"),
    ("lti:num=1,den=1+1+1+1+1+1+1+1+1+1,kp_max=1,ki_max=1,kd_max=1", "problem lti: den: a plant of order 9; at most 8"),
])
def test_bad_lti_specs_are_one_line_errors(spec, message, cli, tmp_path):
    p = cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "10", "--out", str(tmp_path / "r"), check=False)
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1, p.stderr
    assert not (tmp_path / "r").exists()


def test_requirements_on_margins_tune_like_pidtune(cli, tmp_path):
    # pidtune-like: the least load IAE with pm > 60 and ms < 1.4 on 1/(s+1)^4; the margins hold
    # at the optimum, which is better than the Ziegler-Nichols point's IAE yet more robust.
    spec = "lti:controller=pid,require=pm>60+ms<1.4"
    cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "1500", "--seed", "1", "--out", str(tmp_path / "r"))
    d = json.loads((tmp_path / "r" / "result.json").read_text())
    assert d["best_violation"] == 0.0
    best = d["closed_loop"]["best"]["metrics"]
    zn = d["closed_loop"]["references"]["zn"]["metrics"]
    assert best["pm"] > 60 and best["ms"] < 1.4 and zn["ms"] > 1.4
    # The gain margin of 1/(s+1)^4 under PID is finite; with gm> on a loop without a phase
    # crossover (+inf) the requirement holds.
    x = dict(zip(["kp", "ki", "kd"], d["best_x"]))
    f = tmp_path / "p.json"
    f.write_text(json.dumps([x]))
    got = json.loads(cli("simulate", "--problem", spec, "--points", str(f)).stdout)
    assert got["metrics"]["cost"] == d["best_f"]
    first = cli("tune", "--problem", "lti:num=1,den=1+1,controller=pi,kp_max=10,ki_max=10,require=gm>3", "--optimizer", "cmaes",
                "--budget", "200", "--out", str(tmp_path / "g"))
    g = json.loads((tmp_path / "g" / "result.json").read_text())
    assert g["best_violation"] == 0.0 and g["closed_loop"]["best"]["metrics"]["gm"] is None


def test_figures_bode_nyquist_and_steps(cli, tmp_path):
    d = tmp_path / "fig"
    cli("simulate", "--problem", "lti:num=1,den=1+4+6+4+1,delay=0.5", "--figures", str(d))
    for name in ("setpoint", "load", "bode_magnitude", "bode_phase", "sensitivity", "nyquist"):
        assert (d / f"{name}.png").stat().st_size > 10000, name
    figures = json.loads((d / "figures.json").read_text())["figures"]
    titles = {f["name"]: f["title"] for f in figures}
    assert "gm 5.846 dB" in titles["bode_magnitude"] and "pm 51.652 deg" in titles["bode_phase"]


def test_back_calculation_removes_the_windup(cli, tmp_path):
    # A PI on 1/(s+1)^2 saturated at 1.2: without anti-windup (tt=0) the integrator winds up and
    # the step overshoots 14 %; back-calculation (tt = Ti, the default) removes it and settles sooner.
    base = "lti:num=1,den=1+2+1,controller=pi,kp_max=10,ki_max=10,dt=0.01,horizon=30"
    x = [(2.0, 1.0)]
    free, wound, aw = (gaintune_points(cli, tmp_path, base + extra, x)[0]["metrics"] for extra in ("", ",u_max=1.2,tt=0", ",u_max=1.2"))
    assert free["peak_u"] > 2.0 and wound["peak_u"] == aw["peak_u"] == 1.2
    assert wound["overshoot"] > 10.0 and aw["overshoot"] < 1.0 and aw["settling_time"] < wound["settling_time"]
    assert free["ms"] == wound["ms"] == aw["ms"]  # the frequency metrics are the linear loop's


def test_the_shipped_lti_suite_runs_and_meets_its_requirements(cli, tmp_path):
    # experiments/lti.toml (docs/lti.md) at 2 seeds: CMA-ES meets every requirement on its seven
    # problems, and beats the infeasible Ziegler-Nichols point; the front has a hypervolume.
    import os
    src = os.path.join(os.path.dirname(__file__), "..", "..", "experiments", "lti.toml")
    suite = tmp_path / "lti.toml"
    plants = os.path.abspath(os.path.join(os.path.dirname(src), "..", "tests", "data", "lti"))
    suite.write_text(open(src).read().replace("seeds = 5", "seeds = 2").replace("../tests/data/lti", plants))
    cli("run", str(suite), "--out", str(tmp_path / "out"), "--quiet")
    rows = json.loads(cli("results", str(tmp_path / "out"), "--format", "json").stdout)["rows"]
    assert len(rows) == (2 + 7 + 7 + 1) * 2
    for r in rows:
        if r["optimizer"] == "CMA-ES":
            assert r["best_violation"] == 0.0, r["problem"]
        if r["optimizer"] == "ZN":
            assert r["best_violation"] > 0.0, r["problem"]  # ZN is too aggressive for these requirements
        if r["optimizer"] == "NSGA-II":
            assert r["hypervolume"] > 0.0 and r["front_size"] >= 5
    cli("report", str(tmp_path / "out"), "--quiet")
    assert (tmp_path / "out" / "report" / "report.html").stat().st_size > 10000


DATA = __import__("pathlib").Path(__file__).resolve().parent.parent / "data" / "lti"


def test_plant_files_tf_zpk_and_state_space(cli, tmp_path):
    x = [(2.4, 0.76, 1.9)]
    inline = gaintune_points(cli, tmp_path, "lti:num=1,den=1+4+6+4+1", x)[0]
    for f in ("lag4_tf.toml", "lag4_zpk.toml"):
        got = gaintune_points(cli, tmp_path, f"lti:plant={DATA / f}", x)[0]
        assert got["metrics"] == inline["metrics"], f
        assert got["problem"].startswith(f"lti:plant={DATA / f},mimo=diagonal,controller=pid")  # absolute, num/den left out
    # The state space of the DC motor against its transfer function 2 / (s (s^2 + 12 s + 20.02)).
    motor = "kp_max=500,ki_max=200,kd_max=100"
    a = gaintune_points(cli, tmp_path, f"lti:plant={DATA / 'motor_ss.toml'},{motor}", [(60.0, 1.0, 15.0)])[0]["metrics"]
    b = gaintune_points(cli, tmp_path, f"lti:num=2,den=1+12+20.02+0,{motor}", [(60.0, 1.0, 15.0)])[0]["metrics"]
    for k, v in b.items():
        assert a[k] == pytest.approx(v, rel=1e-9, abs=1e-12), k
    # A state space with direct feedthrough, x' = -x + u, y = x + 2 u: (2 s + 3) / (s + 1).
    f = tmp_path / "biproper.toml"
    f.write_text("A = [[-1]]\nB = [[1]]\nC = [[1]]\nD = [[2]]\n")
    a = gaintune_points(cli, tmp_path, f"lti:plant={f},controller=pi,kp_max=5,ki_max=5", [(1.0, 1.0)])[0]["metrics"]
    b = gaintune_points(cli, tmp_path, "lti:num=2+3,den=1+1,controller=pi,kp_max=5,ki_max=5", [(1.0, 1.0)])[0]["metrics"]
    for k, v in b.items():
        assert a[k] == pytest.approx(v, rel=1e-12, abs=1e-14), k
    assert cli("simulate", "--problem", f"lti:plant={f},controller=sf,kp_max=5", check=False).returncode == 2
    # A complex pole pair and a delay from a file, against numpy's evaluation of the same plant.
    spec = f"lti:plant={DATA / 'resonant_zpk_delay.toml'},controller=pi,kp_max=1,ki_max=1,dt=0.01,horizon=40"
    m = gaintune_points(cli, tmp_path, spec, [(0.05, 0.3)])[0]["metrics"]
    den = np.poly([-0.1 + 4.99899990j, -0.1 - 4.99899990j, -1.0]).real
    ref = frequency_reference("lti:num=24.9901,den=" + "+".join(repr(float(c)) for c in den) + ",delay=0.1,controller=pi", (0.05, 0.3))
    assert m["ms"] == pytest.approx(ref["ms"], rel=1e-6) and m["pm"] == pytest.approx(ref["pm"], rel=1e-6)


def test_a_run_records_its_plant_file_and_rerun_checks_it(cli, tmp_path):
    plant = tmp_path / "plant.toml"
    plant.write_text((DATA / "lag4_tf.toml").read_text())
    run = tmp_path / "run"
    cli("tune", "--problem", f"lti:plant={plant},controller=pi", "--optimizer", "cmaes", "--budget", "60", "--out", str(run), "--quiet")
    d = json.loads((run / "result.json").read_text())
    import hashlib
    assert d["inputs"] == [{"file": str(plant), "sha256": hashlib.sha256(plant.read_bytes()).hexdigest()}]
    assert json.loads((run / "manifest.json").read_text())["inputs"] == d["inputs"]
    cli("rerun", str(run), "--out", str(tmp_path / "again"), "--quiet")
    assert (tmp_path / "again" / "result.json").read_bytes() == (run / "result.json").read_bytes()
    plant.write_text(plant.read_text().replace("[1, 4, 6, 4, 1]", "[1, 4, 6, 4, 2]"))
    p = cli("rerun", str(run), "--out", str(tmp_path / "changed"), "--quiet", check=False)
    assert p.returncode == 2 and "has changed since the run" in p.stderr and p.stderr.count("\n") == 1
    assert not (tmp_path / "changed").exists()
    plant.unlink()
    p = cli("rerun", str(run), "--out", str(tmp_path / "gone"), "--quiet", check=False)
    assert p.returncode == 2 and "does not exist any more" in p.stderr
    # Built-in problems' runs are unchanged: no inputs key.
    cli("tune", "--problem", "lti:controller=pi", "--optimizer", "cmaes", "--budget", "20", "--out", str(tmp_path / "inline"), "--quiet")
    assert "inputs" not in json.loads((tmp_path / "inline" / "result.json").read_text())


def test_a_suite_takes_plant_files_relative_to_itself(cli, tmp_path, monkeypatch):
    (tmp_path / "plants").mkdir()
    (tmp_path / "plants" / "lag4.toml").write_text((DATA / "lag4_tf.toml").read_text())
    (tmp_path / "suite.toml").write_text('name = "plants"\nbudget = 30\nseeds = 1\n'
                                        '[[problems]]\nlabel = "lag4"\nspec = "lti:plant=plants/lag4.toml,controller=pi"\n'
                                        '[[optimizers]]\nname = "cmaes"\n')
    monkeypatch.chdir("/")
    cli("run", str(tmp_path / "suite.toml"), "--out", str(tmp_path / "out"), "--quiet")
    rows = json.loads(cli("results", str(tmp_path / "out"), "--format", "json").stdout)["rows"]
    assert rows[0]["problem_spec"].startswith(f"lti:plant={tmp_path / 'plants' / 'lag4.toml'},")


@pytest.mark.parametrize("text,message", [
    ("num = [1]\nden = [1, 1]\nbogus = 1\n", ":3: key 'bogus': unknown (allowed: num, den | zeros, poles, gain | A, B, C, D; and delay, description)"),
    ("num = [1]\npoles = [[-1, 0]]\n", ": give exactly one form: num and den | zeros, poles and gain | A, B, C (and D); found num, poles"),
    ("num = [1]\n", ": key 'den': missing"),
    ("num = [1, 2, 3]\nden = [1, 1]\n", "num has degree 2, den 1: the plant is improper"),
    ("num = [1]\nden = [0, 1, 1]\n", "den: the leading coefficient is 0"),
    ("num = [1]\nden = [1, nan]\n", ":2: key 'den[1]': expected a finite number"),
    ("num = [1]\nden = [1, 'x']\n", ":2: key 'den[1]': expected a number"),
    ("A = [[0, 1], [0, 0]]\nB = [[0], [1], [2]]\nC = [[1, 0]]\n", ":2: key 'B': 3 rows for 2 states"),
    ("A = [[0, 1], [0]]\nB = [[0], [1]]\nC = [[1, 0]]\n", ":1: key 'A': rows of different lengths"),
    ("A = [[0, 1], [0, 0]]\nB = [[0, 1], [1, 0]]\nC = [[1, 0]]\n", "key 'B': a 1 x 2 plant; one input and one output, or two and two (a 2 x 2 MIMO plant), are supported"),
    ("A = [[-1]]\nB = [[1]]\nC = [[1]]\nD = [[1, 0]]\n", ":4: key 'D': must be 1 x 1 (outputs x inputs)"),
    ("zeros = []\npoles = [[-1]]\ngain = 1\n", ":2: key 'poles[0]': expected [re, im]"),
    ("num = [1\n", ":1: "),
    ("num = [1]\nden = [1, 1]\ndelay = -1\n", ":3: key 'delay': must be >= 0"),
])
def test_bad_plant_files_are_one_line_errors(text, message, cli, tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    p = cli("tune", "--problem", f"lti:plant={f},controller=pi,kp_max=1,ki_max=1", "--optimizer", "cmaes", "--budget", "10",
            "--out", str(tmp_path / "r"), check=False)
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1, p.stderr
    assert not (tmp_path / "r").exists()
    p = cli("tune", "--problem", f"lti:plant={tmp_path / 'none.toml'}", "--optimizer", "cmaes", "--budget", "10", "--out", str(tmp_path / "r"),
            check=False)
    assert p.returncode == 2 and "is not a regular file" in p.stderr


def test_pid2_tunes_the_set_point_weights(cli, tmp_path):
    # The least set-point IAE at Ms <= 1.4 on 1/(s+1)^4: the weights b and c of pid2 only shape
    # the set-point response (Ms is the feedback path's), so pid2 does at least as well as pid.
    best = {}
    for ctl in ("pid", "pid2"):
        out = tmp_path / ctl
        cli("tune", "--problem", f"lti:controller={ctl},cost=iae_setpoint,require=ms<1.4", "--optimizer", "cmaes", "--budget", "1500",
            "--seed", "2", "--out", str(out), "--quiet")
        d = json.loads((out / "result.json").read_text())
        assert d["best_violation"] == 0.0
        best[ctl] = d
    assert best["pid2"]["best_f"] < best["pid"]["best_f"]
    assert best["pid2"]["variables"] == ["kp", "ki", "kd", "b", "c"]


BATCH = [("fotd", "T=1,L=1", "T=1,L=1"), ("sotd", "T=2,L=1", "T=2,L=1"), ("lag", "n=3", "n=3"), ("lag", "n=8", "n=8"),
         ("fourpole", "alpha=0.5", "alpha=0.5"), ("rhpzero", "alpha=0.5", "alpha=0.5")]


@pytest.mark.parametrize("family,lti_params,pid_params", BATCH, ids=[f"{f}-{p}" for f, p, _ in BATCH])
def test_the_pid_batch_as_named_lti_plants(family, lti_params, pid_params, cli, tmp_path):
    # One loop, one Ms: the PID problem's plant at its AMIGO point, and the same plant as an lti
    # family, give the same Ms (the PID problem's grid differs: to 1e-9) and the same poles.
    pid = json.loads(cli("simulate", "--problem", f"pid:plant={family},{pid_params},controller=pid", "--reference", "amigo", "--json").stdout)
    x = pid["variables"]
    got = gaintune_points(cli, tmp_path, f"lti:family={family},{lti_params},controller=pid", [(x["kp"], x["ki"], x["kd"])])[0]
    assert got["metrics"]["ms"] == pytest.approx(pid["metrics"]["ms"], rel=1e-9)
    assert got["metrics"]["rhp_poles"] == pid["metrics"]["rhp_poles"] == 0


def test_state_feedback_stabilises_the_inverted_pendulum(cli, tmp_path):
    # The cart-pendulum (open-loop unstable: a pole at +5.6) under u = kr r - K x: CMA-ES finds
    # stable gains meeting damping >= 0.5 and settling within 4 s for the least set-point IAE;
    # the CTMS LQR gains are stable too (its gain margin is a gain-reduction margin, < 1).
    plant = DATA / "pendulum_ss.toml"
    lqr = gaintune_points(cli, tmp_path, f"lti:plant={plant},controller=sf,kp_max=50,dt=0.001,horizon=10",
                          [(-1.0, -1.6567, 18.6854, 3.4594)])[0]
    assert lqr["status"] == "ok" and lqr["metrics"]["rhp_poles"] == 0 and lqr["metrics"]["gm"] < 1
    spec = f"lti:plant={plant},controller=sf,kp_max=50,dt=0.002,horizon=10,cost=iae_setpoint,require=damping_min>0.5+settling_time<4"
    cli("tune", "--problem", spec, "--optimizer", "cmaes", "--budget", "2000", "--seed", "1", "--out", str(tmp_path / "r"), "--quiet")
    d = json.loads((tmp_path / "r" / "result.json").read_text())
    m = d["closed_loop"]["best"]["metrics"]
    assert d["best_violation"] == 0.0 and m["rhp_poles"] == 0 and m["spectral_abscissa"] < 0
    assert m["damping_min"] > 0.5 and m["settling_time"] < 4 and d["variables"] == ["k1", "k2", "k3", "k4"]
    p = cli("tune", "--problem", "lti:controller=sf,kp_max=1", "--optimizer", "cmaes", "--budget", "5", "--out", str(tmp_path / "x"),
            check=False)
    assert p.returncode == 2 and "needs a state-space plant" in p.stderr


def test_lti_runs_are_identical_for_1_and_2_threads(cli, tmp_path):
    spec = f"lti:plant={DATA / 'pendulum_ss.toml'},controller=sf,kp_max=50,dt=0.002,horizon=10,cost=iae_setpoint,require=damping_min>0.5"
    for th in ("1", "2"):
        cli("tune", "--problem", spec, "--optimizer", "pso", "--budget", "300", "--seed", "4", "--threads", th, "--out", str(tmp_path / th), "--quiet")
    assert (tmp_path / "1" / "result.json").read_bytes() == (tmp_path / "2" / "result.json").read_bytes()
    assert (tmp_path / "1" / "trace.csv").read_bytes() == (tmp_path / "2" / "trace.csv").read_bytes()
