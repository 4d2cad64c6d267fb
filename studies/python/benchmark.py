#!/usr/bin/env python3
"""Speed of the module: simulate() from Python against the C++ run it makes, and the cost per
lookahead of a Python-subclassed plant against the built-in (and expression) plant.

1. The pendulum-sine case of the performance study (paper Fig. 5, T = 0.15, alpha = 20, Euler
   loop dt = 0.01 to 35 s, Euler lookahead with 100 steps): per repetition, the wall time of the
   Python call lookahead.simulate(...) and the C++ time inside it (result.wall_seconds: predictor
   and controller built, Simulate, metrics, timed in C++ with the GIL released). The ratio is
   Python / C++; reported: the median over repetitions and the ratio of the fastest ones.
   Recorded every 35 s (two samples, as the performance study times it) and every 0.01 s (3501
   samples: the result's arrays are views, so recording costs what it costs in C++).
2. One lookahead (Predictor.predict, g and dg/du, Euler, 100 steps, T = 0.15) of the built-in
   InvertedPendulumPlant, of the same pendulum as a Python subclass of Plant with Jacobians and
   without them (central differences), and as an expression plant when the module has one:
   median CPU time per call over batches (process CPU time: the lookahead is single-threaded).
3. The closed loop of a Python plant (a Duffing oscillator with exact Jacobians, NumPy arrays
   in and out) run by lookahead.simulate (forward-Euler loop dt = 0.01 to 10 s, RK4 lookahead
   of 10 steps with its exact discrete sensitivity, T = 0.5, alpha = 5) against the same
   algorithm written as a plain NumPy loop calling the same plant methods: median wall time of
   each, their ratio (library / plain; the target is <= 1.5), and the largest difference of the
   final states (the same arithmetic: 0 or rounding).

Run:    PYTHONPATH=build/lib/python python3 studies/python/benchmark.py [--repetitions N]
        [--quick] [--json FILE]
Writes: a table on stdout; with --json, the numbers as JSON. The simulate ratio compares two
        wall-clock times of one call, the C++ one nested in the Python one, so a machine's load
        stretches both alike; still, run it on an otherwise idle machine.
"""
import argparse
import json
import math
import statistics
import sys
import time

import numpy

import lookahead


class PythonPendulumWithoutJacobians(lookahead.Plant):
    """InvertedPendulumPlant (a = 1, b = 0.2) as a Python plant with f and h only (the library
    differences them)."""

    def __init__(self):
        super().__init__(2, 1, name="python-pendulum")

    def f(self, t, x, u):
        return [x[1], math.sin(x[0]) - 0.2 * x[1] + u[0]]

    def h(self, x):
        return [x[0]]


class PythonPendulum(PythonPendulumWithoutJacobians):
    """The same with exact Jacobians."""

    def jacobians(self, t, x, u):
        return [[0.0, 1.0], [math.cos(x[0]), -0.2]], [[0.0], [1.0]]

    def output_jacobian(self, x):
        return [[1.0, 0.0]]


class PythonDuffing(lookahead.Plant):
    """x1' = x2, x2' = -0.1 x2 - x1 - x1^3 + u, y = x1, with exact Jacobians, NumPy in and out."""

    def __init__(self):
        super().__init__(2, 1, name="python-duffing")

    def f(self, t, x, u):
        return numpy.array([x[1], -0.1 * x[1] - x[0] - x[0] ** 3 + u[0]])

    def jacobians(self, t, x, u):
        return (numpy.array([[0.0, 1.0], [-1.0 - 3.0 * x[0] ** 2, -0.1]]),
                numpy.array([[0.0], [1.0]]))

    def h(self, x):
        return numpy.array([x[0]])

    def output_jacobian(self, x):
        return numpy.array([[1.0, 0.0]])


def rk4_lookahead(plant, t, x, u, horizon, steps):
    """g = h(xi(t + T)) and dg/du by RK4 on xi and on its sensitivity S = dxi/du."""
    h, xi, sensitivity = horizon / steps, x.copy(), numpy.zeros((len(x), len(u)))
    for i in range(steps):
        s = t + i * h
        stages, state, stage_sensitivity = [], xi, sensitivity
        for offset, weight in ((0.0, 0.5), (0.5, 0.5), (0.5, 1.0), (1.0, None)):
            k = plant.f(s + offset * h, state, u)
            df_dx, df_du = plant.jacobians(s + offset * h, state, u)
            dk = df_dx @ stage_sensitivity + df_du
            stages.append((k, dk))
            if weight is not None:
                state, stage_sensitivity = xi + weight * h * k, sensitivity + weight * h * dk
        (k1, d1), (k2, d2), (k3, d3), (k4, d4) = stages
        xi = xi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        sensitivity = sensitivity + h / 6 * (d1 + 2 * d2 + 2 * d3 + d4)
    return plant.h(xi), plant.output_jacobian(xi) @ sensitivity


def plain_numpy_loop(plant, reference, horizon, alpha, steps, dt, t_final):
    """The paper's loop by hand: Euler on (x, u), u' = alpha (dg/du)^-1 (r(t + T) - g)."""
    x, u = numpy.zeros(2), numpy.zeros(1)
    for j in range(int(round(t_final / dt))):
        t = j * dt
        g, dg_du = rk4_lookahead(plant, t, x, u, horizon, steps)
        u_rate = alpha * numpy.linalg.solve(dg_du, numpy.array([reference(t + horizon)]) - g)
        x, u = x + dt * plant.f(t, x, u), u + dt * u_rate
    return x


def time_python_plant_loop(repetitions):
    plant, horizon, alpha, steps, dt, t_final = PythonDuffing(), 0.5, 5.0, 10, 0.01, 10.0
    target = lookahead.SinusoidReference(offset=0.5, amplitude=0.3, omega=1.0)
    config = lookahead.IntegratorConfig("rk4", step_count=steps)
    library_times, plain_times = [], []
    for _ in range(repetitions):
        start = time.perf_counter()
        run = lookahead.simulate(plant, target, T=horizon, alpha=alpha, t_final=t_final,
                                 output_step=t_final, lookahead=config)
        library_times.append(time.perf_counter() - start)
        start = time.perf_counter()
        plain = plain_numpy_loop(plant, lambda t: 0.5 + 0.3 * math.sin(t), horizon, alpha, steps,
                                 dt, t_final)
        plain_times.append(time.perf_counter() - start)
    return {"repetitions": repetitions, "median_library_seconds": statistics.median(library_times),
            "median_plain_numpy_seconds": statistics.median(plain_times),
            "median_ratio": statistics.median(library_times) / statistics.median(plain_times),
            "final_state_difference": float(numpy.max(numpy.abs(run.states[-1] - plain)))}


def expression_pendulum():
    if not hasattr(lookahead, "ExpressionPlant"):
        return None
    return lookahead.ExpressionPlant(
        states=["x1", "x2"], inputs=["u1"], parameters={"a": 1.0, "b": 0.2},
        f=["x2", "a*sin(x1) - b*x2 + u1"], h=["x1"], name="expression-pendulum")


def time_simulate(repetitions, output_step):
    plant = lookahead.InvertedPendulumPlant(1.0, 0.2)
    target = lookahead.SinusoidReference(math.pi / 6, math.pi / 8, 1.0)
    ratios, python_times, cpp_times = [], [], []
    for _ in range(repetitions):
        start = time.perf_counter()
        run = lookahead.simulate(plant, target, T=0.15, alpha=20, t_final=35.0,
                                 output_step=output_step, error_window=(5.0, 35.0))
        python_times.append(time.perf_counter() - start)
        cpp_times.append(run.wall_seconds)
        ratios.append(python_times[-1] / cpp_times[-1])
    return {"output_step": output_step, "samples": len(run), "repetitions": repetitions,
            "median_python_seconds": statistics.median(python_times),
            "median_cpp_seconds": statistics.median(cpp_times),
            "median_ratio": statistics.median(ratios),
            "ratio_of_fastest": min(python_times) / min(cpp_times)}


def time_predict(plant, batches, minimum_seconds):
    predictor = lookahead.Predictor(plant, T=0.15, lookahead="euler")
    x, u = numpy.array([0.3, -0.2]), numpy.array([0.1])  # float64, read in place
    predictor.predict(0.0, x, u, with_state_jacobian=False)  # warm-up
    per_call = []
    for _ in range(batches):  # CPU time of this process: steadier than the wall on a shared machine
        calls, start = 0, time.process_time()
        while calls < 3 or time.process_time() - start < minimum_seconds:
            predictor.predict(0.0, x, u, with_state_jacobian=False)
            calls += 1
        per_call.append((time.process_time() - start) / calls)
    return statistics.median(per_call)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repetitions", type=int, default=31)
    parser.add_argument("--quick", action="store_true", help="few repetitions (a smoke run)")
    parser.add_argument("--json", help="write the numbers to this file")
    arguments = parser.parse_args()
    if arguments.repetitions < 1:
        parser.error("--repetitions must be >= 1")
    repetitions = 3 if arguments.quick else arguments.repetitions
    batches, minimum = (1, 0.0) if arguments.quick else (7, 0.2)
    cpu_start = time.process_time()

    simulate = [time_simulate(repetitions, step) for step in (35.0, 0.01)]
    plants = {"built-in InvertedPendulumPlant": lookahead.InvertedPendulumPlant(1.0, 0.2),
              "Python plant with Jacobians": PythonPendulum(),
              "Python plant, central differences": PythonPendulumWithoutJacobians()}
    expression = expression_pendulum()
    if expression is not None:
        plants["expression plant"] = expression
    lookaheads = {name: time_predict(plant, batches, minimum) for name, plant in plants.items()}
    closed_loop = time_python_plant_loop(1 if arguments.quick else 5)

    print("| simulate, pendulum-sine case | samples | Python | C++ inside | median ratio | "
          "ratio of fastest |")
    print("|---|---|---|---|---|---|")
    for row in simulate:
        print(f"| output_step = {row['output_step']:g} | {row['samples']} | "
              f"{1e3 * row['median_python_seconds']:.3f} ms | "
              f"{1e3 * row['median_cpp_seconds']:.3f} ms | {row['median_ratio']:.3f} | "
              f"{row['ratio_of_fastest']:.3f} |")
    print()
    print("| one lookahead (Euler, 100 steps, g and dg/du) | CPU time per call | vs built-in |")
    print("|---|---|---|")
    built_in = lookaheads["built-in InvertedPendulumPlant"]
    for name, seconds in lookaheads.items():
        print(f"| {name} | {1e6 * seconds:.2f} us | {seconds / built_in:.0f}x |")
    if expression is not None:
        factor = lookaheads["Python plant with Jacobians"] / lookaheads["expression plant"]
        print(f"\nexpression plant: {factor:.0f} times faster than the Python plant")
    print()
    print("| Python plant (Duffing), closed loop to 10 s | library simulate | plain NumPy loop | "
          "ratio | final states differ by |")
    print("|---|---|---|---|---|")
    print(f"| Euler loop dt = 0.01, RK4 lookahead 10 steps | "
          f"{closed_loop['median_library_seconds']:.3f} s | "
          f"{closed_loop['median_plain_numpy_seconds']:.3f} s | {closed_loop['median_ratio']:.2f} | "
          f"{closed_loop['final_state_difference']:.3g} |")
    print(f"CPU time of this script: {time.process_time() - cpu_start:.1f} s", file=sys.stderr)
    if arguments.json:
        with open(arguments.json, "w") as out:
            json.dump({"simulate": simulate, "lookahead_seconds": lookaheads,
                       "python_plant_closed_loop": closed_loop}, out, indent=2)


if __name__ == "__main__":
    main()
