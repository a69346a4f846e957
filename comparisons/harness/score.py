"""``spf score``: judge another code's snapshots by a scene's own metrics, checks and ceilings.

The snapshots are read through spf's checked readers (harness/score_input.py: GADGET/SWIFT
HDF5 in either naming convention, one file or split over several, spf.snapshot_reader; Phantom
dumps through sarracen, spf.phantom_reader), converted into the scene's units, and checked to be the scene's before
anything is judged: the box (the scene's ``box(p)``), the particle count (its ``cost(p)``) and
the time (its ``t_end``, or ``--time``) must be the scene's at the resolution (inferred from the
count, or ``--resolution``). Then the scene's ``metrics(result, p)`` runs on a result made from
the snapshot, so the rows, names, ceilings and verdicts are those ``spf run`` gives spf:

- the final state is the snapshot at the judged time; a metric that needs the initial state
  (Sedov's total energy change) takes it from ``--initial`` or from a snapshot at t = 0 among
  those given, and the scene's ``result.records["conservation"]`` is made of the two;
- smoothing lengths are the scene's own where the file is not spf's: codes define h
  differently (SWIFT: kernel support / 1.826 for the cubic spline; GADGET: the support; spf and
  Phantom: half of it), and the tolerances that are stated in h (Sod's shock position, Sedov's
  shock radius) must mean the same length for every code. So h_i = (1/2)(3 N_SPH m_i /
  (4 pi rho_i))^(1/3), spf's h at the particle's own density (N_SPH neighbours within 2h) with
  the scene's n_sph; an spf file keeps the h it wrote, so scoring spf's own snapshot repeats
  ``spf run``'s rows exactly;
- a file without pressures gets P = (gamma - 1) rho u with the scene's gamma (said in the notes);
  density is required (it is the code's result, not something spf may recompute).

The code's name, version and revision come from the file (SWIFT's Code group: "Code", "Code
Version", "Git Revision"; spf's: spf_version, git_revision; Phantom's file identifier), or from
``--code`` / ``--code-version``. Outputs: metrics.json (the summary, as ``spf run`` writes it,
plus the code, the files and the notes), results.csv (verify's columns, the case being the code)
and the scene's figure, stamped with the code that made the snapshot.
"""

import dataclasses
import math
import tempfile
import typing
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

import spf
from spf.errors import InputError
from spf.snapshot import git_revision

from ..common import checks as checks_module
from ..common import parameters
from ..common.jsonio import write_atomic, write_json
from .outputs import RunFolder, move_into, output_path_problem
from .registry import get_scene
from .runner import SceneError, _parse, params_dict
from .score_input import Snapshot, code_from, load, load_all, parse_units  # noqa: F401 (API)

# Scenes whose metrics read one final state (and, for Sedov, the initial one).
HYDRO_SCENES = ("sod", "sedov", "soundwave")
SCORABLE = HYDRO_SCENES + ("drag_decelerating",)
NEEDS_INITIAL = ("sedov",)  # its energy rows compare the final state with the initial one
# BoxSize agrees with the scene's to float32 precision (7 digits): some codes store it so.
BOX_RELATIVE_TOLERANCE = 1e-6
# The snapshot's time equals the judged time to round-off: codes on an integer time line
# (SWIFT's time base, 2^-56 of the run) and float32 headers land within 1e-7 of t_end.
TIME_RELATIVE_TOLERANCE = 1e-6
MAX_RESOLUTION = 1 << 16  # the search for the resolution that gives the particle count


@dataclass
class ScoredResult:
    """What a scene's ``metrics`` and ``figure`` read of a run (spf.integrator.RunResult's
    fields), made from another code's snapshot; ``stamp`` replaces spf's figure provenance."""

    particles: object
    time: float
    records: dict
    stamp: str
    steps: int = 0
    wall_s: float = float("nan")
    neighbour_pairs: int = 0
    constraint_impulse: np.ndarray = field(default_factory=lambda: np.zeros(3))
    dt_history: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _same_time(a, b):
    return abs(a - b) <= TIME_RELATIVE_TOLERANCE * max(abs(a), abs(b), 1e-300)


def pick(snapshots, time, initial=None):
    """(final, initial, ignored): the snapshot at ``time`` (one snapshot alone is the final
    state, whose time the geometry checks judge), the initial state (the given one, else a
    snapshot at t = 0 when the final is later), and the rest."""
    final = [s for s in snapshots if _same_time(s.time, time)]
    if len(snapshots) == 1:
        final = snapshots
    if not final:
        found = ", ".join(f"{s.label} at t = {s.time:.6g}" for s in snapshots)
        raise InputError(f"no snapshot at the judged time t = {time:.6g}: found {found}; give "
                         "the snapshot at that time, or --time T to judge at another time")
    if len(final) > 1:
        raise InputError(f"{len(final)} snapshots at t = {time:.6g} ("
                         + ", ".join(s.label for s in final) + "): give one")
    final = final[0]
    if initial is None and time > 0:
        initial = next((s for s in snapshots if s.time == 0.0), None)
    ignored = [s for s in snapshots if s is not final and s is not initial]
    return final, initial, ignored


def score_params(scene, overrides, resolution, time):
    """The scene's Params for judging: --set values parsed and range-checked as ``spf run``
    does, the resolution and the judged time put in; the constraints of generating initial
    conditions (glass tiling) do not apply to a snapshot, the scene's time limits do."""
    hints = typing.get_type_hints(scene.Params)
    names = {f.name for f in dataclasses.fields(scene.Params)}
    unknown = sorted(set(overrides) - names)
    if unknown:
        raise SceneError(f"scene {scene.NAME!r} has no parameter {', '.join(map(repr, unknown))};"
                         f" valid parameters: {', '.join(sorted(names))}")
    parsed = {k: _parse(k, v, hints.get(k, str)) if isinstance(v, str) else v
              for k, v in overrides.items()}
    if resolution is not None:
        parsed["resolution"] = resolution
    if time is not None and "t_end" in names:
        parsed["t_end"] = time
    values = {f.name: parameters.default_of(f) for f in dataclasses.fields(scene.Params)} | parsed
    lines = parameters.problems(scene.Params, values, scene.NAME)
    if lines:
        raise SceneError(lines)
    try:
        p = scene.Params(**parsed)
    except (TypeError, ValueError) as error:
        raise SceneError(f"scene {scene.NAME!r}: {error}") from None
    lines = scene.time_problems(p) if hasattr(scene, "time_problems") else []
    if lines:
        raise SceneError([f"{scene.NAME}: {line}" for line in lines])
    return p


def _count(scene, overrides, resolution):
    return scene.cost(score_params(scene, overrides, resolution, None)).particles


def infer_resolution(scene, overrides, n):
    """The resolution at which the scene has ``n`` particles (its ``cost``), or InputError
    saying which counts it has."""
    counts = {}

    def count(r):
        if r not in counts:
            counts[r] = _count(scene, overrides, r)
        return counts[r]

    low, high = 1, MAX_RESOLUTION
    while low < high:  # the count grows with the resolution
        middle = (low + high) // 2
        if count(middle) < n:
            low = middle + 1
        else:
            high = middle
    if count(low) == n:
        return low
    examples = ", ".join(f"{count(r):,} at {r}" for r in (16, 32, 64))
    raise InputError(f"holds {n:,} particles, which scene {scene.NAME} has at no resolution "
                     f"({examples}); is it a snapshot of {scene.NAME}? (--resolution N says "
                     "which resolution it is, --set the other parameters that set the count)")


def _box_text(box):
    if box.size is None:
        return "an open domain"
    return ("periodic " if box.periodic else "") + " x ".join(f"{s:g}" for s in box.size)


def _at(p):
    """Where in the scene's parameter space a check stands, in words."""
    return f"at resolution {p.resolution}" if hasattr(p, "resolution") else "at its parameters"


def geometry_problems(scene, p, snapshot, role="final"):
    """What makes the snapshot not the scene's at these parameters: box, count (and time for the
    final state), each line saying what was found and what was expected."""
    lines = []
    expected = scene.box(p)
    same = (snapshot.box.size is not None and expected.size is not None
            and snapshot.box.periodic == expected.periodic
            and np.allclose(snapshot.box.size, expected.size, rtol=BOX_RELATIVE_TOLERANCE, atol=0))
    if not same and not (snapshot.box.size is None and expected.size is None):
        lines.append(f"{snapshot.label}: the box is {_box_text(snapshot.box)} (in the scene's "
                     f"units; units {snapshot.units}), but scene {scene.NAME} {_at(p)} has "
                     f"{_box_text(expected)}")
    n = scene.cost(p).particles
    if snapshot.particles.n != n:
        lines.append(f"{snapshot.label}: holds {snapshot.particles.n:,} particles, but scene "
                     f"{scene.NAME} {_at(p)} has {n:,}")
    if role == "final" and not _same_time(snapshot.time, p.t_end):
        lines.append(f"{snapshot.label}: t = {snapshot.time:.6g}, but scene {scene.NAME} is "
                     f"judged at t = {p.t_end:.6g} (--time T judges at another time)")
    if role == "initial" and not snapshot.time < p.t_end:
        lines.append(f"{snapshot.label}: the initial state is at t = {snapshot.time:.6g}, not "
                     f"before the judged time {p.t_end:.6g}")
    return lines


def scene_smoothing_length(particles, n_sph):
    """h_i = (1/2)(3 N_SPH m_i / (4 pi rho_i))^(1/3): spf's h at the particle's own density."""
    return 0.5 * (3.0 * n_sph * particles.mass / (4.0 * math.pi * particles.density)) ** (1 / 3)


def _prepared(scene, p, snapshot):
    """The snapshot's particles as the metrics read them: h and (if absent) P filled in."""
    missing = [a for a in ("density", "internal_energy") if a not in snapshot.present]
    if missing:
        raise InputError(f"{snapshot.label}: has no {' or '.join(missing)} of the gas, which "
                         f"scene {scene.NAME}'s metrics judge (the code's own result)")
    particles = snapshot.particles.copy()
    if np.any(particles.density <= 0.0):
        raise InputError(f"{snapshot.label}: {int(np.sum(particles.density <= 0))} particles "
                         "have density <= 0; a finished run's densities are positive")
    if "pressure" not in snapshot.present:
        particles.pressure = (scene.GAMMA - 1.0) * particles.density * particles.internal_energy
        snapshot.notes.append(f"{snapshot.label}: no pressures; P = (gamma - 1) rho u with "
                              f"the scene's gamma = {scene.GAMMA:.6g}")
    if not snapshot.by_spf:
        particles.smoothing_length = scene_smoothing_length(particles, p.n_sph)
        snapshot.notes.append(f"{snapshot.label}: smoothing lengths are the scene's, "
                              f"(1/2)(3 N_SPH m/(4 pi rho))^(1/3) with N_SPH = {p.n_sph}, "
                              "so that the tolerances stated in h mean one length for every "
                              "code")
    return particles


def _energies(particles):
    kinetic = 0.5 * float(np.sum(particles.mass * np.einsum("ij,ij->i", particles.velocity,
                                                            particles.velocity)))
    return kinetic, float(np.sum(particles.mass * particles.internal_energy))


def scored_result(scene, p, final, initial):
    """The ScoredResult of a final snapshot (and the initial one where the scene needs it)."""
    particles = _prepared(scene, p, final)
    records = {}
    if initial is not None:
        start = initial.particles
        k0, u0 = _energies(start)
        k1, u1 = _energies(particles)
        records["conservation"] = {"time": np.array([initial.time, final.time]),
                                   "kinetic": np.array([k0, k1]), "thermal": np.array([u0, u1])}
    code = final.code
    stamp = (f"{code['name']} {code['version']}".strip()
             + (f" ({code['revision']})" if code["revision"] else "")
             + f" | N = {particles.n} | t = {final.time:.4g} | scored by spf {git_revision()}")
    return ScoredResult(particles, final.time, records, stamp)


def code_label(code):
    return f"{code['name']} {code['version']}".strip()


def another_code(check):
    """A row as it applies to another code: a property of spf's own scheme (role "scheme",
    e.g. round-off momentum under one global step, which individual time steps do not keep) is
    kept for the record but not judged; "spf / X" in a name becomes "scored / X"."""
    if check.role == "scheme":
        check = checks_module.unjudged(check, "a property of spf's own scheme, not a verdict "
                                              "on another code")
    return dataclasses.replace(check, check=check.check.replace("spf / ", "scored / "))


def score_snapshots(scene_name, paths, *, resolution=None, time=None, code=None,
                    code_version=None, units=None, initial=None, overrides=None):
    """(scene, p, result, checks, summary) of another code's snapshots; InputError (exit 2) for
    anything that is not a snapshot of the scene."""
    scene = get_scene(scene_name)
    if scene.NAME not in HYDRO_SCENES:
        raise SceneError(f"spf score judges scenes {', '.join(SCORABLE)}, not {scene.NAME!r}")
    overrides = dict(overrides or {})
    units = parse_units(units) if isinstance(units, str) or units is None else units
    snapshots = load_all(paths, units)
    given_initial = load_all([initial], units)[0] if initial is not None else None
    judged_time = time if time is not None else score_params(scene, overrides, None, None).t_end
    final, start, ignored = pick(snapshots, judged_time, given_initial)
    if resolution is None:
        try:
            resolution = infer_resolution(scene, overrides, final.particles.n)
        except InputError as error:
            default = score_params(scene, overrides, None, time)
            others = [line for line in geometry_problems(scene, default, final)
                      if " particles, but scene " not in line]
            raise InputError([f"{final.label}: {error.problems[0]}"] + [
                f"{line} (at its default resolution)" if "the box is" in line else line
                for line in others]) from None
    p = score_params(scene, overrides, resolution, time)
    problems = geometry_problems(scene, p, final)
    if start is not None:
        problems += geometry_problems(scene, p, start, "initial")
    if scene.NAME in NEEDS_INITIAL and start is None:
        problems.append(f"scene {scene.NAME} measures the energy change from the initial state: "
                        "give the initial snapshot (--initial FILE, or a snapshot at t = 0 among "
                        "the SNAPSHOTs)")
    if problems:
        raise InputError(problems)
    if code is not None or code_version is not None:
        final.code = {**final.code, "name": code or final.code["name"],
                      "version": code_version if code_version is not None
                      else final.code["version"], "source": "the command line"}
    result = scored_result(scene, p, final, start if scene.NAME in NEEDS_INITIAL else None)
    case = code_label(final.code)
    checks = [dataclasses.replace(c, case=case) for c in scene.metrics(result, p)]
    if not final.by_spf:  # spf's own snapshot repeats spf run's rows exactly
        checks = [another_code(c) for c in checks]
    notes = final.notes + (start.notes if start is not None else [])
    notes += [f"{s.label} (t = {s.time:.6g}) not used" for s in ignored]
    summary = {"scene": scene.NAME, "case": case, "checks": [c.row() for c in checks],
               "code": final.code, "time": final.time, "n_particles": result.particles.n,
               "snapshot": final.files, "initial": start.files if start is not None else None,
               "units": final.units, "notes": notes, "parameters": params_dict(p),
               "scored_by": {"spf_version": spf.__version__, "git_revision": git_revision()},
               "steps": None, "wall_s": None,
               "judged_checks": sum(c.judged for c in checks),
               "passed": checks_module.all_passed(checks)}
    return scene, p, result, checks, summary


def results_table(scene, checks):
    """results.csv's text: verify's columns, one row per check."""
    from .verify import result_row, results_csv

    return results_csv([result_row(scene, c) for c in checks])


def score(scene_name, paths, out=None, *, overwrite=False, **options):
    """Score snapshots and write metrics.json, results.csv and the scene's figure to ``out``
    (default runs/score_SCENE); returns (checks, summary)."""
    out = Path(out) if out is not None else Path("runs") / f"score_{scene_name}"
    if problem := output_path_problem(out):
        raise SceneError(problem)
    scene, p, result, checks, summary = score_snapshots(scene_name, paths, **options)
    existing = "clear" if overwrite else "refuse"
    with RunFolder(out, {"scene": scene.NAME, "case": summary["case"]}, existing) as folder:
        for note in summary["notes"]:
            folder.log(note)
        if hasattr(scene, "figure"):
            with tempfile.TemporaryDirectory(dir=folder.path, prefix=".figure-") as staging:
                figure = scene.figure(result, p, Path(staging))
                if figure is not None:
                    summary["figure"] = Path(figure).name
                move_into(staging, folder.path)
        write_atomic(folder.path / "results.csv", results_table(scene, checks))
        write_json(folder.path / "metrics.json", summary)
        status = {True: "PASS", False: "FAIL", None: "INFO"}[summary["passed"]]
        folder.log(f"score {scene.NAME} of {summary['case']}: {status}")
    return checks, summary
