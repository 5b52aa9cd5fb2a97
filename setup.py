"""Build step for the C++ part (src/search/): CMake builds libadversary_search.so into builds/release/,
and build_ext copies it into the package as adversarial_translate/adversary/windows/_native/ (the source tree
for `pip install -e .`, the wheel for `pip install .`). Everything else is in pyproject.toml.

CMake is a build requirement (the `cmake` package from PyPI, in pyproject.toml), so pip brings it into the
build environment; that one is preferred, a cmake on PATH serves builds without isolation. A missing cmake or
C++17 compiler, or a failed build, fails the install with a message saying so, rather than installing a
package whose h_add/h_ff quietly run in Python (ADVERSARY_NATIVE=0 asks for that at run time).

The library is loaded with ctypes and uses no Python C-API, so the wheel is tagged `py3-none-<platform>`:
one wheel per platform serves every Python 3.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.bdist_wheel import bdist_wheel
from setuptools.command.build_ext import build_ext
from setuptools.errors import CompileError

ROOT = Path(__file__).resolve().parent
SOURCE = ROOT / "src" / "search"
BUILD = ROOT / "builds" / "release"
LIBRARY = "libadversary_search.so" if sys.platform != "darwin" else "libadversary_search.dylib"
EXTENSION = "adversarial_translate.adversary.windows._native.libadversary_search"


def cmake_program() -> str | None:
    """The cmake of the `cmake` PyPI package (the build requirement) if importable, else the one on PATH."""
    try:
        import cmake  # type: ignore[import-not-found]
    except ImportError:
        return shutil.which("cmake")
    program = Path(cmake.CMAKE_BIN_DIR) / "cmake"
    return str(program) if program.is_file() else shutil.which("cmake")


def stale_cache(build: Path, cmake: str) -> bool:
    """A CMakeCache.txt that this build cannot reuse: written for another source folder (a moved or copied
    checkout) or by another cmake (each isolated pip build has its own, and the old one may be gone)."""
    cache = build / "CMakeCache.txt"
    if not cache.is_file():
        return False
    entries = dict(line.split("=", 1) for line in cache.read_text(errors="replace").splitlines()
                   if "=" in line and not line.startswith(("#", "//")))
    home = entries.get("CMAKE_HOME_DIRECTORY:INTERNAL")
    command = entries.get("CMAKE_COMMAND:INTERNAL")
    return (home is None or Path(home).resolve() != SOURCE
            or command is None or Path(command).resolve() != Path(cmake).resolve())


def build_library() -> Path:
    """Configure and build with CMake (Release); the built library's path. Raises CompileError."""
    cmake = cmake_program()
    if cmake is None:
        raise CompileError("cmake not found: install it (`pip install cmake` or the OS package), or let pip "
                           "install the package with build isolation, which brings it")
    if stale_cache(BUILD, cmake):
        shutil.rmtree(BUILD)
    BUILD.mkdir(parents=True, exist_ok=True)
    jobs = str(max(1, min(2, os.cpu_count() or 1)))
    steps = [("configure", [cmake, "-S", str(SOURCE), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Release"]),
             ("build", [cmake, "--build", str(BUILD), "--parallel", jobs])]
    for step, command in steps:
        try:
            subprocess.run(command, check=True)
        except subprocess.CalledProcessError as error:
            raise CompileError(
                f"the C++ heuristics (src/search/) failed to {step}: cmake exited with status "
                f"{error.returncode} (its output above says why; a C++17 compiler, g++ or clang++, is "
                f"required)") from error
        except OSError as error:
            raise CompileError(f"cannot run cmake ({cmake}): {error}") from error
    library = BUILD / LIBRARY
    if not library.is_file():
        raise CompileError(f"the C++ build finished without {library}")
    return library


class CMakeBuild(build_ext):
    """build_ext whose one extension is the CMake-built library, copied under its plain name."""

    def run(self) -> None:
        # CompileError propagates: setuptools prints "error: ..." and the install exits non-zero
        self._built = build_library()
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


class PlatformWheel(bdist_wheel):
    """A wheel tagged py3-none-<platform>: it holds a native library, but no CPython extension."""

    def get_tag(self) -> tuple[str, str, str]:
        platform = super().get_tag()[2]
        return "py3", "none", platform


setup(ext_modules=[Extension(EXTENSION, sources=[])],
      cmdclass={"build_ext": CMakeBuild, "bdist_wheel": PlatformWheel})
