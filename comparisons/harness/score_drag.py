"""``spf score --scene drag_decelerating SNAPSHOT_SERIES...``: another code's run of the paper's
decelerating clump (Tittley, Pearce & Couchman 2001 sets 2 and 3), judged by the paper's numbers.

The series is one run's snapshots (any order; GADGET/SWIFT HDF5 or Phantom, as harness/score.py
reads them), converted into the drag suite's units (Mpc, 1e10 Msun, km/s). The clump is found
by its particle ids: those of ``--ids FILE`` (a text or .npy list), or those tagged
``--group TAG`` (default comparisons.drag.setup.CLUMP = 1) in GroupIDs of the earliest snapshot
that carries them (spf's initial conditions do; SWIFT does not write GroupIDs, so give spf's
snapshot_0000 among the series, or --ids). Checked before judging: the box and the particle
count are the scene's at the given parameters (``--set`` them as the run had them: velocity_kms,
temperature_k, the density factors, ...; the count less the few hot particles the start's
cleared sphere removed, count_problems), every snapshot holds every clump id, the last
snapshot is at the scene's t_end = travel_mpc / velocity_kms (``--time`` sets travel_mpc), a
snapshot at t = 0 has the clump moving at (velocity_kms, 0, 0), and at least MIN_FIT_POINTS
snapshots lie after the transient the fit skips.

Measured: V(t), the x-velocity of the clump's centre of mass in each snapshot (found as
spf.physics.GroupMotion finds it); R_eff fitted to it through eq. 1
(comparisons.drag.analysis.deceleration_fit, reference.drag) for the printed a0 = 1e-9 cm and,
as info rows, the alternative a0 = 1e-10 cm; h_clump, h_hot, h_ij from the final snapshot
(analysis.smoothing_lengths), with spf's h at each particle's density where the file is not
spf's (harness/score.py), floored as spf floors h in this scene (at h_min, the hot medium at
its own floor, setup.medium_h_floor); the clump's compactness at the start and the end
(drag.run_checks.clump_state_rows); the clump's travel after the transient against the too-short rule; and the paper's Table 1 and 2 rows for this model (drag_decelerating.table_rows
and table_comparison) as the run's info rows, and judged, within the combined error under the
printed a0, as spf verify's tier judges a model (drag.decelerating_rows.table_mean_rows) with
this run its one realisation: our error is then the fit's alone, where spf's own x1 models pool
the scatter of three realisations. The rows and their names are those of
drag_decelerating.metrics that a snapshot series can give, and those of the tier's Table rows.

The remoras and the stacked correlation shell (drag.run_checks.remora_rows): spf's own
neighbourhood record is made from the snapshots by spf's own measurement
(spf.terms.GroupNeighbourhoodMeasurement, the scene's radius and bins, one sample per snapshot
after t = 0), and judged by drag.run_checks.remora_measurement, the criterion spf's runs get.
The cadence is then the snapshots' (spf's runs sample neighbourhood_samples = 100 times over
t_end): the row "remoras: sample interval / t_end" states it, and a run sampled more sparsely
than spf's is not the same measurement (the residence test sees fewer samples). Not scored: the
rule on steps after the transient (it counts the run's own steps, which snapshots do not hold).
"""

import dataclasses
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from reference import drag as drag_law
from spf.errors import InputError

from ..common import checks as checks_module
from ..common.jsonio import write_atomic, write_json
from .outputs import RunFolder, move_into, output_path_problem
from .registry import get_scene
from .runner import SceneError, params_dict
from .score import (code_label, geometry_problems, load_all, parse_units, score_params,
                    scene_smoothing_length)

SCENE = "drag_decelerating"
# Two fitted parameters (R_eff and the nuisance V_0) whose errors are scaled by the residual
# variance: at least three degrees of freedom, so five points after the transient.
MIN_FIT_POINTS = 5
# The scene launches the clump at exactly (V, 0, 0) (drag.setup.initial_conditions); a file
# stores it to float32 precision at worst, so 1 % tells a wrong --set velocity_kms from rounding.
LAUNCH_RELATIVE_TOLERANCE = 0.01
# The cleared sphere's count is Poisson-like about its mean: 5 deviations (p ~ 3e-7 one-sided)
# tell a run with another n_hot from a realisation that lost one more particle.
CLEARED_SIGMAS = 5.0


def _readings():
    """(row name, a0, how) of the two readings of a0, named as drag_decelerating.metrics names
    them: the printed a0 judged, the alternative as info rows."""
    from ..drag import run_checks

    return (("R_eff", drag_law.A0_PRINTED, "fit of V(t), printed a0 = 1e-9 cm"),
            (run_checks.ALTERNATIVE + "R_eff", drag_law.A0_ALTERNATIVE,
             "fit of V(t), a0 = 1e-10 cm"))


def read_ids(path):
    """Particle ids from a .npy file or a text file (whitespace- or comma-separated integers)."""
    path = Path(path)
    try:
        values = (np.load(path) if path.suffix == ".npy"
                  else np.array(path.read_text().replace(",", " ").split(), dtype=float))
    except (OSError, ValueError) as error:
        raise InputError(f"--ids {path}: cannot be read as a list of particle ids ({error})") \
            from None
    values = np.ravel(values)
    if values.size == 0 or not np.all(np.isfinite(values)) or np.any(values != np.round(values)):
        raise InputError(f"--ids {path}: expects whole-number particle ids, got "
                         f"{values.size} values")
    return np.unique(values.astype(np.int64))


def clump_ids(snapshots, ids_file=None, group=None):
    """The clump's ids: from --ids, else GroupIDs == group (default CLUMP) in the earliest
    snapshot that carries GroupIDs."""
    from ..drag import setup

    if ids_file is not None:
        return read_ids(ids_file), f"--ids {ids_file}"
    tag = setup.CLUMP if group is None else group
    tagged = [s for s in snapshots if "group" in s.present]
    if not tagged:
        raise InputError("no snapshot of the series carries GroupIDs: give the clump's ids "
                         "(--ids FILE), or spf's initial conditions (snapshot_0000, whose "
                         f"GroupIDs = {setup.CLUMP} mark the clump) among the SNAPSHOTs")
    first = min(tagged, key=lambda s: s.time)
    ids = first.particles.ids[first.particles.group == tag]
    if ids.size == 0:
        raise InputError(f"{first.label}: no particle has GroupIDs = {tag} (the clump's tag; "
                         "--group TAG names another)")
    return np.unique(ids), f"GroupIDs = {tag} in {first.label}"


def count_problems(p, series):
    """The particle count: the same in every snapshot, and the scene's (hot glass plus clump)
    less at most cleared_allowance(p) hot particles (the start's cleared sphere)."""
    from ..drag import setup

    full = setup.cost(p).particles
    counts = sorted({s.particles.n for s in series})
    lines = []
    if len(counts) > 1:
        lines.append("the snapshots hold different particle counts ("
                     + ", ".join(f"{n:,}" for n in counts) + "): one run's series keeps them all")
    allowance = cleared_allowance(p)
    for n in counts:
        if not full - allowance <= n <= full:
            lines.append(f"{series[0].label}: holds {n:,} particles, but scene {SCENE} at its "
                         f"parameters has {full:,} less at most {allowance} cleared from the "
                         "clump's start (--set the parameters the run had)")
    return lines


def cleared_allowance(p):
    """How many hot particles the initial conditions may remove within clear_radius_kpc of the
    clump's start (drag.setup.initial_conditions): the glass's mean number there plus
    CLEARED_SIGMAS Poisson deviations, at least one (0.3 on average at the paper's set-up;
    glass seed 2 loses one)."""
    from ..drag import setup

    volume = 4.0 / 3.0 * np.pi * (p.clear_radius_kpc * setup.KPC) ** 3 / p.box_mpc ** 3
    mean = setup.hot_particle_count(p) * volume
    return max(1, int(np.ceil(mean + CLEARED_SIGMAS * np.sqrt(mean))))


def clump_motion(particles, mask, box_mpc):
    """(centre of mass, centre-of-mass velocity, half-mass radius) of the masked particles, as
    spf.physics.GroupMotion measures them: minimum image about the heaviest member, then about
    the centre found."""
    position, mass = particles.position[mask], particles.mass[mask]

    def offsets(centre):
        d = position - centre
        return d - box_mpc * np.round(d / box_mpc)

    centre = position[np.argmax(mass)]
    for _ in range(2):
        centre = centre + np.average(offsets(centre), axis=0, weights=mass)
    d = offsets(centre)
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    order = np.argsort(r)
    cumulative = np.cumsum(mass[order])
    half = float(r[order][np.searchsorted(cumulative, 0.5 * cumulative[-1])])
    velocity = np.average(particles.velocity[mask], axis=0, weights=mass)
    return centre % box_mpc, velocity, half


def neighbourhood_record(series, masks, p):
    """spf's neighbourhood record (spf.terms.GroupNeighbourhoodMeasurement, as spf's runs make
    it, with the scene's radius and bins) from the snapshots after t = 0, one sample each."""
    from spf.terms import GroupNeighbourhoodMeasurement

    from ..drag import setup

    later = [(s, mask) for s, mask in zip(series, masks) if s.time > 0.0]
    spec = dataclasses.replace(setup.neighbourhood(p), times=tuple(s.time for s, _ in later))
    measurement = GroupNeighbourhoodMeasurement(spec, None)
    for s, mask in later:
        particles = s.particles.copy()
        particles.group = np.where(mask, setup.CLUMP, setup.MEDIUM).astype(np.int32)
        measurement.record(SimpleNamespace(time=s.time, particles=particles, box=s.box))
    return measurement.result()


def remora_rows_for(record, p, h_clump, h_hot, claims):
    """(the remora and shell rows of drag.run_checks, the window rule, the cadence row, the
    measurement) from a neighbourhood record, with spf's criterion (DragParams)."""
    from ..drag import remoras, run_checks

    result = SimpleNamespace(records={"neighbourhood": record})
    remora, _ = run_checks.remora_measurement(result, p, h_clump, h_hot, p.transient_fraction)
    times = record["time"]
    interval = float(np.median(np.diff(times))) / p.t_end if len(times) > 1 else float("nan")
    window_rule = checks_module.lower_bound(
        "run length: samples in the remora window", remora["window_samples"],
        remoras.MIN_WINDOW_SAMPLES, "samples",
        "two per correlation block: comparisons.drag.run_checks")
    remoras_claimed = claims and p.number_density_factor == 1 and p.mass_density_factor == 1
    rows = [*run_checks.remora_rows(remora, p),
            checks_module.info("remoras: sample interval / t_end", interval, "",
                               f"the snapshots' cadence ({len(times)} samples after t = 0); "
                               f"spf's runs: 1/{p.neighbourhood_samples}"),
            window_rule if remoras_claimed else checks_module.unjudged(
                window_rule, "this run's remoras are not judged")]
    return rows, remora


def table_rows_for(scene, p, fits, h):
    """The paper's Table rows for this run as drag_decelerating.metrics makes them: every column
    of scene.table_comparison as an info row (a run's own Table rows are not verdicts), under the
    printed a0 and the alternative reading."""
    from ..drag import run_checks

    mpc = drag_law.MEGAPARSEC
    (_, printed), (_, alternative) = fits
    rows = []
    for row in scene.table_rows(p):
        where = f"Tittley+2001 Table {row.table}, Mach {row.mach_label}, x{row.factor}"
        for name, (value, error), ours, our_error, note in scene.table_comparison(
                row, printed.radius / mpc, printed.radius_error / mpc, h):
            rows.append(checks_module.info(f"{name} vs Table {row.table}", ours, "",
                                           f"{where}; printed a0; judged in the model's rows"
                                           + (f"; {note}" if note else ""),
                                           error=our_error, expected=value))
        for name, (value, error), ours, our_error, note in scene.table_comparison(
                row, alternative.radius / mpc, alternative.radius_error / mpc, h):
            rows.append(run_checks.alternative(f"{name} vs Table {row.table}", ours, value,
                                               float(np.hypot(error, our_error)), "",
                                               where + (f"; {note}" if note else "")))
    return rows


def model_rows(scene, p, rows):
    """The Tables judged as spf verify's tier judges a model (drag.decelerating_rows
    .table_mean_rows): here the one run is the model's one realisation, so our error is the
    fit's alone (no realisation scatter to pool), combined with the paper's."""
    from ..drag import decelerating_rows, runs

    if not scene.table_rows(p):
        return []
    summary = {"case": "scored", "parameters": params_dict(p),
               "checks": [r.row() for r in rows]}
    models = runs.models_of(runs.runs_from([summary], scene.Params))
    return decelerating_rows.table_mean_rows(models)


def _params(scene, overrides, time):
    """The scene's Params as the run had them; --time T is the run length travel_mpc = T V."""
    p = score_params(scene, overrides, None, None)
    if time is not None:
        p = score_params(scene, {**overrides, "travel_mpc": time * p.velocity_kms}, None, None)
    return p


def judged_rows(scene, p, measured):
    """(rows, fits, remora measurement) of a measured series (the dict score_drag_series makes
    and score_drag_reduced stores): the rows of drag_decelerating.metrics that snapshots give,
    the remoras and the shell, and the model's Table rows."""
    from ..drag import analysis, run_checks, setup

    mpc = drag_law.MEGAPARSEC
    times, centres, velocity = measured["time"], measured["centre"], measured["velocity"]
    h_clump, h_hot, h_ij = measured["h_clump"], measured["h_hot"], measured["h_ij"]
    keep = times >= p.transient_fraction * times[-1]
    readings = _readings()
    fits = [(name, analysis.deceleration_fit(times[keep], velocity[keep, 0], p, a0=a0))
            for name, a0, _ in readings]
    steps = analysis.minimum_image(np.diff(centres[keep], axis=0), p.box_mpc)
    travel = float(np.linalg.norm(steps.sum(axis=0))) if len(steps) else 0.0
    claims = len(scene.table_rows(p)) > 0
    clump = measured["clump_density_end"]
    state = SimpleNamespace(
        particles=SimpleNamespace(density=clump, group=np.full(len(clump), setup.CLUMP)),
        records={"clump": {"half_mass_radius": measured["half_mass_radius"][[0, -1]]}})
    length_rule = checks_module.lower_bound(
        "run length: clump travel after the transient / h_ij",
        travel / run_checks.arithmetic_h_ij(h_clump, h_hot), run_checks.MIN_TRAVEL_HIJ, "",
        "the medium crosses the 2 x 2 h_ij interaction region once: comparisons.drag.run_checks")
    rows = [checks_module.upper_bound("clump slows down (V_end / V_0)",
                                      velocity[-1, 0] / p.velocity_kms, 1.0, "",
                                      "physics: drag decelerates")]
    rows += [checks_module.info(name, fit.radius / mpc, "Mpc", how, fit.radius_error / mpc)
             for (name, fit), (_, _, how) in zip(fits, readings)]
    rows += [checks_module.info("h_clump", h_clump, "Mpc", "measured: median over the clump"),
             checks_module.info("h_hot", h_hot, "Mpc", "measured: median, > 0.5 Mpc from clump"),
             checks_module.info("h_ij", h_ij, "Mpc", f"{p.symmetrisation} mean of the two "
                                "(kernel: the larger, comparisons.drag.analysis.pair_length)"),
             checks_module.info("Mach", float(setup.mach(p)), "", "V / V_s, eq. 3"),
             checks_module.info("V", p.velocity_kms, "km/s", "initial"),
             checks_module.info("T_hot", p.temperature_k, "K", "imposed"),
             checks_module.info("V_end / V_0", velocity[-1, 0] / p.velocity_kms, "",
                                "how far the clump slowed"),
             *run_checks.clump_state_rows(state, p),
             length_rule if claims else checks_module.unjudged(
                 length_rule, "this run claims no paper measurement")]
    remora_rows, remora = remora_rows_for(measured["neighbourhood"], p, h_clump, h_hot, claims)
    rows += remora_rows
    rows += table_rows_for(scene, p, fits, {"h_clump": h_clump, "h_hot": h_hot, "h_ij": h_ij})
    rows += model_rows(scene, p, rows)
    return rows, fits, remora


def summarised(p, code, rows, fits, remora, measured, notes):
    """(rows with the code as their case, the summary metrics.json holds) of a judged series."""
    from ..drag import setup

    mpc, kms = drag_law.MEGAPARSEC, setup.UNITS.velocity_cm_s
    case = code_label(code)
    rows = [dataclasses.replace(r, case=case) for r in rows]
    times = measured["time"]
    samples = len(measured["neighbourhood"]["time"])
    summary = {"scene": SCENE, "case": case, "checks": [c.row() for c in rows], "code": code,
               "notes": notes + [f"remoras and the correlation shell from {samples} snapshots "
                                 f"after t = 0 (spf's runs: {p.neighbourhood_samples} "
                                 "samples); the rule on steps after the transient needs the "
                                 "run's own steps: not scored from snapshots"],
               "remora": remora, "parameters": params_dict(p),
               "fit": {name: {"radius_mpc": f.radius / mpc,
                              "radius_error_mpc": f.radius_error / mpc,
                              "initial_velocity_kms": f.initial_velocity / kms,
                              "residual_rms_kms": f.residual_rms / kms}
                       for name, f in fits},
               "fit_start_time": float(times[times >= p.transient_fraction * times[-1]][0]),
               "judged_checks": sum(c.judged for c in rows),
               "passed": checks_module.all_passed(rows)}
    return rows, summary


def score_drag_series(paths, *, ids=None, group=None, resolution=None, time=None, code=None,
                      code_version=None, units=None, overrides=None):
    """(scene, p, motion, checks, summary, measured) of a drag_decelerating snapshot series;
    ``measured`` is what judged_rows reads (and score_drag_reduced stores)."""
    from ..drag import analysis, setup

    scene = get_scene(SCENE)
    if resolution is not None:
        raise SceneError(f"scene {SCENE} has no resolution: --set n_hot, n_clump and the "
                         "density factors say how many particles the run had")
    overrides = dict(overrides or {})
    p = _params(scene, overrides, time)
    units = parse_units(units) if isinstance(units, str) or units is None else units
    series = sorted(load_all(paths, units, setup.UNITS), key=lambda s: s.time)
    final = series[-1]
    problems = [line for line in geometry_problems(scene, p, final)
                + [line for s in series[:-1] for line in geometry_problems(scene, p, s, "initial")]
                if " particles, but scene " not in line] + count_problems(p, series)
    if problems:
        raise InputError(problems)
    ids, id_source = clump_ids(series, ids, group)
    n_clump = p.n_clump * p.number_density_factor
    if ids.size != n_clump:
        problems.append(f"{id_source}: {ids.size} clump particles, but the scene's clump has "
                        f"{n_clump} (n_clump x number_density_factor)")
    masks = []
    for s in series:
        mask = np.isin(s.particles.ids, ids)
        masks.append(mask)
        if mask.sum() != ids.size:
            problems.append(f"{s.label}: holds {int(mask.sum())} of the {ids.size} clump ids")
    if problems:
        raise InputError(problems)
    motion = [clump_motion(s.particles, m, p.box_mpc) for s, m in zip(series, masks)]
    times = np.array([s.time for s in series])
    centres = np.array([c for c, _, _ in motion])
    velocity = np.array([v for _, v, _ in motion])
    launch = [k for k, t in enumerate(times) if t == 0.0]
    if launch:
        v0 = velocity[launch[0]]
        expected = np.array([p.velocity_kms, 0.0, 0.0])
        if np.linalg.norm(v0 - expected) > LAUNCH_RELATIVE_TOLERANCE * p.velocity_kms:
            problems.append(f"{series[launch[0]].label}: the clump moves at "
                            f"({', '.join(f'{x:.4g}' for x in v0)}) km/s at t = 0, but the "
                            f"scene launches it at ({p.velocity_kms:g}, 0, 0): --set "
                            "velocity_kms as the run had it")
    keep = times >= p.transient_fraction * times[-1]
    if keep.sum() < MIN_FIT_POINTS:
        problems.append(f"{int(keep.sum())} snapshots after the transient (t >= "
                        f"{p.transient_fraction:g} t_end = {p.transient_fraction * times[-1]:.4g})"
                        f": the fit of R_eff needs at least {MIN_FIT_POINTS}; write more "
                        "snapshots of the run")
    if problems:
        raise InputError(problems)

    particles = final.particles.copy()
    particles.group = np.where(masks[-1], setup.CLUMP, setup.MEDIUM).astype(np.int32)
    if not final.by_spf:  # spf's h in this scene: from the density, floored as spf floors it
        floor = np.where(particles.group == setup.MEDIUM, setup.medium_h_floor(p),
                         p.h_min_kpc * setup.KPC)
        particles.smoothing_length = np.maximum(scene_smoothing_length(particles, p.n_sph),
                                                floor)
        final.notes.append(f"{final.label}: smoothing lengths are the scene's, (1/2)(3 N_SPH "
                           f"m/(4 pi rho))^(1/3) with N_SPH = {p.n_sph}, and at least h_min = "
                           f"{p.h_min_kpc:g} kpc (the hot medium's floor "
                           f"{setup.medium_h_floor(p) / setup.KPC:g} kpc) as spf's hydra "
                           "smoothing keeps them")
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(particles, centres[-1], p)
    measured = {"time": times, "centre": centres, "velocity": velocity,
                "half_mass_radius": np.array([half for _, _, half in motion]),
                "h_clump": h_clump, "h_hot": h_hot, "h_ij": h_ij,
                "clump_density_end": particles.density[masks[-1]],
                "neighbourhood": neighbourhood_record(series, masks, p)}
    rows, fits, remora = judged_rows(scene, p, measured)
    if code is not None or code_version is not None:
        final.code = {**final.code, "name": code or final.code["name"],
                      "version": code_version if code_version is not None
                      else final.code["version"], "source": "the command line"}
    notes = [n for s in series for n in s.notes]
    rows, summary = summarised(p, final.code, rows, fits, remora, measured, notes)
    summary.update(time=final.time, n_particles=final.particles.n,
                   snapshots=[s.files for s in series], clump_ids=id_source, units=final.units)
    return scene, p, (times, velocity, fits), rows, summary, measured


def figure(path, p, motion, summary, stamp):
    """V(t) of the clump from the snapshots and the two fitted drag-law curves (eq. 1)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..drag import setup

    times, velocity, fits = motion
    mass = p.clump_mass_msun * drag_law.SOLAR_MASS
    rho = p.hot_density_gcc * p.mass_density_factor
    kms, gyr = setup.UNITS.velocity_cm_s, setup.UNITS.time_s
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(times, velocity[:, 0], "o", ms=4, label="clump V_x (snapshots)")
    start = summary["fit_start_time"]
    grid = np.linspace(start, times[-1], 200)
    for ((name, fit), (_, a0, how)), colour in zip(zip(fits, _readings()), ("C1", "C2")):
        model = drag_law.decelerating_velocity(grid * gyr, fit.radius, fit.initial_velocity,
                                               mass, rho, p.temperature_k,
                                               particle_diameter=a0) / kms
        ax.plot(grid, model, color=colour,
                label=f"{how}: R_eff = {fit.radius / drag_law.MEGAPARSEC:.3g} Mpc")
    ax.axvline(start, color="0.6", ls=":", lw=0.8)
    ax.set(xlabel="t [code time, Mpc/(km/s)]", ylabel="V_x [km/s]",
           title=f"{summary['case']}: decelerating clump, Mach {setup.mach(p):.2g}")
    ax.legend(fontsize=7)
    fig.text(0.01, 0.005, stamp, fontsize=7, color="0.35", ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def score_drag(paths, out=None, *, overwrite=False, **options):
    """Score a series and write metrics.json, results.csv and the V(t) figure to ``out``
    (default runs/score_drag_decelerating); returns (checks, summary)."""
    from spf.snapshot import git_revision

    from .score import results_table

    out = Path(out) if out is not None else Path("runs") / f"score_{SCENE}"
    if problem := output_path_problem(out):
        raise SceneError(problem)
    scene, p, motion, rows, summary, _ = score_drag_series(paths, **options)
    code = summary["code"]
    stamp = (f"{code_label(code)}" + (f" ({code['revision']})" if code["revision"] else "")
             + f" | N = {summary['n_particles']} | t = {summary['time']:.4g} | scored by spf "
             f"{git_revision()}")
    existing = "clear" if overwrite else "refuse"
    with RunFolder(out, {"scene": SCENE, "case": summary["case"]}, existing) as folder:
        for note in summary["notes"]:
            folder.log(note)
        with tempfile.TemporaryDirectory(dir=folder.path, prefix=".figure-") as staging:
            figure(Path(staging) / "drag_score.png", p, motion, summary, stamp)
            summary["figure"] = "drag_score.png"
            move_into(staging, folder.path)
        write_atomic(folder.path / "results.csv", results_table(scene, rows))
        write_json(folder.path / "metrics.json", summary)
    return rows, summary
