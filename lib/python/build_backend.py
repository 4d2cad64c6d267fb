"""The PEP 517 build backend of `pip install .`: configures the repository with CMake (Release,
Ninja when found, no tests or studies) into build/pip-<python tag>, builds the target
`lookahead_python` and packs the module into a wheel. It needs CMake, a C++ compiler and the
Debian packages of .ci/install-deps, and downloads nothing, so `requires = []` and
`--no-build-isolation` are both fine. CMAKE_ARGS (split on spaces) is passed to the configure
step, e.g. CMAKE_ARGS="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"."""
import base64
import hashlib
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NAME = "lookahead"


def _version():
    """The project's version, from project(lookahead VERSION x.y.z) in CMakeLists.txt."""
    with open(os.path.join(SOURCE_DIR, "CMakeLists.txt"), encoding="utf-8") as cmake_lists:
        match = re.search(r"project\(lookahead VERSION ([0-9.]+)", cmake_lists.read())
    if not match:
        raise RuntimeError("build_backend: no project(lookahead VERSION ...) in CMakeLists.txt")
    return match.group(1)


def _tag():
    """The wheel tag of this interpreter: cp311-cp311-linux_x86_64 and the like."""
    python = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = re.sub(r"[-.]", "_", sysconfig.get_platform())
    return f"{python}-{python}-{platform}"


def _build_module():
    """Configures and builds the module; returns the path of the built extension file."""
    build_dir = os.path.join(SOURCE_DIR, "build", f"pip-{_tag()}")
    configure = ["cmake", "-S", SOURCE_DIR, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                 "-DLOOKAHEAD_BUILD_TESTS=OFF", "-DLOOKAHEAD_BUILD_STUDIES=OFF",
                 "-DLOOKAHEAD_BUILD_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"]
    if shutil.which("ninja") and not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
        configure += ["-G", "Ninja"]
    configure += os.environ.get("CMAKE_ARGS", "").split()
    subprocess.run(configure, check=True, stdout=sys.stderr)
    jobs = str(os.cpu_count() or 1)
    subprocess.run(["cmake", "--build", build_dir, "-j", jobs, "--target", "lookahead_python"],
                   check=True, stdout=sys.stderr)
    module = os.path.join(build_dir, "lib", "python",
                          NAME + sysconfig.get_config_var("EXT_SUFFIX"))
    if not os.path.isfile(module):
        raise RuntimeError(f"build_backend: the build did not produce {module}")
    return module


def _metadata():
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {_version()}\n"
            "Summary: Tracking control by lookahead simulation: the Newton-Raphson flow "
            "controller\nRequires-Python: >=3.9\nRequires-Dist: numpy\n")


def _record_line(path, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{path},sha256={digest},{len(data)}"


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist_info = f"{NAME}-{_version()}.dist-info"
    os.makedirs(os.path.join(metadata_directory, dist_info), exist_ok=True)
    with open(os.path.join(metadata_directory, dist_info, "METADATA"), "w") as metadata:
        metadata.write(_metadata())
    return dist_info


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    """Builds the module and writes NAME-VERSION-TAG.whl into wheel_directory."""
    module = _build_module()
    version, tag = _version(), _tag()
    dist_info = f"{NAME}-{version}.dist-info"
    files = {
        os.path.basename(module): open(module, "rb").read(),
        f"{dist_info}/METADATA": _metadata().encode(),
        f"{dist_info}/WHEEL": (f"Wheel-Version: 1.0\nGenerator: lookahead build_backend\n"
                               f"Root-Is-Purelib: false\nTag: {tag}\n").encode(),
    }
    record = [_record_line(path, data) for path, data in files.items()]
    record.append(f"{dist_info}/RECORD,,")
    files[f"{dist_info}/RECORD"] = ("\n".join(record) + "\n").encode()
    wheel_name = f"{NAME}-{version}-{tag}.whl"
    with zipfile.ZipFile(os.path.join(wheel_directory, wheel_name), "w",
                         zipfile.ZIP_DEFLATED) as wheel:
        for path, data in files.items():
            wheel.writestr(path, data)
    return wheel_name
