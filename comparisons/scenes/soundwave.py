"""Scene ``soundwave``: a linear travelling sound wave in a periodic box, for one period.

Box 1 x (n_t/n) x (n_t/n) (one wavelength along x, n_t particles across y and z), gamma = 5/3,
rho0 = 1, c_s = 1 (u0 = c_s^2/(gamma (gamma-1)) = 0.9), amplitude A = delta rho/rho = 1e-4,
t_end = 1 = one period. Particles start on a cubic lattice or on a tiled glass and are displaced
so that the mass coordinate gives rho = rho0 (1 + A sin kx) exactly:
x + (A/k)(1 - cos kx) = x0; then v_x = c_s A sin kx and u = u0 (rho/rho0)^(gamma-1), the
right-going wave of the linearised Euler equations (reference.soundwave) at uniform entropy.

Initial particles: a face-centred cubic (close-packed) lattice, the default; a simple cubic
lattice; or a tiled glass. Both lattices are linearly unstable under SPH: a transverse mode
grows from round-off whatever the wave's amplitude, at 0.348 c_s/dx on the simple cubic lattice
(N_SPH 57) and 0.194 c_s/dx on fcc (a dynamical-matrix calculation through spf's own density
and force loops, from an independent review). On fcc that keeps one period clean up to
resolution 128 (rms transverse velocity 2e-11, 7e-10, 6e-5 A at 32, 64, 128, measured); the
simple cubic lattice passes the transverse ceiling at n t ~ 60 and is kept as a negative
control. A glass's residual motion once released (~6e-3 c_s) is many times the wave.

Metrics at t = 1: L1 per particle of v_x and of rho relative to the amplitude (c_s A, rho0 A),
the amplitude and phase of a sine fitted to v_x, and the rms transverse velocity. The density
is compared about its mean: the SPH density of uniform particles carries a uniform
normalisation bias (a few 0.1 % for the M4 kernel, tens of A) that is no part of the wave. The
Monaghan viscosity damps the wave at a rate ~ alpha c_s h k^2 (first order in h); at fixed
N_SPH the phase converges at second order to a floor (the kernel sums' zeroth-order error), so
convergence is judged on the phase's Richardson order and the damping's order, not on L1.
On a glass the fit's standard error (from the residual noise) widens the amplitude and phase
tolerances, and the point-wise L1 norms, which the noise sets, are measured values.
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
INITIALS = ("fcc", "lattice", "glass")  # "lattice": the simple cubic one (a negative control)
LATTICES = ("fcc", "lattice")
NEWTON_TOLERANCE = 1e-15  # of the displacement solve, far below A^2 = 1e-8
BALSARA_EPSILON = 1e-4  # as spf.hydro (Balsara 1995), for the predicted damping only

# The predicted damping rests on continuum coefficients (nu = alpha c h/10, zeta = 5 nu/3) and
# on "half the pairs approach"; 30 % covers those kernel-averaged estimates.
DAMPING_RELATIVE_TOLERANCE = 0.3
# Amplitude floor: inviscid SPH has no damping; KDK at Courant 0.3 changes the amplitude by
# O((omega dt)^2) ~ 1e-3 per period and nonlinear terms by O(A) = 1e-4; 1 % flags a leak.
AMPLITUDE_FLOOR = 0.01
# Phase: at fixed N_SPH the phase error converges at second order to the zeroth-order error of
# the kernel sums. On an fcc lattice at N_SPH 55 an independent review measured 0.076/0.026/
# 0.014/0.011 rad at 16/32/64/128 with n^3 particles per unit volume; 0.1 rad is 1.3x its worst.
# Here resolution n counts lattice planes per wavelength (n^3/2 particles per volume), so the
# review's 16 lies between this scene's 16 and 32 (at 20): the fcc ladder starts at 32, inside
# the range the tolerance was set on (this scene's 16, 2h = 0.19 wavelengths, measured 0.115
# and 0.135 rad, is coarser than any run it rests on). (On the simple cubic lattice at N_SPH 57
# the error was 0.19-0.20 rad at 16: that lattice's floor, 0.107 rad, set the old 0.25.)
PHASE_TOLERANCE = 0.1
# Convergence orders: the phase's Richardson order about its fixed-N_SPH limit (expected 2,
# (kh)^2 dispersion; 25 % margin) and the viscous damping's (first order in h; 25 % margin).
DAMPING_ORDER = 0.75
PHASE_EXPECTED_ORDER = 2.0
PHASE_ORDER = 1.5
# Transverse velocity: a plane wave along a lattice axis exerts no transverse force (the
# lattice's mirror planes y -> -y, z -> -z hold through the wave), so v_y, v_z stay at the
# round-off that seeds them unless the lattice is unstable; 1e-3 A flags growth long before it
# reaches the wave (a stable lattice measures ~1e-12 A).
TRANSVERSE_CEILING = 1e-3
# The simple cubic lattice's transverse growth rate (dynamical matrix at N_SPH 57, above) and
# the round-off that seeds it (|v| ~ 1e-16 c_s): the growth reaches TRANSVERSE_CEILING once
# 0.348 n t > ln(TRANSVERSE_CEILING A / 1e-16), n t ~ 60 at A = 1e-4.
CUBIC_GROWTH_RATE = 0.348  # c_s / dx
ROUND_OFF_VELOCITY = 1e-16  # c_s
# The fitted amplitude and phase on noisy particles: the least-squares standard error of a sine
# coefficient is sigma_residual sqrt(2/N); the tolerances add twice it (the measurement's own
# scatter), which is ~0 on a lattice.
FIT_ERROR_SIGMAS = 2.0


@dataclass(frozen=True)
class Params(HydroOptions):
    resolution: int = parameter(32, "particles per wavelength along x",
                                units="1/wavelength", minimum=1,
                                constraint="even on the fcc lattice; with initial=glass, a "
                                "multiple of transverse_particles")
    initial: str = parameter("fcc", "unperturbed particles: a face-centred cubic lattice, a "
                             "simple cubic lattice (unstable: a negative control) or a tiled "
                             "glass", choices=INITIALS)
    # linear: A^2 terms 1e-8; below 1 so that the density rho0 (1 + A sin kx) stays positive
    amplitude: float = parameter(1e-4, "density amplitude delta rho / rho", above=0.0, below=1.0)
    transverse_particles: int = parameter(8, "particles (lattice planes) across y and z; even "
                                          "on the fcc lattice (whole cells); for a glass the "
                                          "tile's n_per_side", units="particles", minimum=1)
    # 55, not the paper's 52: on a lattice, N_SPH must close a shell of neighbours, or a 1e-4
    # compression moves a whole shell across 2h and the counted N_neigh (and h) jumps. On fcc
    # the shells hold 1, 13, 19, 43, 55, 79 particles: 55 puts 2h = 1.49 a between the sqrt(2) a
    # and sqrt(5/2) a shells. (On the simple cubic lattice 57 does it: 2h = 2.34 dx between the
    # sqrt(5) and sqrt(6) dx shells; its cases set n_sph = 57.)
    n_sph: int = parameter(55, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    glass_seed: int = parameter(0, "random seed of the glass tile", minimum=0)
    t_end: float = parameter(1.0, "end time (1 = one period)", units="periods", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="periods", minimum=0.0)


def parameter_problems(p):
    lines = []
    if p.initial == "fcc" and (p.resolution % 2 or p.transverse_particles % 2):
        lines.append(f"the fcc lattice has two planes per cell: resolution ({p.resolution}) and "
                     f"transverse_particles ({p.transverse_particles}) must be even")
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


def particles_per_plane_cell(p):
    """Particles per (1/resolution)^3 of volume: 1 on the simple cubic lattice and a glass, 1/2
    on the fcc lattice (4 per cell of side 2/resolution)."""
    return 0.5 if p.initial == "fcc" else 1.0


def cost(p):
    """Particles: resolution x transverse_particles^2 (half that on fcc). Steps: Courant at
    v_sig = 2 c_s (measured 183 on the simple cubic lattice at 32, estimated 179)."""
    fraction = particles_per_plane_cell(p)
    h = smoothing_length(DENSITY * fraction * p.resolution ** 3, p.n_sph)
    return Cost(int(fraction * p.resolution * p.transverse_particles ** 2),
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
    if p.initial == "fcc":
        return fcc_lattice(p.resolution // 2, nt // 2, 2.0 / p.resolution), width
    if p.initial == "glass":
        if p.resolution % nt:
            raise ValueError(f"resolution ({p.resolution}) must be a multiple of "
                             f"transverse_particles ({nt}) to tile the glass along x")
        glass, _ = cached_glass(n_per_side=nt, seed=p.glass_seed, n_sph=p.n_sph, kernel=p.kernel)
        return tile(glass, (p.resolution // nt, 1, 1), (width, width, width)), width
    raise ValueError(f"unknown initial {p.initial!r}; valid: {', '.join(INITIALS)}")


FCC_BASIS = np.array([[0.0, 0.0, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5], [0.5, 0.5, 0.0]])


def fcc_lattice(cells_x, cells_t, cell):
    """A face-centred cubic lattice of cells_x x cells_t x cells_t cubic cells of side ``cell``
    (4 particles each), shifted by a quarter cell so that no particle sits on the box's faces."""
    corners = np.array(np.meshgrid(np.arange(cells_x), np.arange(cells_t), np.arange(cells_t),
                                   indexing="ij")).reshape(3, -1).T
    points = (corners[:, None, :] + FCC_BASIS[None, :, :]).reshape(-1, 3) + 0.25
    return points * cell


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
    noise = float(np.sqrt(np.mean(residual ** 2))) / (SOUND_SPEED * p.amplitude)
    amplitude_error = noise * math.sqrt(2.0 / len(x))  # standard error of a sine coefficient
    transverse = particles.velocity[:, 1:]
    return {
        "velocity": l1_per_particle(v, v_exact) / (SOUND_SPEED * p.amplitude),
        "density": l1_per_particle(rho - rho.mean(), rho_exact - DENSITY) / (DENSITY * p.amplitude),
        "amplitude": amplitude / (SOUND_SPEED * p.amplitude) - 1.0,
        "phase": phase_error,
        "noise": noise,
        "amplitude standard error": amplitude_error,
        "phase standard error": amplitude_error * SOUND_SPEED * p.amplitude / max(amplitude,
                                                                                  1e-300),
        "transverse": float(np.sqrt(np.mean(np.sum(transverse ** 2, axis=1))))
                      / (SOUND_SPEED * p.amplitude),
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


def cubic_growth_exceeds_ceiling(p):
    """True when the simple cubic lattice's transverse mode, grown from round-off at
    CUBIC_GROWTH_RATE for the run's length, passes TRANSVERSE_CEILING (a known-bad run)."""
    needed = math.log(TRANSVERSE_CEILING * p.amplitude / ROUND_OFF_VELOCITY)
    return CUBIC_GROWTH_RATE * p.resolution * p.t_end * SOUND_SPEED / WAVELENGTH > needed


def negative_control(p):
    """Why a case is a negative control: the simple cubic lattice run long enough for its
    unstable transverse mode to reach the ceiling; '' otherwise."""
    if p.initial == "lattice" and cubic_growth_exceeds_ceiling(p):
        return ("the simple cubic lattice is linearly unstable under SPH (a transverse mode "
                f"grows as exp({CUBIC_GROWTH_RATE:g} c_s t/dx)): after {p.t_end:g} period(s) at "
                f"{p.resolution} it passes the transverse ceiling")
    return ""


def metrics(result, p):
    errors = wave_errors(result.particles, p, result.time)
    h_mean = float(np.mean(result.particles.smoothing_length))
    damping = predicted_damping(p, h_mean, result.time)
    fit_amplitude = FIT_ERROR_SIGMAS * errors["amplitude standard error"]
    fit_phase = FIT_ERROR_SIGMAS * errors["phase standard error"]
    amplitude_tolerance = max(DAMPING_RELATIVE_TOLERANCE * abs(damping), AMPLITUDE_FLOOR) \
        + fit_amplitude
    phase_tolerance = PHASE_TOLERANCE + fit_phase
    # L1 of a wave sitting at both the amplitude and the phase limits: the L1 ceilings follow
    # from the two fitted-sine tolerances rather than being set on their own.
    l1_ceiling = sine_l1(1.0 + damping - amplitude_tolerance, phase_tolerance)
    fit = (f"; + {FIT_ERROR_SIGMAS:g}x the fit's standard error {fit_amplitude / 2:.3g}"
           if fit_amplitude > 1e-6 else "")
    l1 = [checks.upper_bound("L1 v_x / (c_s A)", errors["velocity"], l1_ceiling, "fraction",
                             "ceiling: L1 of a sine at the amplitude and phase tolerances"),
          checks.upper_bound("L1 (rho - <rho>) / (rho0 A)", errors["density"], l1_ceiling,
                             "fraction", "ceiling as for v_x; mean removed (uniform SPH bias)")]
    transverse = checks.upper_bound(
        "rms transverse velocity / (c_s A)", errors["transverse"], TRANSVERSE_CEILING, "fraction",
        "a plane wave along a lattice axis exerts no transverse force: round-off unless the "
        "lattice is unstable")
    if p.initial == "glass":
        why = ("the glass's own motion once released (rms about the fitted sine "
               f"{errors['noise']:.3g} A) sets these, not the wave")
        l1 = [checks.unjudged(c, why) for c in l1]
        transverse = checks.unjudged(transverse, why)
    return l1 + [
        checks.absolute("fitted v_x amplitude error", errors["amplitude"], damping,
                        amplitude_tolerance, "fraction",
                        f"Monaghan viscosity damping 0.075 alpha c h k^2 (h = {h_mean:.4g}){fit}"),
        checks.absolute("fitted v_x phase error", errors["phase"], 0.0, phase_tolerance, "rad",
                        "c_s t k (reference.soundwave); the fcc ladder's fixed-N_SPH floor" +
                        (f"; + {FIT_ERROR_SIGMAS:g}x the fit's standard error" if fit else "")),
        transverse,
        checks.info("rms v_x about the fitted sine / (c_s A)", errors["noise"], "fraction",
                    "particle noise (glass disorder, lattice instability) the L1 norms include"),
    ]


def _series(summaries):
    """{series: [(resolution, summary), ...]} of the judged runs (negative controls left out);
    a case is named '<series>_<resolution>'."""
    series = {}
    for s in summaries:
        if s.get("control"):
            continue
        name = s["case"].rsplit("_", 1)[0]
        resolution = int(s.get("overrides", {}).get("resolution", Params.resolution))
        series.setdefault(name, []).append((resolution, s))
    return {name: sorted(runs, key=lambda run: run[0]) for name, runs in series.items()}


def tier_checks(summaries):
    """Convergence over each series' resolutions (16, 32, 64, 128).

    The order of the fitted amplitude error (the viscous damping, first order in h) and the
    Richardson order of the phase error over successive triples (phi_1 - phi_2)/(phi_2 - phi_3)
    = 2^p, which measures convergence to the scheme's own limit at fixed N_SPH even when that
    limit differs from the exact phase. The L1 orders are measured values: at fixed N_SPH the
    phase floor stalls L1 on any lattice, so no L1 order is expected. On a glass every order is
    a measured value (its noise, not the resolution, sets the errors).
    """
    rows = []
    for name, runs in _series(summaries).items():
        if len(runs) < 2:
            continue
        overrides = runs[0][1].get("overrides", {})
        viscous = float(overrides.get("alpha", Params.alpha)) > 0.0
        glass = overrides.get("initial", Params.initial) == "glass"
        judged = (lambda row: checks.unjudged(row, "the glass's noise sets its errors")) \
            if glass else (lambda row: row)
        l1 = {n: measured_value(s, "L1 v_x / (c_s A)") for n, s in runs}
        amplitude = {n: measured_value(s, "fitted v_x amplitude error") for n, s in runs}
        phase = {n: measured_value(s, "fitted v_x phase error") for n, s in runs}
        ladder = [n for n, _ in runs]
        for low, high in zip(ladder[:-1], ladder[1:]):
            rows.append(checks.info(
                f"{name}: L1 v_x order {low}->{high}",
                convergence_order((low, high), (l1[low], l1[high])), "order",
                "measured: the fixed-N_SPH phase floor stalls L1"))
            if viscous:
                rows.append(judged(checks.lower_bound(
                    f"{name}: amplitude error order {low}->{high}",
                    convergence_order((low, high), (abs(amplitude[low]), abs(amplitude[high]))),
                    DAMPING_ORDER, "order", "viscous damping rate ~ alpha c h k^2: first order")))
        for a, b, c in zip(ladder[:-2], ladder[1:-1], ladder[2:]):
            ratio = (phase[a] - phase[b]) / (phase[b] - phase[c])
            order = math.log(ratio) / math.log(b / a) if ratio > 0 else float("nan")
            rows.append(judged(checks.lower_bound(
                f"{name}: phase Richardson order {a},{b},{c}", order, PHASE_ORDER, "order",
                "SPH dispersion error ~ (kh)^2 about its fixed-N_SPH limit")))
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
    """One first-page row per series (fcc inviscid, fcc viscous, glass viscous): the wave's
    amplitude and phase after one period at every resolution, and the series' orders."""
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
                      f"{PHASE_TOLERANCE:g} rad (reference.soundwave); no transverse motion",
            measured=f"amplitude error {amplitudes[-1]:+.2g}, phase error {phases[-1]:+.3f} rad "
                     f"(at {runs[-1][0]})" if phases and amplitudes else "",
            figure=figure, caption=caption))
    return out


def _ladder(series, overrides, resolutions):
    return {f"{series}_{n}": {**overrides, "resolution": n} for n in resolutions}


INVISCID = {"alpha": 0.0, "beta": 0.0}
CUBIC = {"initial": "lattice", "n_sph": 57}  # the simple cubic lattice closes its shell at 57
GLASS = {"initial": "glass", "n_sph": 57}  # the glass ladder as before (its tiles' N_SPH)
# The negative control: the simple cubic lattice, inviscid, long enough for its unstable mode
# (n t = 128) to pass the transverse ceiling: the quick tier runs 64 for two periods (the same
# growth as 128 for one, and an eighth of the particles), the full tier 128 for one.
TIERS = {
    "quick": {**_ladder("fcc_inviscid", INVISCID, (32,)), **_ladder("fcc_viscous", {}, (32,)),
              "cubic_inviscid_64 two periods (control)": {**CUBIC, **INVISCID, "resolution": 64,
                                                           "t_end": 2.0}},
    "full": {**_ladder("fcc_inviscid", INVISCID, (32, 64, 128)),
             **_ladder("fcc_viscous", {}, (32, 64, 128)),
             **_ladder("glass_viscous", GLASS, (16, 32, 64, 128)),
             "cubic_inviscid_128 (control)": {**CUBIC, **INVISCID, "resolution": 128}},
}
