"""Rows every clump-drag run reports, whichever scene: remoras and the correlation shell, the
state of the clump, whether the run was long enough to measure what it claims, and the
alternative reading's rows.

The too-short rules (issue 10: a 20-step run must not pass): a run that claims a measurement
fails a rule when

- MIN_STEPS_AFTER_TRANSIENT: it holds fewer than 10 steps per block of stats.BLOCKS after the
  transient; fewer, and a block mean averages a handful of correlated steps;
- MIN_BLOCK_OVER_AUTOCORRELATION (drag averages only): a block is shorter than 4 integrated
  autocorrelation times of the drag series; the block estimate of the variance of a mean is
  biased low by about 2 tau_int / L for blocks of length L, so at most 50 % here;
- MIN_TRAVEL_HIJ: the clump moved less than 4 h_ij through the medium over the measured stretch:
  the interaction region is ~2 h_ij in radius (eq. 2), and a medium that has not passed across
  its whole diameter once has not yet made the flow being measured;
- MIN_WINDOW_SAMPLES (comparisons.drag.remoras): the remora window (the clump's last travel of
  one residence diameter, after the transient) does not exist or holds fewer than two samples
  per correlation block, so neither remoras nor the stacked shell are measured.
"""

import numpy as np

from ..common import checks
from . import analysis
from . import remoras
from . import setup
from . import stats

MIN_STEPS_AFTER_TRANSIENT = 10 * stats.BLOCKS
MIN_BLOCK_OVER_AUTOCORRELATION = 4.0
MIN_TRAVEL_HIJ = 4.0
SHELL_SEARCH_HIJ = (1.0, 4.0)  # the shell peak is looked for between h_ij and 4 h_ij
ALTERNATIVE = "alternative reading (a0 = 1e-10 cm): "  # the prefix of every alternative row


def alternative(row_name, measured, expected, error, units, reference):
    """An alternative-reading row: info, never a verdict; the paper's value in the expected
    column and the combined 1-sigma error in the tolerance column."""
    return checks.info(ALTERNATIVE + row_name, measured, units,
                       reference + "; not a verdict (docs/design.md, 'Drag law')", error,
                       expected)


def arithmetic_h_ij(h_clump, h_hot):
    """h_ij = (h_hot + h_clump)/2, as sec. 5.2.1 defines it for the remoras and the shell."""
    return 0.5 * (h_clump + h_hot)


def remora_measurement(result, p, h_clump, h_hot, transient_fraction):
    """Remoras, the instantaneous count and the stacked correlation shell of one run (dict;
    NaN where the run holds no remora window)."""
    record = result.records["neighbourhood"]
    h_ij = arithmetic_h_ij(h_clump, h_hot)
    residence = p.remora_radius_hij * h_ij
    window = remoras.remora_window(record, p.box_mpc, p.remora_window_diameters * 2 * residence,
                                   transient_fraction * p.t_end)
    last = len(record["time"]) - 1
    out = {"h_ij_arithmetic_mpc": h_ij,
           "instantaneous": len(remoras.captured_at_sample(
               record, last, residence, p.remora_instant_speed_fraction)),
           "window_samples": window.samples if window else 0,
           "window_travel_mpc": window.travel if window else float("nan")}
    nan = float("nan")
    out.update(remoras=nan, candidates=nan, shell_radius_kpc=nan, shell_one_plus_xi=nan,
               shell_error=nan, shell_width_kpc=nan, shell_stacked_count=nan,
               shell_expected_count=nan, snapshot_count=nan, snapshot_expected=nan,
               snapshot_probability=nan, bins_searched=0)
    if window is None or window.samples < remoras.MIN_WINDOW_SAMPLES:
        return out, None
    count = remoras.count_remoras(record, p.box_mpc, residence, window,
                                  p.remora_comoving_fraction)
    corr = remoras.stacked_correlation(record, p.box_mpc ** 3, window)
    r_kpc = corr.radius / setup.KPC
    lo, hi = (f * h_ij / setup.KPC for f in SHELL_SEARCH_HIJ)
    radius, height, width = analysis.shell_peak(r_kpc, corr.one_plus_xi - 1.0, lo, hi)
    peak = int(np.argmin(np.abs(r_kpc - radius)))
    found, expected, probability = remoras.single_sample_peak_counts(
        record, last, p.box_mpc ** 3, peak)
    out.update(remoras=len(count.ids), candidates=len(count.candidate_ids),
               shell_radius_kpc=radius, shell_one_plus_xi=height,
               shell_error=float(corr.error[peak]), shell_width_kpc=width,
               shell_stacked_count=float(corr.stacked_counts[peak]),
               shell_expected_count=float(corr.expected_counts[peak]),
               snapshot_count=found, snapshot_expected=expected,
               snapshot_probability=probability,
               bins_searched=int(np.sum((r_kpc >= lo) & (r_kpc <= hi))))
    return out, count


def remora_rows(m, p):
    """The per-run remora and shell rows (info: judged across runs in the tier checks)."""
    where = "comparisons.drag.remoras; criterion: DragParams"
    shell = "stacked over the remora window's samples"
    return [
        checks.info("remoras", m["remoras"], "particles",
                    f"within {p.remora_radius_hij:g} h_ij throughout the window, moved < "
                    f"{p.remora_comoving_fraction:g} of the clump's travel relative to it; "
                    f"{where}"),
        checks.info("remoras: window travel", m["window_travel_mpc"], "Mpc",
                    f"the clump's last {p.remora_window_diameters:g} residence diameter(s) of "
                    "travel after the transient"),
        checks.info("remoras: window samples", m["window_samples"], "samples",
                    "neighbourhood samples in the window"),
        checks.info("hot particles captured at the last sample", m["instantaneous"],
                    "particles", f"instantaneous count: inside {p.remora_radius_hij:g} h_ij, "
                    f"moving within {p.remora_instant_speed_fraction:g} of the clump's speed "
                    "relative to it, at one sample"),
        checks.info("correlation shell: 1 + xi at the peak", m["shell_one_plus_xi"], "",
                    f"hot about clump, highest bin in {SHELL_SEARCH_HIJ[0]:g}-"
                    f"{SHELL_SEARCH_HIJ[1]:g} h_ij, {shell}; error: "
                    f"{remoras.CORRELATION_BLOCKS} block means", m["shell_error"]),
        checks.info("correlation shell: radius / 2 h_ij", m["shell_radius_kpc"] * setup.KPC
                    / (2.0 * m["h_ij_arithmetic_mpc"]), "", "peak bin, arithmetic h_ij"),
        checks.info("correlation shell: radius", m["shell_radius_kpc"], "kpc", "peak bin"),
        checks.info("correlation shell: width", m["shell_width_kpc"], "kpc",
                    "full width at half maximum of the excess xi, interpolated"),
        checks.info("correlation shell: stacked pair count in the peak bin",
                    m["shell_stacked_count"], "pairs", shell),
        checks.info("correlation shell: pairs a uniform medium puts in the peak bin",
                    m["shell_expected_count"], "pairs", shell),
        checks.info("correlation shell, last sample: hot particles in the peak bin",
                    m["snapshot_count"], "particles", "about the clump centre, one snapshot"),
        checks.info("correlation shell, last sample: hot particles a uniform medium puts there",
                    m["snapshot_expected"], "particles", "Poisson mean of that count"),
        checks.info("correlation shell, last sample: Poisson probability of that many",
                    m["snapshot_probability"], "",
                    f"P(N >= found) per bin; {m['bins_searched']} bins searched"),
    ]


def clump_state_rows(result, p):
    """How compact the clump was at the start and the end of the run (the clump preparation's
    effect): half-mass radius and the mean density within it over rho_hot."""
    motion = result.records["clump"]
    half_mass = motion["half_mass_radius"]
    clump_mass = p.clump_mass_msun * setup.SOLAR_MASS_G / setup.UNITS.mass_g
    rho_hot = p.hot_density_gcc / setup.UNITS.density_g_cm3

    def contrast(radius):
        return 0.5 * clump_mass / (4.0 / 3.0 * np.pi * radius ** 3) / rho_hot

    clump = result.particles.group == setup.CLUMP
    return [
        checks.info("clump: half-mass radius at the start", half_mass[0] / setup.KPC, "kpc",
                    f"clump_preparation = {p.clump_preparation}"),
        checks.info("clump: half-mass radius at the end", half_mass[-1] / setup.KPC, "kpc",
                    "measured"),
        checks.info("clump: mean density within the half-mass radius / rho_hot, start",
                    contrast(half_mass[0]), "", "paper: contrast 100 (sec. 4, set 1)"),
        checks.info("clump: mean density within the half-mass radius / rho_hot, end",
                    contrast(half_mass[-1]), "", "measured"),
        checks.info("clump: SPH density / rho_hot at the end (median)",
                    float(np.median(result.particles.density[clump])) / rho_hot, "",
                    "the density the viscosity's rho_ij sees"),
    ]


def run_length_rows(claims, steps, travel_mpc, h_ij_mpc, window_samples, tau_int=None,
                    remoras_claimed=True):
    """The too-short rules of the module docstring as checks (info when the run claims no
    paper measurement, e.g. the quick tier's smoke run; the remora window's rule info when the
    run's remoras are not judged, e.g. the x2 and x5 models)."""
    rows = [checks.lower_bound("run length: steps after the transient", steps,
                               MIN_STEPS_AFTER_TRANSIENT, "steps",
                               f"{MIN_STEPS_AFTER_TRANSIENT // stats.BLOCKS} per block of "
                               f"{stats.BLOCKS}: comparisons.drag.run_checks"),
            checks.lower_bound("run length: clump travel after the transient / h_ij",
                               travel_mpc / h_ij_mpc, MIN_TRAVEL_HIJ, "",
                               "the medium crosses the 2 x 2 h_ij interaction region once: "
                               "comparisons.drag.run_checks"),
            checks.lower_bound("run length: samples in the remora window", window_samples,
                               remoras.MIN_WINDOW_SAMPLES, "samples",
                               "two per correlation block: comparisons.drag.run_checks")]
    if tau_int is not None:
        block = steps / stats.BLOCKS
        rows.append(checks.lower_bound(
            "run length: block length / integrated autocorrelation time of the drag",
            block / tau_int if np.isfinite(tau_int) else float("nan"),
            MIN_BLOCK_OVER_AUTOCORRELATION, "",
            "block error biased low by <= 50 %; "
            + (f"tau_int = {tau_int:.3g} steps" if np.isfinite(tau_int)
               else "tau_int not estimable: the series is too short")
            + ": comparisons.drag.run_checks"))
    if not claims:
        return [checks.unjudged(row, "this run claims no paper measurement") for row in rows]
    if not remoras_claimed:
        rows[2] = checks.unjudged(rows[2], "this run's remoras are not judged")
    return rows
