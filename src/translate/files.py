"""Writing output files safely, the one way every command does it.

A file appears whole or not at all: the text goes to a temporary file in the same directory,
which then replaces the target by a rename. The new file gets the mode a plain `open` would
give (0666 less the umask, 0644 usually), as FD's own outputs have, not mkstemp's private 0600.
A target that exists but is not a regular file (/dev/null, a FIFO) is written to, never replaced.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomically(path: str | Path, data: str | bytes) -> None:
    """Write `data` to `path` so that readers see the old file or the whole new one."""
    path = Path(path)
    mode = "wb" if isinstance(data, bytes) else "w"
    if path.exists() and not path.is_file():
        with open(path, mode) as stream:
            stream.write(data)
        return
    handle, temporary = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                                         prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(handle, 0o666 & ~_umask())
        with os.fdopen(handle, mode) as stream:
            stream.write(data)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise
