"""Writing output files safely, the one way every command does it.

A file appears whole or not at all: the text goes to a temporary file in the same directory,
which then replaces the target by a rename. The new file gets the mode a plain `open` would
give (0666 less the umask, 0644 usually), as FD's own outputs have, not mkstemp's private 0600.
A target that exists but is not a regular file (/dev/null, a FIFO) is written to, never replaced.

A run with several outputs (output.sas and its report) writes them with `write_all_atomically`:
every temporary file is written first, and only then are they renamed into place, so a failure
(an unwritable report, a full disk) leaves every previous output as it was.
"""

from __future__ import annotations

import contextlib
import errno
import os
import signal
import tempfile
import threading
from pathlib import Path
from typing import Iterator, Mapping

# Temporary files of writes under way, so a signal handler that ends the process can remove them.
_temporaries: set[str] = set()
# Signals held back while the renames run, so a run ends with all its outputs or none of them.
_HELD_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGXCPU)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _written_in_place(path: Path) -> bool:
    """An existing target that is not a regular file (a device, a FIFO): renaming onto it would replace it."""
    return path.exists() and not path.is_file() and not path.is_dir()


def _write_in_place(path: Path, data: str | bytes) -> None:
    with open(path, "wb" if isinstance(data, bytes) else "w") as stream:
        stream.write(data)


def _temporary_beside(path: Path, suffix: str) -> str:
    """A new empty file in the target's directory (registered until it is renamed or removed)."""
    handle, temporary = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                                         prefix=f".{path.name}.", suffix=suffix)
    _temporaries.add(temporary)
    os.close(handle)
    return temporary


def _remove(temporary: str) -> None:
    with contextlib.suppress(FileNotFoundError):
        os.unlink(temporary)
    _temporaries.discard(temporary)


def _write_temporary(path: Path, data: str | bytes) -> str:
    temporary = _temporary_beside(path, ".tmp")
    try:
        os.chmod(temporary, 0o666 & ~_umask())
        _write_in_place(Path(temporary), data)
    except BaseException:
        _remove(temporary)
        raise
    return temporary


def _backup(target: Path) -> str | None:
    """A second name for an existing target (a hard link), to put it back if a later rename fails."""
    if not os.path.lexists(target):
        return None
    backup = _temporary_beside(target, ".old")
    try:
        os.unlink(backup)
        os.link(target, backup, follow_symlinks=False)
    except OSError:
        _remove(backup)
        return None
    return backup


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT, SIGTERM, SIGHUP and SIGXCPU back (main thread only), then deliver the ones that came."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    arrived: list[int] = []
    held = [signum for signum in _HELD_SIGNALS if signal.getsignal(signum) is not None]  # None: set in C
    previous = {signum: signal.signal(signum, lambda number, frame: arrived.append(number)) for signum in held}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(arrived):
            signal.raise_signal(signum)


def _rename_all(staged: list[tuple[str, Path]]) -> None:
    """Rename each temporary onto its target; if one rename fails, undo the ones done before it
    (so every target but the last keeps a backup name until all are done)."""
    done: list[tuple[Path, bool, str | None]] = []  # target, existed before, backup
    try:
        for position, (temporary, target) in enumerate(staged):
            existed = os.path.lexists(target)
            backup = _backup(target) if position < len(staged) - 1 else None
            try:
                os.replace(temporary, target)
            except BaseException:
                if backup is not None:
                    _remove(backup)
                raise
            _temporaries.discard(temporary)
            done.append((target, existed, backup))
    except BaseException:
        for target, existed, backup in reversed(done):
            if backup is not None:
                os.replace(backup, target)
                _temporaries.discard(backup)
            elif not existed:
                _remove(str(target))
            # else: the file system refused a hard link, so the old file is gone
        raise
    for _, _, backup in done:
        if backup is not None:
            _remove(backup)


def write_all_atomically(outputs: Mapping[str | Path, str | bytes]) -> None:
    """Write every `path: data` of one run, or none: the temporary files are all written before any
    rename. On failure the targets keep their previous content and no temporary file is left."""
    targets = [(Path(path), data) for path, data in outputs.items()]
    seen: dict[str, Path] = {}
    for path, _ in targets:
        if not _written_in_place(path):
            other = seen.setdefault(os.path.realpath(path), path)
            if other is not path:
                raise ValueError(f"{other} and {path} are the same file")
    staged: list[tuple[str, Path]] = []
    try:
        for path, data in targets:
            if path.is_dir():
                raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
            if not _written_in_place(path):
                staged.append((_write_temporary(path, data), path))
        for path, data in targets:
            if _written_in_place(path):
                _write_in_place(path, data)
        with _signals_held():
            _rename_all(staged)
    finally:
        for temporary, _ in staged:
            if temporary in _temporaries:
                _remove(temporary)


def write_atomically(path: str | Path, data: str | bytes) -> None:
    """Write `data` to `path` so that readers see the old file or the whole new one."""
    write_all_atomically({path: data})


def discard_temporaries() -> None:
    """Remove the temporary files of writes under way: for a signal handler about to end the process."""
    for temporary in list(_temporaries):
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        _temporaries.discard(temporary)
