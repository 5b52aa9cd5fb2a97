"""Build step for the C++ part (src/search/): CMake builds libadversary_search.so into builds/release/,
and build_ext copies it into the package as adversarial_translate/adversary/windows/_native/ (the source tree
for `pip install -e .`, the wheel for `pip install .`). Everything else is in pyproject.toml.

A missing cmake or compiler, or a failed build, is a warning, not an error: the heuristics then run
in Python (adversary/native_heuristics.py says so at run time).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
SOURCE = ROOT / "src" / "search"
BUILD = ROOT / "builds" / "release"
LIBRARY = "libadversary_search.so" if sys.platform != "darwin" else "libadversary_search.dylib"
EXTENSION = "adversarial_translate.adversary.windows._native.libadversary_search"


def cmake_program() -> str | None:
    """The cmake on PATH, else the one of the `cmake` PyPI package if installed."""
    found = shutil.which("cmake")
    if found:
        return found
    try:
        import cmake  # type: ignore[import-not-found]
    except ImportError:
        return None
    return str(Path(cmake.CMAKE_BIN_DIR) / "cmake")


def stale_cache(build: Path) -> bool:
    """A CMakeCache.txt written for another source folder (a moved or copied checkout)."""
    cache = build / "CMakeCache.txt"
    if not cache.is_file():
        return False
    for line in cache.read_text(errors="replace").splitlines():
        if line.startswith("CMAKE_HOME_DIRECTORY:"):
            return Path(line.split("=", 1)[1]).resolve() != SOURCE
    return True


def build_library() -> Path:
    """Configure and build with CMake (Release); the built library's path."""
    cmake = cmake_program()
    if cmake is None:
        raise OSError("cmake not found (install cmake, e.g. `pip install cmake` or the OS package)")
    if stale_cache(BUILD):
        shutil.rmtree(BUILD)
    BUILD.mkdir(parents=True, exist_ok=True)
    subprocess.run([cmake, "-S", str(SOURCE), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Release"],
                   check=True)
    jobs = str(max(1, min(2, os.cpu_count() or 1)))
    subprocess.run([cmake, "--build", str(BUILD), "--parallel", jobs], check=True)
    return BUILD / LIBRARY


class CMakeBuild(build_ext):
    """build_ext whose one extension is the CMake-built library, copied under its plain name."""

    def run(self) -> None:
        try:
            self._built = build_library()
        except (OSError, subprocess.CalledProcessError) as error:
            print(f"WARNING: C++ heuristics not built ({error}); h_add/h_ff will run in Python",
                  file=sys.stderr)
            self.extensions = []
            return
        if self.inplace or getattr(self, "editable_mode", False):
            # the source-tree copy (editable installs) needs its folder
            package = EXTENSION.rsplit(".", 1)[0]
            Path(self.get_finalized_command("build_py").get_package_dir(package)).mkdir(exist_ok=True)
        super().run()

    def get_ext_filename(self, fullname: str) -> str:
        return os.path.join(*fullname.split(".")[:-1], LIBRARY)

    def build_extension(self, ext: Extension) -> None:
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(self._built, target)


setup(ext_modules=[Extension(EXTENSION, sources=[])], cmdclass={"build_ext": CMakeBuild})
