"""Output folders that belong to one run: claimed under a lock, never mixed with another run's
files, and left as they were found when the run is refused.

``RunFolder(path, owner, existing)`` claims a folder for one run:
- a path that is an existing file, or that cannot be created or written, is an InputError;
- ``.spf-run`` in the folder names the run that owns it (scene, case, pid, host, start) and is
  locked (``flock``) while the run is on, so a second run into the same folder is refused at
  once; it is removed when the run ends, and the lock dies with its process, so a killed run
  leaves no stale lock (only an unlocked marker, which marks the folder as spf's);
- a folder holding another run's files is refused (``existing="refuse"``, the command line's
  default), cleared first (``"clear"``: ``--overwrite``, and what ``spf verify`` does to a case
  it reruns) or kept (``"resume"``: continuing that run); a folder with files that spf did not
  write (no ``.spf-run``, no ``params.json``) is never cleared;
- ``log(line)`` appends a time-stamped line to ``run.log`` (a log grows as the run goes, so it
  is the one file not written through a temporary name);
- if the run fails with bad input after the claim, the files it wrote are removed again (and the
  folder, if the run created it), so a refused run leaves nothing behind.
"""

import fcntl
import json
import os
import shutil
import socket
import time
from pathlib import Path

from spf.errors import InputError

MARKER = ".spf-run"
LOG = "run.log"
EXISTING = ("refuse", "clear", "resume")
# Files that identify a folder as spf's once its run has ended (the marker goes with the run).
SPF_FILES = ("params.json", "metrics.json", LOG)


def output_path_problem(path):
    """Why ``path`` cannot be an output folder, checked without creating anything (or None)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        return f"output folder {path} is an existing file, not a folder; give a folder (--out DIR)"
    parent = next((p for p in [path, *path.parents] if p.exists()), None)
    if parent is None or not parent.is_dir():
        return f"output folder {path} cannot be created: {parent} is not a folder"
    if not os.access(parent, os.W_OK | os.X_OK):
        return f"output folder {path} cannot be created or written: {parent} is not writable"
    return None


class RunFolder:
    """A claimed output folder (a context manager); see the module docstring."""

    def __init__(self, path, owner, existing="refuse", resumable=None):
        """resumable: with existing="resume", a function of the folder's path that returns why
        the run must not continue there (a one-line reason, refused as InputError) or None;
        it runs under the lock, after the scene check."""
        if existing not in EXISTING:
            raise ValueError(f"existing must be one of {EXISTING}, got {existing!r}")
        self.path = Path(path)
        self.owner = dict(owner)
        self.existing = existing
        self.resumable = resumable
        self.created = False
        self.fresh = False  # the folder held nothing of value when claimed
        self._fd = None

    def __enter__(self):
        problem = output_path_problem(self.path)
        if problem:
            raise InputError(problem)
        self.created = not self.path.exists()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise InputError(f"output folder {self.path} cannot be created "
                             f"({error.strerror or error}); choose a writable folder") from None
        marker = self.path / MARKER
        had_marker = marker.exists()
        try:
            self._fd = os.open(marker, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as error:
            self._undo_create()
            raise InputError(f"output folder {self.path} is not writable: "
                             f"{error.strerror or error}") from None
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            if os.fstat(self._fd).st_ino != os.stat(marker).st_ino:
                raise BlockingIOError  # its owner removed it as we opened it: in use still
        except OSError:
            holder = _read_marker(marker)
            os.close(self._fd)
            self._fd = None
            raise InputError(f"output folder {self.path} is in use by another spf run "
                             f"({_describe(holder)}); wait for it to finish or choose another "
                             "--out") from None
        try:
            self._check_contents(had_marker)
        except BaseException:
            self._release(remove_marker=not had_marker)
            self._undo_create()
            raise
        self.owner.update(pid=os.getpid(), host=socket.gethostname(),
                          started=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
        text = json.dumps(self.owner, default=str).encode()
        os.ftruncate(self._fd, 0)
        os.pwrite(self._fd, text + b"\n", 0)
        return self

    def _check_contents(self, had_marker):
        others = sorted(p.name for p in self.path.iterdir() if p.name != MARKER)
        if not others:
            self.fresh = True
            return
        listed = ", ".join(others[:4]) + (", ..." if len(others) > 4 else "")
        spf_owned = had_marker or any(name in others for name in SPF_FILES)
        if self.existing == "refuse":
            raise InputError(f"output folder {self.path} holds another run's files ({listed}); "
                             "use --overwrite to replace them, or choose another --out")
        if not spf_owned:
            raise InputError(f"output folder {self.path} holds files that spf did not write "
                             f"({listed}); refusing to clear it: choose another --out")
        if self.existing == "resume":
            scene = (_read_marker(self.path / "params.json").get("scene")
                     or _read_marker(self.path / MARKER).get("scene"))
            if scene is not None and scene != self.owner.get("scene"):
                raise InputError(f"output folder {self.path} holds a run of scene {scene!r}, "
                                 f"not {self.owner.get('scene')!r}: it cannot be resumed here")
            problem = self.resumable(self.path) if self.resumable is not None else None
            if problem:
                raise InputError(problem)
            return
        for name in others:
            target = self.path / name
            if target.is_dir() and not target.is_symlink():
                shutil.rmtree(target)
            else:
                target.unlink()
        self.fresh = True

    def log(self, line):
        """Append a time-stamped line to run.log."""
        with open(self.path / LOG, "a") as f:
            f.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {line}\n")

    def __exit__(self, kind, error, traceback):
        refused = kind is not None and issubclass(kind, InputError)
        if refused and self.fresh:
            for entry in self.path.iterdir():
                if entry.name == MARKER:
                    continue
                if entry.is_dir() and not entry.is_symlink():
                    shutil.rmtree(entry)
                else:
                    entry.unlink()
        # The marker goes with the run: params.json (or run.log) marks the folder as spf's.
        self._release(remove_marker=True)
        if refused and self.fresh:
            self._undo_create()
        return False

    def _release(self, remove_marker):
        if self._fd is None:
            return
        if remove_marker:
            (self.path / MARKER).unlink(missing_ok=True)
        os.close(self._fd)  # releases the flock
        self._fd = None

    def _undo_create(self):
        if self.created:
            try:
                self.path.rmdir()
            except OSError:
                pass


def _read_marker(path):
    try:
        return json.loads(Path(path).read_text() or "{}")
    except (OSError, ValueError):
        return {}


def _describe(owner):
    if not owner:
        return "owner unknown"
    parts = [f"scene {owner['scene']}" if owner.get("scene") else None,
             f"pid {owner['pid']}" if owner.get("pid") else None,
             f"on {owner['host']}" if owner.get("host") else None,
             f"since {owner['started']}" if owner.get("started") else None]
    return ", ".join(p for p in parts if p)


def move_into(staging, folder):
    """Rename every file of ``staging`` into ``folder`` (the same file system, so each rename is
    atomic), world-readable; returns the names moved."""
    moved = []
    for entry in sorted(Path(staging).iterdir()):
        entry.chmod(0o644)
        os.replace(entry, Path(folder) / entry.name)
        moved.append(entry.name)
    return moved
