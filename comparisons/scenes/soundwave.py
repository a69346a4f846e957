"""Scene ``soundwave``: a linear travelling sound wave in a periodic box, for one period.

Box 1 x (n_t/n) x (n_t/n) (one wavelength along x, n_t particles across y and z), gamma = 5/3,
rho0 = 1, c_s = 1 (u0 = c_s^2/(gamma (gamma-1)) = 0.9), amplitude A = delta rho/rho = 1e-4,
t_end = 1 = one period. Particles start on a cubic lattice or on a tiled glass and are displaced
so that the mass coordinate gives rho = rho0 (1 + A sin kx) exactly:
x + (A/k)(1 - cos kx) = x0; then v_x = c_s A sin kx and u = u0 (rho/rho0)^(gamma-1), the
right-going wave of the linearised Euler equations (reference.soundwave) at uniform entropy.

Metrics at t = 1: L1 per particle of v_x and of rho relative to the amplitude (c_s A, rho0 A),
and the amplitude and phase of a sine fitted to v_x. The density is compared about its mean:
the SPH density of uniform particles carries a uniform normalisation bias (a few 0.1 % for
the M4 kernel, tens of A) that is no part of the wave. Issue 3 expects close to second order
without viscosity on a lattice and about first order with alpha = 1, whose Monaghan viscosity
damps the wave at a rate ~ alpha c_s h k^2. Measured (lattice, 16-64): the damping follows
0.075 alpha c_s h k^2 at first order, but the phase converges at second order to a floor of
0.107 rad (sound 1.7 % slow at fixed N_SPH), so the L1 norms stall near 0.07.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reference.soundwave import soundwave
from spf.particles import Box, Particles
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.cost import Cost, courant_steps, periodic_fit_problem, smoothing_length
from ..common.engine_options import HydroOptions, hydro_spec
from ..common.parameters import parameter
from .glass import cached_glass, glass_problems, tile
from ..common.profiles import convergence_order, l1_per_particle, measured_value, profile_figure

NAME = "soundwave"
DESCRIPTION = ("linear sound wave (A = 1e-4, gamma 5/3, c_s = 1) for one period in a periodic "
               "box one wavelength long, lattice or glass")

GAMMA = 5.0 / 3.0
DENSITY = 1.0
SOUND_SPEED = 1.0
WAVELENGTH = 1.0
INITIALS = ("lattice", "glass")
NEWTON_TOLERANCE = 1e-15  # of the displacement solve, far below A^2 = 1e-8
BALSARA_EPSILON = 1e-4  # as spf.hydro (Balsara 1995), for the predicted damping only

# The predicted damping rests on continuum coefficients (nu = alpha c h/10, zeta = 5 nu/3) and
# on "half the pairs approach"; 30 % covers those kernel-averaged estimates.
DAMPING_RELATIVE_TOLERANCE = 0.3
# Amplitude floor: inviscid SPH has no damping; KDK at Courant 0.3 changes the amplitude by
# O((omega dt)^2) ~ 1e-3 per period and nonlinear terms by O(A) = 1e-4; 1 % flags a leak.
AMPLITUDE_FLOOR = 0.01
# Phase: calibrated on the lattice (issue 3: "assert what you measure, with margins"). At fixed
# N_SPH = 57 the phase error is 0.107 rad (sound 1.7 % slow, a zeroth-order error of the
# h/dx = 1.17 kernel sums) + O(h^2): 0.19-0.20 rad at 16, 0.13 at 32; 0.25 is 1.25x the worst.
PHASE_TOLERANCE = 0.25
# Convergence orders: issue 3's expectations with a 25 % margin (2 inviscid, 1 viscous).
INVISCID_L1_ORDER = 1.5
VISCOUS_L1_ORDER = 0.75
DAMPING_ORDER = 0.75  # the damping rate is first order in h; 25 % margin
PHASE_EXPECTED_ORDER = 2.0  # dispersion error of a symmetric kernel: (kh)^2
PHASE_ORDER = 1.5  # 25 % margin on it


@dataclass(frozen=True)
class Params(HydroOptions):
    resolution: int = parameter(32, "particles per wavelength along x",
                                units="1/wavelength", minimum=1,
                                constraint="with initial=glass, a multiple of "
                                "transverse_particles")
    initial: str = parameter("lattice", "unperturbed particles: a cubic lattice or a tiled glass",
                             choices=INITIALS)
    # issue 3; below 1 so that the density rho0 (1 + A sin kx) stays positive
    amplitude: float = parameter(1e-4, "density amplitude delta rho / rho", above=0.0, below=1.0)
    transverse_particles: int = parameter(8, "particles across y and z (for a glass: the tile's "
                                          "n_per_side)", units="particles", minimum=1)
    # 57, not the paper's 52: on a cubic lattice 52 falls inside the sqrt(5) dx shell (33 < 52
    # < 57), so a 1e-4 compression moves whole shells across 2h and the counted N_neigh (and h)
    # jumps by 24; 57 closes the shell (2h = 2.34 dx, between the sqrt(5) and sqrt(6) shells).
    n_sph: int = parameter(57, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    glass_seed: int = parameter(0, "random seed of the glass tile", minimum=0)
    t_end: float = parameter(1.0, "end time (1 = one period)", units="periods", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="periods", minimum=0.0)


def parameter_problems(p):
    lines = []
    if p.initial == "glass":
        if p.resolution % p.transverse_particles:
            lines.append(f"resolution ({p.resolution}) must be a multiple of "
                         f"transverse_particles ({p.transverse_particles}) to tile the glass "
                         "along x")
        lines += glass_problems(p.transverse_particles ** 3, p.n_sph)
    width = p.transverse_particles / p.resolution
    fit = periodic_fit_problem((WAVELENGTH, width, width), DENSITY * p.resolution ** 3, p.n_sph)
    if fit:
        lines.append(f"transverse_particles = {p.transverse_particles}: {fit}")
    return lines


def cost(p):
    """Particles: resolution x transverse_particles^2. Steps: Courant at v_sig = 2 c_s (measured
    183 at the default, estimated 179)."""
    h = smoothing_length(DENSITY * p.resolution ** 3, p.n_sph)
    return Cost(p.resolution * p.transverse_particles ** 2,
                courant_steps(p.t_end * WAVELENGTH / SOUND_SPEED, h, 2.0 * SOUND_SPEED))


def box(p):
    width = p.transverse_particles / p.resolution
    return Box((WAVELENGTH, width, width))


def _unperturbed(p):
    nt = p.transverse_particles
    width = nt / p.resolution
    if p.initial == "lattice":
        gx = (np.arange(p.resolution) + 0.5) / p.resolution
        gt = (np.arange(nt) + 0.5) / p.resolution
        return np.array(np.meshgrid(gx, gt, gt, indexing="ij")).reshape(3, -1).T.copy(), width
    if p.initial == "glass":
        if p.resolution % nt:
            raise ValueError(f"resolution ({p.resolution}) must be a multiple of "
                             f"transverse_particles ({nt}) to tile the glass along x")
        glass, _ = cached_glass(n_per_side=nt, seed=p.glass_seed, n_sph=p.n_sph, kernel=p.kernel)
        return tile(glass, (p.resolution // nt, 1, 1), (width, width, width)), width
    raise ValueError(f"unknown initial {p.initial!r}; valid: {', '.join(INITIALS)}")


def displace(x0, amplitude, wavenumber):
    """Solve x + (A/k)(1 - cos kx) = x0 (Newton), the Lagrangian map of rho0 (1 + A sin kx)."""
    x = np.array(x0, dtype=float)
    for _ in range(50):
        f = x + amplitude / wavenumber * (1.0 - np.cos(wavenumber * x)) - x0
        x -= f / (1.0 + amplitude * np.sin(wavenumber * x))
        if np.max(np.abs(f)) < NEWTON_TOLERANCE:
            break
    return x


def initial_conditions(p):
    position, width = _unperturbed(p)
    k = 2.0 * math.pi / WAVELENGTH
    position[:, 0] = displace(position[:, 0], p.amplitude, k) % WAVELENGTH
    n = len(position)
    wave = p.amplitude * np.sin(k * position[:, 0])
    velocity = np.zeros((n, 3))
    velocity[:, 0] = SOUND_SPEED * wave
    u0 = SOUND_SPEED ** 2 / (GAMMA * (GAMMA - 1.0))
    u = u0 * (1.0 + wave) ** (GAMMA - 1.0)
    mass = DENSITY * WAVELENGTH * width * width / n
    particles = Particles(position, velocity, np.full(n, mass), u)
    return particles, box(p), DIMENSIONLESS


def physics(p):
    return [hydro_spec(p, gamma=GAMMA)]


def reference(p, t):
    x = np.linspace(0.0, WAVELENGTH, 1001)
    rho, v, pressure = soundwave(x, t, DENSITY, SOUND_SPEED, p.amplitude, WAVELENGTH, GAMMA)
    return {"x": x, "density": rho, "velocity": v, "pressure": pressure}


def fit_sine(x, values, wavenumber):
    """Least squares values ~ c0 + a sin kx + b cos kx; returns (amplitude, phase, c0) with
    values ~ c0 + amplitude sin(kx + phase)."""
    design = np.column_stack([np.ones_like(x), np.sin(wavenumber * x), np.cos(wavenumber * x)])
    (c0, a, b), *_ = np.linalg.lstsq(design, values, rcond=None)
    return float(np.hypot(a, b)), float(math.atan2(b, a)), float(c0)


def wave_errors(particles, p, t):
    """L1 of v_x and rho (about its mean) over the amplitude, and the fitted v_x sine."""
    x = particles.position[:, 0]
    k = 2.0 * math.pi / WAVELENGTH
    rho_exact, v_exact, _ = soundwave(x, t, DENSITY, SOUND_SPEED, p.amplitude, WAVELENGTH, GAMMA)
    v = particles.velocity[:, 0]
    rho = particles.density
    amplitude, phase, offset = fit_sine(x, v, k)
    residual = v - offset - amplitude * np.sin(k * x + phase)
    expected_phase = -SOUND_SPEED * k * t
    phase_error = (phase - expected_phase + math.pi) % (2.0 * math.pi) - math.pi
    return {
        "velocity": l1_per_particle(v, v_exact) / (SOUND_SPEED * p.amplitude),
        "density": l1_per_particle(rho - rho.mean(), rho_exact - DENSITY) / (DENSITY * p.amplitude),
        "amplitude": amplitude / (SOUND_SPEED * p.amplitude) - 1.0,
        "phase": phase_error,
        "noise": float(np.sqrt(np.mean(residual ** 2))) / (SOUND_SPEED * p.amplitude),
    }


def predicted_damping(p, h_mean, t):
    """Fractional amplitude change exp(-Gamma t) - 1 from the Monaghan viscosity.

    Its continuum limit is a shear viscosity nu = alpha c h/10 and a bulk viscosity
    zeta = 5 nu/3 in 3-D (Monaghan 2005 sec. 4.3; Lodato & Price 2010), acting only where
    v_ij . r_ij < 0, i.e. on half the wave: Gamma = (k^2/2)(4 nu/3 + zeta)/2 = 0.075 alpha c h k^2.
    With the Balsara switch Gamma is scaled by its mean factor over the wave, weighted by
    cos^2 kx as the dissipation is: f = |div v|/(|div v| + 1e-4 c/h) with |div v| = c A k |cos kx|.
    """
    k = 2.0 * math.pi / WAVELENGTH
    rate = 0.075 * p.alpha * SOUND_SPEED * h_mean * k * k
    if p.balsara:
        phase = np.linspace(0.0, 2.0 * math.pi, 721)[:-1]
        divergence = SOUND_SPEED * p.amplitude * k * np.abs(np.cos(phase))
        factor = divergence / (divergence + BALSARA_EPSILON * SOUND_SPEED / h_mean)
        rate *= float(np.sum(factor * np.cos(phase) ** 2) / np.sum(np.cos(phase) ** 2))
    return math.exp(-rate * t) - 1.0


def sine_l1(amplitude_ratio, phase):
    """L1 per particle of a sine of relative amplitude a and phase shift phi against the exact
    unit sine: mean |a sin(kx + phi) - sin(kx)| = (2/pi) |a e^(i phi) - 1|."""
    return 2.0 / math.pi * abs(amplitude_ratio * complex(math.cos(phase), math.sin(phase)) - 1.0)


def metrics(result, p):
    errors = wave_errors(result.particles, p, result.time)
    h_mean = float(np.mean(result.particles.smoothing_length))
    damping = predicted_damping(p, h_mean, result.time)
    amplitude_tolerance = max(DAMPING_RELATIVE_TOLERANCE * abs(damping), AMPLITUDE_FLOOR)
    # L1 of a wave sitting at both the amplitude and the phase limits: the L1 ceilings follow
    # from the two fitted-sine tolerances rather than being set on their own.
    l1_ceiling = sine_l1(1.0 + damping - amplitude_tolerance, PHASE_TOLERANCE)
    return [
        checks.upper_bound("L1 v_x / (c_s A)", errors["velocity"], l1_ceiling, "fraction",
                           "ceiling: L1 of a sine at the amplitude and phase tolerances"),
        checks.upper_bound("L1 (rho - <rho>) / (rho0 A)", errors["density"], l1_ceiling,
                           "fraction", "ceiling as for v_x; mean removed (uniform SPH bias)"),
        checks.absolute("fitted v_x amplitude error", errors["amplitude"], damping,
                        amplitude_tolerance, "fraction",
                        f"Monaghan viscosity damping 0.075 alpha c h k^2 (h = {h_mean:.4g})"),
        checks.absolute("fitted v_x phase error", errors["phase"], 0.0, PHASE_TOLERANCE, "rad",
                        "c_s t k (reference.soundwave); calibrated ceiling"),
        checks.info("rms v_x about the fitted sine / (c_s A)", errors["noise"], "fraction",
                    "particle noise (glass disorder, lattice instability) the L1 norms include"),
    ]


def _series(summaries):
    """{series: [(resolution, summary), ...]}; a case is named '<series>_<resolution>'."""
    series = {}
    for s in summaries:
        name = s["case"].rsplit("_", 1)[0]
        resolution = int(s.get("overrides", {}).get("resolution", Params.resolution))
        series.setdefault(name, []).append((resolution, s))
    return {name: sorted(runs, key=lambda run: run[0]) for name, runs in series.items()}


def tier_checks(summaries):
    """Convergence over each series' resolutions (issue 3: 16, 32, 64, 128).

    Pairwise L1 v_x orders against the issue's expectation (2 inviscid, 1 with alpha > 0);
    the order of the fitted amplitude error (the viscous damping, first order in h); and the
    Richardson order of the phase error over successive triples (phi_1 - phi_2)/(phi_2 - phi_3)
    = 2^p, which measures convergence to the scheme's own limit at fixed N_SPH even when that
    limit differs from the exact phase.
    """
    rows = []
    for name, runs in _series(summaries).items():
        if len(runs) < 2:
            continue
        viscous = float(runs[0][1].get("overrides", {}).get("alpha", Params.alpha)) > 0.0
        expected, reason = ((VISCOUS_L1_ORDER, "issue 3 expects ~1 with alpha = 1")
                            if viscous else
                            (INVISCID_L1_ORDER, "issue 3 expects ~2 without viscosity"))
        l1 = {n: measured_value(s, "L1 v_x / (c_s A)") for n, s in runs}
        amplitude = {n: measured_value(s, "fitted v_x amplitude error") for n, s in runs}
        phase = {n: measured_value(s, "fitted v_x phase error") for n, s in runs}
        ladder = [n for n, _ in runs]
        for low, high in zip(ladder[:-1], ladder[1:]):
            rows.append(checks.lower_bound(
                f"{name}: L1 v_x order {low}->{high}",
                convergence_order((low, high), (l1[low], l1[high])), expected, "order", reason))
            if viscous:
                rows.append(checks.lower_bound(
                    f"{name}: amplitude error order {low}->{high}",
                    convergence_order((low, high), (abs(amplitude[low]), abs(amplitude[high]))),
                    DAMPING_ORDER, "order", "viscous damping rate ~ alpha c h k^2: first order"))
        for a, b, c in zip(ladder[:-2], ladder[1:-1], ladder[2:]):
            ratio = (phase[a] - phase[b]) / (phase[b] - phase[c])
            order = math.log(ratio) / math.log(b / a) if ratio > 0 else float("nan")
            rows.append(checks.lower_bound(
                f"{name}: phase Richardson order {a},{b},{c}", order, PHASE_ORDER, "order",
                "SPH dispersion error ~ (kh)^2 about its fixed-N_SPH limit"))
            limit = phase[c] - (phase[b] - phase[c]) / (2.0 ** PHASE_EXPECTED_ORDER - 1.0)
            rows.append(checks.info(
                f"{name}: extrapolated phase error {a},{b},{c}", limit, "rad",
                "Richardson limit (order 2) at fixed N_SPH: the zeroth-order error"))
    return rows


def figure(result, p, out_dir):
    particles = result.particles
    x = particles.position[:, 0]
    ref = reference(p, result.time)
    edges = np.linspace(0.0, WAVELENGTH, min(p.resolution, 64) + 1)
    rho = particles.density
    panels = [
        {"label": "(rho - <rho>) / (rho0 A)", "coordinate": x,
         "values": (rho - rho.mean()) / (DENSITY * p.amplitude), "edges": edges,
         "exact_coordinate": ref["x"],
         "exact_values": (ref["density"] - DENSITY) / (DENSITY * p.amplitude)},
        {"label": "v_x / (c_s A)", "coordinate": x,
         "values": particles.velocity[:, 0] / (SOUND_SPEED * p.amplitude), "edges": edges,
         "exact_coordinate": ref["x"], "exact_values": ref["velocity"] / (SOUND_SPEED * p.amplitude)},
    ]
    return profile_figure(Path(out_dir) / "soundwave.png", panels, result, physics(p),
                          f"sound wave, {p.initial}, resolution {p.resolution}, A = "
                          f"{p.amplitude:g}, after {result.time:g} period(s)", ncols=2)


def claims(summaries, rows):
    """One first-page row per series (lattice inviscid, lattice viscous, glass viscous): the
    wave's amplitude and phase after one period at every resolution, and the series' orders."""
    from ..harness.claims import VERIFICATION, figure_of, from_rows

    out = []
    for name, runs in _series(summaries).items():
        cases = {s["case"] for _, s in runs}
        judged = [r for r in rows if r["kind"] != "info" and
                  (r["case"] in cases or r["check"].startswith(f"{name}:"))]
        if not judged:
            continue
        phases = [r["measured"] for r in judged if r["check"] == "fitted v_x phase error"]
        amplitudes = [r["measured"] for r in judged if r["check"] == "fitted v_x amplitude error"]
        resolutions = ", ".join(str(n) for n, _ in runs)
        figure, caption = figure_of(summaries, runs[-1][1]["case"])
        out.append(from_rows(
            VERIFICATION, f"Sound wave, {name.replace('_', ' ')}: one period at resolution "
            f"{resolutions}", judged, NAME,
            reference=f"amplitude: the predicted viscous damping; phase within "
                      f"{PHASE_TOLERANCE:g} rad (reference.soundwave)",
            measured=f"amplitude error {amplitudes[-1]:+.2g}, phase error {phases[-1]:+.3f} rad "
                     f"(at {runs[-1][0]})" if phases and amplitudes else "",
            figure=figure, caption=caption))
    return out


def _ladder(series, overrides, resolutions):
    return {f"{series}_{n}": {**overrides, "resolution": n} for n in resolutions}


INVISCID = {"alpha": 0.0, "beta": 0.0}
# The full ladders are issue 3's. Known (calibration, see the report): the cubic lattice is
# unstable at 128 within one period (round-off grows ~e^40), and the glass's particle noise
# (~50x A in v_x) swamps the point-wise L1 norms; only its fitted sine is meaningful.
TIERS = {
    "quick": {**_ladder("lattice_inviscid", INVISCID, (32,)), **_ladder("lattice_viscous", {}, (32,))},
    "full": {**_ladder("lattice_inviscid", INVISCID, (16, 32, 64, 128)),
             **_ladder("lattice_viscous", {}, (16, 32, 64, 128)),
             **_ladder("glass_viscous", {"initial": "glass"}, (16, 32, 64, 128))},
}
