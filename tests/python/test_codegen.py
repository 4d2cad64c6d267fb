"""Generated C controllers from Python (lookahead::codegen): codegen(case, out_dir, prefix=...)
writes the files of the program `codegen` and returns their paths; the demo it writes, compiled
and run, ends where run_case ends (the two tanks: an Euler loop whose step is the sample
period, so the sampled-data loop is the plain one); a case it cannot generate raises
CaseFileError naming the key."""
import os
import shutil
import subprocess

import pytest

import lookahead
from conftest import relative_difference, source_dir

CASES = os.path.join(source_dir(), "data", "cases")
TANKS = os.path.join(CASES, "two_tanks.toml")


def test_codegen_writes_the_files_and_returns_their_paths(tmp_path):
    paths = lookahead.codegen(TANKS, tmp_path / "out", prefix="tanks")
    names = ["tanks.h", "tanks.c", "tanks_demo.c", "CMakeLists.txt"]
    assert paths == [str(tmp_path / "out" / name) for name in names]
    assert all(os.path.isfile(path) for path in paths)
    header = open(paths[0]).read()
    assert "#define tanks_N 2" in header and "#define tanks_K 1" in header
    assert "tanks_step_with_reference" in header


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_the_demo_ends_where_run_case_ends(tmp_path):
    case = lookahead.load_case(TANKS)
    paths = lookahead.codegen(case, tmp_path, prefix="tanks")
    demo = str(tmp_path / "demo")
    subprocess.run(["cc", "-std=c99", "-O1", paths[1], paths[2], "-o", demo, "-lm"], check=True)
    output = subprocess.run([demo], capture_output=True, text=True, check=True).stdout
    last = [line.split() for line in output.splitlines() if line.startswith("sample ")][-1]
    run = lookahead.run_case(case)
    assert float(last[1]) == pytest.approx(run.time[-1], abs=1e-12)
    assert relative_difference([float(v) for v in last[2:4]], run.states[-1]) <= 1e-12
    assert relative_difference(float(last[4]), run.inputs[-1][0]) <= 1e-12


def test_a_case_it_cannot_generate_names_the_key(tmp_path):
    with pytest.raises(lookahead.CaseFileError) as error:
        lookahead.codegen(os.path.join(CASES, "two_tanks_reference_mp.toml"), tmp_path)
    assert error.value.key == "lookahead.name" and "reference-mp" in str(error.value)
    assert not os.listdir(tmp_path)
    with pytest.raises(ValueError, match="half"):
        lookahead.codegen(TANKS, tmp_path, precision="half")
