#!/usr/bin/env python3
"""Writes data/golden/integrator_comparison.json from a quick run's summary.json.

    ./build/studies/integrator_comparison --quick --out /tmp/ic
    python3 tests/studies/golden_integrator_comparison.py /tmp/ic/summary.json \
        > data/golden/integrator_comparison.json

Every value gets the tolerance its kind of number allows, with the reason in "why" (the rules
the file has always used; check_golden compares within max(abs_tol, rel_tol |value|)):
- fixed-step work-precision errors: deterministic arithmetic, rel_tol = max(1e-9,
  1e3 eps / error, 10 u_ref / error) (round-off of the scheme and of the double-rounded
  reference, and the reference's own uncertainty u_ref);
- observed orders: least-squares slopes of those errors, and the orders with the next term
  of the expansion fitted (e = C h^p (1 + d h)), abs_tol 1e-3;
- the references' own uncertainties (reference-mp against its check run): abs_tol 1e-20, i.e.
  they must stay below about 1e-20;
- agreement of the derivative methods: order of magnitude only (within 10x, or 1e-13);
- CVODES tolerance-proportionality slopes: deterministic runs, abs_tol 0.05;
- closed loop: E rel 1e-6 (fixed-step lookahead) or 1e-3 (adaptive at 1e-8), diverged exact;
- T*: abs 1e-8 (fixed-step or closed form) or 1e-6 (adaptive).
Row identities (problem, integrator, setting, ...) are compared exactly before their values.
"""
import json
import sys

EPS = 2.220446049250313e-16
FIXED_STEP = {"euler", "rk4", "odeint-rk4"}


def value(case, key, v, rel=0.0, abs_=0.0, why=""):
    return {"case": case, "key": key, "value": v, "rel_tol": rel, "abs_tol": abs_, "why": why}


def identities(prefix, row, names, why="row identity of the next values"):
    return [value("", f"{prefix}.{name}", row[name], why=why) for name in names]


def main(path):
    with open(path) as f:
        summary = json.load(f)
    cases = {c["label"]: c for c in summary["cases"]}
    u_ref = max(max(c["metrics"].get("reference_uncertainty_g", 0.0),
                    c["metrics"].get("reference_uncertainty_dgdu", 0.0))
                for label, c in cases.items() if label.startswith("problem "))
    out = [value("", "references_agree", True,
                 why="reference-mp's own uncertainty below 1e-20 at every horizon; PredictLti "
                     "and Eqs. 28-29 agree with it to 1e-12; cvodes-bdf 1e-12 to 1e-9")]
    for label, c in cases.items():
        if not label.startswith("problem "):
            continue
        for quantity in ("g", "dgdu"):
            out.append(value(label, f"metrics.reference_uncertainty_{quantity}",
                             c["metrics"][f"reference_uncertainty_{quantity}"], abs_=1e-20,
                             why="reference-mp minus its check run (tolerances x 100), relative "
                                 "max-norm: must stay below ~1e-20"))
    for i, row in enumerate(summary["work_precision"]):
        if row["integrator"] not in FIXED_STEP:
            continue
        out += identities(f"work_precision.{i}", row, ["problem", "integrator", "setting"])
        for quantity in ("error_g", "error_dgdu"):
            error = row[quantity]
            rel = max(1e-9, 1e3 * EPS / error, 10 * u_ref / error)
            out.append(value("", f"work_precision.{i}.{quantity}", error, rel=rel,
                             why="fixed-step error, deterministic; rel_tol = max(1e-9, 1e3 eps "
                                 "/ error, 10 u_ref / error)"))
    for i, row in enumerate(summary["orders"]):
        if row["order"] is None:
            continue
        out += identities(f"orders.{i}", row, ["problem", "integrator", "quantity"],
                          why="row identity of the next value")
        out.append(value("", f"orders.{i}.order", row["order"], abs_=1e-3,
                         why="least-squares slope of deterministic fixed-step errors against "
                             "the reference-mp reference (no reference floor); expected euler "
                             "1, rk4 4"))
        if row.get("order_with_next_term") is not None:
            out.append(value("", f"orders.{i}.order_with_next_term", row["order_with_next_term"],
                             abs_=1e-3,
                             why="p of the least-squares fit e = C h^p (1 + d h) over the same "
                                 "points: deterministic; expected euler 1, rk4 4 (+- 0.05 on "
                                 "the pendulum)"))
    for i, row in enumerate(summary["sensitivity_agreement"]):
        out += identities(f"sensitivity_agreement.{i}", row, ["problem", "method_a", "method_b"],
                          why="row identity of the next value")
        d = row["max_rel_diff_dgdu"]
        out.append(value("", f"sensitivity_agreement.{i}.max_rel_diff_dgdu", d,
                         abs_=max(10 * d, 1e-13),
                         why="regression guard on the order of magnitude: the difference is "
                             "round-off (finite differences: round-off of g / cbrt(eps); rk4 "
                             "1000 steps ~1e3 eps) or tolerance (cvodes 1e-10) dominated, so "
                             "only within 10x (or 1e-13)"))
    for i, row in enumerate(summary["tolerance_fits"]):
        if row["slope"] is None:
            continue
        out += identities(f"tolerance_fits.{i}", row,
                          ["problem", "integrator", "sensitivity_error_control", "quantity"],
                          why="row identity of the next value")
        out.append(value("", f"tolerance_fits.{i}.slope", row["slope"], abs_=0.05,
                         why="slope of log error vs log rtol of deterministic CVODES runs "
                             "(rtol 1e-4, 1e-8, 1e-12 in the quick run)"))
    for label, c in cases.items():
        params = c.get("params", {})
        if " | " in label:
            fixed = label.split(" | ")[1].split(" ")[0] in FIXED_STEP
            out.append(value(label, "metrics.error_integral", c["metrics"]["error_integral"],
                             rel=1e-6 if fixed else 1e-3,
                             why="E over [5, 7] (quick run), fixed-step lookahead and loop: "
                                 "deterministic; round-off of |e| ~1e-4 built from O(1) states"
                             if fixed else
                             "E over [5, 7] (quick run), adaptive lookahead at rtol 1e-8: g "
                             "moves by ~1e-8 against |e| ~1e-4"))
            out.append(value(label, "metrics.diverged", False,
                             why="T = 0.15 with alpha = 20 is stable (paper Fig. 5)"))
        elif label.startswith("T* position"):
            lookahead = params.get("lookahead", "")
            adaptive = "rtol=" in lookahead
            out.append(value(label, "metrics.T_star", c["metrics"]["T_star"],
                             abs_=1e-6 if adaptive else 1e-8,
                             why="bisection to 1e-9 on rho(I + dt J) = 1; dg/du, dg/dx at "
                                 "tolerance 1e-8 move T* by ~1e-8" if adaptive else
                             "bisection to 1e-9 on rho(I + dt J) = 1, deterministic Jacobians"))
    json.dump({"study": "integrator_comparison", "values": out}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: golden_integrator_comparison.py SUMMARY.json > GOLDEN.json")
    main(sys.argv[1])
