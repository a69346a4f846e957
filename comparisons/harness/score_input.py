"""The snapshots ``spf score`` judges, read and put into the scene's units (harness/score.py).

GADGET/SWIFT HDF5 (one file or split) through spf.snapshot_reader, Phantom dumps through
spf.phantom_reader; the code that wrote them from their Code attributes; units from the file,
the scene's (``--units scene``), or three numbers (``--units L_cm,M_g,V_cm_s``).
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

from spf.errors import InputError
from spf.phantom_reader import is_phantom_dump, read_phantom
from spf.snapshot import read_initial_conditions
from spf.snapshot_units import in_units
from spf.units import DIMENSIONLESS, UnitSystem


@dataclass
class Snapshot:
    """One snapshot in the scene's units, with what the file says about itself."""

    particles: object
    box: object
    time: float
    code: dict  # name, version, revision, source
    files: list
    present: set  # attributes the file gave (of the gas)
    notes: list = field(default_factory=list)
    units: str = ""  # how the units were taken, in words
    by_spf: bool = False

    @property
    def label(self):
        return self.files[0] if len(self.files) == 1 else f"{self.files[0]} (+{len(self.files) - 1} parts)"


def code_from(attributes):
    """{name, version, revision} from a file's Code attributes (SWIFT's or spf's names)."""
    text = {k: (v.decode() if isinstance(v, bytes) else str(v)) for k, v in attributes.items()}
    if "spf_version" in text:
        return {"name": "spf", "version": text["spf_version"],
                "revision": text.get("git_revision", "")}
    return {"name": text.get("Code", "unknown code"), "version": text.get("Code Version", ""),
            "revision": text.get("Git Revision", "")}


def parse_units(text):
    """--units: None or "file" (the file's Units group), "scene" (the values are in the
    scene's units), or "L,M,V": one code unit of length (cm), mass (g), velocity (cm/s)."""
    if text is None or text == "file":
        return None
    if text in ("scene", "code"):
        return "scene"
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) and v > 0 for v in values):
        raise InputError(f"--units expects 'file', 'scene' or three positive numbers "
                         f"L_cm,M_g,V_cm_s (e.g. 3.0857e21,1.989e43,1e5), got {text!r}")
    return UnitSystem(*values, "given with --units")


def load(path, units=None, scene_units=DIMENSIONLESS):
    """A Snapshot from a GADGET/SWIFT HDF5 file (or split snapshot) or a Phantom dump, in the
    scene's units: the file's own (``units`` None), the scene's ("scene"), or a UnitSystem."""
    path = Path(path)
    if path.is_file() and is_phantom_dump(path):
        particles, box, time, info = read_phantom(path)
    else:
        particles, box, time, info = read_initial_conditions(path)
    gas = particles.particle_type == 0
    if not gas.all():  # the hydro scenes are gas only; PartType1 has no hydro fields
        raise InputError(f"{path}: holds {int((~gas).sum())} collisionless (PartType1) "
                         "particles; the scored scenes are gas only")
    notes = list(info["notes"])
    if units == "scene":
        source, how = scene_units, "the scene's (--units scene)"
    elif isinstance(units, UnitSystem):
        source, how = units, f"--units {units.length_cm:g} cm, {units.mass_g:g} g, " \
                             f"{units.velocity_cm_s:g} cm/s"
    elif info["units_stated"]:
        source, how = info["units"], (f"the file's: {info['units'].length_cm:g} cm, "
                                      f"{info['units'].mass_g:g} g, "
                                      f"{info['units'].velocity_cm_s:g} cm/s")
    else:
        source, how = scene_units, "not stated in the file: the scene's taken"
        notes.append(f"{path}: the file states no units; its values are taken to be in the "
                     "scene's units (--units says otherwise)")
    particles, box, time = in_units(particles, box, time, source, scene_units)
    code = {**code_from(info["code"]), "source": "the file"}
    return Snapshot(particles, box, time, code, info["files"], set(info["present"].get(0, [])),
                    notes, how, by_spf="spf_version" in info["code"])


def load_all(paths, units=None, scene_units=DIMENSIONLESS):
    """Snapshots of several paths (the parts of one split snapshot counted once); every
    file's problems raised together."""
    snapshots, problems, seen = [], [], set()
    for path in paths:
        try:
            snapshot = load(path, units, scene_units)
        except InputError as error:
            problems += error.problems
            continue
        key = tuple(sorted(snapshot.files))
        if key not in seen:
            seen.add(key)
            snapshots.append(snapshot)
    if problems:
        raise InputError(problems)
    return snapshots
