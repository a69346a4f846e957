"""Atomic file writes: every output goes to a temporary file in its own folder and is renamed
onto its name only when complete, so a kill leaves the previous complete file or none."""

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path, suffix=".tmp", fsync=False):
    """Yield a temporary path beside ``path``; when the block ends normally the file is made
    world-readable (0644; mkstemp makes 0600), optionally fsync'd, and renamed onto ``path``.
    On any exception the temporary file is removed and the exception re-raised."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=suffix)
    os.close(handle)
    try:
        yield temporary
        if fsync:
            with open(temporary, "rb") as stream:
                os.fsync(stream.fileno())
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise
