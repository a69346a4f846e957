"""Reading snapshots and initial-condition files, checked as a whole first.

A file is read only after every problem in it has been looked for, so that a user fixes them all
in one go: ``snapshot_problems(path)`` lists them one line each (an empty list: the file is
usable); ``read_initial_conditions(path, defaults)`` raises ``spf.errors.InputError`` with that
list, or returns (particles, box, time, info). What is checked:
- the file: exists, is a regular readable file, carries the HDF5 signature (at byte 0 or a
  user-block offset 512, 1024, ...), and opens (a truncated file does not);
- the layout (GADGET-2 format 3 / SWIFT): a ``Header`` group; BoxSize (one or three finite
  lengths; 0 with Periodic = 0 is an open domain, 0 otherwise is no usable box); one file per
  snapshot; PartType0 (gas) and/or PartType1 (collisionless) and no other particle types;
- every dataset in ``FIELDS`` (the one table of names, shapes and rules): the expected shape and
  dtype kind, as many rows as Coordinates and as NumPart_ThisFile says, finite values, positive
  masses, non-negative internal energy, smoothing length, density and pressure;
- the particles: inside a periodic box, ids unique, at least one particle.
A required field that is missing is a problem unless ``defaults`` gives its value (the scene's
stated default): ``info["notes"]`` then says which defaults were taken, for the run's log.
Masses may instead come from the header's MassTable (the GADGET convention).
"""

import json
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .errors import InputError
from .particles import PARTICLE_TYPE_COLLISIONLESS, PARTICLE_TYPE_GAS, Box, Particles
from .units import UnitSystem

HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
PART_TYPES = {PARTICLE_TYPE_GAS: "PartType0", PARTICLE_TYPE_COLLISIONLESS: "PartType1"}
MAX_PROBLEMS_PER_FILE = 30  # beyond this the rest is noise; the count of the rest is said


@dataclass(frozen=True)
class Field:
    """One particle dataset: its HDF5 name, the Particles attribute, shape and rules.

    components: 3 for (N, 3) vectors, 1 for (N,) scalars; integer: ids and tags; rule: what the
    values must be ("positive", "non_negative" or "any", always finite); types: the particle
    types that carry it; required: a missing one is a problem unless a default is given;
    aliases: other names for the same data that readers accept (e.g. SWIFT's plural names).
    """

    dataset: str
    attribute: str
    components: int
    integer: bool
    rule: str
    types: tuple
    required: bool
    aliases: tuple = ()


GAS, BOTH = (PARTICLE_TYPE_GAS,), (PARTICLE_TYPE_GAS, PARTICLE_TYPE_COLLISIONLESS)
FIELDS = (
    Field("Coordinates", "position", 3, False, "any", BOTH, True),
    Field("Velocities", "velocity", 3, False, "any", BOTH, True),
    Field("Masses", "mass", 1, False, "positive", BOTH, True),
    Field("InternalEnergy", "internal_energy", 1, False, "non_negative", GAS, True),
    # 0 (or absent): computed by the engine at the start (spf.terms.HydroTerm)
    Field("SmoothingLength", "smoothing_length", 1, False, "non_negative", GAS, False),
    Field("Density", "density", 1, False, "non_negative", GAS, False),
    Field("Pressure", "pressure", 1, False, "non_negative", GAS, False),
    Field("ParticleIDs", "ids", 1, True, "any", BOTH, False),
    Field("GroupIDs", "group", 1, True, "any", BOTH, False),
)
RULES = {"positive": (lambda v: v > 0.0, "> 0"), "non_negative": (lambda v: v >= 0.0, ">= 0"),
         "any": (lambda v: np.ones(np.shape(v), dtype=bool), "")}


def fields_of(particle_type):
    return [f for f in FIELDS if particle_type in f.types]


def _file_problem(path):
    """Why the path is not a readable HDF5 file (None if it looks like one)."""
    if not path.exists():
        return "does not exist"
    if not path.is_file():
        return "is not a regular file"
    try:
        size = path.stat().st_size
        with open(path, "rb") as f:
            if size == 0:
                return "is empty (0 bytes), not an HDF5 file"
            offset = 0
            while offset + len(HDF5_SIGNATURE) <= size:
                f.seek(offset)
                if f.read(len(HDF5_SIGNATURE)) == HDF5_SIGNATURE:
                    return None
                offset = 512 if offset == 0 else 2 * offset
    except OSError as error:
        return f"cannot be read: {error.strerror or error}"
    return "is not an HDF5 file (no HDF5 signature)"


def _first(mask):
    return int(np.flatnonzero(mask)[0])


class _Reader:
    """Collects problems while reading one file; ``arrays`` holds what was read."""

    def __init__(self, path, defaults):
        self.path = path
        self.defaults = dict(defaults or {})
        self.problems = []
        self.notes = []
        self.arrays = {}  # particle type -> {attribute: array}
        self.box = None
        self.time = 0.0

    def problem(self, text):
        self.problems.append(f"{self.path}: {text}")

    def read(self, f):
        if "Header" not in f or not isinstance(f["Header"], h5py.Group):
            self.problem("no Header group (a GADGET/SWIFT snapshot has Header with BoxSize, "
                         "NumPart_ThisFile, ...)")
            header = {}
        else:
            header = f["Header"].attrs
            self._header(header)
        present = [t for t, name in PART_TYPES.items() if name in f]
        others = [name for name in f if name.startswith("PartType") and
                  name not in PART_TYPES.values()]
        for name in others:
            self.problem(f"{name} is not supported: spf reads gas (PartType0) and collisionless "
                         "(PartType1) particles")
        if not present:
            self.problem("no particles: neither PartType0 (gas) nor PartType1 (collisionless)")
        for ptype in present:
            self._group(f, ptype, header)
        if self.arrays and not self.problems:
            self._whole()

    def _header(self, header):
        if "NumFilesPerSnapshot" in header and int(np.ravel(header["NumFilesPerSnapshot"])[0]) != 1:
            self.problem(f"NumFilesPerSnapshot = {header['NumFilesPerSnapshot']}: snapshots split "
                         "over several files are not supported")
        if "Time" in header:
            time = np.ravel(header["Time"]).astype(np.float64)
            if time.size != 1 or not np.isfinite(time[0]):
                self.problem(f"Header Time = {header['Time']!r} is not one finite number")
            else:
                self.time = float(time[0])
        if "BoxSize" not in header:
            self.problem("Header has no BoxSize (three edge lengths, or 0 with Periodic = 0 for "
                         "an open domain)")
            return
        try:
            size = np.ravel(header["BoxSize"]).astype(np.float64)
        except (TypeError, ValueError):
            self.problem(f"Header BoxSize = {header['BoxSize']!r} is not numeric")
            return
        periodic = header.get("Periodic")
        if size.size not in (1, 3) or not np.all(np.isfinite(size)) or np.any(size < 0):
            self.problem(f"Header BoxSize = {size.tolist()} must be one or three finite lengths "
                         ">= 0")
        elif np.all(size == 0):
            if periodic is None or int(np.ravel(periodic)[0]) != 0:
                self.problem("Header BoxSize = 0 gives no usable box: a periodic box needs its "
                             "edge lengths; an open domain says Periodic = 0")
            else:
                self.box = Box(None, periodic=False)
        elif np.any(size == 0):
            self.problem(f"Header BoxSize = {size.tolist()} has a zero edge")
        else:
            is_periodic = True if periodic is None else bool(int(np.ravel(periodic)[0]))
            self.box = Box(tuple(np.broadcast_to(size, (3,))), periodic=is_periodic)

    def _dataset(self, group, field):
        for name in (field.dataset, *field.aliases):
            if name in group:
                return name, group[name]
        return None, None

    def _group(self, f, ptype, header):
        gname = PART_TYPES[ptype]
        group = f[gname]
        if not isinstance(group, h5py.Group):
            self.problem(f"{gname} is not a group")
            return
        _, coordinates = self._dataset(group, FIELDS[0])
        if not isinstance(coordinates, h5py.Dataset):
            self.problem(f"{gname} has no Coordinates dataset (N x 3 positions)")
            return
        n = coordinates.shape[0] if coordinates.ndim >= 1 else 0
        counts = header.get("NumPart_ThisFile") if hasattr(header, "get") else None
        if counts is not None and np.size(counts) > ptype and int(np.ravel(counts)[ptype]) != n:
            self.problem(f"Header NumPart_ThisFile[{ptype}] = {int(np.ravel(counts)[ptype])} but "
                         f"{gname}/Coordinates has {n} rows")
        arrays = {}
        for field in fields_of(ptype):
            value = self._field(group, gname, field, n, ptype, header)
            if value is not None:
                arrays[field.attribute] = value
        self.arrays[ptype] = arrays

    def _field(self, group, gname, field, n, ptype, header):
        name, dataset = self._dataset(group, field)
        where = f"{gname}/{name or field.dataset}"
        if dataset is None:
            return self._missing(gname, field, n, ptype, header)
        if not isinstance(dataset, h5py.Dataset):
            self.problem(f"{where} is not a dataset")
            return None
        shape = (n, 3) if field.components == 3 else (n,)
        if dataset.shape != shape:
            self.problem(f"{where} has shape {dataset.shape}, expected {shape}")
            return None
        kind = dataset.dtype.kind
        if field.integer and kind not in "iu":
            self.problem(f"{where} has dtype {dataset.dtype}, expected integers")
            return None
        if not field.integer and kind not in "fiu":
            self.problem(f"{where} has dtype {dataset.dtype}, expected floating-point numbers")
            return None
        try:
            value = dataset[...]
        except OSError as error:
            self.problem(f"{where} cannot be read (damaged file?): {error}")
            return None
        if not field.integer:
            value = value.astype(np.float64)
            bad = ~np.isfinite(value)
            if bad.any():
                index = _first(bad.reshape(n, -1).any(axis=1))
                self.problem(f"{where}: {int(bad.sum())} values are not finite (first at "
                             f"particle {index}: {value[index].tolist()})")
                return None
            ok, text = RULES[field.rule]
            good = ok(value)
            if not np.all(good):
                index = _first(~good)
                self.problem(f"{where}: {int((~good).sum())} values are not {text} (first at "
                             f"particle {index}: {value[index].tolist()}); {field.attribute} "
                             f"must be {text}")
                return None
        return value

    def _missing(self, gname, field, n, ptype, header):
        if field.attribute == "mass":
            table = header.get("MassTable") if hasattr(header, "get") else None
            if table is not None and np.size(table) > ptype and float(np.ravel(table)[ptype]) > 0:
                mass = float(np.ravel(table)[ptype])
                return np.full(n, mass)
        if field.attribute in self.defaults:
            value = self.defaults[field.attribute]
            shown = f"{value:.6g}" if isinstance(value, (int, float)) else repr(value)
            self.notes.append(f"{self.path}: {gname} has no {field.dataset}; the scene's "
                              f"default {field.attribute} = {shown} was taken")
            return np.broadcast_to(np.asarray(value, dtype=np.float64),
                                   (n, 3) if field.components == 3 else (n,)).copy()
        if field.required:
            extra = " (nor a MassTable entry)" if field.attribute == "mass" else ""
            self.problem(f"{gname} has no {field.dataset}{extra}, which this run needs and for "
                         "which the scene states no default")
        elif field.attribute == "ids":
            self.notes.append(f"{self.path}: {gname} has no ParticleIDs; particles numbered in "
                              "file order")
        return None

    def _whole(self):
        """Checks across the particle types: count, ids, box."""
        n_total = sum(len(a["position"]) for a in self.arrays.values())
        if n_total == 0:
            self.problem("holds no particles")
            return
        given = [a["ids"] for a in self.arrays.values() if "ids" in a]
        start = int(max((ids.max() for ids in given if ids.size), default=-1)) + 1
        for arrays in self.arrays.values():
            if "ids" not in arrays:
                n = len(arrays["position"])
                arrays["ids"] = np.arange(start, start + n, dtype=np.int64)
                start += n
        ids = np.concatenate([a["ids"] for a in self.arrays.values()])
        unique, counts = np.unique(ids, return_counts=True)
        if np.any(counts > 1):
            self.problem(f"ParticleIDs: {int(np.sum(counts > 1))} ids occur more than once "
                         f"(e.g. {int(unique[counts > 1][0])}); ids must be unique")
        if self.box is not None and self.box.periodic:
            lengths = self.box.lengths
            position = np.concatenate([a["position"] for a in self.arrays.values()])
            outside = np.any((position < 0.0) | (position > lengths), axis=1)
            if outside.any():
                index = _first(outside)
                self.problem(f"{int(outside.sum())} particles lie outside the periodic box "
                             f"[0, {list(self.box.size)}] (first: particle {index} at "
                             f"{position[index].tolist()})")


def _inspect(path, defaults):
    path = Path(path)
    reader = _Reader(path, defaults)
    problem = _file_problem(path)
    if problem:
        reader.problem(problem)
        return reader, None
    try:
        f = h5py.File(path, "r")
    except OSError as error:
        reader.problem(f"cannot be opened as HDF5 (truncated or damaged?): "
                       f"{str(error).splitlines()[0]}")
        return reader, None
    return reader, f


def snapshot_problems(path, defaults=None):
    """Every problem of the file as an initial condition, one line each ([] if usable)."""
    reader, f = _inspect(path, defaults)
    if f is not None:
        with f:
            _safe_read(reader, f)
    return _capped(reader.problems)


def _safe_read(reader, f):
    try:
        reader.read(f)
    except (OSError, KeyError, TypeError, ValueError) as error:  # a damaged object in the file
        reader.problem(f"cannot be read (damaged file?): {type(error).__name__}: {error}")


def _capped(problems):
    if len(problems) <= MAX_PROBLEMS_PER_FILE:
        return problems
    return problems[:MAX_PROBLEMS_PER_FILE] + [
        f"... and {len(problems) - MAX_PROBLEMS_PER_FILE} more problems"]


def read_initial_conditions(path, defaults=None):
    """(particles, box, time, info) from a checked file; InputError listing every problem.

    defaults: {Particles attribute: value} for fields the file may omit (the scene's stated
    defaults); info holds units, parameters, code attributes and ``notes`` (defaults taken)."""
    reader, f = _inspect(path, defaults)
    if f is None:
        raise InputError(reader.problems)
    with f:
        _safe_read(reader, f)
        if reader.problems:
            raise InputError(_capped(reader.problems))
        info = {"units": _units(f), "notes": reader.notes,
                "parameters": dict(f["Parameters"].attrs) if "Parameters" in f else {},
                "code": dict(f["Code"].attrs) if "Code" in f else {}}
        names = _group_names(f["Header"].attrs.get("GroupNames", "{}"))
    columns, types = {}, []
    for ptype, arrays in reader.arrays.items():
        n = len(arrays["position"])
        for field in FIELDS:
            default = np.zeros((n, 3) if field.components == 3 else n,
                               dtype=np.int64 if field.integer else np.float64)
            columns.setdefault(field.attribute, []).append(arrays.get(field.attribute, default))
        types.append(np.full(n, ptype, dtype=np.int32))
    try:
        particles = Particles(**{k: np.concatenate(v) for k, v in columns.items()},
                              particle_type=np.concatenate(types), group_names=names)
    except ValueError as error:
        raise InputError(f"{path}: {error}") from None
    return particles, reader.box, reader.time, info


def read_snapshot(path):
    """Read one of spf's snapshots (or any file that passes the checks, with no defaults)."""
    return read_initial_conditions(path)


def _units(f):
    attrs = f["Units"].attrs if "Units" in f else {}
    return UnitSystem(float(attrs.get("UnitLength_in_cm", 1.0)),
                      float(attrs.get("UnitMass_in_g", 1.0)),
                      float(attrs.get("UnitVelocity_in_cm_per_s", 1.0)), "from file")


def _group_names(text):
    try:
        names = json.loads(text if isinstance(text, str) else bytes(text).decode())
        return {int(k): str(v) for k, v in names.items()}
    except (ValueError, TypeError, AttributeError):
        return {}
