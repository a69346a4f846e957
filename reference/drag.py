"""Drag on a sphere moving through a neutral gas, as used by Tittley, Pearce & Couchman 2001.

Tittley, Pearce & Couchman 2001, ApJ 561, 69 (hereafter TPC01), eq. 1 and Appendix eqs A1-A4:

    F_D    = C_D(Re) rho V^2 pi R^2 / 2                      (eq. 1)
    Re     = R V rho / eta                                   (eq. A1; R is the radius, as printed)
    C_D    = Churchill (1988) correlation, three branches    (eq. A2)
    eta    = rho v_rms lambda / 3                            (eq. A3, after Sarazin 1986)
    lambda = A m_u / (rho pi a0^2)                           (eq. A4, after Lang 1980)
    V_s    = (gamma k T / (mu m_u))^(1/2)                    (eq. 3)

Everything is cgs. Every constant is a keyword argument whose default is a module constant below.
The functions that need eta (reynolds_number, drag_force, effective_radius, decelerating_velocity,
fit_effective_radius) take ``**gas`` and hand it to :func:`dynamic_viscosity`. An unknown key is
therefore a TypeError. The keywords are ``mean_molecular_weight``, ``mean_atomic_mass_number``,
``particle_diameter`` (a0), ``boltzmann_constant`` and ``atomic_mass_unit``.

What the paper leaves unsaid, and what we chose:
- mu and A are not printed. mu = 0.59 gives eq. 3's 484 and 1529 km/s to within 0.25% (it gives
  484.6 and 1532.6 km/s). A = 0.59 is our choice (the mean particle mass in m_u, the same as mu).
- v_rms ("the mean thermal velocity", eq. A3) is taken as sqrt(3 k T / (mu m_u)).
- Only A / a0^2 enters eta. So "a0 is 10x too large" and "A is 100x too small" cannot be told
  apart. We expose both and vary a0, because the paper states its choice in terms of a0.

Which a0 (docs/design.md, "Drag law"). The default is the printed "intermediate value of
a0 = 1e-9 cm" (``A0_PRINTED``), with set 5 run in the 1e8 K medium ("the speed of sound in the
hot medium", 1529 km/s). eta is then 6.76 g/cm/s at 1e7 K. Evidence for it, all from the paper's
own numbers: set 5's arithmetic drag of 1.0e36 dyne at 1529 km/s inverts to R_eff = 0.163 Mpc =
2.40 h_ij (Table 1's h_ij = 68 kpc), eq. 4 exactly; Table 1's x1 radii give stopping times M V/F
of 1.9-4.7 Gyr, so a clump crosses much of the 2 Mpc box, which is why the paper sized the box
"so the cold clump ... would move across the box only once without encountering its own wake".
Against it: the appendix says "The Reynolds number is generally small (~1)", while the printed
a0 gives Re = 380-1300 at Table 1's radii; and the paper's "F ~ rho_hot^(1/3)" (sec. 5.1.3), which
assumes a constant C_D, follows from its own Table 2 through eq. 1 only with the alternative.

The alternative reading, a0 = 1e-10 cm (``A0_ALTERNATIVE``), a parameter here and one labelled
section of the report, never a verdict: eta = 676 g/cm/s at 1e7 K and Re = 4-13 ("~1"), and set 5
read as 484 km/s in 1e7 K gas inverts to 0.168 Mpc = 2.48 h_ij, also in line with eq. 4. Against
it: Table 1's Mach-1/3 radius then means a clump that stops within 0.14 Gyr (about 70 kpc, one
h_ij, of travel) and feels 16x the ram pressure on a 2 h_ij sphere, and the same set-5 drag read
in the 1e8 K medium would need R_eff = 0.33 h_ij.

The last branch of eq. A2 is printed "0.2, Re <= 2e5". That overlaps the other two branches, so
">=" is meant, and that is what is implemented. Eq. A2 is not continuous: at Re = 1e4 the first
branch ends at 0.408 and the second starts at 0.5. At 2e5 (the drag crisis) C_D drops from 0.5 to
0.2. :func:`effective_radius` deals with both jumps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, curve_fit

# --- Physical constants (cgs) and their sources -------------------------------------------------
BOLTZMANN_CONSTANT = 1.380649e-16  # erg/K; exact in the 2019 SI (CODATA 2018)
ATOMIC_MASS_UNIT = 1.66053906660e-24  # g; CODATA 2018
GRAVITATIONAL_CONSTANT = 6.67430e-8  # cm^3 g^-1 s^-2; CODATA 2018
ASTRONOMICAL_UNIT = 1.495978707e13  # cm; exact, IAU 2012 Resolution B2
PARSEC = ASTRONOMICAL_UNIT * 648000.0 / np.pi  # cm; IAU 2015 Resolution B2
KILOPARSEC = 1.0e3 * PARSEC
MEGAPARSEC = 1.0e6 * PARSEC
SOLAR_MASS = 1.3271244e26 / GRAVITATIONAL_CONSTANT  # g; IAU 2015 B3 nominal GM_sun / CODATA G
KILOMETRE_PER_SECOND = 1.0e5  # cm/s
GIGAYEAR = 1.0e9 * 365.25 * 86400.0  # s; Julian year (IAU)

# --- Gas and drag-law parameters ------------------------------------------------------------------
ADIABATIC_INDEX = 5.0 / 3.0  # TPC01 eq. 3, "ideal monatomic gas"
MEAN_MOLECULAR_WEIGHT = 0.59  # not printed; reproduces TPC01's 484 / 1529 km/s to 0.25%
MEAN_ATOMIC_MASS_NUMBER = 0.59  # A-bar of eq. A4; not printed; our choice, equal to mu
A0_PRINTED = 1.0e-9  # cm; TPC01 appendix, "an intermediate value of a0 = 1e-9 cm"; the default
A0_ALTERNATIVE = 1.0e-10  # cm; the alternative reading (module docstring), not the default

# Eq. A2 branch boundaries.
REYNOLDS_FIRST_BRANCH_END = 1.0e4
REYNOLDS_DRAG_CRISIS = 2.0e5


def sound_speed(temperature, *, adiabatic_index=ADIABATIC_INDEX,
                mean_molecular_weight=MEAN_MOLECULAR_WEIGHT,
                boltzmann_constant=BOLTZMANN_CONSTANT, atomic_mass_unit=ATOMIC_MASS_UNIT):
    """Adiabatic sound speed V_s = (gamma k T / (mu m_u))^(1/2) [cm/s]; TPC01 eq. 3."""
    temperature = np.asarray(temperature, dtype=float)
    return np.sqrt(adiabatic_index * boltzmann_constant * temperature
                   / (mean_molecular_weight * atomic_mass_unit))


def thermal_velocity_rms(temperature, *, mean_molecular_weight=MEAN_MOLECULAR_WEIGHT,
                         boltzmann_constant=BOLTZMANN_CONSTANT,
                         atomic_mass_unit=ATOMIC_MASS_UNIT):
    """RMS thermal speed <v>_rms = (3 k T / (mu m_u))^(1/2) [cm/s], the v_rms of TPC01 eq. A3.

    The paper calls it "the mean thermal velocity" and does not define it further. The
    Maxwellian rms speed is our choice (see the module docstring).
    """
    temperature = np.asarray(temperature, dtype=float)
    return np.sqrt(3.0 * boltzmann_constant * temperature
                   / (mean_molecular_weight * atomic_mass_unit))


def mean_free_path(density, *, mean_atomic_mass_number=MEAN_ATOMIC_MASS_NUMBER,
                   particle_diameter=A0_PRINTED, atomic_mass_unit=ATOMIC_MASS_UNIT):
    """Mean free path lambda = A m_u / (rho pi a0^2) [cm]; TPC01 eq. A4 (after Lang 1980).

    ``particle_diameter`` is the paper's a0. Its default is the printed ``A0_PRINTED``; the
    module docstring gives the evidence for it and for the alternative ``A0_ALTERNATIVE``.
    """
    density = np.asarray(density, dtype=float)
    return (mean_atomic_mass_number * atomic_mass_unit
            / (density * np.pi * particle_diameter ** 2))


def dynamic_viscosity(density, temperature, *, mean_molecular_weight=MEAN_MOLECULAR_WEIGHT,
                      mean_atomic_mass_number=MEAN_ATOMIC_MASS_NUMBER,
                      particle_diameter=A0_PRINTED,
                      boltzmann_constant=BOLTZMANN_CONSTANT, atomic_mass_unit=ATOMIC_MASS_UNIT):
    """Dynamic viscosity eta = rho v_rms lambda / 3 [g cm^-1 s^-1]; TPC01 eq. A3 with eq. A4.

    rho cancels: eta = A m_u v_rms / (3 pi a0^2), which scales as T^(1/2) ("Note that
    eta ~ T^(1/2)", appendix). With the defaults (printed a0) it is 6.76 g/cm/s at 1e7 K.
    """
    velocity = thermal_velocity_rms(temperature, mean_molecular_weight=mean_molecular_weight,
                                    boltzmann_constant=boltzmann_constant,
                                    atomic_mass_unit=atomic_mass_unit)
    path = mean_free_path(density, mean_atomic_mass_number=mean_atomic_mass_number,
                          particle_diameter=particle_diameter, atomic_mass_unit=atomic_mass_unit)
    return np.asarray(density, dtype=float) * velocity * path / 3.0


def reynolds_number(radius, velocity, density, temperature, **gas):
    """Reynolds number Re = R V rho / eta; TPC01 eq. A1.

    As printed, this uses the radius. Churchill's correlation (eq. A2) is usually written with the
    diameter. With the radius, the Stokes limit of eq. 1 is 12 pi eta R V, twice Stokes's
    6 pi eta R V. We follow the paper, since its R_eff values were fitted this way.
    """
    eta = dynamic_viscosity(density, temperature, **gas)
    return (np.asarray(radius, dtype=float) * np.asarray(velocity, dtype=float)
            * np.asarray(density, dtype=float) / eta)


def drag_coefficient(reynolds):
    """Drag coefficient of a sphere C_D(Re); TPC01 eq. A2 (Churchill 1988).

        C_D = 24/Re + 3.63/Re^(1/2) - 4.83e-3 Re^(1/2)/(1 + 3e-6 Re^(3/2)) + 0.49   Re < 1e4
            = 0.5                                                               1e4 <= Re < 2e5
            = 0.2                                                               Re >= 2e5

    The last branch is printed "Re <= 2e5"; ">=" is meant and is what is implemented. The
    coefficients are as printed. They are not checked against Churchill (1988) itself. The
    function jumps at Re = 1e4 (0.408 -> 0.5) and at 2e5 (0.5 -> 0.2).
    """
    reynolds = np.asarray(reynolds, dtype=float)
    with np.errstate(divide="ignore"):
        root = np.sqrt(reynolds)
        first = (24.0 / reynolds + 3.63 / root
                 - 4.83e-3 * root / (1.0 + 3.0e-6 * reynolds * root) + 0.49)
    return np.where(reynolds < REYNOLDS_FIRST_BRANCH_END, first,
                    np.where(reynolds < REYNOLDS_DRAG_CRISIS, 0.5, 0.2))


def _drag_coefficient_times_reynolds_squared(reynolds):
    """C_D(Re) Re^2, written out so that it is finite (zero) at Re = 0, where C_D ~ 24/Re."""
    reynolds = np.asarray(reynolds, dtype=float)
    root = np.sqrt(reynolds)
    first = (24.0 * reynolds + 3.63 * reynolds * root
             - 4.83e-3 * reynolds ** 2 * root / (1.0 + 3.0e-6 * reynolds * root)
             + 0.49 * reynolds ** 2)
    return np.where(reynolds < REYNOLDS_FIRST_BRANCH_END, first,
                    np.where(reynolds < REYNOLDS_DRAG_CRISIS, 0.5, 0.2) * reynolds ** 2)


def _drag_coefficient_times_reynolds_squared_scalar(reynolds):
    """Float-only twin of the function above, for the ODE right-hand side (numpy is slow on
    scalars there); tests check the two agree on every branch."""
    if reynolds < REYNOLDS_FIRST_BRANCH_END:
        root = math.sqrt(reynolds)
        return (24.0 * reynolds + 3.63 * reynolds * root
                - 4.83e-3 * reynolds * reynolds * root / (1.0 + 3.0e-6 * reynolds * root)
                + 0.49 * reynolds * reynolds)
    return (0.5 if reynolds < REYNOLDS_DRAG_CRISIS else 0.2) * reynolds * reynolds


def _drag_force_given_viscosity(radius, velocity, density, viscosity):
    # Eq. 1 rewritten with R V = Re eta / rho: F = pi eta^2 [C_D Re^2] / (2 rho). It is the same
    # expression, but it stays finite as V -> 0, where C_D diverges and V^2 vanishes.
    reynolds = radius * velocity * density / viscosity
    return (np.pi * viscosity ** 2 / (2.0 * density)
            * _drag_coefficient_times_reynolds_squared(reynolds))


def drag_force(radius, velocity, density, temperature, **gas):
    """Drag F_D = C_D(Re) rho V^2 pi R^2 / 2 [dyne] on a sphere; TPC01 eq. 1 with eqs A1-A4.

    ``radius`` [cm] and ``velocity`` [cm/s, >= 0] may be arrays. ``**gas`` goes to
    :func:`dynamic_viscosity`.
    """
    eta = dynamic_viscosity(density, temperature, **gas)
    return _drag_force_given_viscosity(np.asarray(radius, dtype=float),
                                       np.asarray(velocity, dtype=float),
                                       np.asarray(density, dtype=float), eta)


def effective_radius(force, velocity, density, temperature, *, which="smallest", **gas):
    """Radius R [cm] at which eq. 1 gives ``force``: TPC01 eq. 1 inverted for R_eff (sec. 3).

    C_D depends on R through Re, so we find a root. Substituting R = Re eta / (rho V) turns eq. 1
    into C_D(Re) Re^2 = 2 rho F / (pi eta^2). We solve that for Re on each branch of eq. A2. On
    the first branch the left side rises monotonically, so there brentq runs to round-off. On the
    other two it is solved in closed form. Scalars only.

    Because eq. A2 jumps, a force can have no root or two:
    - If C_D Re^2 falls between 0.408e8 and 0.5e8 (the jump at Re = 1e4), there is no root and a
      ValueError is raised.
    - Between 0.8e10 and 2e10 (the drag crisis) there are two roots. ``which`` ("smallest" or
      "largest") picks one.
    """
    if which not in ("smallest", "largest"):
        raise ValueError(f"which must be 'smallest' or 'largest', not {which!r}")
    force, velocity, density = float(force), float(velocity), float(density)
    if force <= 0.0 or velocity <= 0.0 or density <= 0.0:
        raise ValueError("force, velocity and density must be positive")
    eta = float(dynamic_viscosity(density, temperature, **gas))
    target = 2.0 * density * force / (np.pi * eta ** 2)

    roots = []
    end_of_first = REYNOLDS_FIRST_BRANCH_END * (1.0 - 1e-15)
    if target < float(_drag_coefficient_times_reynolds_squared(end_of_first)):
        def residual(reynolds):
            return float(_drag_coefficient_times_reynolds_squared(reynolds)) - target
        roots.append(brentq(residual, 0.0, end_of_first, xtol=1e-300, rtol=1e-15, maxiter=500))
    for coefficient, low, high in ((0.5, REYNOLDS_FIRST_BRANCH_END, REYNOLDS_DRAG_CRISIS),
                                   (0.2, REYNOLDS_DRAG_CRISIS, np.inf)):
        reynolds = np.sqrt(target / coefficient)
        if low <= reynolds < high:
            roots.append(reynolds)
    if not roots:
        raise ValueError(
            f"no radius gives F = {force:.4g} dyne: C_D Re^2 = {target:.4g} lies in the jump of "
            "eq. A2 at Re = 1e4")
    reynolds = min(roots) if which == "smallest" else max(roots)
    return reynolds * eta / (density * velocity)


def decelerating_velocity(time, radius, initial_velocity, mass, density, temperature, *,
                          ode_rtol=1e-11, **gas):
    """V(t) of a sphere slowing under its drag alone: dV/dt = -F_D(V, R)/M; TPC01 sec. 5.1.2.

    (The paper writes "V' = -F_D(V, R_eff)" and leaves out the 1/M.) Integrated with
    scipy.integrate.solve_ivp (DOP853) from time[0], where V = initial_velocity, and returned at
    ``time`` (ascending, in s). cgs units.
    """
    time = np.asarray(time, dtype=float)
    eta = float(dynamic_viscosity(density, temperature, **gas))
    radius, density, mass = float(radius), float(density), float(mass)

    force_scale = np.pi * eta ** 2 / (2.0 * density * mass)
    reynolds_per_speed = radius * density / eta

    def rate(_t, state):
        speed = float(state[0])
        # The drag opposes the motion.
        acceleration = force_scale * _drag_coefficient_times_reynolds_squared_scalar(
            reynolds_per_speed * abs(speed))
        return [-math.copysign(acceleration, speed)]

    solution = solve_ivp(rate, (time[0], time[-1]), [float(initial_velocity)], method="DOP853",
                         t_eval=time, rtol=ode_rtol, atol=ode_rtol * abs(initial_velocity))
    if not solution.success:
        raise RuntimeError(f"solve_ivp failed: {solution.message}")
    return solution.y[0]


@dataclass(frozen=True)
class EffectiveRadiusFit:
    """Result of :func:`fit_effective_radius` (cgs). Errors are 1 sigma."""

    radius: float
    radius_error: float
    initial_velocity: float
    initial_velocity_error: float  # 0.0 when the initial velocity was held at V[0]
    residual_rms: float
    degrees_of_freedom: int
    uncertainty_method: str


def _starting_radius(time, velocity, mass, density, temperature, gas):
    # Scan log R over the radii whose initial deceleration time M V0 / F lies between 1% and 100
    # times the time span of the data. That keeps the integrations non-stiff, and the least-squares
    # step then starts inside the right basin.
    span = time[-1] - time[0]
    radii = np.logspace(np.log10(1e-6 * MEGAPARSEC), np.log10(1e3 * MEGAPARSEC), 91)
    t_decel = mass * velocity[0] / drag_force(radii, velocity[0], density, temperature, **gas)
    candidates = radii[(t_decel > 0.01 * span) & (t_decel < 100.0 * span)]
    if candidates.size == 0:
        raise ValueError("no radius gives a deceleration time comparable to the data's span")
    misfit = [np.sum((decelerating_velocity(time, r, velocity[0], mass, density, temperature,
                                            ode_rtol=1e-8, **gas) - velocity) ** 2)
              for r in candidates]
    return float(candidates[int(np.argmin(misfit))])


def fit_effective_radius(time, velocity, mass, density, temperature, *, velocity_sigma=None,
                         fit_initial_velocity=True, radius_guess=None, **gas):
    """Fit R_eff to a decelerating clump's V(t): the method of TPC01 sec. 5.1.2.

    The model is :func:`decelerating_velocity` (dV/dt = -F_D(V, R_eff)/M, eq. 1, solve_ivp). It is
    fitted to (time, velocity) by least squares (scipy.optimize.curve_fit, trust-region
    reflective). By default the initial velocity is a nuisance parameter. With
    ``fit_initial_velocity=False`` it is held at velocity[0].

    Uncertainty: 1 sigma from the covariance of the linearised problem, (J^T J)^-1. Without
    ``velocity_sigma`` it is scaled by the residual variance SSR/(N - p) (curve_fit,
    absolute_sigma=False). With ``velocity_sigma`` (per point or scalar, cm/s), the weights are
    taken as absolute. No bootstrap is done.
    """
    time = np.asarray(time, dtype=float)
    velocity = np.asarray(velocity, dtype=float)
    if time.ndim != 1 or time.shape != velocity.shape or time.size < 3:
        raise ValueError("time and velocity must be 1-D arrays of equal length >= 3")
    mass, density = float(mass), float(density)
    # Check the gas keywords (TypeError for unknown names) before any integration.
    dynamic_viscosity(density, temperature, **gas)
    radius_scale = (float(radius_guess) if radius_guess is not None
                    else _starting_radius(time, velocity, mass, density, temperature, gas))
    velocity_scale = float(velocity[0])

    def model(t, *parameters):
        radius = parameters[0] * radius_scale
        start = parameters[1] * velocity_scale if fit_initial_velocity else velocity_scale
        return decelerating_velocity(t, radius, start, mass, density, temperature, **gas)

    initial = [1.0, 1.0] if fit_initial_velocity else [1.0]
    lower = [1e-8, 1e-8] if fit_initial_velocity else [1e-8]
    sigma = None if velocity_sigma is None else np.broadcast_to(
        np.asarray(velocity_sigma, dtype=float), velocity.shape)
    best, covariance = curve_fit(model, time, velocity, p0=initial, sigma=sigma,
                                 absolute_sigma=velocity_sigma is not None, method="trf",
                                 bounds=(lower, np.inf), diff_step=1e-6)
    residuals = velocity - model(time, *best)
    errors = np.sqrt(np.diag(covariance))
    if velocity_sigma is None:
        method = "covariance (J^T J)^-1 scaled by residual variance SSR/(N-p)"
    else:
        method = "covariance (J^T J)^-1 with absolute velocity_sigma weights"
    if fit_initial_velocity:
        start, start_error = best[1] * velocity_scale, errors[1] * velocity_scale
    else:
        start, start_error = velocity_scale, 0.0
    return EffectiveRadiusFit(
        radius=float(best[0] * radius_scale),
        radius_error=float(errors[0] * radius_scale),
        initial_velocity=float(start),
        initial_velocity_error=float(start_error),
        residual_rms=float(np.sqrt(np.mean(residuals ** 2))),
        degrees_of_freedom=int(time.size - len(initial)),
        uncertainty_method=method,
    )
