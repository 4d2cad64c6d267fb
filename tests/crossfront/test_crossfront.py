"""The cross-front-end test: every entry of the settings schema (lookahead.case_settings()), given
through each front-end it has -- the flag of `track`, the key in the case file, a one-point grid
of the program `sweep` (its row's metrics) and of CaseSweep (lookahead.run_sweep_point: the case
it builds), the keyword of lookahead.run_case -- yields the same case (the case JSON of
ClosedLoopCaseToJson: params and metrics, compared exactly: the same case runs the same
operations), and a value out of the schema's range, a value of the wrong type and a setting the
case would not read (a read_when condition fails) are refused by each with the same schema text
after its own prefix.

The case is a plant the toolkit does not ship (an expression plant x' = -a x + u, y = x) run
for 0.05 s, so that each run takes milliseconds. The programs are named by LOOKAHEAD_TRACK and
LOOKAHEAD_SWEEP (set by CTest)."""
import csv
import json
import os
import subprocess

import pytest

import lookahead

TRACK = os.environ.get("LOOKAHEAD_TRACK", "")
SWEEP = os.environ.get("LOOKAHEAD_SWEEP", "")
SETTINGS = {s["name"]: s for s in lookahead.case_settings()}


class Inline(dict):
    """A TOML inline table ({ initial = 1, ... })."""


def base_case():
    """The case file as nested sections: [controller] ... [analysis]."""
    return {
        "label": "crossfront lag",
        "plant": {"type": "expression", "name": "crossfront-lag", "states": ["x1"],
                  "inputs": ["u1"], "f": ["-a*x1 + u1"], "h": ["x1"],
                  "parameters": {"a": 1.5}},
        "reference": {"type": "constant", "value": [0.5]},
        "controller": {"T": 0.1, "alpha": 4.0},
        "loop": {"name": "euler", "step_size": 0.01},
        "lookahead": {"name": "euler", "step_count": 10},
        "simulation": {"t_final": 0.05, "output_step": 0.01, "x0": [0.1], "u0": [0.0]},
        "analysis": {"error_window": [0.0, 0.05]},
    }


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, Inline):
        return "{ " + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return repr(value)


def toml_text(case):
    lines = [f"{k} = {toml_value(v)}" for k, v in case.items() if not isinstance(v, dict)]

    def section(name, table):
        lines.append(f"[{name}]")
        subtables = []
        for key, value in table.items():
            if isinstance(value, dict) and not isinstance(value, Inline):
                subtables.append((f"{name}.{key}", value))
            else:
                lines.append(f"{key} = {toml_value(value)}")
        for sub in subtables:
            section(*sub)

    for name, table in case.items():
        if isinstance(table, dict):
            section(name, table)
    return "\n".join(lines) + "\n"


def with_keys(case, keys):
    """The case with dotted file keys set (None: removed)."""
    case = json.loads(json.dumps(case))
    for dotted, value in keys.items():
        *path, last = dotted.split(".")
        table = case
        for part in path:
            table = table.setdefault(part, {})
        if value is None:
            table.pop(last, None)
        else:
            table[last] = Inline(value) if isinstance(value, dict) else value
    return case


ADAPTIVE_LOOP = {"loop.name": "cvodes-bdf", "loop.step_size": None}
ADAPTIVE_LOOKAHEAD = {"lookahead.name": "cvodes-bdf", "lookahead.step_count": None}
SAMPLED = {"simulation.sample_period": 0.02, "simulation.output_step": 0.02}
LIMITS = {"controller.input_limits.lower": [-2.0], "controller.input_limits.upper": [2.0]}


class Row:
    """How an entry is exercised: a value the base case takes (its Python form), the file keys
    the case needs to read it, the settings given with it through the same front-end (`with_`:
    an entry without a file key), the file keys under which it is not read (default: the base
    case), a value out of its range (None: derived from the schema's range)."""

    def __init__(self, value, needs=None, with_=None, unread=None, bad=None):
        self.value, self.needs, self.with_ = value, needs or {}, with_ or {}
        self.unread, self.bad = unread, bad


def tolerance_rows(section, adaptive):
    return {f"{section}_rtol": Row(1e-6, adaptive), f"{section}_atol": Row(1e-9, adaptive),
            f"{section}_max_steps": Row(5000, adaptive),
            f"{section}_sensitivity_error_control": Row(False, adaptive)}


ROWS = {
    "T": Row(0.2),
    "alpha": Row(2.5),
    "alpha_schedule": Row({"initial": 1.0, "final": 3.0, "ramp_time": 0.02},
                          needs={"controller.alpha": None},
                          bad={"initial": -1.0, "final": 3.0, "ramp_time": 0.02}),
    "preview": Row("t"),
    "derivative_method": Row("finite-difference"),
    "law": Row("feedforward"),
    "newton": Row("damped"),
    "newton_damping": Row(0.01, needs={"controller.newton": "damped"}),
    "newton_cutoff": Row(1e-6, needs={"controller.newton": "pinv"}),
    "input_limits": Row("2"),
    "input_lower": Row([-1.0], needs=LIMITS),
    "input_upper": Row([1.0], needs=LIMITS),
    "barrier_gamma": Row(10.0, needs=LIMITS),
    "loop_integrator": Row("rk4"),
    "loop_step_size": Row(0.005, unread=ADAPTIVE_LOOP),
    "loop_step_count": Row(2, needs={"loop.step_size": None}, unread=ADAPTIVE_LOOP),
    **tolerance_rows("loop", ADAPTIVE_LOOP),
    "lookahead_integrator": Row("rk4"),
    "lookahead_step_size": Row(0.01, needs={"lookahead.step_count": None},
                               unread=ADAPTIVE_LOOKAHEAD),
    "lookahead_steps": Row(20, unread=ADAPTIVE_LOOKAHEAD),
    **tolerance_rows("lookahead", ADAPTIVE_LOOKAHEAD),
    "rtol": Row(1e-6, ADAPTIVE_LOOP),
    "atol": Row(1e-9, ADAPTIVE_LOOP),
    "t_final": Row(0.06),
    "output_step": Row(0.02),
    "sample_period": Row(0.02, needs={"simulation.output_step": 0.02}),
    "dt": Row(0.005, unread=ADAPTIVE_LOOP),
    "x0": Row([0.2]),
    "u0": Row([0.1]),
    "noise_standard_deviation": Row(0.01, needs=SAMPLED),
    "noise_seed": Row(7, needs=SAMPLED, with_={"noise_standard_deviation": 0.01}),
    "input_delay_samples": Row(1, needs=SAMPLED),
    "error_window": Row([0.01, 0.05]),
}


def test_every_entry_has_a_row():
    assert sorted(ROWS) == sorted(SETTINGS)


# ---- the front-ends ----------------------------------------------------------------------------

def flag_text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(repr(v) for v in value)
    if isinstance(value, dict):
        return ",".join(repr(v) for v in value.values())
    return str(value)


def write_case(tmp_path, keys, name="case.toml"):
    path = tmp_path / name
    path.write_text(toml_text(with_keys(base_case(), keys)))
    return path


def case_json(entry):
    """The case as ClosedLoopCaseToJson gives it, without what differs run to run."""
    return {"params": entry["params"], "metrics": entry["metrics"]}


class Refused(Exception):
    """A front-end's refusal: its message."""


def by_keyword(tmp_path, row, name, value):
    path = write_case(tmp_path, row.needs)
    keywords = {SETTINGS[n]["python"]: v for n, v in row.with_.items()}
    keywords[SETTINGS[name]["python"]] = value
    try:
        return case_json(lookahead.run_case(str(path), **keywords).to_json())
    except (ValueError, TypeError) as error:
        raise Refused(str(error)) from None


def by_file(tmp_path, row, name, value, keys=None):
    keys = dict(row.needs if keys is None else keys)
    keys[SETTINGS[name]["file_key"]] = value
    path = write_case(tmp_path, keys, "file.toml")
    try:
        return case_json(lookahead.run_case(str(path)).to_json())
    except ValueError as error:
        raise Refused(str(error)) from None


def run_program(arguments):
    """Runs a program; its refusal (exit status 2, nothing written: no --out directory) as
    Refused."""
    out = arguments[arguments.index("--out") + 1]
    done = subprocess.run(arguments, capture_output=True, text=True, timeout=60)
    if done.returncode == 2:
        assert not os.path.exists(out), (arguments, "written before the refusal", done.stderr)
        raise Refused(done.stderr)
    assert done.returncode == 0, (arguments, done.stderr)
    return done


def by_flag(tmp_path, row, name, value, keys=None):
    path = write_case(tmp_path, row.needs if keys is None else keys, "flag.toml")
    arguments = [TRACK, str(path), "--out", str(tmp_path / "track")]
    for n, v in row.with_.items():
        arguments += [SETTINGS[n]["flag"], flag_text(v)]
    run_program(arguments + [SETTINGS[name]["flag"], flag_text(value)])
    with open(tmp_path / "track" / "summary.json") as summary:
        return case_json(json.load(summary)["cases"][0])


SWEEP_METRICS = ["error_integral", "mean_abs_error", "max_abs_output", "peak_abs_input"]


def grid_fields(row, name, value):
    """The one-point grid of the entry and of the settings given with it: (field, value),
    an array by its entries (`simulation.x0[0]`)."""
    fields = []
    for n, v in list(row.with_.items()) + [(name, value)]:
        key = SETTINGS[n]["sweep_key"]
        if isinstance(v, (list, tuple)):
            fields += [(f"{key}[{i}]", entry) for i, entry in enumerate(v)]
        else:
            fields.append((key, v))
    return fields


def by_sweep(tmp_path, row, name, value, keys=None):
    """The program sweep's row: the metrics it reports (it writes no case JSON per point)."""
    path = write_case(tmp_path, row.needs if keys is None else keys, "sweep.toml")
    arguments = [SWEEP, str(path), "--out", str(tmp_path / "sweep"), "--threads", "1"]
    for field, v in grid_fields(row, name, value):
        arguments += ["--grid", f"{field}={flag_text(v)}"]
    run_program(arguments)
    with open(tmp_path / "sweep" / "sweep.csv") as table:
        rows = list(csv.DictReader(table))
    assert len(rows) == 1 and rows[0]["status"] == "ok", rows
    return {key: float(rows[0][key]) for key in SWEEP_METRICS if key in rows[0]}


def by_sweep_point(tmp_path, row, name, value, keys=None):
    """The case a one-point grid builds (CaseSweep::CheckGrid and CaseAt), run: its case JSON."""
    path = write_case(tmp_path, row.needs if keys is None else keys, "point.toml")
    point = {field: flag_text(v) if isinstance(v, bool) else v
             for field, v in grid_fields(row, name, value)}
    try:
        return case_json(lookahead.run_sweep_point(str(path), point).to_json())
    except (ValueError, TypeError) as error:
        raise Refused(str(error)) from None


FRONT_ENDS = {"keyword": ("python", by_keyword), "file": ("file_key", by_file),
              "flag": ("flag", by_flag), "sweep": ("sweep_key", by_sweep),
              "sweep_point": ("sweep_key", by_sweep_point)}


def cases_of(front_end):
    column = FRONT_ENDS[front_end][0]
    return sorted(name for name, s in SETTINGS.items() if s[column])


# ---- the same case -----------------------------------------------------------------------------

@pytest.mark.parametrize("name", cases_of("keyword"))
def test_the_keyword_changes_the_case(tmp_path, name):
    row = ROWS[name]
    base = case_json(lookahead.run_case(str(write_case(tmp_path, row.needs))).to_json())
    if row.with_:
        keywords = {SETTINGS[n]["python"]: v for n, v in row.with_.items()}
        base = case_json(lookahead.run_case(str(write_case(tmp_path, row.needs)),
                                            **keywords).to_json())
    assert by_keyword(tmp_path, row, name, row.value) != base, name


@pytest.mark.parametrize("front_end", ["file", "flag", "sweep", "sweep_point"])
@pytest.mark.parametrize("name", sorted(ROWS))
def test_each_front_end_yields_the_keywords_case(tmp_path, name, front_end):
    column, through = FRONT_ENDS[front_end]
    if not SETTINGS[name][column]:
        pytest.skip(f"{name} has no {column}")
    row = ROWS[name]
    if front_end == "file" and row.with_:
        pytest.skip(f"{name} needs {list(row.with_)}, which have no file key")
    expected = by_keyword(tmp_path, row, name, row.value)
    got = through(tmp_path, row, name, row.value)
    if front_end == "sweep":
        expected = {key: expected["metrics"][key] for key in got}
        assert got, "the sweep's row has none of " + ", ".join(SWEEP_METRICS)
    if front_end == "flag":  # track adds metrics of its own (max_abs_error) to the case JSON
        got["metrics"] = {key: got["metrics"].get(key, "missing") for key in expected["metrics"]}
    assert got == expected


# ---- the same refusal --------------------------------------------------------------------------

def out_of_range(name):
    """A value outside the schema's range, or None when the entry has no range."""
    row, setting = ROWS[name], SETTINGS[name]
    if row.bad is not None:
        return row.bad
    text = setting["range"]
    if setting["type"] == "name":
        return "nonesuch"
    if setting["type"] not in ("real", "integer") or not text:
        return None
    if text.startswith("in ("):
        return float(text[4:].split(",")[1].rstrip(")")) + 1.0
    low = text.split(" and ")[0].split()
    bound = float(low[1])
    below = bound - 1 if setting["type"] == "integer" else bound - 1.0
    return int(below) if setting["type"] == "integer" else below


def wrong_type(name):
    """A Python value of the wrong type for the entry."""
    kind = SETTINGS[name]["type"]
    return 3 if kind in ("name", "text", "boolean") else "abc"


def reason(message, label):
    """The schema's text after 'LABEL = VALUE: ', up to where a front-end names its origins."""
    start = message.find(label + " = ")
    assert start >= 0, (label, message)
    rest = message[start + len(label) + 3:]
    why = rest[rest.find(": ") + 2:]
    for end in (" (from ", "; drop it", "\n"):
        if end in why:
            why = why[:why.find(end)]
    return why


def label_of(name):
    return SETTINGS[name]["file_key"] or name


def refusal(tmp_path, front_end, name, row):
    """The front-end's refusal of row.value given with row.needs (the file keys) and row.with_."""
    through = by_keyword if front_end == "keyword" else FRONT_ENDS[front_end][1]
    with pytest.raises(Refused) as refused:
        through(tmp_path, row, name, row.value)
    return str(refused.value)


def has_front_end(name, front_end):
    column = FRONT_ENDS[front_end][0]
    return bool(SETTINGS[name][column]) and not (front_end == "file" and ROWS[name].with_)


def unread_row(name):
    """The entry's value in a case that does not read it (a read_when condition fails)."""
    row = ROWS[name]
    if name == "noise_seed":  # sampled, but the noise is off: the seed selects nothing
        return Row(row.value, SAMPLED)
    return Row(row.value, row.unread if row.unread is not None else {}, row.with_)


def refused_rows():
    """(kind, name, row) for every refusal the schema defines for an entry."""
    rows = []
    for name in sorted(ROWS):
        bad = out_of_range(name)
        if bad is not None:
            rows.append(("out_of_range", name, Row(bad, ROWS[name].needs, ROWS[name].with_)))
        rows.append(("wrong_type", name,
                     Row(wrong_type(name), ROWS[name].needs, ROWS[name].with_)))
        if SETTINGS[name]["read_when"]:
            rows.append(("unread", name, unread_row(name)))
    return rows


@pytest.mark.parametrize("kind, name, row", refused_rows(),
                         ids=[f"{k}-{n}" for k, n, _ in refused_rows()])
def test_run_case_refuses_with_the_schemas_text(tmp_path, kind, name, row):
    keyword = SETTINGS[name]["python"]
    message = refusal(tmp_path, "keyword", name, row)
    assert message.startswith(f"keyword {keyword}: {label_of(name)} = "), message
    if kind == "wrong_type":
        with pytest.raises(TypeError):
            by_keyword_raw(tmp_path, row, name, row.value)
    else:
        with pytest.raises(ValueError):
            by_keyword_raw(tmp_path, row, name, row.value)
    if kind == "unread":
        assert "not read by this case: it is read when" in message, message


@pytest.mark.parametrize("front_end", ["file", "flag", "sweep", "sweep_point"])
@pytest.mark.parametrize("kind, name, row", refused_rows(),
                         ids=[f"{k}-{n}" for k, n, _ in refused_rows()])
def test_each_front_end_refuses_with_the_keywords_text(tmp_path, kind, name, row, front_end):
    if not has_front_end(name, front_end):
        pytest.skip(f"{name} has no {FRONT_ENDS[front_end][0]}")
    if (kind == "wrong_type" and front_end in ("flag", "sweep") and
            SETTINGS[name]["type"] in ("name", "text")):
        pytest.skip("a flag and a grid value are text: an unknown name is out of range")
    label = label_of(name)
    expected = reason(refusal(tmp_path, "keyword", name, row), label)
    assert expected
    assert reason(refusal(tmp_path, front_end, name, row), label) == expected


def by_keyword_raw(tmp_path, row, name, value):
    keywords = {SETTINGS[n]["python"]: v for n, v in row.with_.items()}
    keywords[SETTINGS[name]["python"]] = value
    return lookahead.run_case(str(write_case(tmp_path, row.needs)), **keywords)


def test_an_unknown_keyword_lists_the_valid_ones(tmp_path):
    with pytest.raises(TypeError, match=r"unknown keyword 'alhpa'; the keywords are T, alpha, "):
        lookahead.run_case(str(write_case(tmp_path, {})), alhpa=2.0)
