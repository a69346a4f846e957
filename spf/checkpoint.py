"""Restart files: the whole integrator state, written atomically, read back bit for bit.

A checkpoint is one HDF5 file, ``checkpoint_<step>.hdf5`` in the run's checkpoint folder:
- root attrs: ``format`` = "spf-checkpoint", ``format_version``, ``spf_version``,
  ``git_revision``, ``step``, ``time``;
- ``fingerprint`` attr: JSON of what must match for a resume to continue the same run (the
  physics specs, t_end, the output times, the step controls, the particle count and box, and
  whatever the caller adds, e.g. the scene and its parameters);
- ``state``: ``spf.integrator.State.state_dict()`` (particles, time, step, accelerations,
  du/dt, per-particle arrays such as the h-update's neighbour counts, the constraint impulse,
  the pending re-sort order, the output counter, the time-step history);
- ``terms/<k>``: term k's ``state_dict()`` (e.g. the hydro term's Verlet pair list with its
  build positions and radii; a measurement's records so far), with the term's spec as text.
Every array is stored as it is in memory (float64, int64, ...), so reading it back gives the
same bits, and an uninterrupted run and a resumed one take the same steps.

The tree codec below stores nested dicts, lists, numpy arrays, scalars, None and Particles.
Writing goes to a temporary file in the same folder, which is flushed and renamed over the
final name, so a kill at any moment leaves the previous checkpoint intact or the new one whole.
"""

import json
import re
import time as wallclock
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from . import __version__
from .atomic import atomic_path
from .errors import CheckpointError
from .particles import Particles

FORMAT = "spf-checkpoint"
FORMAT_VERSION = 1
NAME_PATTERN = re.compile(r"checkpoint_(\d+)\.hdf5$")
KEEP = 2  # checkpoints kept: the newest and one before it, in case the newest is unreadable

_PARTICLE_ARRAYS = ("position", "velocity", "mass", "internal_energy", "smoothing_length",
                    "density", "pressure", "ids", "group", "particle_type")


def parse_interval(text):
    """``"600s"``, ``"10m"``, ``"2h"`` -> (None, seconds); ``"500"`` -> (steps, None).

    Raises ValueError naming the text and the accepted forms."""
    value = str(text).strip().lower()
    units = {"s": 1.0, "m": 60.0, "h": 3600.0}
    try:
        if value and value[-1] in units:
            seconds = float(value[:-1]) * units[value[-1]]
            if np.isfinite(seconds) and seconds > 0.0:
                return None, seconds
        else:
            steps = int(value)
            if steps > 0:
                return steps, None
    except ValueError:
        pass
    raise ValueError(f"--checkpoint-every expects a positive whole number of steps (e.g. 500) "
                     f"or a time with s, m or h (e.g. 600s, 10m), got {text!r}")


@dataclass
class Checkpointing:
    """When and where the integrator writes restart files.

    every_steps: after every this many steps; every_seconds: when this much wall time has passed
    since the last checkpoint (or the start); either or both."""

    directory: Path
    every_steps: int = None
    every_seconds: float = None
    keep: int = KEEP
    written: int = 0
    _last_wall: float = field(default=None, repr=False)

    def __post_init__(self):
        self.directory = Path(self.directory)
        if self.every_steps is None and self.every_seconds is None:
            raise ValueError("Checkpointing needs every_steps or every_seconds")

    def due(self, step):
        now = wallclock.perf_counter()
        if self._last_wall is None:
            self._last_wall = now
        if self.every_steps is not None and step % self.every_steps == 0:
            return True
        return self.every_seconds is not None and now - self._last_wall >= self.every_seconds

    def write(self, state_dict, term_dicts, fingerprint, step, time):
        path = write_checkpoint(self.directory / f"checkpoint_{step:09d}.hdf5", state_dict,
                                term_dicts, fingerprint, step, time)
        self.written += 1
        self._last_wall = wallclock.perf_counter()
        for old in checkpoint_files(self.directory)[:-self.keep]:
            old.unlink(missing_ok=True)
        return path


def checkpoint_files(directory):
    """The checkpoint files in ``directory``, oldest (lowest step) first."""
    directory = Path(directory)
    if not directory.is_dir():
        return []
    found = [(int(m.group(1)), path) for path in directory.iterdir()
             if (m := NAME_PATTERN.match(path.name))]
    return [path for _, path in sorted(found)]


def latest_checkpoint(directory):
    """The newest readable checkpoint in ``directory``, or None if there is none."""
    for path in reversed(checkpoint_files(directory)):
        try:
            with h5py.File(path, "r") as f:
                if f.attrs.get("format") == FORMAT:
                    return path
        except OSError:
            continue  # a file another process is writing, or a damaged one: try the older
    return None


def write_checkpoint(path, state_dict, term_dicts, fingerprint, step, time):
    """Write one checkpoint atomically (temporary file, flush, fsync, rename)."""
    from .snapshot import git_revision

    with atomic_path(path, fsync=True) as temporary:
        with h5py.File(temporary, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["spf_version"] = __version__
            f.attrs["git_revision"] = git_revision()
            f.attrs["step"] = int(step)
            f.attrs["time"] = float(time)
            f.attrs["fingerprint"] = canonical(fingerprint)
            _write_tree(f.create_group("state"), state_dict)
            _write_tree(f.create_group("terms"), list(term_dicts))
    return Path(path)


def _open(path):
    path = Path(path)
    try:
        f = h5py.File(path, "r")
    except OSError as error:
        raise CheckpointError(f"checkpoint {path} cannot be read: {error}") from None
    if f.attrs.get("format") != FORMAT:
        f.close()
        raise CheckpointError(f"{path} is not an spf checkpoint")
    version = int(f.attrs.get("format_version", -1))
    if version != FORMAT_VERSION:
        f.close()
        raise CheckpointError(f"checkpoint {path} has format version {version}; this spf "
                              f"reads version {FORMAT_VERSION}")
    return f


def check_fingerprint(path, fingerprint, only=None):
    """Raise CheckpointError naming the keys (of ``only``, default all) in which the
    checkpoint's fingerprint differs from ``fingerprint``."""
    with _open(path) as f:
        stored = json.loads(f.attrs["fingerprint"])
    wanted = json.loads(canonical(fingerprint))
    keys = sorted(k for k in (only or set(stored) | set(wanted)) if stored.get(k) != wanted.get(k))
    if keys:
        differences = "; ".join(_difference(k, stored.get(k), wanted.get(k)) for k in keys)
        raise CheckpointError(f"checkpoint {path} was written by a different run ({differences});"
                              " rerun without --resume, or with the same parameters")


def _difference(key, stored, wanted):
    if isinstance(stored, dict) and isinstance(wanted, dict):
        inner = sorted(k for k in set(stored) | set(wanted) if stored.get(k) != wanted.get(k))
        return ", ".join(f"{key}.{k}: stored {stored.get(k)!r}, now {wanted.get(k)!r}"
                         for k in inner)
    return f"{key}: stored {stored!r}, now {wanted!r}"


def read_checkpoint(path, fingerprint=None):
    """(state_dict, [term_dict, ...], attrs) from a checkpoint; with ``fingerprint``, raise
    CheckpointError unless the file was written by a run with the same one (naming the keys
    that differ)."""
    if fingerprint is not None:
        check_fingerprint(path, fingerprint)
    with _open(path) as f:
        attrs = {k: f.attrs[k] for k in f.attrs}
        return _read_tree(f["state"]), _read_tree(f["terms"]), attrs


def canonical(value):
    """JSON text of a fingerprint, keys sorted, non-JSON values as their repr."""
    return json.dumps(value, sort_keys=True, default=repr)


# --- the tree codec -------------------------------------------------------------------------
# A dict or list becomes a group (kind "dict" or "list", list items named 0, 1, ...); an array
# a dataset; Particles a group of kind "particles"; a scalar or None an attribute of its
# parent, its Python type recorded in the parent's "__types__" so ints stay ints.

def _write_tree(group, value):
    if isinstance(value, Particles):
        group.attrs["__kind__"] = "particles"
        for name in _PARTICLE_ARRAYS:
            group.create_dataset(name, data=getattr(value, name))
        group.attrs["group_names"] = json.dumps({str(k): v for k, v in value.group_names.items()})
        return
    if isinstance(value, dict):
        items, kind = value.items(), "dict"
    elif isinstance(value, (list, tuple)):
        items, kind = ((str(k), v) for k, v in enumerate(value)), "list"
    else:
        raise TypeError(f"cannot store {type(value).__name__} as a checkpoint tree")
    group.attrs["__kind__"] = kind
    types = {}
    for key, item in items:
        key = str(key)
        if "/" in key or key.startswith("__"):
            raise ValueError(f"checkpoint key {key!r} is not storable")
        if isinstance(item, np.ndarray):
            group.create_dataset(key, data=item)
        elif isinstance(item, (dict, list, tuple, Particles)):
            _write_tree(group.create_group(key), item)
        elif item is None:
            types[key] = "none"
        elif isinstance(item, (bool, np.bool_)):
            group.attrs[key], types[key] = bool(item), "bool"
        elif isinstance(item, (int, np.integer)):
            group.attrs[key], types[key] = np.int64(item), "int"
        elif isinstance(item, (float, np.floating)):
            group.attrs[key], types[key] = np.float64(item), "float"
        elif isinstance(item, str):
            group.attrs[key], types[key] = item, "str"
        else:
            raise TypeError(f"cannot store {key!r} of type {type(item).__name__} in a checkpoint")
    group.attrs["__types__"] = json.dumps(types)
    group.attrs["__order__"] = json.dumps([str(k) for k, _ in
                                           (value.items() if kind == "dict" else
                                            ((str(i), None) for i in range(len(value))))])


def _read_tree(group):
    kind = group.attrs["__kind__"]
    if kind == "particles":
        arrays = {name: group[name][...] for name in _PARTICLE_ARRAYS}
        names = json.loads(group.attrs["group_names"])
        return Particles(**arrays, group_names={int(k): v for k, v in names.items()})
    types = json.loads(group.attrs["__types__"])
    out = {}
    for key in json.loads(group.attrs["__order__"]):
        if key in types:
            out[key] = _scalar(group.attrs.get(key), types[key])
        elif isinstance(group[key], h5py.Group):
            out[key] = _read_tree(group[key])
        else:
            out[key] = group[key][...]
    return list(out.values()) if kind == "list" else out


def _scalar(value, kind):
    if kind == "none":
        return None
    if kind == "bool":
        return bool(value)
    if kind == "int":
        return int(value)
    if kind == "float":
        return float(value)
    return str(value)
