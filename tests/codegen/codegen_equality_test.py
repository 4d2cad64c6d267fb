#!/usr/bin/env python3
"""codegen_equality_test.py BIN_DIR CASES_DIR OWN_CASES_DIR SCRATCH_DIR

The generated C controllers against the library. For every case file of data/cases/ that
`codegen` accepts (it refuses the others with exit 2 naming a key, which is checked too) and for
the test's own plants (tests/codegen/*.toml, plants the toolkit does not ship, which must be
accepted): generate, compile with cc -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror (the two tanks;
the others at -O1 with the same warnings, and once as C++), run the demo and compare every sample of x and u with `track` run in sampled-data mode
([simulation] sample_period = the controller's period) on the same case.

Agreement: |x_c - x_lib| <= 1e-12 * max(|x_lib|, max |x_lib| of that column) for every sample.
The plant's C is the library's evaluation tape printed statement by statement (EmitPlantC), the
lookahead's loops are the kernels' loops in the same order, so most cases agree to the last
bit; not always bit-identical: the Newton step is partial-pivoting LU (and the damped step a
closed form) written in C where the library calls Eigen, the products dh/dx W are summed in
index order where Eigen may pair terms, and an expression reference is printed by GiNaC's C
printer rather than the tape: each a few ulps per step, which these closed loops carry along
without amplifying them.

Also: `nm` shows no allocation function in the controller's object; two workspaces stepped in
one process, interleaved, give exactly the samples of one alone; the generated CMakeLists.txt
builds the two-tanks controller and demo on its own; the float controller of the two tanks is
measured against the double one (its deviation printed, bounded by 1e-3 relative).
"""
import csv
import math
import glob
import os
import re
import shutil
import subprocess
import sys

bin_dir, cases_dir, own_dir, scratch = sys.argv[1:5]
CC = os.environ.get("CC", "cc")
CXX = os.environ.get("CXX", "g++")
STRICT = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
# The other cases compile at -O1 with the same warnings (half the compile time on 2 cores).
QUICK = ["-std=c99", "-O1", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
failures = []


def run(command, **kwargs):
    return subprocess.run(command, capture_output=True, text=True, **kwargs)


def generate(case, out, prefix, extra=()):
    return run([os.path.join(bin_dir, "codegen"), case, "--out", out, "--prefix", prefix, *extra])


def compile_demo(out, prefix, flags):
    exe = os.path.join(out, prefix + "_demo")
    result = run([CC, *flags, "-I", out, os.path.join(out, prefix + ".c"),
                  os.path.join(out, prefix + "_demo.c"), "-o", exe, "-lm"])
    if result.returncode != 0:
        failures.append(f"{out}: cc failed:\n{result.stderr}")
        return None
    return exe


def demo_samples(exe):
    result = run([exe])
    rows = [list(map(float, line.split()[1:])) for line in result.stdout.splitlines()
            if line.startswith("sample ")]
    metrics = {line.split()[1]: line.split()[2:] for line in result.stdout.splitlines()
               if line.startswith("metric ")}
    return rows, metrics


def sampled_copy(case, period, path):
    """The case with [simulation] sample_period = period (unless it has one)."""
    text = open(case).read()
    if not re.search(r"^\s*sample_period\s*=", text, re.M):
        text = re.sub(r"^\[simulation\]\s*$", f"[simulation]\nsample_period = {period!r}", text,
                      count=1, flags=re.M)
    with open(path, "w") as f:
        f.write(text)


def track_samples(case, out, n, k):
    result = run([os.path.join(bin_dir, "track"), case, "--out", out])
    if result.returncode != 0:
        failures.append(f"track {case}: {result.stderr}")
        return None
    csv_path = [p for p in glob.glob(os.path.join(out, "*.csv"))][0]
    with open(csv_path) as f:
        rows = list(csv.reader(f))
    return [[float(v) for v in row[:1 + n + k]] for row in rows[1:]]


def compare(name, generated, library, tolerance=1e-12):
    if len(generated) != len(library):
        failures.append(f"{name}: {len(generated)} samples from the demo, {len(library)} from track")
        return float("inf")
    columns = len(library[0])
    scale = [max(abs(row[j]) for row in library) for j in range(columns)]
    worst = 0.0
    for a, b in zip(generated, library):
        for j in range(columns):
            bound = max(abs(b[j]), scale[j], 1e-300)
            worst = max(worst, abs(a[j] - b[j]) / bound)
    if worst > tolerance:
        failures.append(f"{name}: largest relative difference {worst:.3g} > {tolerance:g}")
    return worst


# The demo's metrics against track's summary.json, every one track reports for the case.
SCALARS = ["error_integral", "mean_abs_error", "max_abs_error", "max_abs_output",
           "peak_abs_input", "peak_abs_input_rate", "input_limit_violation"]
VECTORS = ["final_output", "final_state"]


def compare_metrics(name, demo, track, k, newton, tolerance=1e-12):
    """Each metric to 1e-12 relative (the samples they are computed from agree to that), except
    min_reciprocal_condition for LU with k >= 2: the library takes Eigen's estimate of
    1/(|A|_1 |A^-1|_1), the generated code the exact value; the estimate bounds |A^-1|_1 from
    below, so the library's value is >= the exact one, and checked to be within 1e-12 of it or
    above. A value the library leaves null is NaN (or inf) in the demo."""
    worst = 0.0

    def number(text):
        return float(text)

    def check(metric, mine, theirs, scale):
        nonlocal worst
        if theirs is None:
            if not (math.isnan(mine) or math.isinf(mine)):
                failures.append(f"{name}: {metric} {mine} from the demo, null from track")
            return
        if mine == theirs:
            return
        difference = abs(mine - theirs) / max(scale, 1e-300)
        worst = max(worst, difference)
        if not difference <= tolerance:
            failures.append(f"{name}: {metric} {mine!r} from the demo, {theirs!r} from track")

    missing = [m for m in SCALARS + VECTORS + ["min_reciprocal_condition", "status",
                                               "diverged", "divergence_time"] if m not in demo]
    if missing:
        failures.append(f"{name}: the demo printed no {missing}")
        return float("inf")
    for metric in SCALARS:
        theirs = track[metric]
        # The violation is a difference of inputs: relative to the inputs' size.
        scale = abs(theirs or 0.0) if metric != "input_limit_violation" else track["peak_abs_input"]
        check(metric, number(demo[metric][0]), theirs, scale)
    for metric in VECTORS:
        mine = [number(v) for v in demo[metric]]
        if len(mine) != len(track[metric]):
            failures.append(f"{name}: {metric} has {len(mine)} entries, track {len(track[metric])}")
            continue
        scale = max(abs(v) for v in track[metric])
        for a, b in zip(mine, track[metric]):
            check(metric, a, b, scale)
    mine, theirs = number(demo["min_reciprocal_condition"][0]), track["min_reciprocal_condition"]
    if k >= 2 and newton == "lu" and theirs is not None:
        if mine > theirs:  # the estimate is at or above the exact value
            check("min_reciprocal_condition", mine, theirs, theirs)
        print(f"rcond    {name}: exact {mine:.6g}, Eigen's estimate {theirs:.6g}")
    else:
        check("min_reciprocal_condition", mine, theirs, abs(theirs or 0.0))
    if demo["status"][0] != track["status"]:
        failures.append(f"{name}: status {demo['status'][0]} from the demo, {track['status']} "
                        "from track")
    if (demo["diverged"][0] == "1") != track["diverged"]:
        failures.append(f"{name}: diverged {demo['diverged'][0]}, track {track['diverged']}")
    check("divergence_time", number(demo["divergence_time"][0]), track["divergence_time"], 1.0)
    return worst


# The shipped cases the generator refuses, and the key it must name.
REFUSED = {"nmpc_pendulum_sine.toml": "controller.kind",
           "two_tanks_reference_mp.toml": "lookahead.name"}


def check_case(case, refused_at):
    name = os.path.splitext(os.path.basename(case))[0]
    out = os.path.join(scratch, name)
    prefix = re.sub(r"\W", "_", name)
    if prefix[0].isdigit():
        prefix = "c_" + prefix
    result = generate(case, out, prefix)
    if result.returncode == 2:
        if refused_at is None:
            failures.append(f"{name}: refused: {result.stderr.strip()}")
        elif not re.search(rf":\d+:\d+: {re.escape(refused_at)}: ", result.stderr):
            failures.append(f"{name}: refused without naming {refused_at}: {result.stderr.strip()}")
        else:
            print(f"refused  {name}: {result.stderr.strip().splitlines()[-1]}")
        return None
    if refused_at is not None:
        failures.append(f"{name}: accepted, expected a refusal at {refused_at}")
    if result.returncode != 0:
        failures.append(f"{name}: codegen exited {result.returncode}: {result.stderr}")
        return None
    import json
    summary = json.load(open(os.path.join(out, "summary.json")))
    period = summary["generated"]["sample_period"]
    if summary["generated"]["files"] != [prefix + ".h", prefix + ".c", prefix + "_demo.c",
                                         "CMakeLists.txt"]:
        failures.append(f"{name}: summary.json files {summary['generated']['files']}")
    exe = compile_demo(out, prefix, STRICT if name == "two_tanks" else QUICK)
    if exe is None:
        return None
    generated, metrics = demo_samples(exe)
    sampled = os.path.join(scratch, name + "_sampled.toml")
    sampled_copy(case, period, sampled)
    header = open(os.path.join(out, prefix + ".h")).read()
    n = int(re.search(rf"#define {prefix}_N (\d+)", header).group(1))
    k = int(re.search(rf"#define {prefix}_K (\d+)", header).group(1))
    library = track_samples(sampled, out + "_track", n, k)
    if library is None:
        return None
    worst = compare(name, generated, library)
    track = json.load(open(os.path.join(out + "_track", "summary.json")))
    metric_worst = compare_metrics(name, metrics, track["cases"][0]["metrics"], k,
                                   track["cases"][0]["params"]["newton"])
    print(f"agrees   {name}: {len(generated)} samples, largest relative difference {worst:.2e}, "
          f"metrics {metric_worst:.2e}")
    return out, prefix, generated


def check_no_allocation(out, prefix):
    obj = os.path.join(out, prefix + ".o")
    run([CC, *STRICT, "-c", os.path.join(out, prefix + ".c"), "-o", obj])
    symbols = run(["nm", "-u", obj]).stdout.split()
    allocating = [s for s in symbols if re.fullmatch(r"_?(malloc|calloc|realloc|free|"
                                                     r"aligned_alloc|posix_memalign|_Znwm|_Znam|"
                                                     r"alloca|sbrk|mmap)", s)]
    if allocating:
        failures.append(f"{prefix}: the object references {allocating}")
    # As C++ once: the header's extern "C" and the source compile as C++ too.
    result = run([CXX, "-x", "c++", "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", "-c",
                  os.path.join(out, prefix + ".c"), "-o", obj + "xx"])
    if result.returncode != 0:
        failures.append(f"{prefix}: g++ -x c++ failed:\n{result.stderr}")


TWO_WORKSPACES = r"""
#include <stdio.h>
#include <string.h>
#include "P.h"
/* Two controllers from two states, stepped interleaved, against each alone. */
static int run(int which, P_real* out) {
  P_workspace ws;
  P_real x[P_N], u[P_K], xdot[P_N];
  P_real u0[P_K];
  int j, a;
  for (a = 0; a < P_K; ++a) u0[a] = which ? 0.25 : 0.35;
  P_init(&ws, u0);
  for (a = 0; a < P_N; ++a) x[a] = which ? 0.7 : 0.4;
  for (j = 0; j < 200; ++j) {
    P_step(&ws, j * P_SAMPLE_PERIOD, x, u);
    P_plant_dynamics(x, u, xdot);
    for (a = 0; a < P_N; ++a) x[a] += P_SAMPLE_PERIOD * xdot[a];
    for (a = 0; a < P_K; ++a) out[j * P_K + a] = u[a];
  }
  return 0;
}
int main(void) {
  static P_real alone[2][200 * P_K], together[2][200 * P_K];
  P_workspace ws[2];
  P_real x[2][P_N], u[P_K], xdot[P_N], u0[P_K];
  int j, a, w;
  run(0, alone[0]);
  run(1, alone[1]);
  for (w = 0; w < 2; ++w) {
    for (a = 0; a < P_K; ++a) u0[a] = w ? 0.25 : 0.35;
    P_init(&ws[w], u0);
    for (a = 0; a < P_N; ++a) x[w][a] = w ? 0.7 : 0.4;
  }
  for (j = 0; j < 200; ++j) {
    for (w = 0; w < 2; ++w) {
      P_step(&ws[w], j * P_SAMPLE_PERIOD, x[w], u);
      P_plant_dynamics(x[w], u, xdot);
      for (a = 0; a < P_N; ++a) x[w][a] += P_SAMPLE_PERIOD * xdot[a];
      for (a = 0; a < P_K; ++a) together[w][j * P_K + a] = u[a];
    }
  }
  if (memcmp(alone, together, sizeof alone) != 0) { printf("interfere\n"); return 1; }
  if (memcmp(alone[0], alone[1], sizeof alone[0]) == 0) { printf("same runs\n"); return 1; }
  printf("independent\n");
  return 0;
}
"""


def check_two_workspaces(out, prefix):
    source = os.path.join(out, "two_workspaces.c")
    with open(source, "w") as f:
        f.write(TWO_WORKSPACES.replace("P_", prefix + "_").replace('"P.h"', f'"{prefix}.h"'))
    exe = os.path.join(out, "two_workspaces")
    result = run([CC, "-std=c99", "-O1", "-I", out, os.path.join(out, prefix + ".c"), source,
                  "-o", exe, "-lm"])
    if result.returncode != 0 or run([exe]).returncode != 0:
        failures.append(f"{prefix}: two workspaces interfere ({result.stderr})")


def check_float(case, double_samples):
    out = os.path.join(scratch, "float")
    result = generate(case, out, "tanks_float", ["--precision", "float"])
    if result.returncode != 0:
        failures.append(f"float: codegen exited {result.returncode}: {result.stderr}")
        return
    exe = compile_demo(out, "tanks_float", STRICT)
    if exe is None:
        return
    samples, _ = demo_samples(exe)
    worst = compare("float against double", samples, double_samples, tolerance=1e-3)
    print(f"float    two_tanks: largest relative deviation from double {worst:.2e}")


def check_cmake(out, prefix):
    build = os.path.join(scratch, "standalone")
    shutil.rmtree(build, ignore_errors=True)
    configure = run(["cmake", "-S", out, "-B", build])
    built = run(["cmake", "--build", build]) if configure.returncode == 0 else configure
    if built.returncode != 0 or run([os.path.join(build, prefix + "_demo")]).returncode != 0:
        failures.append(f"{prefix}: the generated CMakeLists.txt did not build and run: "
                        f"{configure.stderr}{built.stderr}")


def check_usage():
    """--help exits 0; a bad --precision or --prefix exits 2 naming the flag, writing nothing."""
    tanks = os.path.join(cases_dir, "two_tanks.toml")
    if run([os.path.join(bin_dir, "codegen"), "--help"]).returncode != 0:
        failures.append("codegen --help did not exit 0")
    for flag, value in (("--precision", "half"), ("--prefix", "9lives"), ("--prefix", "a-b")):
        out = os.path.join(scratch, "usage")
        result = run([os.path.join(bin_dir, "codegen"), tanks, "--out", out, flag, value])
        if result.returncode != 2 or flag not in result.stderr or value not in result.stderr:
            failures.append(f"codegen {flag} {value}: exit {result.returncode}, {result.stderr}")
        if os.path.exists(out):
            failures.append(f"codegen {flag} {value} wrote {out}")
    # Settings the generator does not implement, set by a flag: exit 2 naming the case's key.
    for flags, key in ((["--sensitivity", "finite-difference"], "controller.derivative_method"),
                       (["--lookahead-integrator", "cvodes-bdf"], "lookahead.name"),
                       (["--loop-integrator", "odeint-dopri5"], "loop.name")):
        out = os.path.join(scratch, "usage")
        result = run([os.path.join(bin_dir, "codegen"), tanks, "--out", out, *flags])
        if result.returncode != 2 or f": {key}: " not in result.stderr or os.path.exists(out):
            failures.append(f"codegen {' '.join(flags)}: exit {result.returncode}, "
                            f"{result.stderr.strip()} (expected the key {key})")


shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
check_usage()
tanks = None
for case in sorted(glob.glob(os.path.join(cases_dir, "*.toml"))):
    checked = check_case(case, refused_at=REFUSED.get(os.path.basename(case)))
    if checked and os.path.basename(case) == "two_tanks.toml":
        tanks = checked
for case in sorted(glob.glob(os.path.join(own_dir, "*.toml"))):
    checked = check_case(case, refused_at=None)
    if checked:
        check_no_allocation(checked[0], checked[1])
if tanks:
    check_no_allocation(tanks[0], tanks[1])
    check_two_workspaces(tanks[0], tanks[1])
    check_float(os.path.join(cases_dir, "two_tanks.toml"), tanks[2])
    check_cmake(tanks[0], tanks[1])
else:
    failures.append("two_tanks.toml was not generated")
for failure in failures:
    print("FAIL:", failure)
print(f"{0 if failures else 1} passed, {1 if failures else 0} failed")
sys.exit(1 if failures else 0)
