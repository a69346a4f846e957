"""Set 6 under each reading the paper allows (issue 24 item 5).

Sec. 5.2.2 gives the compact clump's drag (6.0e35 dyne, "found earlier") and the extended one's
(4.2e35), but neither the Mach number, the medium nor the symmetrisation. spf's judged set-6 rows
(fixed_rows.set6_rows) take one reading, Mach 1/3 in the 1e8 K medium with arithmetic h_ij
(docs/design.md). Here every reading of Mach {1/3, 1} x T {1e8, 1e7} K x {arithmetic, harmonic}
is run (compact and extended, three realisations: comparisons.drag.cases.SET6_READINGS) and
shown beside the paper's numbers, as info rows: which reading the paper used is the question, so
no reading can fail the engine.

Which reading the paper's other numbers support: "found earlier" names a drag the paper measured
before, so for each reading with a paper number at that configuration -- set 5's drags at
Mach 1 in the 1e8 K medium (sec. 5.1.4), and eq. 1 at Table 1's printed R_eff for its Mach-1/3
(1e8 K) and Mach-1 (1e7 K) models -- the row compares that number with 6.0e35 within
fixed_rows.SET5_DRAG_RELATIVE_TOLERANCE. A reading is consistent when it is within.
"""

import numpy as np

from reference import drag as drag_law
from reference import tittley2001 as paper

from ..common import checks
from . import cases
from . import fixed_rows
from . import runs

PREFIX = "set 6 reading"
OWN = "the paper's own drag here / its set-6 compact 6.0e35"  # a reading's paper-number row
RATIO = "drag ratio compact / extended"  # a reading's set-6 ratio row
TOLERANCE = fixed_rows.SET5_DRAG_RELATIVE_TOLERANCE  # the paper's drags carry no error: 30 %,
# the allowance every set-5/6 drag row uses
TABLE1_MODELS = {("1/3", 1e8): 500.0, ("1", 1e7): 500.0}  # Table 1's x1 models: the Mach label
# and medium of sec. 4's set 2, with their velocities (km/s), as cases.SET2_MODELS


def label(mach, temperature, symmetrisation):
    return f"Mach {'1/3' if mach < 0.5 else '1'}, {temperature:.0e} K, {symmetrisation}"


def row_name(reading, what):
    """The name of a reading's tier row (``reading`` a label(), ``what`` e.g. RATIO, OWN)."""
    return f"{PREFIX} [{reading}]: {what}"


def reading_of(name):
    """The reading label of a tier row name, or None for another row."""
    return name[len(PREFIX) + 2:name.index("]")] if name.startswith(PREFIX + " [") else None


def paper_drag(mach, temperature, symmetrisation, params_class):
    """(drag in dyne, where) of the paper's own numbers at this configuration, or None."""
    if mach == 1.0 and temperature == 1e8:
        value = fixed_rows.SET5_PAPER.get(symmetrisation)
        return (value.value, f"set 5, {value.citation}") if value else None
    if symmetrisation != "arithmetic":
        return None
    mach_label = "1/3" if mach < 0.5 else "1"
    velocity = TABLE1_MODELS.get((mach_label, temperature))
    if velocity is None:
        return None
    row = paper.table_row(1, mach_label, 1)
    density = params_class().hot_density_gcc
    force = drag_law.drag_force(row.r_eff_mpc[0] * drag_law.MEGAPARSEC,
                                velocity * drag_law.KILOMETRE_PER_SECOND, density, temperature,
                                particle_diameter=drag_law.A0_PRINTED)
    return float(force), (f"eq. 1 (printed a0) at Table 1's R_eff {row.r_eff_mpc[0]:g} Mpc, "
                          f"Mach {mach_label} x1, {velocity:g} km/s")


def pairs(models, params_class, axes):
    """{(mach, T, symmetrisation): {"compact": model, "extended": model}} of the readings."""
    out = {}
    for mach, temperature, symmetrisation in cases.SET6_READINGS:
        for m in models:
            if (not runs.at_mach(m.params, mach) or m["temperature_k"] != temperature
                    or m["symmetrisation"] != symmetrisation):
                continue
            key = (mach, temperature, symmetrisation)
            free = ("velocity_kms", "temperature_k", "symmetrisation")
            if runs.defaults_except(m.params, params_class, free, axes):
                out.setdefault(key, {})["compact"] = m
            elif (m["clump_repulsion_kpc"] == cases.SET6_REPULSION_KPC and runs.defaults_except(
                    m.params, params_class, (*free, "clump_repulsion_kpc"), axes)):
                out.setdefault(key, {})["extended"] = m
    return {k: v for k, v in out.items() if {"compact", "extended"} <= set(v)}


def rows(models, params_class):
    """Per reading, at the ablation's default setting: spf's compact and extended drags and
    their ratio beside the paper's (info, with the paper's value), and whether the paper's own
    number at that configuration is the 6.0e35 "found earlier"; nothing when no reading ran."""
    axes = tuple(cases.ABLATION_AXES)
    default = runs.default_setting(params_class, axes)
    found = pairs([m for m in models if runs.setting(m.params, axes) == default], params_class,
                  axes)
    out = []
    compact_paper = paper.SET6_DRAG_COMPACT.value
    for key in cases.SET6_READINGS:
        if key not in found:
            continue
        compact, extended = found[key]["compact"], found[key]["extended"]
        reading = label(*key)
        where = f"{paper.SET6_DRAG_COMPACT.citation}; mean of {compact.n} and {extended.n}"
        for kind, model, value in (("compact", compact, compact_paper),
                                   ("extended", extended, paper.SET6_DRAG_EXTENDED.value)):
            drags = model.values("drag")
            out.append(checks.info(row_name(reading, f"drag, {kind}"), float(drags.mean()),
                                   "dyne", where,
                                   float(drags.std(ddof=1) / np.sqrt(len(drags)))
                                   if len(drags) > 1 else None, expected=value))
        out.append(checks.info(row_name(reading, RATIO),
                               compact.mean("drag") / extended.mean("drag"), "", where,
                               expected=compact_paper / paper.SET6_DRAG_EXTENDED.value))
        own = paper_drag(*key, params_class)
        if own is not None:
            value, source = own
            within = abs(value / compact_paper - 1.0) <= TOLERANCE  # as consistent_readings
            out.append(checks.info(
                row_name(reading, OWN), value
                / compact_paper, "", f"{source}: {value:.3g} dyne; "
                + ("consistent" if within else "not consistent")
                + f" with 'found earlier' (within {TOLERANCE:.0%})", expected=1.0))
    return out


def consistent_readings(measured):
    """The reading labels whose paper-number row is within TOLERANCE of 1 (the test the row's
    reference states), from {row name: its measured value} of the tier rows."""
    return [reading_of(name) for name, value in measured.items()
            if reading_of(name) is not None and name.endswith(OWN)
            and abs(value - 1.0) <= TOLERANCE]
