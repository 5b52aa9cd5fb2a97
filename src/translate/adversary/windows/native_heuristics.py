"""ctypes binding of the C++ relaxed exploration (src/search/) behind search_heuristics.py's h_add and h_ff.

The library `libadversary_search.so` is built by the package's install step (setup.py runs CMake)
into `adversary/windows/_native/`; a developer's own `cmake --build builds/release` at the repository root
is found too. When it is missing or does not load, `load()` says so once on stderr and returns
None, and the heuristics stay in Python. ADVERSARY_NATIVE=0 forces Python; ADVERSARY_NATIVE=PATH
names the library file.
"""

from __future__ import annotations

import ctypes
import os
import sys
import weakref
from array import array
from pathlib import Path
from typing import Callable, Sequence

ABI_VERSION = 2
LIBRARY_NAMES = ("libadversary_search.so", "libadversary_search.dylib")
_HERE = Path(__file__).resolve().parent

_library: ctypes.CDLL | None = None
_load_error: str | None = None
_loaded = False


def candidates() -> list[Path]:
    """Where the library is looked for, in order."""
    setting = os.environ.get("ADVERSARY_NATIVE", "")
    if setting and setting not in ("0", "1", "off", "on"):
        return [Path(setting)]
    folders = [_HERE / "_native", _HERE.parents[3] / "builds" / "release"]
    return [folder / name for folder in folders for name in LIBRARY_NAMES]


def _declare(lib: ctypes.CDLL) -> None:
    p, i, d = ctypes.c_void_p, ctypes.c_int, ctypes.c_double
    lib.adv_abi_version.restype = i
    lib.adv_abi_version.argtypes = []
    lib.adv_relaxed_create.restype = p
    lib.adv_relaxed_create.argtypes = [i, p, i, i, p, p, p, p, p, p, i, i, p]
    lib.adv_relaxed_destroy.restype = None
    lib.adv_relaxed_destroy.argtypes = [p]
    lib.adv_relaxed_set_alive.restype = None
    lib.adv_relaxed_set_alive.argtypes = [p, ctypes.c_char_p]
    lib.adv_h2_create.restype = p
    lib.adv_h2_create.argtypes = [i, p, i, p, p, p, p, i, p, i, p]
    lib.adv_h2_destroy.restype = None
    lib.adv_h2_destroy.argtypes = [p]
    lib.adv_h2_dead_end.restype = i
    lib.adv_h2_dead_end.argtypes = [p, ctypes.c_char_p]
    for name in ("adv_relaxed_h_add", "adv_relaxed_h_ff"):
        getattr(lib, name).restype = d
        getattr(lib, name).argtypes = [p, p]


def load() -> ctypes.CDLL | None:
    """The loaded library, or None (with a one-time note on stderr saying why)."""
    global _library, _load_error, _loaded
    if _loaded:
        return _library
    _loaded = True
    if os.environ.get("ADVERSARY_NATIVE", "").lower() in ("0", "off"):
        _load_error = "disabled by ADVERSARY_NATIVE"
        return None
    errors = []
    for path in candidates():
        if not path.is_file():
            continue
        try:
            lib = ctypes.CDLL(str(path))
            _declare(lib)
            version = lib.adv_abi_version()
        except (OSError, AttributeError) as error:
            errors.append(f"{path}: {error}")
            continue
        if version != ABI_VERSION:
            errors.append(f"{path}: ABI version {version}, expected {ABI_VERSION}")
            continue
        _library = lib
        return lib
    _load_error = "; ".join(errors) or "libadversary_search not built (pip install the package, see builds/README.md)"
    print(f"adversary: C++ relaxed exploration unavailable ({_load_error}); h_add/h_ff run in Python",
          file=sys.stderr)
    return None


def load_error() -> str | None:
    """Why the library is not in use (None when it is, or when load() has not run)."""
    return _load_error


def _ints(values: Sequence[int]) -> array:
    return array("i", values)


def compressed_rows(rows: Sequence[Sequence[int]]) -> tuple[array, array]:
    """Compressed rows: starts (len(rows) + 1 of them) and the concatenated items."""
    starts, items = array("i", [0]), array("i")
    for row in rows:
        items.extend(row)
        starts.append(len(items))
    return starts, items


class NativeExploration:
    """The C++ relaxed exploration over plain arrays: facts are integers (variable offset + value),
    relaxed action a has preconditions pre[a], effects eff[a], a cost and the operator op_of[a];
    `alive()` returns the current flags, one per operator, of the operators not removed (read before
    each evaluation, so removals made during a search count at once)."""

    def __init__(self, lib: ctypes.CDLL, offsets: Sequence[int], num_facts: int,
                 pre: Sequence[Sequence[int]], eff: Sequence[Sequence[int]], cost: Sequence[int],
                 op_of: Sequence[int], goal: Sequence[int], num_operators: int,
                 alive: Callable[[], list[bool]]) -> None:
        self._lib = lib
        self._alive = alive
        pre_start, pre_facts = compressed_rows(pre)
        eff_start, eff_facts = compressed_rows(eff)
        arrays = [_ints(offsets), pre_start, pre_facts, eff_start, eff_facts,
                  _ints(cost), _ints(op_of), _ints(goal)]
        pointers = [a.buffer_info()[0] for a in arrays]
        self._num_vars = len(offsets)
        handle = lib.adv_relaxed_create(
            self._num_vars, pointers[0], num_facts, len(pre), *pointers[1:7], num_operators, len(goal),
            pointers[7])
        if not handle:
            raise MemoryError("adv_relaxed_create failed")
        self._handle = handle
        self._finalizer = weakref.finalize(self, lib.adv_relaxed_destroy, handle)
        self._alive_seen: list[bool] = []
        self._sync_alive()
        self._h_add = lib.adv_relaxed_h_add
        self._h_ff = lib.adv_relaxed_h_ff

    def _sync_alive(self) -> None:
        alive = self._alive()
        self._alive_seen = list(alive)
        self._lib.adv_relaxed_set_alive(self._handle, bytes(alive))

    def h_add(self, state: Sequence[int]) -> float:
        return self._evaluate(self._h_add, state)

    def h_ff(self, state: Sequence[int]) -> float:
        return self._evaluate(self._h_ff, state)

    def _evaluate(self, function, state: Sequence[int]) -> float:
        """One C++ evaluation, after telling the library which operators are still alive."""
        if self._alive() != self._alive_seen:
            self._sync_alive()
        values = array("i", state)
        if len(values) != self._num_vars:
            raise ValueError(f"state of {len(values)} values for {self._num_vars} variables")
        return function(self._handle, values.buffer_info()[0])
