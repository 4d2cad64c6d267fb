#!/usr/bin/env python3
"""Paper Fig. 5 from Python: the inverted pendulum tracking r(t) = pi/6 + (pi/8) sin t.

Plant x1' = x2, x2' = a sin x1 - b x2 + u (a = 1, b = 0.2), y = x1, from rest, to t = 35 s, with
the paper's settings (Euler loop dt = 0.01, Euler lookahead with 100 steps). Cases: T = 2
(paper: stable, no tracking); T = 0.15 (paper: unstable, |x1| about 1e21 at t = 35); T = 0.15
with alpha = 20 and T = 0.2 with alpha = 8 (paper: tracking, E = int_5^35 |r - x1| dt = 1.056
and 1.419), each with the reference preview r(t + T) (Eq. 15) and r(t).

Run:    PYTHONPATH=build/lib/python python3 studies/python/pendulum_sine.py [--out DIR]
        [--preview t+T|t] [--quick]
Writes: DIR/pendulum_sine.png (default DIR: results/python): one panel of the tracking cases
        and r per preview, and |x1| of the unstable T = 0.15 case on a log axis; a table of E
        on stdout.
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)

import lookahead  # noqa: E402

CASES = [(2.0, 1.0), (0.15, 1.0), (0.15, 20.0), (0.2, 8.0)]
PAPER_E = {(0.15, 20.0): 1.056, (0.2, 8.0): 1.419}


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join("results", "python"),
                        help="output directory (default results/python)")
    parser.add_argument("--preview", choices=["t+T", "t"],
                        help="one reference preview (default: both)")
    parser.add_argument("--quick", action="store_true", help="run to t = 10 s instead of 35 s")
    return parser.parse_args()


def run_cases(previews, t_final):
    plant = lookahead.InvertedPendulumPlant(a=1.0, b=0.2)
    target = lookahead.SinusoidReference(offset=math.pi / 6, amplitude=math.pi / 8, omega=1.0)
    runs = {}
    for preview in previews:
        for T, alpha in CASES:
            runs[preview, T, alpha] = lookahead.simulate(
                plant, target, T=T, alpha=alpha, preview=preview, t_final=t_final,
                error_window=(5.0, t_final), label=f"T = {T:g}, alpha = {alpha:g}")
    return runs


def draw(runs, previews, path):
    figure, axes = plt.subplots(1, len(previews) + 1, figsize=(6 * (len(previews) + 1), 5.4))
    for axis, preview in zip(axes, previews):
        reference = runs[preview, 2.0, 1.0]
        axis.plot(reference.time, reference.references[:, 0], "k-.", lw=1.5, label="target r(t)")
        for T, alpha in CASES:
            if (T, alpha) == (0.15, 1.0):
                continue  # unstable: the last panel
            run = runs[preview, T, alpha]
            axis.plot(run.time, run.outputs[:, 0], lw=1.2, label=run.label)
        axis.set(title=f"tracking cases, preview r({preview})", xlabel="time t (s)",
                 ylabel="angle x1(t) (rad)")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    unstable = axes[-1]
    for preview, style in zip(previews, ["-", "--"]):
        run = runs[preview, 0.15, 1.0]
        unstable.semilogy(run.time, abs(run.outputs[:, 0]), style, lw=1.2,
                          label=f"T = 0.15, alpha = 1, preview {preview}")
    unstable.set(title="unstable T = 0.15, alpha = 1", xlabel="time t (s)",
                 ylabel="|x1(t)| (rad, log scale)")
    unstable.grid(alpha=0.3, which="both")
    unstable.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=1)
    figure.suptitle("Fig. 5: inverted pendulum (a = 1, b = 0.2), "
                    "target r(t) = pi/6 + (pi/8) sin t")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main():
    arguments = parse_arguments()
    previews = [arguments.preview] if arguments.preview else ["t+T", "t"]
    t_final = 10.0 if arguments.quick else 35.0
    runs = run_cases(previews, t_final)
    os.makedirs(arguments.out, exist_ok=True)
    path = os.path.join(arguments.out, "pendulum_sine.png")
    draw(runs, previews, path)
    print(f"| case | preview | E = int_5^{t_final:g} abs(r - x1) dt | paper | max abs(x1) |")
    print("|---|---|---|---|---|")
    for (preview, T, alpha), run in runs.items():
        paper = PAPER_E.get((T, alpha), "")
        print(f"| {run.label} | {preview} | {run.metrics.error_integral:.6g} | {paper} | "
              f"{run.metrics.max_abs_output:.4g} |")
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
