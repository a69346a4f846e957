"""Reading snapshots and initial-condition files, checked as a whole first.

A file is read only after every problem in it has been looked for, so that a user fixes them all
in one go: ``snapshot_problems(path)`` lists them one line each (an empty list: the file is
usable); ``read_initial_conditions(path, defaults)`` raises ``spf.errors.InputError`` with that
list, or returns (particles, box, time, info). What is checked:
- the file: exists, is a regular readable file, carries the HDF5 signature (at byte 0 or a
  user-block offset 512, 1024, ...), and opens (a truncated file does not);
- the layout (GADGET-2 format 3 / SWIFT): a ``Header`` group; BoxSize (one or three finite
  lengths; 0 with Periodic = 0 is an open domain, 0 otherwise is no usable box); PartType0 (gas)
  and/or PartType1 (collisionless) and no other particle types;
- a snapshot written as several files (NumFilesPerSnapshot = n > 1, named BASE.0.hdf5 ...
  BASE.(n-1).hdf5 as GADGET and SWIFT write them): any one part, or BASE.hdf5, names them all;
  every part must exist, say the same Time, BoxSize and NumFilesPerSnapshot, carry its own index
  in ThisFile, and their NumPart_ThisFile must add up to NumPart_Total;
- every dataset in ``FIELDS`` (the one table of names, shapes and rules), under its GADGET/spf
  name or an alias (SWIFT's plural ``Densities``, ``InternalEnergies``, ...): the expected shape
  and dtype kind, as many rows as Coordinates and as NumPart_ThisFile says, finite values,
  positive masses, non-negative internal energy, smoothing length, density and pressure;
- the particles: inside a periodic box, ids unique, at least one particle;
- the Units group, where present (GADGET's UnitLength_in_cm, ... or SWIFT's "Unit length in cgs
  (U_L)", ...): positive finite units; ``info["units"]`` is the file's unit system and
  ``info["units_stated"]`` whether the file states one (spf.snapshot_units.in_units
  converts to another).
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
from .snapshot_files import file_problem as _file_problem, snapshot_parts
from .snapshot_units import file_units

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
    # SWIFT (since 0.9) names its gas fields in the plural; GADGET and spf in the singular
    Field("InternalEnergy", "internal_energy", 1, False, "non_negative", GAS, True,
          ("InternalEnergies",)),
    # 0 (or absent): computed by the engine at the start (spf.terms.HydroTerm)
    Field("SmoothingLength", "smoothing_length", 1, False, "non_negative", GAS, False,
          ("SmoothingLengths",)),
    Field("Density", "density", 1, False, "non_negative", GAS, False, ("Densities",)),
    Field("Pressure", "pressure", 1, False, "non_negative", GAS, False, ("Pressures",)),
    Field("ParticleIDs", "ids", 1, True, "any", BOTH, False),
    Field("GroupIDs", "group", 1, True, "any", BOTH, False),
)
RULES = {"positive": (lambda v: v > 0.0, "> 0"), "non_negative": (lambda v: v >= 0.0, ">= 0"),
         "any": (lambda v: np.ones(np.shape(v), dtype=bool), "")}


def fields_of(particle_type):
    return [f for f in FIELDS if particle_type in f.types]


def _first(mask):
    return int(np.flatnonzero(mask)[0])


class _Reader:
    """Collects problems while reading one file; ``arrays`` holds what was read, ``present``
    which attributes the file itself gave (not a default), ``info`` what describes the file."""

    def __init__(self, path, defaults, parts=1):
        self.path = path
        self.defaults = dict(defaults or {})
        self.parts = parts  # how many files the snapshot is split over
        self.problems = []
        self.notes = []
        self.arrays = {}  # particle type -> {attribute: array}
        self.present = {}  # particle type -> {attribute read from the file}
        self.box = None
        self.time = 0.0
        self.header = {}
        self.info = {}

    def problem(self, text):
        self.problems.append(f"{self.path}: {text}")

    def read(self, f):
        if "Header" not in f or not isinstance(f["Header"], h5py.Group):
            self.problem("no Header group (a GADGET/SWIFT snapshot has Header with BoxSize, "
                         "NumPart_ThisFile, ...)")
            header = {}
        else:
            header = f["Header"].attrs
            self.header = {k: header[k] for k in header}
            self._header(header)
        present = [t for t, name in PART_TYPES.items() if name in f]
        others = [name for name in f if name.startswith("PartType") and
                  name not in PART_TYPES.values()]
        for name in others:
            self.problem(f"{name} is not supported: spf reads gas (PartType0) and collisionless "
                         "(PartType1) particles")
        if not present and self.parts == 1:  # one part of several may hold none
            self.problem("no particles: neither PartType0 (gas) nor PartType1 (collisionless)")
        for ptype in present:
            self._group(f, ptype, header)
        units, stated, problem = file_units(f)
        if problem:
            self.problem(problem)
        self.info = {"units": units, "units_stated": stated,
                     "parameters": _attrs(f, "Parameters"), "code": _attrs(f, "Code"),
                     "group_names": _group_names(header.get("GroupNames", "{}")
                                                 if hasattr(header, "get") else "{}")}

    def _header(self, header):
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
            if self.parts > 1 and not len(group):  # an empty group in one part of several
                return
            self.problem(f"{gname} has no Coordinates dataset (N x 3 positions)")
            return
        n = coordinates.shape[0] if coordinates.ndim >= 1 else 0
        counts = header.get("NumPart_ThisFile") if hasattr(header, "get") else None
        if counts is not None and np.size(counts) > ptype and int(np.ravel(counts)[ptype]) != n:
            self.problem(f"Header NumPart_ThisFile[{ptype}] = {int(np.ravel(counts)[ptype])} but "
                         f"{gname}/Coordinates has {n} rows")
        arrays, present = {}, set()
        for field in fields_of(ptype):
            value, given = self._field(group, gname, field, n, ptype, header)
            if value is not None:
                arrays[field.attribute] = value
            if given:
                present.add(field.attribute)
        self.arrays[ptype] = arrays
        self.present[ptype] = present

    def _field(self, group, gname, field, n, ptype, header):
        """(value or None, whether the file gave it)."""
        name, dataset = self._dataset(group, field)
        where = f"{gname}/{name or field.dataset}"
        if dataset is None:
            return self._missing(gname, field, n, ptype, header)
        if not isinstance(dataset, h5py.Dataset):
            self.problem(f"{where} is not a dataset")
            return None, False
        shape = (n, 3) if field.components == 3 else (n,)
        if dataset.shape != shape:
            self.problem(f"{where} has shape {dataset.shape}, expected {shape}")
            return None, False
        kind = dataset.dtype.kind
        if field.integer and kind not in "iu":
            self.problem(f"{where} has dtype {dataset.dtype}, expected integers")
            return None, False
        if not field.integer and kind not in "fiu":
            self.problem(f"{where} has dtype {dataset.dtype}, expected floating-point numbers")
            return None, False
        try:
            value = dataset[...]
        except OSError as error:
            self.problem(f"{where} cannot be read (damaged file?): {error}")
            return None, False
        if not field.integer:
            value = value.astype(np.float64)
            bad = ~np.isfinite(value)
            if bad.any():
                index = _first(bad.reshape(n, -1).any(axis=1))
                self.problem(f"{where}: {int(bad.sum())} values are not finite (first at "
                             f"particle {index}: {value[index].tolist()})")
                return None, False
            ok, text = RULES[field.rule]
            good = ok(value)
            if not np.all(good):
                index = _first(~good)
                self.problem(f"{where}: {int((~good).sum())} values are not {text} (first at "
                             f"particle {index}: {value[index].tolist()}); {field.attribute} "
                             f"must be {text}")
                return None, False
        return value, True

    def _missing(self, gname, field, n, ptype, header):
        if field.attribute == "mass":
            table = header.get("MassTable") if hasattr(header, "get") else None
            if table is not None and np.size(table) > ptype and float(np.ravel(table)[ptype]) > 0:
                mass = float(np.ravel(table)[ptype])
                return np.full(n, mass), True
        if field.attribute in self.defaults:
            value = self.defaults[field.attribute]
            shown = f"{value:.6g}" if isinstance(value, (int, float)) else repr(value)
            self.notes.append(f"{self.path}: {gname} has no {field.dataset}; the scene's "
                              f"default {field.attribute} = {shown} was taken")
            return np.broadcast_to(np.asarray(value, dtype=np.float64),
                                   (n, 3) if field.components == 3 else (n,)).copy(), False
        if field.required:
            extra = " (nor a MassTable entry)" if field.attribute == "mass" else ""
            self.problem(f"{gname} has no {field.dataset}{extra}, which this run needs and for "
                         "which the scene states no default")
        elif field.attribute == "ids":
            self.notes.append(f"{self.path}: {gname} has no ParticleIDs; particles numbered in "
                              "file order")
        return None, False

    def whole(self):
        """Checks across the particle types (and the parts): count, ids, box."""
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


def _attrs(f, name):
    return dict(f[name].attrs) if name in f and isinstance(f[name], h5py.Group) else {}


def _read_file(path, defaults, parts=1):
    """One file read into a _Reader (its problems collected, never raised)."""
    reader = _Reader(path, defaults, parts)
    problem = _file_problem(path)
    if problem:
        reader.problem(problem)
        return reader
    try:
        f = h5py.File(path, "r")
    except OSError as error:
        reader.problem(f"cannot be opened as HDF5 (truncated or damaged?): "
                       f"{str(error).splitlines()[0]}")
        return reader
    with f:
        try:
            reader.read(f)
        except (OSError, KeyError, TypeError, ValueError) as error:  # a damaged object
            reader.problem(f"cannot be read (damaged file?): {type(error).__name__}: {error}")
    return reader


def _read(path, defaults):
    """The snapshot at ``path`` (one file, or every part of a split one) as one _Reader whose
    problems list everything found; the reader's ``files`` are the parts read."""
    files, problems = snapshot_parts(Path(path))
    if problems:
        reader = _Reader(Path(path), defaults)
        reader.problems = problems
        reader.files = files
        return reader
    readers = [_read_file(part, defaults, len(files)) for part in files]
    merged = readers[0] if len(readers) == 1 else _merge(readers, Path(path))
    merged.files = files
    if merged.arrays is not None and not merged.problems:
        merged.whole()
    return merged


def _merge(readers, path):
    """The parts of a split snapshot as one reader: their problems, or their arrays joined."""
    first = readers[0]
    merged = _Reader(path, first.defaults, len(readers))
    merged.problems = [line for r in readers for line in r.problems]
    merged.notes = sorted(set(line for r in readers for line in r.notes))
    merged.box, merged.time, merged.info, merged.header = (first.box, first.time, first.info,
                                                           first.header)
    if merged.problems:
        merged.arrays = None
        return merged
    merged.problems += _consistency(readers)
    for ptype in PART_TYPES:
        holding = [r for r in readers if ptype in r.arrays]
        if not holding:
            continue
        names = [frozenset(r.present[ptype]) for r in holding]
        if len(set(names)) > 1:
            missing = sorted(set().union(*names) - set.intersection(*map(set, names)))
            merged.problem(f"the parts of {PART_TYPES[ptype]} do not carry the same fields "
                           f"({', '.join(missing)} only in some parts)")
            continue
        merged.arrays[ptype] = {a: np.concatenate([r.arrays[ptype][a] for r in holding])
                                for a in holding[0].arrays[ptype]}
        merged.present[ptype] = set(names[0])
    if merged.problems:
        merged.arrays = None
    return merged


def _consistency(readers):
    """Problems between the parts of one snapshot: index, time, box, counts."""
    first, lines = readers[0], []
    for index, r in enumerate(readers):
        this = r.header.get("ThisFile")
        if this is not None and int(np.ravel(this)[0]) != index:
            lines.append(f"{r.path}: Header ThisFile = {int(np.ravel(this)[0])}, but it is part "
                         f"{index} by its name")
        if r.time != first.time:
            lines.append(f"{r.path}: Time = {r.time:g} but part 0 ({first.path}) says "
                         f"{first.time:g}: not parts of one snapshot")
        if r.box != first.box:
            lines.append(f"{r.path}: BoxSize {r.box} differs from part 0's {first.box}")
    total = first.header.get("NumPart_Total")
    if total is not None:
        high = first.header.get("NumPart_Total_HighWord", np.zeros(np.size(total)))
        total = (np.ravel(total).astype(np.int64)
                 + (np.ravel(high).astype(np.int64) << 32))[:len(PART_TYPES)]
        found = [sum(len(r.arrays[t]["position"]) for r in readers if t in r.arrays)
                 for t in PART_TYPES]
        for ptype, (want, have) in enumerate(zip(total, found)):
            if int(want) != have:
                lines.append(f"{first.path}: NumPart_Total[{ptype}] = {int(want)} but the "
                             f"{len(readers)} parts hold {have} {PART_TYPES[ptype]} particles")
    return lines


def snapshot_problems(path, defaults=None):
    """Every problem of the file (or split snapshot) as an initial condition, one line each
    ([] if usable)."""
    return _capped(_read(path, defaults).problems)


def _capped(problems):
    if len(problems) <= MAX_PROBLEMS_PER_FILE:
        return problems
    return problems[:MAX_PROBLEMS_PER_FILE] + [
        f"... and {len(problems) - MAX_PROBLEMS_PER_FILE} more problems"]


def read_initial_conditions(path, defaults=None):
    """(particles, box, time, info) from a checked file; InputError listing every problem.

    defaults: {Particles attribute: value} for fields the file may omit (the scene's stated
    defaults); info holds units (the file's UnitSystem) and units_stated, parameters, code
    attributes, ``notes`` (defaults taken), ``files`` (the parts read) and ``present``
    ({particle type: attributes the file gave}, the rest being defaults or zeros)."""
    reader = _read(path, defaults)
    if reader.problems:
        raise InputError(_capped(reader.problems))
    info = {**{k: v for k, v in reader.info.items() if k != "group_names"},
            "notes": reader.notes, "files": [str(f) for f in reader.files],
            "present": {t: sorted(a) for t, a in reader.present.items()}}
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
                              particle_type=np.concatenate(types),
                              group_names=reader.info.get("group_names", {}))
    except ValueError as error:
        raise InputError(f"{path}: {error}") from None
    return particles, reader.box, reader.time, info


def read_snapshot(path):
    """Read one of spf's snapshots (or any file that passes the checks, with no defaults)."""
    return read_initial_conditions(path)


def _group_names(text):
    try:
        names = json.loads(text if isinstance(text, str) else bytes(text).decode())
        return {int(k): str(v) for k, v in names.items()}
    except (ValueError, TypeError, AttributeError):
        return {}
