"""What the stability stress tier (``spf verify --tier stress``) shares across scenes.

Courant sweeps. A sweep case runs a scene with the Courant factor C alone setting the step (the
acceleration and energy limits switched off, ``courant_only``: with them on, they take over
above C ~ 1.5 and the sweep would measure them instead). Per
symmetrisation it finds where the L1 error against the exact solution leaves the plateau of the
default C0 and where the run breaks down, which NumericalBreakdown must report (the tier shows a
broken case as rows, never a NaN snapshot). "Guarded" cases rerun the largest C with the
default limits on, to show what they protect.

Drift. The conserved totals of a Conservation record against time: energy relative to its
initial value, momentum relative to sqrt(2 M K_max) >= sum m|v| (Cauchy-Schwarz), a scale that
exists for a blast that starts at rest.
"""

import json
import math
from pathlib import Path

import numpy as np

from spf.integrator import ACCELERATION_FACTOR
from spf.physics import Hydro
from spf.snapshot import git_revision

from . import checks
from .jsonio import write_json

# From the default C0 = 0.3 in factors of 2, and sqrt(2) between the last two, where the
# first runs of the sweep's trial (Sod and Sedov at 32, 16) broke down.
SWEEP_COURANT = (0.3, 0.6, 1.2, 2.4, 3.4, 4.8)
DEFAULT_COURANT = Hydro.courant
# A KDK step has an O(dt^2) error, so L1(C) = L1_0 + k C^2 and the time error at C0 is
# (L1(2 C0) - L1(C0)) / 3 (Richardson). It may be at most a tenth of L1(C0): the L1 the
# verification reports then measures the spatial scheme, not the time step.
TIME_ERROR_TOLERANCE = 0.1
# "Converged in time": L1 within the same tenth of its value at the default C0.
PLATEAU_TOLERANCE = TIME_ERROR_TOLERANCE
COURANT_ALONE = {"courant_only": True}
STEP_CONTROL_KEYS = ("courant", "energy_factor", "acceleration_factor", "courant_only")


def sweep_cases(symmetrisations, base=None, courants=SWEEP_COURANT, prefix="sweep"):
    """{case: overrides}: every symmetrisation at every Courant factor (C alone sets the step),
    plus each symmetrisation at the largest C with the default limits ("guarded")."""
    cases = {}
    for symmetrisation in symmetrisations:
        for courant in courants:
            cases[f"{prefix} {symmetrisation} C={courant:g}"] = {
                **(base or {}), "symmetrisation": symmetrisation, "courant": courant,
                **COURANT_ALONE}
        cases[f"{prefix} {symmetrisation} C={courants[-1]:g} guarded"] = {
            **(base or {}), "symmetrisation": symmetrisation, "courant": courants[-1]}
    return cases


def is_sweep(overrides):
    """A sweep case (Courant alone) by its parameters."""
    return bool(overrides.get("courant_only", False))


def changes_step_controls(p):
    """True when a run's step controls differ from the defaults (a sweep or guarded case)."""
    return (p.courant != Hydro.courant or p.energy_factor != Hydro.energy_factor
            or p.acceleration_factor != ACCELERATION_FACTOR or getattr(p, "courant_only", False))


def breakdown_rows(error, p):
    """Rows for a run stopped by NumericalBreakdown. With the default step controls the run was
    meant to finish: a FAIL with the fraction of t_end reached. A case that changed the step
    controls (a sweep) explores where runs break: info rows, judged across cases."""
    reached = (error.time or 0.0) / p.t_end if p.t_end > 0 else float("nan")
    where = (f"{error.quantity}" + (f" of particle id {error.particle_id}"
                                    if getattr(error, "particle_id", None) is not None else ""))
    if not changes_step_controls(p):
        return [checks.lower_bound("fraction of t_end reached (stopped by NumericalBreakdown)",
                                   reached, 1.0, "fraction", str(error), expected=1.0)]
    return [checks.info("fraction of t_end reached before NumericalBreakdown", reached,
                        "fraction", f"{where}: {error}"),
            checks.info("step of the NumericalBreakdown", float(error.step or 0), "steps",
                        where)]


def _sweep_table(summaries, l1_check):
    """{symmetrisation: {courant: (L1 or NaN, broke?)}} of the sweep cases (Courant alone)."""
    table = {}
    for s in summaries:
        overrides = s.get("overrides", {})
        if "courant" not in overrides or not is_sweep(overrides):
            continue
        l1 = next((row["measured"] for row in s["checks"] if row["check"] == l1_check), None)
        table.setdefault(overrides.get("symmetrisation", Hydro.symmetrisation), {})[
            float(overrides["courant"])] = (float("nan") if l1 is None else float(l1),
                                            "breakdown" in s)
    return table


def sweep_checks(summaries, l1_check, courant_default=DEFAULT_COURANT):
    """Per symmetrisation: how far the Courant factor can go (judged against the default),
    where L1 leaves its plateau, and the time error at the default (judged)."""
    rows = []
    for symmetrisation, by_courant in _sweep_table(summaries, l1_check).items():
        courants = sorted(by_courant)
        broke = [c for c in courants if by_courant[c][1]]
        stable = 0.0
        for c in courants:
            if by_courant[c][1]:
                break
            stable = c
        tag = f"{symmetrisation}, Courant alone"
        rows.append(checks.lower_bound(
            f"largest C run to t_end with every smaller C ({tag})", stable, courant_default,
            "Courant factor", f"swept {', '.join(f'{c:g}' for c in courants)}; "
            + (f"first breakdown at C = {broke[0]:g}" if broke else "none broke down")
            + f"; must reach the default C0 = {courant_default:g}"))
        rows.append(checks.info(
            f"first C stopped by NumericalBreakdown ({tag})",
            broke[0] if broke else float("nan"), "Courant factor",
            "NaN: no breakdown in the sweep" if not broke else
            "the run was stopped with NumericalBreakdown, no NaN snapshot"))
        l1_default = by_courant.get(courant_default, (float("nan"), True))[0]
        plateau = [c for c in courants if not by_courant[c][1]
                   and abs(by_courant[c][0] / l1_default - 1.0) <= PLATEAU_TOLERANCE]
        last_plateau = 0.0
        for c in courants:
            if c not in plateau:
                break
            last_plateau = c
        rows.append(checks.info(
            f"largest C with {l1_check} within {PLATEAU_TOLERANCE:.0%} of C0's ({tag})",
            last_plateau, "Courant factor", "where the run stops converging in time"))
        doubled = by_courant.get(2.0 * courant_default, (float("nan"), True))
        time_error = (abs(doubled[0] - l1_default) / 3.0 / l1_default if not doubled[1]
                      else float("nan"))
        rows.append(checks.upper_bound(
            f"time error of {l1_check} at C0 = {courant_default:g} ({tag})", time_error,
            TIME_ERROR_TOLERANCE, "fraction of L1",
            "Richardson |L1(2 C0) - L1(C0)| / 3 for a second-order step; NaN if 2 C0 broke"))
    for s in summaries:
        overrides = s.get("overrides", {})
        if "courant" in overrides and not is_sweep(overrides):
            reached = 1.0 if "breakdown" not in s else s["breakdown"]["time"] / s["t_end"]
            rows.append(checks.info(
                f"fraction of t_end reached at C = {float(overrides['courant']):g} with the "
                f"default limits ({overrides.get('symmetrisation', Hydro.symmetrisation)})",
                reached, "fraction", s.get("breakdown", {}).get(
                    "message", "ran to t_end: the acceleration and energy limits took over")))
    return rows


def sweep_markdown(summaries, l1_check, courant_default=DEFAULT_COURANT):
    """The sweep as a table filled from the runs: L1 per symmetrisation and Courant factor, or
    where the run was stopped; empty when the tier has no sweep."""
    table = _sweep_table(summaries, l1_check)
    if not table:
        return ""
    breakdowns = {}
    for s in summaries:
        overrides = s.get("overrides", {})
        if "breakdown" in s and "courant" in overrides:
            breakdowns[(overrides.get("symmetrisation", Hydro.symmetrisation),
                        float(overrides["courant"]), is_sweep(overrides))] = s["breakdown"]
    courants = sorted({c for by_c in table.values() for c in by_c})
    lines = [f"{l1_check} against the Courant factor C, with the acceleration and energy "
             f"limits off (C alone sets the step); the default is C0 = {courant_default:g}. "
             "A stopped run shows the step, the time and the quantity NumericalBreakdown "
             "named; no snapshot or record of such a run holds a NaN.", "",
             "| symmetrisation | " + " | ".join(f"C = {c:g}" for c in courants) + " |",
             "|---|" + "---|" * len(courants)]
    for symmetrisation, by_courant in sorted(table.items()):
        cells = []
        for c in courants:
            if c not in by_courant:
                cells.append("-")
            elif by_courant[c][1]:
                b = breakdowns.get((symmetrisation, c, True), {})
                cells.append(f"stopped: step {b.get('step')}, t = {b.get('time', float('nan')):.3g},"
                             f" {b.get('quantity')}")
            else:
                cells.append(f"{by_courant[c][0]:.4g}")
        lines.append(f"| {symmetrisation} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot_sweep(ax, summaries, l1_check, title, courant_default=DEFAULT_COURANT):
    """L1 against the Courant factor per symmetrisation on ``ax``; broken runs marked x above
    the curves. Returns False when there are no sweep cases."""
    table = _sweep_table(summaries, l1_check)
    if not table:
        return False
    guarded = {}
    for s in summaries:
        overrides = s.get("overrides", {})
        if "courant" in overrides and not is_sweep(overrides) and "breakdown" not in s:
            l1 = next((row["measured"] for row in s["checks"] if row["check"] == l1_check), None)
            if l1 is not None:
                guarded[overrides.get("symmetrisation", Hydro.symmetrisation)] = (
                    float(overrides["courant"]), float(l1))
    finite = [v[0] for by_c in table.values() for v in by_c.values() if np.isfinite(v[0])]
    top = 1.15 * max(finite) if finite else 1.0
    every = sorted({c for by_c in table.values() for c in by_c})
    for k, (symmetrisation, by_courant) in enumerate(sorted(table.items())):
        courants = sorted(by_courant)
        ok = [c for c in courants if not by_courant[c][1]]
        line, = ax.plot(ok, [by_courant[c][0] for c in ok], "o-", label=symmetrisation)
        broken = [c for c in courants if by_courant[c][1]]
        if broken:
            ax.plot(broken, [top * (1.0 + 0.03 * k)] * len(broken), "x", ms=10, mew=2,
                    color=line.get_color())
        if symmetrisation in guarded:
            ax.plot(*guarded[symmetrisation], "s", mfc="none", ms=9, color=line.get_color())
    ax.axvline(courant_default, ls=":", c="k", label=f"default C0 = {courant_default:g}")
    ax.set(xscale="log", xlabel="Courant factor (acceleration and energy limits off)",
           ylabel=l1_check, title=title)
    ax.set_xticks(every, [f"{c:g}" for c in every])
    ax.minorticks_off()
    ax.text(0.02, 0.97, "x: stopped by NumericalBreakdown\nopen squares: default "
            "acceleration and energy limits on", transform=ax.transAxes, fontsize=8, va="top")
    ax.legend(fontsize=8, loc="center left")
    return True


def stress_figure(path, title, sweep=None, drift=None):
    """One tier figure: a Courant-sweep panel (sweep = (summaries, l1_check, panel title)) and/or
    the two drift panels (drift = (summaries, out_dir, bounds)); None if there is nothing."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series = _drift_series(*drift[:2]) if drift else []
    has_sweep = sweep is not None and bool(_sweep_table(sweep[0], sweep[1]))
    panels = int(has_sweep) + (2 if series else 0)
    if panels == 0:
        return None
    fig, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4.3), squeeze=False)
    axes = list(axes[0])
    if has_sweep:
        plot_sweep(axes.pop(0), *sweep)
    if series:
        for case, data in series:
            _plot_drift(axes, data, case, data.get("usual_time"))
        for name, (energy, momentum) in (drift[2] or {}).items():
            axes[0].axhline(energy, ls="--", c="tab:red", lw=0.8, label=f"bound: {name}")
            axes[0].axhline(-energy, ls="--", c="tab:red", lw=0.8)
            axes[1].axhline(momentum, ls="--", c="tab:red", lw=0.8, label=f"bound: {name}")
        for ax in axes:
            ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.text(0.01, 0.005, f"spf {git_revision()} | spf verify --tier stress", fontsize=7,
             color="0.35", ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --- drift ----------------------------------------------------------------------------------

def conservation_drift(record, particles):
    """time, (E(t) - E(0)) / E(0), max-component |P(t) - P(0)| / sqrt(2 M K_max) from a
    spf.physics.Conservation record (momentum includes nothing injected: no constraints)."""
    energy = record["kinetic"] + record["thermal"]
    momentum = record["momentum"] - record["constraint_impulse"]
    total_mass = float(np.sum(particles.mass))
    scale = math.sqrt(2.0 * total_mass * float(np.max(record["kinetic"])))
    return {"time": np.asarray(record["time"]),
            "energy": (energy - energy[0]) / energy[0],
            "momentum": np.abs(momentum - momentum[0]).max(axis=1) / max(scale, 1e-300)}


def drift_rows(drift, energy_tolerance, energy_reason, momentum_tolerance, usual_time=None):
    rows = [checks.upper_bound("max |E(t)/E(0) - 1|", float(np.max(np.abs(drift["energy"]))),
                               energy_tolerance, "fraction", energy_reason),
            checks.info("E(end)/E(0) - 1", float(drift["energy"][-1]), "fraction",
                        "signed drift at the end"),
            checks.upper_bound("max |P(t) - P(0)| / sqrt(2 M K_max)",
                               float(np.max(drift["momentum"])), momentum_tolerance, "fraction",
                               "antisymmetric pair forces: round-off only")]
    if usual_time is not None and drift["time"][-1] > usual_time:
        k = int(np.searchsorted(drift["time"], usual_time))
        rows.append(checks.info("max |E(t)/E(0) - 1| over the usual length",
                                float(np.max(np.abs(drift["energy"][:k + 1]))), "fraction",
                                "the same drift within the first usual length (is it bounded?)"))
    return rows


def write_drift(out_dir, result, usual_time=None):
    """Store a run's drift series as drift.json in its folder (the tier figure reads it); None
    for a record without the momentum series (``spf score``'s two snapshots of another code)."""
    if "momentum" not in result.records.get("conservation", {}):
        return None
    drift = conservation_drift(result.records["conservation"], result.particles)
    write_json(Path(out_dir) / "drift.json",
               {key: np.asarray(value).tolist() for key, value in drift.items()}
               | {"usual_time": usual_time})
    return drift


def drift_figure(path, result, specs, title, usual_time=None):
    """Energy and momentum drift against time for one run (and its drift.json)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import stamp_figure

    path = Path(path)
    drift = write_drift(path.parent, result, usual_time)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    _plot_drift(axes, drift, None, usual_time)
    fig.suptitle(title)
    stamp_figure(fig, result, specs)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _plot_drift(axes, drift, label, usual_time):
    axes[0].plot(drift["time"], drift["energy"], label=label)
    axes[0].set(xlabel="t", ylabel="E(t)/E(0) - 1", title="energy drift")
    axes[1].semilogy(drift["time"], np.maximum(drift["momentum"], 1e-20), label=label)
    axes[1].set(xlabel="t", ylabel="|P(t) - P(0)| / sqrt(2 M K_max)", title="momentum drift")
    if usual_time is not None:
        for ax in axes:
            ax.axvline(usual_time, ls=":", c="0.5")


def _drift_series(summaries, out_dir):
    """[(case, drift)] of the cases whose folder holds a drift.json."""
    series = []
    for s in summaries:
        path = Path(out_dir) / s.get("out_dir", "") / "drift.json"
        if path.exists():
            data = json.loads(path.read_text())
            series.append((s["case"], {k: np.asarray(v, dtype=float) if isinstance(v, list)
                                       else v for k, v in data.items()}))
    return series
