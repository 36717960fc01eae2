"""gaintune from Python (docs/python.md): problems, optimizers, runs, suites, results and
statistics — a thin layer over the C++ objects the ``gaintune`` command line uses.

    import gaintune
    p = gaintune.Problem("pvtol:controller=hob,gains=paper")
    r = gaintune.tune(p, "cmaes", budget=500, seed=1, threads=2)
    r.best_f, r.best_x, r.trace

Names are the CLI's: problem and optimizer specs as in ``gaintune problems`` and
``gaintune optimizers``, options as keyword arguments. Bad input raises ValueError with the
CLI's one-line message; Ctrl-C stops a run or suite at its next batch boundary.
"""
import inspect
import json as _json
import os

import numpy as _np

from . import _gaintune
from ._gaintune import (AskTell, Rng, Optimizer, a12_magnitude, canonical_problem, derive_seed,
                        load_plugin, set_capping, set_simd, simd, STREAM_OPTIMIZER)

__all__ = ["Problem", "Optimizer", "AskTell", "Rng", "Result", "tune", "register_algorithm", "register_problem",
           "run_suite", "report", "results", "traces", "study", "compare", "optimizers", "problems",
           "mann_whitney_u", "wilcoxon", "a12", "a12_magnitude", "holm", "friedman",
           "bootstrap_median_interval", "derive_seed", "load_plugin", "set_capping", "set_simd",
           "simd", "canonical_problem", "STREAM_OPTIMIZER"]


class Problem(_gaintune.Problem):
    """A problem by spec (``Problem("pid:process=fotd")``, ``Problem("python:NAME:...")`` for one
    registered by ``register_problem``) or a problem defined in Python: an object with
    ``bounds`` (a pair lower, upper; or ``get_bounds()``) and ``fitness(x)`` -> float (pygmo's
    interface: with ``get_nobj()`` objectives and ``get_nic()`` constraints c(x) <= 0 it returns
    ``[f_1, ..., f_nobj, c_1, ..., c_nic]``), optionally ``metrics(x)`` -> dict of finite
    floats, ``batch_fitness(X)`` and ``batch_metrics(X)`` on an (N x d) block,
    ``reference_points`` (dict name -> x), ``reference_objectives`` (required with several
    objectives), ``name``, ``variable_names``, ``objective_names``, ``metric_names``
    (docs/python.md)."""

    def report_frames(self, x, every=1):
        """The point report of x with its time series as pandas DataFrames (one per series)."""
        import pandas as pd
        r = self.report(x, every=every, series=True)
        r["series"] = {name: pd.DataFrame(cols) for name, cols in r["series"].items()}
        return r


def _problem(p):
    return p if isinstance(p, _gaintune.Problem) else Problem(p)


def _optimizer(o):
    return o if isinstance(o, _gaintune.Optimizer) else Optimizer(o)


class Result:
    """One run: best_x, best_f, evaluations, stop, trace (evals, best_f, violation arrays), and
    ``json``: the run's result.json as a dict (with ``out`` given, what the file holds)."""

    def __init__(self, native):
        self._r = native

    def __getattr__(self, name):
        return getattr(self._r, name)

    @property
    def trace(self):
        return {"evals": self._r.trace_evals, "best_f": self._r.trace_best_f,
                "violation": self._r.trace_violation}

    @property
    def result_json_text(self):
        """result.json's text (the CLI's bytes for the same arguments; with ``out``, the file's)."""
        return self._r._result_json()

    @property
    def trace_csv_text(self):
        return self._r._trace_csv()

    @property
    def json(self):
        return _json.loads(self.result_json_text)

    def __repr__(self):
        return repr(self._r)


def tune(problem, optimizer, budget=2500, seed=1, threads=1, out=None, run=0, target=None,
         max_seconds=None, quiet=False):
    """Minimises ``problem`` with ``optimizer`` as ``gaintune tune`` does. With ``out`` the run's
    files are written there (the CLI's bytes for the same arguments); threads=0 uses all cores
    (results do not depend on it)."""
    # Integers go through as given: the native layer checks them as the CLI checks its flags.
    native = _gaintune.tune(_problem(problem), _optimizer(optimizer), budget, seed, threads,
                            None if out is None else os.fspath(out), run, target, max_seconds, bool(quiet))
    return Result(native)


def register_algorithm(name, cls, summary="", options=None, constraints=False):
    """Registers an ask/tell algorithm defined in Python under ``name``: usable by
    ``tune``, ``AskTell`` and suites run from this process like a built-in. ``cls(**options)``
    builds it; its methods: ``initialize(lower, upper, budget, rng)`` (optional; ``rng`` is the
    run's gaintune.Rng), ``ask()`` -> (N x d) array, ``tell(X, f, v)``, ``converged()``
    (optional). Options default to the keyword defaults of ``cls.__init__`` (bool, int, float
    or str); spec strings ("name:key=value") set them."""
    if options is None:
        options = _defaults(cls)
    _gaintune.register_algorithm(name, cls, summary, dict(options), bool(constraints))


def _defaults(factory):
    return {p.name: p.default for p in inspect.signature(factory).parameters.values()
            if p.default is not inspect.Parameter.empty and isinstance(p.default, (bool, int, float, str))}


def register_problem(name, factory, summary="", params=None):
    """Registers a problem defined in Python as the spec family ``python:NAME``: usable by
    ``Problem``, ``tune``, ``AskTell`` and suites run from this process (``run_suite``) like a
    built-in, with ``require=``, ``objectives=`` and ``reference=`` on its metrics
    (``python:NAME:gain=2,require=overshoot<5``). ``factory(**params)`` builds the object (see
    ``Problem``); the parameters default to the keyword defaults of ``factory``'s signature
    (bool, int, float or str), and spec strings set them. The command line refuses
    ``python:`` specs: run those suites from Python."""
    if params is None:
        params = _defaults(factory)
    _gaintune.register_problem(name, factory, summary, dict(params))


def run_suite(path, out=None, resume=True, threads=0, pool=16, quiet=False):
    """Runs (or resumes) a suite file as ``gaintune run``; returns its output directory."""
    return _gaintune.run_suite(os.fspath(path), None if out is None else os.fspath(out), bool(resume), threads, pool,
                               bool(quiet))


def report(dir, out=None, quiet=True):
    """``gaintune report DIR``: statistics, tables and figures; returns the report.html path."""
    _gaintune.report(os.fspath(dir), None if out is None else os.fspath(out), bool(quiet))
    return os.path.join(os.path.abspath(out) if out else os.path.join(os.path.abspath(dir), "report"), "report.html")


def _frame(text):
    import pandas as pd
    return pd.DataFrame(_json.loads(text))


def results(dir):
    """One row per complete run of a suite (the columns of ``gaintune results``)."""
    return _frame(_gaintune._rows(os.fspath(dir), "", False))


def traces(dir):
    """The runs' best-so-far traces, long form: problem, optimizer, budget, seed, evals, best_f."""
    return _frame(_gaintune._rows(os.fspath(dir), "", True))


def study(dir, label):
    """The rows of a suite's study (``gaintune results DIR --study LABEL``)."""
    return _frame(_gaintune._rows(os.fspath(dir), label, False))


def optimizers():
    return dict(_gaintune.optimizers())


def problems():
    return dict(_gaintune.problems())


def _vector(x, what):
    a = _np.asarray(x, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{what}: expected a vector of numbers, got shape {a.shape}")
    return a


def mann_whitney_u(x, y, alternative="two-sided"):
    """(U1, p, exact) as scipy.stats.mannwhitneyu."""
    return _gaintune.mann_whitney_u(_vector(x, "x"), _vector(y, "y"), alternative)


def wilcoxon(d, alternative="two-sided"):
    """(statistic, p, exact) of the signed-rank test of paired differences, as scipy.stats.wilcoxon."""
    return _gaintune.wilcoxon(_vector(d, "d"), alternative)


def a12(x, y):
    """Vargha–Delaney A12 = P(X > Y) + P(X = Y) / 2."""
    return _gaintune.a12(_vector(x, "x"), _vector(y, "y"))


def holm(p):
    return _np.asarray(_gaintune.holm(_vector(p, "p")))


def friedman(table):
    return _gaintune.friedman([list(map(float, row)) for row in table])


def bootstrap_median_interval(x, seed=1, level=0.95, resamples=2000):
    return _gaintune.bootstrap_median_interval(_vector(x, "x"), int(seed), float(level), int(resamples))


def compare(x, y, paired=False):
    """The report's comparison of two samples of costs (smaller is better), the C++ one itself
    (report.json's pairwise keys): Wilcoxon signed-rank (paired) or Mann–Whitney U, two-sided;
    ``p_a_better`` = 1 - A12 (x beats y), its ``magnitude``, the sizes and medians. +inf stands
    for a run without a feasible point; two of them tie."""
    return _json.loads(_gaintune._compare_samples(x, y, bool(paired)))
