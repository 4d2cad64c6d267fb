"""Case files from Python (lookahead::cases): run_case gives simulate()'s numbers for the same
case, its keywords override the file as the programs' flags do, an expression-plant case runs,
and a bad file raises CaseFileError with its FILE:LINE:COLUMN."""
import math
import os
import re

import pytest

import lookahead
from conftest import PythonPendulum, relative_difference, source_dir

CASES = os.path.join(source_dir(), "data", "cases")
# The same library calls on the same settings: equal but for a changed evaluation order.
SAME_COMPUTATION = 1e-12


def test_run_case_equals_simulate(pendulum, target):
    run = lookahead.run_case(os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml"))
    direct = lookahead.simulate(pendulum, target, T=0.15, alpha=20, t_final=35,
                                error_window=(5, 35))
    assert run.label == "T = 0.15, alpha = 20, preview t+T"
    assert relative_difference(run.metrics.error_integral, direct.metrics.error_integral) <= \
        SAME_COMPUTATION
    assert relative_difference(run.states, direct.states) <= SAME_COMPUTATION


def test_keywords_override_the_file(pendulum, target):
    case = lookahead.load_case(os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml"))
    assert case.T == 0.15 and case.alpha.final_alpha == 20.0 and case.preview == "t+T"
    run = lookahead.run_case(case, T=0.2, alpha=8.0, preview="t")
    # The file's label states T = 0.15, alpha = 20: it is marked with what replaced them.
    assert run.label == "T = 0.15, alpha = 20, preview t+T (overridden: T = 0.2, alpha = 8, " \
                        "preview = t)"
    direct = lookahead.simulate(pendulum, target, T=0.2, alpha=8, preview="t", t_final=35,
                                error_window=(5, 35))
    assert relative_difference(run.metrics.error_integral, direct.metrics.error_integral) <= \
        SAME_COMPUTATION


def test_an_expression_plant_case_equals_a_python_plant_of_the_same_model():
    class TwoTanks(lookahead.Plant):
        c1, c2 = 0.5, 0.4

        def __init__(self):
            super().__init__(2, 1, name="python-two-tanks")

        def f(self, t, x, u):
            return [u[0] - self.c1 * math.sqrt(x[0]),
                    self.c1 * math.sqrt(x[0]) - self.c2 * math.sqrt(x[1])]

        def h(self, x):
            return [x[1]]

        def jacobians(self, t, x, u):
            d1, d2 = 0.5 * self.c1 / math.sqrt(x[0]), 0.5 * self.c2 / math.sqrt(x[1])
            return [[-d1, 0.0], [d1, -d2]], [[1.0], [0.0]]

        def output_jacobian(self, x):
            return [[0.0, 1.0]]

    case = lookahead.load_case(os.path.join(CASES, "two_tanks.toml"))
    assert isinstance(case.plant, lookahead.ExpressionPlant)
    run = lookahead.run_case(case)
    python = lookahead.simulate(TwoTanks(), case.reference, T=case.T, alpha=case.alpha,
                                preview=case.preview, lookahead=case.lookahead, loop=case.loop,
                                x0=[0.5, 0.5], u0=[0.3], t_final=case.t_final,
                                error_window=case.error_window)
    assert not run.diverged
    # Sums may be evaluated in another order by the tape (states before inputs) and the
    # derivative 0.5 c / sqrt(x) another way: rounding, amplified little by a stable loop.
    assert relative_difference(run.states, python.states) <= 1e-10
    assert abs(run.outputs[-1, 0] - 1.0) < 1e-3  # tank 2 settles at the target level


def test_a_bad_file_raises_case_file_error_at_its_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[plant]\ntype = "inverted-pendulum"\nmass = 2.0\n')
    with pytest.raises(lookahead.CaseFileError) as raised:
        lookahead.run_case(path)
    error = raised.value
    assert isinstance(error, ValueError)
    assert error.line == 3 and error.key == "plant.mass"
    assert str(error).startswith(f"{path}:3:")


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(lookahead_steps=10**12), ValueError,
     r"^keyword lookahead_steps: lookahead.step_count = 1000000000000: must be an integer >= 1 "
     r"and <= 1000000$"),
    (dict(lookahead_steps=2.5), TypeError,
     r"^keyword lookahead_steps: lookahead.step_count = 2.5: must be an integer >= 1"),
    (dict(T=math.nan), ValueError, r"^keyword T: controller.T = nan: must be a number > 0$"),
    (dict(alpha=-1.0), ValueError, r"^keyword alpha: controller.alpha = -1: must be a number > 0$"),
    (dict(alpha="abc"), TypeError,
     r"^keyword alpha: controller.alpha = 'abc': must be a number > 0$"),
    (dict(alpha=1j), TypeError, r"^keyword alpha: controller.alpha = 1j: must be a number > 0$"),
    (dict(dt=True), TypeError, r"^keyword dt: dt = True: must be a number > 0$"),
    (dict(law="fast"), ValueError,
     r"^keyword law: controller.law = \"fast\": must be one of paper, feedforward$"),
    (dict(alhpa=2.0), TypeError, r"^run_case: unknown keyword 'alhpa'; the keywords are T, alpha, "),
])
def test_run_case_keywords_are_refused_with_the_schemas_text(kwargs, error, message):
    # A value of the wrong Python type: TypeError; a bad value: ValueError; each with the
    # settings schema's text (the one a flag, a case-file key and a sweep point give).
    case = os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml")
    with pytest.raises(error, match=message) as raised:
        lookahead.run_case(case, **kwargs)
    assert type(raised.value) is error


def test_the_controller_variants_reach_run_case(tmp_path):
    # law, newton, newton_damping, input_limits, barrier_gamma: keywords of the schema, each
    # honoured (recorded in the case JSON) or refused when the case would not read it.
    path = os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml")
    text = open(path).read().replace("t_final = 35.0", "t_final = 1.0")
    short = tmp_path / "short.toml"
    short.write_text(re.sub(r"(?m)^(lyapunov_window|error_window) = .*$", "", text))
    run = lookahead.run_case(short, law="feedforward", newton="damped", newton_damping=0.01,
                             input_limits="3", barrier_gamma=10.0)
    params = run.to_json()["params"]
    assert (params["law"], params["newton"], params["newton_damping"]) == ("feedforward",
                                                                           "damped", 0.01)
    assert params["barrier_gamma"] == 10.0 and "3" in params["input_limits"]
    with pytest.raises(ValueError, match=r"^keyword newton_damping: controller.newton_damping = "
                                         r"0.01: not read by this case: it is read when "
                                         r"controller.newton = \"damped\""):
        lookahead.run_case(short, newton_damping=0.01)
    with pytest.raises(ValueError, match=r"^keyword barrier_gamma: controller.input_limits.gamma"
                                         r" = 10: not read by this case"):
        lookahead.run_case(short, barrier_gamma=10.0)


def test_case_settings_is_the_schema_and_run_case_documents_every_keyword():
    settings = lookahead.case_settings()
    names = [s["name"] for s in settings]
    assert len(names) == len(set(names)) and "alpha" in names and "newton_damping" in names
    alpha = next(s for s in settings if s["name"] == "alpha")
    assert (alpha["file_key"], alpha["flag"], alpha["python"], alpha["type"], alpha["range"],
            alpha["unit"]) == ("controller.alpha", "--alpha", "alpha", "real", "> 0", "1/s")
    assert set(alpha) == {"name", "file_key", "flag", "python", "sweep_key", "type", "range",
                          "unit", "default", "default_source", "applies_to", "read_when",
                          "excludes", "replaces", "help"}
    assert alpha["excludes"] == ["alpha_schedule"]
    loop = next(s for s in settings if s["name"] == "loop_integrator")
    assert "loop_step_size" in loop["replaces"] and loop["excludes"] == []
    doc = lookahead.run_case.__doc__
    for s in settings:
        if s["python"]:
            assert f"\n  {s['python']}: {s['type']}" in doc, s["python"]
            assert s["help"] in doc


def test_a_tolerance_no_integrator_reads_is_refused_by_name():
    # Fixed-step schemes read step_size or step_count: a tolerance for one would change nothing.
    with pytest.raises(ValueError, match=r"rtol = 1e-06; must be unset for the fixed-step "
                                         r"integrator euler"):
        lookahead.IntegratorConfig("euler", rtol=1e-6)
    with pytest.raises(ValueError, match=r"atol = 1e-09; must be unset for the fixed-step "
                                         r"integrator rk4"):
        lookahead.IntegratorConfig("rk4", atol=1e-9)
    with pytest.raises(ValueError, match=r"max_steps = 50; must be unset for the fixed-step "
                                         r"integrator rk4"):
        lookahead.IntegratorConfig("rk4", max_steps=50)
    with pytest.raises(ValueError, match=r"sensitivity_error_control = false; must be unset "
                                         r"for the fixed-step integrator euler"):
        lookahead.IntegratorConfig("euler", sensitivity_error_control=False)
    config = lookahead.IntegratorConfig("euler")
    config.max_steps = 50  # set after construction: refused when it is checked
    with pytest.raises(ValueError, match=r"max_steps = 50; must be unset"):
        config.validate()
    case = os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml")
    with pytest.raises(ValueError, match=r"^keyword rtol: rtol = 1e-06: not read by this case: "
                                         r"it is read when the loop or the lookahead integrator "
                                         r"is adaptive, and the case has loop \"euler\" and "
                                         r"lookahead \"euler\""):
        lookahead.run_case(case, rtol=1e-6)
    with pytest.raises(ValueError, match=r"^keyword atol: atol = 1e-09: not read by this case"):
        lookahead.run_case(case, atol=1e-9)


def test_a_case_reads_back_under_the_summary_names_and_defaults(tmp_path, pendulum, target):
    """Case.derivative_method (the summary's params.derivative_method, the flag --sensitivity)
    and an unset error window: the whole run, [0, t_final], as in simulate()."""
    text = open(os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml")).read()
    path = tmp_path / "whole_run.toml"
    text = re.sub(r"(?m)^(error|lyapunov)_window = .*$", "", text)
    path.write_text(re.sub(r"(?m)^T = 0.15$", 'T = 0.15\nderivative_method = "finite-difference"',
                           text))
    case = lookahead.load_case(path)
    assert case.derivative_method == "finite-difference"
    assert not hasattr(case, "sensitivity")
    assert case.t_final == 35.0 and list(case.error_window) == [0.0, 35.0]
    assert list(lookahead.run_case(case, T=0.5).metrics.error_window) == [0.0, 35.0]
    assert list(lookahead.simulate(pendulum, target, T=0.5, t_final=20.0).metrics.error_window) \
        == [0.0, 20.0]
    controller = lookahead.NewtonFlowController(pendulum, target, T=0.5,
                                                sensitivity="finite-difference")
    assert controller.derivative_method == "finite-difference"
    assert not hasattr(controller, "sensitivity")


def test_a_failed_solve_and_an_unstable_loop_end_with_different_statuses(tmp_path):
    text = open(os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml")).read()
    path = tmp_path / "short.toml"
    path.write_text(re.sub(r"(?m)^lyapunov_window = .*$", "",
                           text.replace("t_final = 35.0", "t_final = 2.0")
                           .replace("error_window = [5.0, 35.0]", "error_window = [0.0, 2.0]")))
    assert lookahead.run_case(path).status == "completed"
    # Forward Euler at alpha dt = 1e4 x 0.01 = 100: the loop is unstable.
    unstable = lookahead.run_case(path, alpha=1e4)
    assert unstable.diverged and unstable.status == "diverged"
    # CVODES allowed one internal step per call: CV_TOO_MUCH_WORK, a failed solve.
    failing = tmp_path / "failing.toml"
    failing.write_text(path.read_text().replace('name = "euler"\nstep_size = 0.01',
                                                'name = "cvodes-bdf"\nmax_steps = 1', 1))
    assert 'max_steps = 1' in failing.read_text()
    failed = lookahead.run_case(failing)
    assert failed.diverged and failed.status == "solver_failure", failed.divergence_reason
    assert "CV_TOO_MUCH_WORK" in failed.divergence_reason


def test_a_device_or_a_directory_is_refused_as_the_case_file(tmp_path):
    # /dev/zero was read until bad_alloc (2.1 GB); a directory read as an empty file.
    with pytest.raises(lookahead.CaseFileError) as raised:
        lookahead.load_case("/dev/zero")
    assert "not a regular file" in str(raised.value)
    with pytest.raises(lookahead.CaseFileError) as raised:
        lookahead.load_case(str(tmp_path))
    assert "a directory, not a case file" in str(raised.value)


def test_floquet_multipliers_of_the_fig5_case(tmp_path):
    """Paper Fig. 5 at T = 0.15, alpha = 20: the orbit attracts (|mu| < 1, largest first, a
    period of 2 pi); the paper's Euler loop (dt = 0.01) does not divide 2 pi and is refused by
    name, as is a loop other than 'loop' / 'continuous' and a constant reference."""
    fig5 = os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml")
    with pytest.raises(ValueError, match="period = 6.28"):
        lookahead.floquet_multipliers(fig5)
    with pytest.raises(ValueError, match="loop"):
        lookahead.floquet_multipliers(fig5, loop="euler")
    text = open(fig5).read().replace("step_size = 0.01", "step_size = %r" % (2 * math.pi / 629))
    case = tmp_path / "fig5_629_steps.toml"
    case.write_text(text)
    result = lookahead.floquet_multipliers(str(case))
    assert result["orbit_found"] and result["steps_per_period"] == 629
    assert abs(result["period"] - 2 * math.pi) < 1e-12
    assert result["moduli"] == sorted(result["moduli"], reverse=True)
    assert [abs(mu) for mu in result["multipliers"]] == result["moduli"]
    assert result["moduli"][0] < 1
    constant = tmp_path / "constant.toml"
    constant.write_text(text.replace('type = "sinusoid"', 'type = "constant"\nvalue = [0.5]')
                        .replace("offset = [", "# offset = [").replace("amplitude = [", "# a = [")
                        .replace("omega = 1.0", ""))
    with pytest.raises(ValueError, match="reference"):
        lookahead.floquet_multipliers(str(constant))


def test_lyapunov_exponents_of_the_fig5_cases_change_sign_with_alpha():
    """Paper Fig. 5 at T = 0.15: alpha = 20 tracks (largest exponent < 0), alpha = 1 loses the
    reference (> 0); the exponents are sorted and a bad window raises ValueError."""
    fast = lookahead.lyapunov_exponents(
        os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml"), (5.0, 35.0))
    slow = lookahead.lyapunov_exponents(
        os.path.join(CASES, "pendulum_sine_T0.15_preview_ahead.toml"), (0.0, 35.0))
    assert fast["exponents"][0] < 0 < slow["exponents"][0]
    assert fast["exponents"] == sorted(fast["exponents"], reverse=True)
    assert fast["steps"] == 3000 and not fast["diverged"] and fast["exact_second_derivatives"]
    with pytest.raises(ValueError, match="window"):
        lookahead.lyapunov_exponents(
            os.path.join(CASES, "pendulum_sine_T0.15_alpha20_preview_ahead.toml"), (5.0, 99.0))
