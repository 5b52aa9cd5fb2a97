"""One attack run per SAS file: an exclusive lock beside it for the whole run.

Two runs in one directory share output.sas: each one's search could read the other's attacked
task and use an operator its own report lists as removed. With --adversary the driver takes a
non-blocking flock on `.output.sas.lock` (for the SAS file's name) before anything runs; a second
run fails at once with one line and FD's driver input error, touching nothing. The kernel drops
the lock when the process ends, however it ends, so a lock file left behind blocks nobody.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

from adversarial_translate.errors import OutputError, UsageError


class RunLocked(UsageError):
    """Another run holds the lock on this SAS file."""


class RunLock:
    """Holds the flock on `.NAME.lock` beside the SAS file NAME until `release`."""

    def __init__(self, sas_file: Path) -> None:
        self.sas_file = sas_file
        self.path = sas_file.parent / f".{sas_file.name}.lock"
        self.descriptor: int | None = None

    def acquire(self) -> None:
        """Lock, or raise RunLocked. A lock file the holder has just removed does not count: after
        locking, it must still be the file at `path` (else open the new one and try again)."""
        while True:
            try:
                descriptor = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
            except OSError as error:
                raise OutputError(f"cannot create the lock file {self.path}: {error.strerror}") from None
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(descriptor)
                raise RunLocked(f"another run is using {self.sas_file} (it holds {self.path}); "
                                "run it in another directory") from None
            try:
                same = os.path.samestat(os.fstat(descriptor), os.stat(self.path))
            except FileNotFoundError:
                same = False
            if same:
                self.descriptor = descriptor
                return
            os.close(descriptor)

    def release(self) -> None:
        """Remove the lock file while still holding the lock, then let go."""
        if self.descriptor is None:
            return
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass
        os.close(self.descriptor)
        self.descriptor = None


def lock_for(sas_file: Path) -> RunLock | None:
    """The lock a run on `sas_file` takes; None for a target that is not a regular file (/dev/null),
    which no search reads back."""
    sas_file = Path(sas_file)
    if sas_file.exists() and not sas_file.is_file():
        return None
    return RunLock(sas_file)
