"""Threads: simulations release the GIL, so two Python threads run them side by side, with the
same results as one after the other; a Python plant takes the GIL back for its callbacks."""
import threading
import time

import numpy as np

import lookahead
from conftest import PythonPendulum

CASES = [(2.0, 1.0), (0.15, 20.0), (0.2, 8.0), (0.15, 1.0)]


def run_case(plant, target, T, alpha, t_final=35.0):
    return lookahead.simulate(plant, target, T=T, alpha=alpha, t_final=t_final,
                              error_window=(5 if t_final > 5 else 0, t_final))


def run_in_two_threads(work):
    """Runs work(i) for i = 0, 1 in two threads started together; returns their results."""
    results, errors = [None, None], []
    barrier = threading.Barrier(2)

    def body(i):
        try:
            barrier.wait()
            results[i] = work(i)
        except BaseException as error:  # reported by the main thread
            errors.append(error)

    threads = [threading.Thread(target=body, args=(i,)) for i in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors, errors
    return results


def assert_same_run(a, b):
    # Same C++ arithmetic on the same inputs in either thread: bit for bit.
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.inputs, b.inputs)
    assert a.metrics.error_integral == b.metrics.error_integral
    assert a.diverged == b.diverged


def test_two_threads_give_the_sequential_results(pendulum, target):
    sequential = [run_case(pendulum, target, T, alpha) for T, alpha in CASES]
    # Each thread runs half of the cases on the one shared plant and reference.
    halves = run_in_two_threads(
        lambda i: [run_case(pendulum, target, T, alpha) for T, alpha in CASES[i::2]])
    for i in range(2):
        for parallel, expected in zip(halves[i], sequential[i::2]):
            assert_same_run(parallel, expected)


def test_python_plants_in_two_threads_give_the_sequential_results(target):
    plants = [PythonPendulum(), PythonPendulum()]
    sequential = [run_case(plants[i], target, *CASES[i + 1], t_final=3.0) for i in range(2)]
    parallel = run_in_two_threads(lambda i: run_case(plants[i], target, *CASES[i + 1],
                                                     t_final=3.0))
    for a, b in zip(parallel, sequential):
        assert_same_run(a, b)


def test_the_gil_is_released_while_cpp_runs(pendulum, target):
    # About half a second of C++ (RK4 lookahead, 4000 steps, 3500 loop steps): while it runs in a
    # thread, the main thread must keep running Python. Holding the GIL would stop it for the
    # whole call (no iterations at all until the thread ends).
    config = lookahead.IntegratorConfig("rk4", step_count=4000)
    done = threading.Event()
    started = time.monotonic()

    def body():
        lookahead.simulate(pendulum, target, T=0.15, alpha=20, lookahead=config, t_final=35)
        done.set()

    thread = threading.Thread(target=body)
    thread.start()
    iterations = 0
    while not done.is_set():
        iterations += 1
        time.sleep(0.001)
    thread.join()
    elapsed = time.monotonic() - started
    assert elapsed > 0.05  # the call lasted long enough for the count to mean something
    # Sleeping 1 ms per iteration, the main thread makes about elapsed / 1 ms iterations; a tenth
    # of that leaves room for a loaded machine.
    assert iterations >= 0.1 * elapsed / 0.001, (iterations, elapsed)


def test_one_controller_is_refused_to_a_second_thread_while_in_use(pendulum, target):
    controller = lookahead.NewtonFlowController(pendulum, target, T=0.15, alpha=20)
    config_busy = threading.Event()
    outcome = {}

    class Slow(PythonPendulum):
        def f(self, t, x, u):
            config_busy.set()
            time.sleep(0.0005)
            return super().f(t, x, u)

    slow = lookahead.NewtonFlowController(Slow(), target, T=0.15, alpha=20,
                                          lookahead=lookahead.IntegratorConfig("euler",
                                                                               step_count=2))

    def body():
        outcome["run"] = lookahead.simulate(slow, t_final=0.5)

    thread = threading.Thread(target=body)
    thread.start()
    config_busy.wait()
    try:
        lookahead.simulate(slow, t_final=0.1)
        outcome["second"] = "ran"
    except RuntimeError as error:
        outcome["second"] = str(error)
    thread.join()
    assert "in use by another thread" in outcome["second"]
    assert not outcome["run"].diverged
    assert len(lookahead.simulate(controller, t_final=0.1)) == 11  # an idle one runs
