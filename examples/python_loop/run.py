"""Runs the Python closed loop's suite and its report (docs/extending.md, "A closed loop in Python"):
    PYTHONPATH=PREFIX/lib/python3/dist-packages /usr/bin/python3 examples/python_loop/run.py [OUT]
prints the report's path. Resumable: run it again and it continues where it stopped."""
import os
import sys

import gaintune

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from motor import MotorPosition  # noqa: E402

# python:motor, with the constructor's keyword defaults as spec parameters (horizon, dt, v_max, band).
gaintune.register_problem("motor", MotorPosition, "DC motor position loop, PID, written in Python (examples/python_loop)")

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else None
directory = gaintune.run_suite(os.path.join(here, "suite.toml"), out=out, threads=0)
print(gaintune.report(directory))
