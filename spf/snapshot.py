"""HDF5 snapshots in GADGET/SWIFT naming, written atomically (mode 0644), readable back into
Particles through the checked reader of ``spf.snapshot_reader``.

Layout (GADGET-2 format 3 / SWIFT conventions, so pynbody, yt and swiftsimio-style readers work):
- ``Header`` attrs: BoxSize (scalar for a cubic box as GADGET writes it, else 3 floats as SWIFT
  does), Time, NumPart_ThisFile, NumPart_Total, NumPart_Total_HighWord (6 ints each),
  NumFilesPerSnapshot = 1, MassTable (6 zeros: masses are per particle), Dimension = 3,
  Periodic (0/1), Redshift = 0, Flag_* = 0.
- ``Units`` attrs: UnitLength_in_cm, UnitMass_in_g, UnitVelocity_in_cm_per_s (+ time, current,
  temperature as SWIFT writes them).
- ``PartType0`` (gas): Coordinates (N,3), Velocities (N,3), Masses, InternalEnergy,
  SmoothingLength, Density, Pressure, ParticleIDs, GroupIDs; ``PartType1`` (collisionless):
  Coordinates, Velocities, Masses, ParticleIDs, GroupIDs.
- ``Parameters`` attrs: every resolved scene parameter; ``Code`` attrs: spf version, git
  revision, kernel, symmetrisation, N_SPH (and whatever else the caller passes).
"""

import json
import subprocess
from pathlib import Path

import h5py
import numpy as np

from . import __version__
from .atomic import atomic_path
from .particles import PARTICLE_TYPE_COLLISIONLESS, PARTICLE_TYPE_GAS
from .snapshot_reader import fields_of, read_initial_conditions, read_snapshot  # noqa: F401
from .units import DIMENSIONLESS

# Dataset name -> Particles attribute, per particle type, from the one table (snapshot_reader).
GAS_FIELDS = {f.dataset: f.attribute for f in fields_of(PARTICLE_TYPE_GAS)}
COLLISIONLESS_FIELDS = {f.dataset: f.attribute for f in fields_of(PARTICLE_TYPE_COLLISIONLESS)}


# Tracked folders of outputs, not code: a run writing into them does not make the tree dirty
OUTPUT_FOLDERS = ("reports", "benchmarks/results")


def git_revision():
    """The git revision of the spf source tree (with '-dirty' if a tracked file other than the
    committed outputs of OUTPUT_FOLDERS is modified), or 'unknown'."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=here,
                             capture_output=True, text=True, timeout=5)
        if rev.returncode != 0:
            return "unknown"
        outputs = [f":(top,exclude){folder}" for folder in OUTPUT_FOLDERS]
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                ":/", *outputs],
                               cwd=here, capture_output=True, text=True, timeout=5)
        return rev.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _attribute(value):
    """An HDF5-storable form of a parameter value (JSON text for anything structured)."""
    if value is None:
        return "None"
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (int, float, str, np.integer, np.floating)):
        return value
    return json.dumps(value, default=str)


def write_snapshot(path, particles, box, time, *, units=DIMENSIONLESS, parameters=None,
                   code=None):
    """Write a snapshot atomically: to a temporary file in the same folder, then rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    particles.validate(box)  # what the reader would refuse is not written
    gas = particles.particle_type == PARTICLE_TYPE_GAS
    collisionless = particles.particle_type == PARTICLE_TYPE_COLLISIONLESS
    counts = np.zeros(6, dtype=np.uint32)
    counts[0] = int(gas.sum())
    counts[1] = int(collisionless.sum())
    with atomic_path(path) as temporary:
        with h5py.File(temporary, "w") as f:
            header = f.create_group("Header")
            if box.size is None:
                header.attrs["BoxSize"] = 0.0
            elif box.is_cubic:
                header.attrs["BoxSize"] = float(box.size[0])
            else:
                header.attrs["BoxSize"] = np.array(box.size, dtype=np.float64)
            header.attrs["Time"] = float(time)
            header.attrs["Redshift"] = 0.0
            header.attrs["NumPart_ThisFile"] = counts
            header.attrs["NumPart_Total"] = counts
            header.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint32)
            header.attrs["NumFilesPerSnapshot"] = 1
            header.attrs["MassTable"] = np.zeros(6)
            header.attrs["Dimension"] = 3
            header.attrs["Periodic"] = int(box.periodic)
            for flag in ("Flag_Sfr", "Flag_Cooling", "Flag_Feedback", "Flag_StellarAge",
                         "Flag_Metals", "Flag_Entropy_ICs"):
                header.attrs[flag] = 0
            header.attrs["GroupNames"] = json.dumps(
                {str(k): v for k, v in particles.group_names.items()})
            u = f.create_group("Units")
            u.attrs["UnitLength_in_cm"] = units.length_cm
            u.attrs["UnitMass_in_g"] = units.mass_g
            u.attrs["UnitVelocity_in_cm_per_s"] = units.velocity_cm_s
            u.attrs["Unit length in cgs (U_L)"] = units.length_cm
            u.attrs["Unit mass in cgs (U_M)"] = units.mass_g
            u.attrs["Unit time in cgs (U_t)"] = units.time_s
            u.attrs["Unit current in cgs (U_I)"] = 1.0
            u.attrs["Unit temperature in cgs (U_T)"] = 1.0
            for name, mask, fields in (("PartType0", gas, GAS_FIELDS),
                                       ("PartType1", collisionless, COLLISIONLESS_FIELDS)):
                if not mask.any():
                    continue
                group = f.create_group(name)
                for dataset, attribute in fields.items():
                    group.create_dataset(dataset, data=getattr(particles, attribute)[mask])
            params = f.create_group("Parameters")
            for key, value in (parameters or {}).items():
                params.attrs[key] = _attribute(value)
            info = f.create_group("Code")
            info.attrs["spf_version"] = __version__
            info.attrs["git_revision"] = git_revision()
            for key, value in (code or {}).items():
                info.attrs[key] = _attribute(value)
    return path
