"""Run one scene: resolve and validate its parameters, check its cost and its initial-condition
file, claim its output folder, build or load the initial conditions, integrate with the physics
it declares, write snapshots, params.json, metrics.json and figures (each through a temporary
name) and run.log.

The scene contract (harness/contract.py): a module with NAME, DESCRIPTION, a frozen ``Params``
dataclass (defaults live there and only there, declared with common.parameters.parameter; it
carries ``t_end`` and ``output_times``), ``initial_conditions(p) -> (particles, box, units)``,
``physics(p) -> [spec, ...]``, ``reference(p, t)``, ``metrics(result, p) -> [Check, ...]`` and
optional hooks: ``figure``, ``run_options``, ``TIERS``, ``parameter_problems(p) -> [str]``
(constraints between parameters), ``cost(p) -> common.cost.Cost``, ``box(p) -> Box`` (the box an
initial-condition file must have) and ``ic_defaults(p) -> {attribute: value}`` (fields such a
file may omit).

Everything that can be known to be wrong is found before any work and raised as SceneError
(an InputError: exit code 2), every problem one line.
"""

import dataclasses
import math
import platform
import sys
import tempfile
import time
import typing
from pathlib import Path

import spf
from spf.errors import InputError
from spf.integrator import run
from spf.physics import Hydro
from spf.snapshot import git_revision, read_initial_conditions, write_snapshot

from ..common import checks as checks_module
from ..common import cost as cost_module
from ..common import parameters
from ..common.engine_options import step_options
from ..common.jsonio import write_json
from .provenance import provenance
from . import interrupts
from . import progress as progress_module
from .outputs import RunFolder, move_into, output_path_problem
from .restart import no_checkpoint_problem, restart_options


class SceneError(InputError):
    """A user error in naming a scene or its parameters (the CLI exits with code 2)."""


def resolve_params(scene, overrides=None):
    """Params from defaults plus overrides, validated; string values are parsed by the field's
    type. Raises SceneError listing every problem: unknown keys (with the valid ones), values of
    the wrong type or out of their range (from the fields' metadata), the scene's own
    constraints (``parameter_problems``), times that are not finite, output times beyond t_end.
    """
    overrides = dict(overrides or {})
    fields = {f.name: f for f in dataclasses.fields(scene.Params)}
    hints = typing.get_type_hints(scene.Params)
    unknown = sorted(set(overrides) - set(fields))
    if unknown:
        raise SceneError(f"scene {scene.NAME!r} has no parameter {', '.join(map(repr, unknown))}; "
                         f"valid parameters: {', '.join(fields)}")
    parsed, lines = {}, []
    for key, value in overrides.items():
        try:
            parsed[key] = (_parse(key, value, hints.get(key, str)) if isinstance(value, str)
                           else value)
        except SceneError as error:
            lines += error.problems
    values = {name: parameters.default_of(f) for name, f in fields.items()} | parsed
    lines += parameters.problems(scene.Params, values, scene.NAME)
    if lines:
        raise SceneError(lines)
    try:
        p = scene.Params(**parsed)
        lines = [f"{scene.NAME}: {line}" for line in
                 (scene.parameter_problems(p) if hasattr(scene, "parameter_problems") else [])]
        lines += _time_problems(scene, p)
        if lines:
            raise SceneError(lines)
        scene.physics(p)  # builds and validates the physics specs (e.g. the symmetrisation name)
    except SceneError:
        raise
    except (TypeError, ValueError) as error:
        raise SceneError(f"scene {scene.NAME!r}: {error}") from None
    return p


def _time_problems(scene, p):
    t_end = getattr(p, "t_end", 0.0)
    if not (isinstance(t_end, (int, float)) and math.isfinite(t_end) and t_end >= 0.0):
        return [f"{scene.NAME}: t_end = {t_end!r} (from the parameters) must be finite and "
                ">= 0"]
    late = [t for t in getattr(p, "output_times", ()) if t > t_end]
    if late:
        return [f"{scene.NAME}: output_times {late} lie beyond t_end = {t_end:g}; valid: "
                f"0 <= t <= {t_end:g}"]
    return []


def _parse(key, text, kind):
    origin = typing.get_origin(kind)
    try:
        if kind is bool:
            lowered = text.strip().lower()
            if lowered in ("1", "true", "yes", "on"):
                return True
            if lowered in ("0", "false", "no", "off"):
                return False
            raise ValueError(text)
        if kind is int:
            return int(text)
        if kind is float:
            return float(text)
        if kind is tuple or origin is tuple:
            return tuple(float(x) for x in text.strip("()[] ").split(",") if x.strip())
        return text
    except ValueError:
        raise SceneError(f"parameter {key!r} expects {getattr(kind, '__name__', kind)}, "
                         f"got {text!r}") from None


def params_dict(p):
    return {f.name: getattr(p, f.name) for f in dataclasses.fields(p)}


def code_info(specs, scene=None):
    """Provenance of a run: version, revision, whether the tree was clean, the content hash of
    the code behind the scene (harness/provenance.py), and the hydro choices of the scheme."""
    info = {"spf_version": spf.__version__, "git_revision": git_revision(),
            "python": platform.python_version()}
    if scene is not None:
        info.update(provenance(scene.__name__))
    for spec in specs:
        if isinstance(spec, Hydro):
            info.update(kernel=spec.kernel, symmetrisation=spec.symmetrisation,
                        n_sph=spec.n_sph, smoothing=spec.smoothing, alpha=spec.alpha,
                        beta=spec.beta, balsara=spec.balsara, courant=spec.courant,
                        energy_factor=spec.energy_factor)
    info["physics"] = [repr(spec) for spec in specs]
    return info


def estimate_cost(scene, p, n_particles=None):
    """The scene's Cost for these parameters (None if the scene states none), its steps scaled
    by the run's step controls (common.cost.with_step_controls); n_particles replaces its
    particle count (a run from an initial-condition file)."""
    if not hasattr(scene, "cost"):
        return None
    estimate = cost_module.with_step_controls(scene.cost(p), p)
    if n_particles is not None:
        estimate = dataclasses.replace(estimate, particles=int(n_particles))
    return estimate


def load_initial_conditions(scene, p, ic):
    """(particles, box, units, notes) from a checked initial-condition file: every problem of
    the file, and a box other than the scene's, is a SceneError naming the file."""
    defaults = scene.ic_defaults(p) if hasattr(scene, "ic_defaults") else None
    try:
        particles, box, _, info = read_initial_conditions(ic, defaults)
    except InputError as error:
        raise SceneError(error.problems) from None
    if hasattr(scene, "box"):
        expected = scene.box(p)
        if (box.periodic, box.size) != (expected.periodic, expected.size):
            raise SceneError(f"{ic}: its box ({_box_text(box)}) is not scene {scene.NAME!r}'s "
                             f"({_box_text(expected)}), whose checks assume that geometry")
    return particles, box, info["units"], info["notes"]


def _box_text(box):
    return f"periodic {box.size}" if box.periodic else "open"


def run_scene(scene, overrides=None, out_dir=None, ic=None, progress=None, case="",
              write_snapshots=True, *, existing="clear", force=True, checkpoint_every=None,
              resume=False):
    """Run a scene and return (result, checks, summary); write outputs when out_dir is given.

    existing: what to do with an output folder that holds a previous run's files: "refuse"
    (the command line's default), "clear" (replace them: --overwrite, and spf verify rerunning a
    case) or "resume". force: False refuses a run whose estimated cost exceeds the limits of
    comparisons.common.cost (the command line's default without --force).
    progress: None reports when stderr is not a terminal (a tqdm bar when it is), False is
    quiet on stderr, True shows the bar; run.log gets the records in every case.
    checkpoint_every: "600s" or "500" (steps): restart files in out_dir/checkpoints; resume:
    continue from the newest of them (comparisons.harness.restart; implies existing="resume").
    """
    p = resolve_params(scene, overrides)
    out = Path(out_dir) if out_dir is not None else None
    if out is not None and (problem := output_path_problem(out)):
        raise SceneError(problem)
    # before any work: a bad interval, or a checkpoint of other parameters, is a usage error
    restart = restart_options(out, checkpoint_every, resume, scene.NAME, params_dict(p), ic)
    no_checkpoint = restart.pop("no_checkpoint", None)  # the line that says it starts over
    resumable = None
    if resume and (no_checkpoint is None or existing != "clear"):
        existing = "resume"
        if no_checkpoint is not None:  # never start over on another run's files, nor this one's
            fingerprint = restart["fingerprint"]
            resumable = lambda path: no_checkpoint_problem(path, fingerprint)  # noqa: E731
    loaded, notes = None, []  # notes: (line, also on stderr)
    if ic is not None:
        loaded = load_initial_conditions(scene, p, ic)
        notes += [(note, True) for note in loaded[3]]
    estimate = estimate_cost(scene, p, loaded[0].n if loaded is not None else None)
    if estimate is not None and not force:
        refusals = cost_module.refusals(estimate, scene.NAME)
        if refusals:
            raise SceneError(refusals)
    label = f"{scene.NAME} {case}".strip()
    if estimate is not None:  # for the log only; the notes of the file go to stderr too
        notes.append((f"{label}: {cost_module.summary(estimate)}", False))
    if out is None:
        return _run(scene, p, None, ic, loaded, notes, progress, case, write_snapshots, restart)
    with RunFolder(out, {"scene": scene.NAME, "case": case}, existing, resumable) as folder:
        progress_module.push_log(folder.log)
        if no_checkpoint is not None:
            progress_module.log(no_checkpoint, sys.stderr)
        # an immediate exit on Ctrl-C (harness/interrupts.py) still says so in run.log
        forget = interrupts.at_hard_exit(lambda: folder.log(f"{label}: run stopped: "
                                                            "interrupted (Ctrl-C)"))
        try:
            return _run(scene, p, folder, ic, loaded, notes, progress, case, write_snapshots,
                        restart)
        except BaseException as error:
            kind = "stopped" if isinstance(error, KeyboardInterrupt) else "failed"
            folder.log(f"{label}: run {kind}: {type(error).__name__}: {error}")
            raise
        finally:
            forget()
            progress_module.pop_log(folder.log)


def _run(scene, p, folder, ic, loaded, notes, progress, case, write_snapshots, restart):
    start = time.perf_counter()
    label = f"{scene.NAME} {case}".strip()
    if progress is not False:
        progress_module.compile_notice()
    for note, loud in notes:
        progress_module.log(note, sys.stderr if loud and progress is not False else None)
    if loaded is not None:
        particles, box, units, _ = loaded
    else:
        particles, box, units = scene.initial_conditions(p)
    specs = scene.physics(p)
    info = code_info(specs, scene)
    parameters_used = params_dict(p)
    out = folder.path if folder is not None else None
    options = {**step_options(p), **(scene.run_options(p) if hasattr(scene, "run_options") else {})}
    if out is not None:
        write_json(out / "params.json",
                   {"scene": scene.NAME, "case": case, "parameters": parameters_used,
                    "code": info, "run_options": options,
                    "metrics_version": getattr(scene, "METRICS_VERSION", 0),
                    "initial_conditions": str(ic) if ic else "generated"})

    def on_output(state):
        if out is None or not write_snapshots:
            return
        write_snapshot(out / f"snapshot_{state.output_count:04d}.hdf5", state.particles,
                       state.box, state.time, units=units, parameters=parameters_used, code=info)

    reporter = progress_module.ProgressReporter(label, p.t_end, show=progress)
    result = run(particles, box, specs, p.t_end, output_times=getattr(p, "output_times", ()),
                 on_output=on_output, progress=reporter, description=label, **options, **restart)
    reporter.finish(result.time, result.steps)
    wall = time.perf_counter() - start
    checks = [dataclasses.replace(c, case=case) for c in scene.metrics(result, p)]
    summary = {"scene": scene.NAME, "case": case, "checks": [c.row() for c in checks],
               "wall_s": wall, "steps": result.steps, "n_particles": result.particles.n,
               "time_stepping": result.time_stepping, "particle_updates": result.particle_updates,
               "neighbour_pairs": result.neighbour_pairs, "git_revision": info["git_revision"],
               "revision": info["revision"], "clean": info["clean"],
               "code_hash": info["code_hash"], "parameters": parameters_used,
               "judged_checks": sum(c.judged for c in checks),
               "passed": checks_module.all_passed(checks)}
    if out is not None:
        if hasattr(scene, "figure"):
            # The figure is drawn in a staging folder and renamed into place, so a kill
            # leaves the previous complete figure or none.
            with tempfile.TemporaryDirectory(dir=out, prefix=".figure-") as staging:
                figure = scene.figure(result, p, Path(staging))
                if figure is not None:
                    summary["figure"] = str(Path(figure).name)
                move_into(staging, out)
        write_json(out / "metrics.json", summary)
        status = {True: "PASS", False: "FAIL", None: "INFO"}[summary["passed"]]
        progress_module.log(f"{label}: {status}, {result.steps} steps, {wall:.1f} s")
    return result, checks, summary


