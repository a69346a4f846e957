"""Run one scene: resolve its parameters, build or load initial conditions, integrate with the
physics it declares, write snapshots, params.json and metrics.json.

The scene contract (STYLE.md): a module with NAME, DESCRIPTION, a frozen ``Params`` dataclass
(defaults live there and only there; it carries ``t_end`` and ``output_times``),
``initial_conditions(p) -> (particles, box, units)``, ``physics(p) -> [spec, ...]``,
``reference(p, t)``, ``metrics(result, p) -> [Check, ...]`` and optionally
``figure(result, p, out_dir) -> path``, ``run_options(p) -> dict`` (extra keyword arguments of
spf.integrator.run, e.g. dt_max) and ``TIERS = {"quick": {case: overrides}, ...}``.
"""

import dataclasses
import platform
import time
import typing
from pathlib import Path

import spf
from spf.integrator import run
from spf.physics import Hydro
from spf.snapshot import git_revision, read_snapshot, write_snapshot

from ..common import checks as checks_module
from ..common.jsonio import write_json
from .provenance import provenance


class SceneError(Exception):
    """A user error in naming a scene or its parameters (the CLI exits with code 2)."""


def resolve_params(scene, overrides=None):
    """Params from defaults plus overrides; string values are parsed by the field's type.

    An unknown key raises SceneError naming it and listing the valid ones.
    """
    overrides = dict(overrides or {})
    fields = {f.name: f for f in dataclasses.fields(scene.Params)}
    hints = typing.get_type_hints(scene.Params)
    unknown = sorted(set(overrides) - set(fields))
    if unknown:
        raise SceneError(f"scene {scene.NAME!r} has no parameter {', '.join(map(repr, unknown))}; "
                         f"valid parameters: {', '.join(fields)}")
    parsed = {}
    for key, value in overrides.items():
        parsed[key] = _parse(key, value, hints.get(key, str)) if isinstance(value, str) else value
    try:
        p = scene.Params(**parsed)
        scene.physics(p)  # builds and validates the physics specs (e.g. the symmetrisation name)
    except (TypeError, ValueError) as error:
        raise SceneError(f"scene {scene.NAME!r}: {error}") from None
    return p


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
                        beta=spec.beta, balsara=spec.balsara, courant=spec.courant)
    info["physics"] = [repr(spec) for spec in specs]
    return info


def run_scene(scene, overrides=None, out_dir=None, ic=None, progress=None, case="",
              write_snapshots=True):
    """Run a scene and return (result, checks, summary); write outputs when out_dir is given."""
    p = resolve_params(scene, overrides)
    start = time.perf_counter()
    if ic is not None:
        particles, box, _, info = read_snapshot(ic)
        units = info["units"]
    else:
        particles, box, units = scene.initial_conditions(p)
    specs = scene.physics(p)
    info = code_info(specs, scene)
    parameters = params_dict(p)
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        write_json(out / "params.json",
                   {"scene": scene.NAME, "case": case, "parameters": parameters, "code": info,
                    "metrics_version": getattr(scene, "METRICS_VERSION", 0),
                    "initial_conditions": str(ic) if ic else "generated"})
    counter = [0]

    def on_output(state):
        if out is None or not write_snapshots:
            return
        write_snapshot(out / f"snapshot_{counter[0]:04d}.hdf5", state.particles, state.box,
                       state.time, units=units, parameters=parameters, code=info)
        counter[0] += 1

    options = scene.run_options(p) if hasattr(scene, "run_options") else {}
    result = run(particles, box, specs, p.t_end, output_times=getattr(p, "output_times", ()),
                 on_output=on_output, progress=progress, description=f"{scene.NAME} {case}".strip(),
                 **options)
    wall = time.perf_counter() - start
    checks = [dataclasses.replace(c, case=case) for c in scene.metrics(result, p)]
    summary = {"scene": scene.NAME, "case": case, "checks": [c.row() for c in checks],
               "wall_s": wall, "steps": result.steps, "n_particles": result.particles.n,
               "neighbour_pairs": result.neighbour_pairs, "git_revision": info["git_revision"],
               "revision": info["revision"], "clean": info["clean"],
               "code_hash": info["code_hash"], "parameters": parameters,
               "judged_checks": sum(c.judged for c in checks),
               "passed": checks_module.all_passed(checks)}
    if out is not None:
        if hasattr(scene, "figure"):
            figure = scene.figure(result, p, out)
            if figure is not None:
                summary["figure"] = str(Path(figure).name)
        write_json(out / "metrics.json", summary)
    return result, checks, summary
