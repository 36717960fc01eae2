"""A closed loop written in Python for gaintune (docs/extending.md, "A closed loop in Python"):
the position loop of a DC motor under a PID controller with a filtered derivative.

Plant (armature-controlled DC motor, the parameters of the CTMS "DC motor speed" example):
    J w' = K i - b w,   L i' = V - R i - K w,   theta' = w,   y = theta,
J = 0.01 kg m^2, b = 0.1 N m s, K = 0.01, R = 1 ohm, L = 0.5 H. Controller, sampled every dt with
the plant held between samples (exact zero-order hold):
    V = kp e + ki int(e) + kd D,   D' = (e' filtered by 1 / (1 + s Tf)),   Tf = 0.01 s,
saturated at +-v_max volts. A 1-rad set-point step at t = 0.

Every point is simulated in one vectorised loop (N points at once), so the point form and the
batch form are the same arithmetic: batch_fitness / batch_metrics give a suite its speed.
"""
import numpy as np
from scipy.linalg import expm


class MotorPosition:
    variable_names = ["kp", "ki", "kd"]

    def __init__(self, horizon=3.0, dt=0.005, v_max=24.0, band=0.02):
        self.n, self.dt, self.v_max, self.band = int(round(horizon / dt)), dt, v_max, band
        self.bounds = ([0.0, 0.0, 0.0], [200.0, 100.0, 50.0])
        # Points every user compares with: a gentle P+D design and a brisk one.
        self.reference_points = {"gentle": [20.0, 0.0, 10.0], "brisk": [100.0, 10.0, 20.0]}
        J, b, K, R, L = 0.01, 0.1, 0.01, 1.0, 0.5
        A = np.array([[0.0, 1.0, 0.0], [0.0, -b / J, K / J], [0.0, -K / L, -R / L]])
        B = np.array([0.0, 0.0, 1.0 / L])
        # Van Loan: the exact ZOH step of (A, B).
        M = np.zeros((4, 4))
        M[:3, :3], M[:3, 3] = A * dt, B * dt
        E = expm(M)
        self.Ad, self.Bd = E[:3, :3], E[:3, 3]
        self.alpha = dt / (0.01 + dt)  # the derivative filter, backward Euler

    def simulate(self, X):
        """The step response of the loops X (N x 3): a dict of N-vectors, one per metric."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        kp, ki, kd = X[:, 0], X[:, 1], X[:, 2]
        z = np.zeros(len(X))
        x0, x1, x2 = z.copy(), z.copy(), z.copy()
        integral, deriv, e_prev = z.copy(), z.copy(), np.ones(len(X))
        iae, peak_y, peak_u, settle = z.copy(), z.copy(), z.copy(), z.copy()
        Ad, Bd = self.Ad, self.Bd
        for k in range(self.n):
            e = 1.0 - x0
            deriv = deriv + self.alpha * ((e - e_prev) / self.dt - deriv)
            u = np.clip(kp * e + ki * integral + kd * deriv, -self.v_max, self.v_max)
            integral = integral + self.dt * e
            e_prev = e
            iae = iae + self.dt * np.abs(e)
            peak_u = np.maximum(peak_u, np.abs(u))
            x0, x1, x2 = (Ad[0, 0] * x0 + Ad[0, 1] * x1 + Ad[0, 2] * x2 + Bd[0] * u,
                          Ad[1, 0] * x0 + Ad[1, 1] * x1 + Ad[1, 2] * x2 + Bd[1] * u,
                          Ad[2, 0] * x0 + Ad[2, 1] * x1 + Ad[2, 2] * x2 + Bd[2] * u)
            peak_y = np.maximum(peak_y, x0)
            settle = np.where(np.abs(1.0 - x0) > self.band, (k + 1) * self.dt, settle)
        # A loop that has not settled by the end is charged the whole horizon (finite: a penalty).
        return {"iae": iae, "overshoot": 100.0 * np.maximum(peak_y - 1.0, 0.0), "settling_time": settle,
                "peak_u": peak_u, "final_error": np.abs(1.0 - x0)}

    # gaintune's interface (docs/python.md): the cost, the metrics, and their batch forms.
    def fitness(self, x):
        return float(self.simulate(x)["iae"][0])

    def metrics(self, x):
        return {name: float(v[0]) for name, v in self.simulate(x).items()}

    def batch_fitness(self, X):
        return self.simulate(X)["iae"]

    def batch_metrics(self, X):
        return self.simulate(X)
