"""The drag suite's cases: the paper's sets (full tier), the open questions, and the ablation
tier generated from a table of option axes x the claims' models x the realisations.

Case names are for folders and the report only; every row is keyed on the parameters
(comparisons.drag.runs), so renaming a case changes no row. Cases that would run the same model
twice (the same physics and seed; see runs.physics_key) are merged, keeping the longest run.

Adding an engine option to the ablation is one line in ABLATION_AXES (its DragParams field and
setup.ENGINE_OPTIONS entry being the others). Only the axes in setup.ABLATION_OPTIONS (run code)
keep a run among the paper's models for drag_decelerating's per-run Table info rows; the tier
rows, which judge, take every axis here.

This module is not run code: the scenes read it only in their ``tiers()`` hook, which the code
hash (comparisons.harness.provenance) leaves out, because a case only chooses parameters and
every run records its parameters. So adding a case, a value of an axis or a combination here
re-runs nothing that is stored; the run code must never import this module (a test says so).
"""

import numpy as np

from spf.gravity.softening import SPLINE_CONVENTIONS
from spf.physics import Hydro
from spf.symmetrisation import SYMMETRISATIONS

from . import runs
from . import setup

SOFTENING_AS_EXTENT_KPC = round(72.0 / SPLINE_CONVENTIONS["gadget"], 1)  # a spline's extent
# is 2.8 Plummer-equivalent lengths (spf.gravity.softening, GADGET's convention)

# Issue 24 item 3's further axes, one value each (axes the run code need not know: a run off
# their defaults is not one of the paper's models for drag_decelerating's per-run Table info
# rows, and the tier rows judge it): Monaghan's viscosity halved one parameter at a
# time (hydra's form at v4.0 is uncertain), eta^2 a decade either side of Monaghan's 0.01 (it
# softens mu_ij where r_ij << h_ij, as at the clump's surface), the Balsara switch on (it damps
# the viscosity in shear), and the paper's 72 kpc read as the spline's extent
# (Plummer-equivalent 72 / 2.8 kpc) rather than as the Plummer-equivalent length; and the
# time step doubled (courant x2: set 5's h-response experiment ran it on set 5 alone; halving it
# would cost twice the runs' time, doubling it half). The viscosity's c_bar is not an option
# ((c_i + c_j)/2, docs/design.md), nor is its per-particle form or the energy equation.
FURTHER_AXES = {"alpha": (1.0, 0.5), "beta": (2.0, 1.0), "eta2": (Hydro.eta2, 0.001, 0.1),
                "balsara": (False, True),
                "softening_kpc": (72.0, SOFTENING_AS_EXTENT_KPC),
                "courant": (Hydro.courant, 2.0 * Hydro.courant),
                # hydra's h update held to 0.1 % per step: added 2026-12-25 after set 5's probes
                # (docs/mechanism_plan.md, "The h-change limit at 0.1 %") restored its spread, so
                # that every other claim the ablation judges is measured under it too
                "h_change_limit": (setup.DragParams.h_change_limit, 0.001)}

# The options the ablation varies, each with its values, the default first (issue 12 item 3:
# the engine's unstated choices, and the clump's preparation).
# Its keys are setup.ABLATION_OPTIONS (run code: which parameters may differ from the defaults
# in a run that is still one of the paper's models).
ABLATION_AXES = {
    "clump_preparation": setup.CLUMP_PREPARATIONS,
    "neighbour_count": ("support", "interacting"),
    "density_estimate": ("symmetrised", "gather"),
    "viscosity_density": ("arithmetic", "geometric", "harmonic"),
    "tc92_pairs": setup.TC92_PAIRS,
    **FURTHER_AXES,
}
# The tier's axes the run code names (setup.ABLATION_OPTIONS: a run off their defaults is still
# one of the paper's models for its own Table rows); the rest are tier definitions only.
RUN_CODE_AXES = setup.ABLATION_OPTIONS
# Settings that change several axes at once, tried beside the one-at-a-time settings (e.g. the
# combination the one-at-a-time matrix points to): ({key: value, ...}, ...).
ABLATION_COMBINATIONS = ()

PRIMARY_T, ALTERNATIVE_T = setup.PRIMARY_T, setup.ALTERNATIVE_T
SET2_MODELS = (("1/3", 1e8, 500.0), ("1", 1e7, 500.0), ("2", 1e7, 1000.0))  # sec. 4, set 2
# The set-2 x1 models again in the other medium at the same Mach (issue 25: SWIFT and spf in both
# media): the velocity scaled by the sound-speed ratio, so the Mach number is the paper's model's
# exactly and only the medium differs (eq. 4 says R_eff/h_ij depends on Mach alone). Mach 2 in
# 1e8 K (3162 km/s) lies above set 1's 1e8 K range (Mach 1.5): kept for the exact counterpart.
OTHER_MEDIUM_MODELS = tuple(
    (label, other, round(float(v * setup.sound_speed_kms(other) / setup.sound_speed_kms(t)), 1))
    for label, t, v in SET2_MODELS for other in (1e7, 1e8) if other != t)
SET1_MACHS = {1e7: (2.0, 1.5, 1.0, 0.5, 1 / 3, 0.2, 0.15, 0.1),
              1e8: (1.5, 1.0, 0.5, 1 / 3, 0.2, 0.15, 0.1)}
# Set 1 spans 100-1000 km/s (Mach 0.2-2) in 1e7 K gas and 150-2250 km/s (Mach 0.1-1.5) in 1e8 K
# gas (sec. 4); Mach 0.1 and 0.15 in both media answer the paper's open question of a plateau
# below Mach 0.2 (sec. 6).
SET6_REPULSION_KPC = 36.0  # the extended clump: repulsion over h_min (clump_relax.repulsion)
SLOW_TRAVEL_MPC = 0.6  # set 1 below Mach 0.5: keep the run within ~2500 steps


def velocity(mach, temperature_k):
    """V = M V_s (eq. 3), rounded to 0.1 km/s."""
    return round(float(mach * setup.sound_speed_kms(temperature_k)), 1)


def realised(name, overrides, seeds=setup.REALISATION_SEEDS):
    """The case and its extra realisations (glass and clump seed k)."""
    out = {}
    for seed in seeds:
        extra = {"glass_seed": seed, "clump_seed": seed} if seed else {}
        out[name + (f" seed={seed}" if seed else "")] = {**overrides, **extra}
    return out


def merged(cases, params_class):
    """``cases`` without those that repeat a model and seed already listed (the longer travel
    kept, under the first name)."""
    kept = {}
    for name, overrides in cases.items():
        params = runs.resolved_parameters({"overrides": overrides}, params_class)
        key = (runs.physics_key(params), tuple(params[k] for k in runs.REALISATION_KEYS))
        if key not in kept or params["travel_mpc"] > kept[key][2]:
            kept[key] = (kept.get(key, (name,))[0], overrides, params["travel_mpc"])
    return {name: overrides for name, overrides, _ in kept.values()}


# Set 6 under each reading the paper allows (comparisons.drag.set6_readings): (Mach, T, mean)
SET6_READINGS = tuple((mach, temperature, symmetrisation) for mach in (1.0 / 3.0, 1.0)
                      for temperature in (PRIMARY_T, ALTERNATIVE_T)
                      for symmetrisation in ("arithmetic", "harmonic"))


def set6_reading_cases():
    """The compact and extended clump at every reading, three realisations each (the Mach-1
    compact ones merge with set 5's runs). The judged reading (Mach 1/3, PRIMARY_T,
    arithmetic) is left out: set 6's own full-tier runs and the ablation's default-setting
    realisations are those models already, under the names the combined tiers keep."""
    out = {}
    for mach, temperature, symmetrisation in SET6_READINGS:
        if (mach, temperature, symmetrisation) == (1.0 / 3.0, PRIMARY_T, "arithmetic"):
            continue
        base = {"temperature_k": temperature, "velocity_kms": velocity(mach, temperature),
                "symmetrisation": symmetrisation}
        name = f"set6 reading M={mach:.2g} T={temperature:.0e} {symmetrisation}"
        out.update(realised(name + " compact", base))
        out.update(realised(name + " extended",
                            {**base, "clump_repulsion_kpc": SET6_REPULSION_KPC}))
    return out


def fixed_full_cases(params_class):
    """Sets 5, 6 and 1 (sec. 4), cheapest first so an interrupted tier (--resume) has most."""
    cases = {}
    for temperature in (PRIMARY_T, ALTERNATIVE_T):
        for name in SYMMETRISATIONS:
            cases.update(realised(f"set5 T={temperature:.0e} {name}", {
                "symmetrisation": name, "temperature_k": temperature,
                "velocity_kms": velocity(1.0, temperature)}))
    for temperature in (PRIMARY_T, ALTERNATIVE_T):
        third = {"temperature_k": temperature, "velocity_kms": velocity(1 / 3, temperature)}
        # the compact clump also tracks hot particles near its path (figs 7-9)
        cases[f"set6 T={temperature:.0e} compact"] = {**third, "track_grazers": 12}
        cases[f"set6 T={temperature:.0e} extended"] = {**third,
                                                       "clump_repulsion_kpc": SET6_REPULSION_KPC}
    for temperature, machs in SET1_MACHS.items():
        for mach in machs:
            cases[f"set1 T={temperature:.0e} M={mach:.3g}"] = {
                "temperature_k": temperature, "velocity_kms": velocity(mach, temperature),
                "travel_mpc": 1.2 if mach >= 0.5 else SLOW_TRAVEL_MPC}
    # the experiments last: cases that repeat a model above merge into its run
    return merged({**cases, **experiment_cases()}, params_class)


def experiment_cases():
    """Issue 24's experiments on the paper's mechanism, run in the full tier: the h-response
    (24 runs), the medium's floor, the lag and the clump's floor (36) and set 6 under each
    reading (28)."""
    return {**h_response_cases(), **mechanism_cases(), **set6_reading_cases()}


def decelerating_full_cases(params_class):
    """Sets 2 and 3 (x1 models in three realisations), and set 3 with geometric symmetrisation
    (the paper's untested prediction F ~ rho_hot^(2/3), sec. 5.1.3)."""
    cases = {}
    for label, temperature, v in SET2_MODELS:
        cases.update(realised(f"M={label} x1", {"temperature_k": temperature,
                                                 "velocity_kms": v}))
    for factor in (2, 5):
        for label, temperature, v in SET2_MODELS:
            base = {"temperature_k": temperature, "velocity_kms": v}
            cases[f"set2 M={label} n x{factor}"] = {**base, "number_density_factor": factor}
            cases[f"set3 M={label} rho x{factor}"] = {**base, "mass_density_factor": factor}
    for label, temperature, v in OTHER_MEDIUM_MODELS:
        cases.update(realised(f"M={label} x1 T={temperature:.0e}",
                              {"temperature_k": temperature, "velocity_kms": v}))
    # The open question whether the remoras follow the density estimate (gather vs symmetrised)
    # (issue 12 item 6): the x1 Mach 1/3 model again with the gather density, three realisations
    label, temperature, v = SET2_MODELS[0]
    cases.update(realised(f"M={label} x1 gather density",
                          {"temperature_k": temperature, "velocity_kms": v,
                           "density_estimate": "gather"}))
    for factor in (1, 2, 5):
        for label, temperature, v in SET2_MODELS:
            cases[f"set3 geometric M={label} rho x{factor}"] = {
                "temperature_k": temperature, "velocity_kms": v, "mass_density_factor": factor,
                "symmetrisation": "geometric"}
    return merged(cases, params_class)


# The models behind the claims the ablation follows (issue 12 item 5), per scene.
FIXED_CLAIM_MODELS = {
    **{f"set5 {name}": {"symmetrisation": name, "temperature_k": PRIMARY_T,
                        "velocity_kms": velocity(1.0, PRIMARY_T)}
       for name in ("kernel", "arithmetic", "harmonic")},
    "set6 compact": {"temperature_k": PRIMARY_T, "velocity_kms": velocity(1 / 3, PRIMARY_T)},
    "set6 extended": {"temperature_k": PRIMARY_T, "velocity_kms": velocity(1 / 3, PRIMARY_T),
                      "clump_repulsion_kpc": SET6_REPULSION_KPC},
}


def in_paper_medium(params):
    """False for a decelerating x1-family model at a paper Mach number in the medium the paper
    did not use for it (OTHER_MEDIUM_MODELS): the cross-code section's, not Tables 1-2's."""
    label = runs.mach_label(params)
    return label is None or any(label == m and np.isclose(params["temperature_k"], t)
                                for m, t, _ in SET2_MODELS)


DECELERATING_CLAIM_MODELS = {"M=1/3 x1": {"temperature_k": 1e8, "velocity_kms": 500.0}}


def settings(axes=None, combinations=None):
    """The ablation's settings: the defaults, each other value of one axis at a time, then the
    combinations."""
    axes = ABLATION_AXES if axes is None else axes
    out = [{}]
    for key, values in axes.items():
        out += [{key: value} for value in values[1:]]
    return out + [dict(c) for c in (ABLATION_COMBINATIONS if combinations is None
                                    else combinations)]


def setting_label(setting, default=None):
    """'key=value, ...' of a setting; with ``default`` only the keys that differ from it."""
    base = dict(default or {})
    return ", ".join(f"{k}={v}" for k, v in dict(setting).items()
                     if k not in base or base[k] != v) or "defaults"


def ablation_cases(claim_models, params_class, axes=None):
    """Every setting x claim model x realisation."""
    cases = {}
    for setting in settings(axes):
        for name, overrides in claim_models.items():
            cases.update(realised(f"{setting_label(setting)} | {name}",
                                  {**overrides, **setting}))
    return merged(cases, params_class)


def fixed_tiers(params_class):
    """drag_fixed's cases per tier."""
    return {
        # Quick: set 5's arithmetic model for 0.3 Mpc of travel (~0.6 Gyr): the drag must
        # oppose the motion; the paper comparison rows are computed but this run claims none.
        "quick": {"quick: Mach 1 arithmetic, 0.3 Mpc": {"travel_mpc": 0.3,
                                                         "compare_with_paper": False}},
        "full": fixed_full_cases(params_class),
        "ablation": ablation_cases(FIXED_CLAIM_MODELS, params_class),
    }


# The h-response experiment (comparisons.drag.h_response): set 5 in all four means at twice the
# step (the clump approaches twice as far per hydra h update, so h lags) and with h solved every
# step (no lag). An experiment of the full tier, not ablation axes: only set 5 enters it.
H_RESPONSE_SETTINGS = ({"courant": 2.0 * Hydro.courant}, {"smoothing": "exact"})


def set5_setting_cases(prefix, settings):
    """Set 5 (Mach 1, PRIMARY_T) in every mean at each of ``settings``, three realisations,
    named "PREFIX SETTING | set5 MEAN"; its defaults are the full tier's set 5."""
    out = {}
    for setting in settings:
        for name in SYMMETRISATIONS:
            out.update(realised(f"{prefix} {setting_label(setting)} | set5 {name}", {
                "symmetrisation": name, "temperature_k": PRIMARY_T,
                "velocity_kms": velocity(1.0, PRIMARY_T), **setting}))
    return out


def h_response_cases():
    """Set 5 in every mean at each H_RESPONSE_SETTINGS (set5_setting_cases)."""
    return set5_setting_cases("h-response", H_RESPONSE_SETTINGS)


def decelerating_tiers(params_class):
    """drag_decelerating's cases per tier (no quick case: a decelerating run is hours long)."""
    return {"quick": {}, "full": decelerating_full_cases(params_class),
            "ablation": ablation_cases(DECELERATING_CLAIM_MODELS, params_class)}


# The tests of the pinning lead fixed in docs/mechanism_plan.md, beside the h-response
# settings: the medium's h floor halved (the clump keeps h_min), and hydra's h update held to a
# 1 % change per step (a lag: the clump approaches ~2.5 kpc per step at Mach 1, so a hot particle
# holding the clump at its kernel's rim, 2h = r, must shrink h by ~1.25 kpc per step, 2.5 % of
# an h of 50 kpc; hydra's own relaxation allows ~7 % at twice N_SPH).
MECHANISM_FLOOR, MECHANISM_H_CHANGE_LIMIT = 0.5, 0.01
# and at a tenth of it (docs/mechanism_plan.md, "The h-change limit at 0.1 %": the frozen hot h
# bracket restored the spread that the 1 % limit did not; the rule is the lag rule's)
MECHANISM_H_CHANGE_LIMITS = (MECHANISM_H_CHANGE_LIMIT, 0.001)
# The third test (docs/mechanism_plan.md, "The clump's floor"): the clump's floor halved while the
# medium keeps its own (h_min halved, the medium's floor twice the new h_min: 36 kpc as before).
CLUMP_FLOOR = 0.5
CLUMP_FLOOR_SETTING = {"h_min_kpc": CLUMP_FLOOR * setup.DragParams.h_min_kpc,
                       "medium_h_floor": 1.0 / CLUMP_FLOOR}
MECHANISM_SETTINGS = ({"medium_h_floor": MECHANISM_FLOOR},
                      *({"h_change_limit": limit} for limit in MECHANISM_H_CHANGE_LIMITS),
                      CLUMP_FLOOR_SETTING)


def mechanism_cases():
    """Set 5 in every mean at each MECHANISM_SETTINGS (set5_setting_cases)."""
    return set5_setting_cases("mechanism", MECHANISM_SETTINGS)
