"""Ctrl-C during a long C++ call: SIGINT sent to a process inside simulate (both forms),
run_case, find_case_boundaries (its grid, and its confirming simulations on two threads) or
compare_lookaheads ends it with KeyboardInterrupt within 2 s of the signal. Each call would run
for minutes, so without the library polling Python's signal handlers the bound cannot be met.
With a Python plant the callbacks run Python's own signal check: there the KeyboardInterrupt
raised inside a callback must reach the caller through the library."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import source_dir

SETUP = """
import math, os, sys, lookahead
plant = lookahead.InvertedPendulumPlant(a=1.0, b=0.2)
target = lookahead.SinusoidReference(offset=math.pi / 6, amplitude=math.pi / 8, omega=1.0)
sys.path.insert(0, TESTS)
from conftest import PythonPendulum
"""

# Each a call of minutes; output_step keeps the recorded samples few.
LONG_CALLS = {
    "simulate": "lookahead.simulate(plant, target, T=0.15, alpha=20, t_final=1e6, "
                "output_step=10.0)",
    "simulate_controller": "lookahead.simulate(lookahead.NewtonFlowController(plant, target, "
                           "T=0.15, alpha=20), t_final=1e6, output_step=10.0)",
    "run_case": "lookahead.run_case(CASE)",
    "simulate_python_plant": "lookahead.simulate(PythonPendulum(), target, T=0.15, alpha=20, "
                             "t_final=1e6, output_step=10.0)",
    "boundary_grid": "lookahead.find_case_boundaries(plant, [math.pi / 6], "
                     "T_range=lookahead.BoundaryRange(0.2, 3.0, 10**5, True), "
                     "loops=[('continuous', 0.0)], "
                     "lookahead=lookahead.IntegratorConfig('euler', step_count=10**4))",
    "boundary_confirmation": "lookahead.find_case_boundaries(plant, [math.pi / 6], "
                             "T_range=lookahead.BoundaryRange(0.2, 3.0, 40, True), "
                             "loops=[('euler', 0.01)], "
                             "lookahead=lookahead.IntegratorConfig('euler', step_count=10), "
                             "confirmation=lookahead.BoundaryConfirmation(t_final=1e6, "
                             "fit_start=4.0, output_step=10.0, threads=2))",
    "compare_lookaheads": "lookahead.compare_lookaheads(plant, 0.0, [0.3, 0.0], [0.0], 0.5, "
                          "[('rk4', 100)], reference=lookahead.IntegratorConfig('rk4', "
                          "step_count=1000), timing_batches=100001, batch_seconds=1.0)",
}


def long_case_file(directory):
    """The paper's pendulum-sine case file run for 10^6 s, recorded every 10 s."""
    path = os.path.join(source_dir(), "data", "cases", "pendulum_sine_T0.2_alpha8_preview_ahead.toml")
    with open(path) as case:
        text = case.read()
    assert "t_final = 35.0" in text
    text = text.replace("t_final = 35.0", "t_final = 1e6\noutput_step = 10.0", 1)
    long_path = os.path.join(directory, "long.toml")
    with open(long_path, "w") as case:
        case.write(text)
    return long_path


@pytest.mark.parametrize("call", sorted(LONG_CALLS))
def test_sigint_during_a_long_call_raises_keyboard_interrupt_within_two_seconds(call, tmp_path):
    if call == "run_case" and not hasattr(__import__("lookahead"), "run_case"):
        pytest.skip("built without case files")
    script = f"TESTS = {os.path.dirname(os.path.abspath(__file__))!r}\n" + SETUP + textwrap.dedent(f"""
        CASE = {str(long_case_file(tmp_path)) if call == "run_case" else ""!r}
        print("started", flush=True)
        try:
            {LONG_CALLS[call]}
        except KeyboardInterrupt:
            print("KeyboardInterrupt", flush=True)
            sys.exit(7)
        print("finished", flush=True)
        """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline() == "started\n", child.stderr.read()
        time.sleep(0.5)  # inside the C++ call
        child.send_signal(signal.SIGINT)
        sent = time.monotonic()
        try:
            child.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            pytest.fail(f"{call}: still running 10 s after SIGINT")
        elapsed = time.monotonic() - sent
        out, err = child.communicate()
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 7 and out == "KeyboardInterrupt\n", (child.returncode, out, err)
    assert elapsed < 2.0, f"{call}: KeyboardInterrupt {elapsed:.2f} s after SIGINT"
