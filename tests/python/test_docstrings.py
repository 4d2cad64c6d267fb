"""Docstrings on everything public, and help(lookahead.simulate) reads like the C++ header
comment of Simulate (lib/include/lookahead/simulation/closed_loop_simulator.h)."""
import inspect
import os
import pydoc

import lookahead
from conftest import source_dir


def described(obj):
    """The docstring's text beyond pybind11's signature lines."""
    doc = inspect.getdoc(obj) or ""
    lines = [line for line in doc.splitlines()
             if line.strip() and not line.lstrip().startswith(obj.__name__ + "(")
             and not line.startswith("Overloaded function") and not line[:2].isdigit()]
    return " ".join(lines)


def public_names():
    return [name for name in dir(lookahead) if not name.startswith("_")]


def test_every_public_function_class_and_method_has_a_docstring():
    missing = []
    for name in public_names():
        obj = getattr(lookahead, name)
        if not callable(obj):
            continue
        if not described(obj):
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member_name, member in vars(obj).items():
                if member_name.startswith("_") or not callable(member):
                    continue
                if isinstance(member, staticmethod):
                    member = member.__func__
                if not described(member):
                    missing.append(f"{name}.{member_name}")
    assert not missing, missing


def test_help_of_simulate_reads_like_the_cpp_header():
    text = pydoc.render_doc(lookahead.simulate, renderer=pydoc.plaintext)
    header_path = os.path.join(source_dir(), "lib", "include", "lookahead", "simulation",
                               "closed_loop_simulator.h")
    with open(header_path) as header:
        cpp = header.read()
    # The phrases of the C++ comment that define the behaviour appear in the Python help.
    for phrase in ["Plain mode", "Sampled-data mode", "divergence_bound", "diverged",
                   "divergence_time", "SolverError or SingularJacobianError", "sliver step",
                   "parameter sweeps"]:
        assert phrase in cpp, phrase  # still the header's wording
        assert phrase in text, phrase
    assert "The GIL is released" in text
    assert "x0" in text and "error_window" in text and "ValueError" in text


def test_exceptions_and_version():
    assert issubclass(lookahead.SolverError, RuntimeError)
    assert issubclass(lookahead.SingularJacobianError, RuntimeError)
    assert "flag_name" in lookahead.SolverError.__doc__
    assert lookahead.__version__.count(".") == 2
