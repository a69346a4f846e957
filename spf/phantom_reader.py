"""Phantom dumps (Price et al. 2018, PASA 35, e031), read through the optional sarracen package.

``pip install -e ".[phantom]"`` brings sarracen; without it, reading a dump is an InputError
that says so. A dump is recognised by its first Fortran record, the capture pattern: a 4-byte
record length of 16 plus the size of a real (4 or 8), then the integer 60769 (Phantom's
``write_header``; sarracen.readers.read_phantom checks the same).

What a dump holds and how it becomes spf's Particles:
- gas particles only (itype 1, or no itype column); dust, sinks or other types are a problem;
- positions x, y, z, velocities vx, vy, vz, smoothing length h and specific internal energy u
  (an isothermal dump has no u and is refused); the mass of every gas particle is
  ``massoftype``; particles with h <= 0 are inactive (accreted) and left out, as sarracen does;
- density from h, Phantom's definition: rho = m (hfact / h)^3 (Price et al. 2018 eq. 10), and
  pressure (gamma - 1) rho u with the dump's gamma (its ieos = 2 adiabatic equation of state);
- the box from the header's xmin ... zmax when all six are there (periodic, and the positions
  shifted so that it starts at 0 as spf's boxes do), else an open domain;
- the time ``time``; the code units from udist (cm), umass (g) and utime (s);
- the code's name and version from the 100-character file identifier, which Phantom writes as
  "FT:Phantom:<version>:<git sha>..." (sarracen: "FT:Phantom:Sarracen: <date>").
"""

from pathlib import Path

import numpy as np

from .errors import InputError
from .particles import Box, Particles, wrap_positions
from .units import UnitSystem

CAPTURE_INTEGER = 60769  # the first integer of Phantom's capture pattern
BOUNDS = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
GAS_ITYPE = 1
INSTALL = 'pip install -e ".[phantom]"'


def is_phantom_dump(path):
    """True if the file starts with Phantom's capture pattern (either byte order)."""
    try:
        with open(path, "rb") as f:
            head = f.read(8)
    except OSError:
        return False
    if len(head) < 8:
        return False
    for order in ("<", ">"):
        length = int(np.frombuffer(head[:4], dtype=f"{order}i4")[0])
        first = int(np.frombuffer(head[4:8], dtype=f"{order}i4")[0])
        if length in (20, 24, 28, 32) and first == CAPTURE_INTEGER:
            return True
    return False


def _sarracen():
    try:
        import sarracen
    except ImportError as error:
        raise InputError(f"reading Phantom dumps needs the optional sarracen package "
                         f"({error}); install it with {INSTALL}") from None
    return sarracen


def code_of(identifier):
    """{"Code", "Code Version", "Git Revision"} from a Phantom file identifier."""
    parts = [p.strip() for p in str(identifier).split(":")]
    name = parts[1] if len(parts) > 1 and parts[1] else "Phantom"
    version = parts[2] if len(parts) > 2 else ""
    revision = parts[3].split()[0] if len(parts) > 3 and parts[3] else ""
    if version.lower() == "sarracen":  # written by sarracen, not by a Phantom build
        return {"Code": f"{name} (written by sarracen)", "Code Version": "",
                "Git Revision": "", "file_identifier": str(identifier).strip()}
    return {"Code": name, "Code Version": version, "Git Revision": revision,
            "file_identifier": str(identifier).strip()}


def read_phantom(path):
    """(particles, box, time, info) of a Phantom dump; InputError listing every problem.
    info as spf.snapshot_reader.read_initial_conditions gives it (units, units_stated, code,
    parameters, notes, files, present)."""
    path = Path(path)
    sarracen = _sarracen()
    try:
        frames = sarracen.read_phantom(str(path), separate_types="all")
    except Exception as error:  # sarracen raises whatever its parser meets in a bad file
        raise InputError(f"{path}: cannot be read as a Phantom dump: "
                         f"{type(error).__name__}: {error}") from None
    frames = frames if isinstance(frames, list) else [frames]
    gas, problems = None, []
    for frame in frames:
        types = sorted(set(frame["itype"].astype(int))) if "itype" in frame else [GAS_ITYPE]
        if types == [GAS_ITYPE] and "h" in frame and gas is None:
            gas = frame
        else:
            problems.append(f"{path}: holds {len(frame)} particles of Phantom type(s) "
                            f"{types or 'sink'} besides gas; spf scores gas only")
    if gas is None:
        problems.append(f"{path}: no gas particles (itype 1 with x, y, z, h)")
        raise InputError(problems)
    params = dict(gas.params)
    missing = [c for c in ("x", "y", "z", "vx", "vy", "vz", "h", "u") if c not in gas]
    if missing:
        problems.append(f"{path}: no {', '.join(missing)} column"
                        + (" (an isothermal dump has no u: spf's scenes need the internal "
                           "energy)" if "u" in missing else ""))
    for key in ("massoftype", "hfact", "time"):
        if key not in params:
            problems.append(f"{path}: the header has no {key}")
    if problems:
        raise InputError(problems)
    columns = {c: np.asarray(gas[c], dtype=np.float64) for c in gas.columns}
    position = np.column_stack([columns["x"], columns["y"], columns["z"]])
    velocity = np.column_stack([columns["vx"], columns["vy"], columns["vz"]])
    h = columns["h"]
    n = len(h)
    mass = np.full(n, float(params["massoftype"]))
    notes = [f"{path}: density from h (rho = m (hfact/h)^3, hfact = {float(params['hfact']):g})"]
    density = mass * (float(params["hfact"]) / h) ** 3
    gamma = float(params.get("gamma", 5.0 / 3.0))
    if "gamma" not in params:
        notes.append(f"{path}: the header has no gamma; 5/3 taken for the pressure")
    pressure = (gamma - 1.0) * density * columns["u"]
    box, shift = _box(params)
    if shift is not None:
        position = position - shift
    else:
        notes.append(f"{path}: the header has no {', '.join(BOUNDS)}: an open domain")
    ids = (columns["iorig"].astype(np.int64) if "iorig" in columns
           else np.arange(n, dtype=np.int64))
    try:
        particles = Particles(position, velocity, mass, columns["u"], smoothing_length=h,
                              density=density, pressure=pressure, ids=ids)
        if box.periodic:  # a particle on the upper bound is the periodic image of one at 0
            wrap_positions(particles.position, box)
        particles.validate(box)
    except ValueError as error:
        raise InputError(f"{path}: {error}") from None
    units, stated = _units(params)
    info = {"units": units, "units_stated": stated, "code": code_of(params.get(
        "file_identifier", "")), "parameters": {k: v for k, v in params.items()
                                                if isinstance(v, (int, float, str, np.generic))},
            "notes": notes, "files": [str(path)],
            "present": {0: ["position", "velocity", "mass", "internal_energy",
                            "smoothing_length", "density", "pressure"]}}
    return particles, box, float(params["time"]), info


def _box(params):
    """(Box, shift): periodic between the header's bounds, or open (shift None)."""
    if not all(key in params for key in BOUNDS):
        return Box(None, periodic=False), None
    low = np.array([float(params[k]) for k in BOUNDS[0::2]])
    high = np.array([float(params[k]) for k in BOUNDS[1::2]])
    return Box(tuple(high - low)), low


def _units(params):
    """(UnitSystem, stated) from udist, umass, utime (cgs)."""
    try:
        length, mass, time = (float(params[k]) for k in ("udist", "umass", "utime"))
    except (KeyError, TypeError, ValueError):
        return UnitSystem(1.0, 1.0, 1.0, "not stated"), False
    if min(length, mass, time) <= 0 or not np.isfinite([length, mass, time]).all():
        return UnitSystem(1.0, 1.0, 1.0, "not stated"), False
    return UnitSystem(length, mass, length / time, "from the dump's udist, umass, utime"), True
