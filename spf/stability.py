"""The per-step health check of the state: NaN or inf anywhere, or a negative internal energy,
stops the run at the step it appears (``spf.errors.NumericalBreakdown``).

One fused, serial pass over the particles reads the nine numbers a particle carries that the
next step depends on (x, v, u, rho, h) and returns the first bad one, so the cost is one read of
the state: ~4 ns per particle, against ~6 us per particle for a step (Sod at resolution 32)
(the integrator's docstring gives the measured ratio). Serial on purpose: the first bad index
must not depend on the thread count, and the pass is memory-bound anyway.
"""

import numpy as np
from numba import njit

from .errors import NumericalBreakdown

# What ``first_bad_value`` found, by code (0: nothing wrong).
QUANTITIES = {1: "position", 2: "velocity", 3: "internal_energy", 4: "density",
              5: "smoothing_length", 6: "internal_energy"}
NEGATIVE_ENERGY = 6  # the code of a finite but negative internal energy


@njit(cache=True)
def first_bad_value(position, velocity, internal_energy, density, smoothing_length):
    """(code, particle) of the first non-finite value in particle order, or of the first
    negative internal energy; (0, -1) when the state is sound.

    ``x - x == 0`` is False exactly for NaN and +-inf, so one subtraction tests finiteness.
    """
    n = position.shape[0]
    for i in range(n):
        for k in range(3):
            x = position[i, k]
            if not x - x == 0.0:
                return 1, i
        for k in range(3):
            x = velocity[i, k]
            if not x - x == 0.0:
                return 2, i
        u = internal_energy[i]
        if not u - u == 0.0:
            return 3, i
        x = density[i]
        if not x - x == 0.0:
            return 4, i
        x = smoothing_length[i]
        if not x - x == 0.0:
            return 5, i
        if u < 0.0:
            return NEGATIVE_ENERGY, i
    return 0, -1


def check_state(state, when="after the step"):
    """Raise NumericalBreakdown naming the particle (index and id), the quantity, its value, how
    many particles share the fault, the step and the time; return None if the state is sound."""
    p = state.particles
    code, index = first_bad_value(p.position, p.velocity, p.internal_energy, p.density,
                                  p.smoothing_length)
    if code == 0:
        return None
    quantity = QUANTITIES[code]
    value = getattr(p, quantity)[index]
    if code == NEGATIVE_ENERGY:
        affected = int(np.count_nonzero(p.internal_energy < 0.0))
        what = f"internal_energy of particle {index} (id {int(p.ids[index])}) went negative"
    else:
        array = getattr(p, quantity)
        bad = ~np.isfinite(array)
        affected = int(np.count_nonzero(bad.any(axis=1) if bad.ndim == 2 else bad))
        what = f"{quantity} of particle {index} (id {int(p.ids[index])}) is not finite"
    message = (f"numerical breakdown at step {state.step}, t = {state.time:.6g} ({when}): {what}: "
               f"{np.asarray(value).tolist()} ({affected} of {p.n} particles affected)")
    raise NumericalBreakdown(message, quantity=quantity, particle=int(index),
                             particle_id=int(p.ids[index]), step=state.step,
                             time=float(state.time))


# Energy-conserving runs (adiabatic hydro only: no gravity, constraints or damping): the pair-
# symmetric equations conserve K + U exactly in continuous time (Monaghan 1992 sec. 3) and the
# KDK error at the default step controls is below 1 % of it (the Sedov and noisy-glass drift
# rows); a total energy twice its initial value is a runaway, not an integration error, even
# while every number is still finite (issue 10: too large a Courant factor heats the gas
# exponentially and the run crawls on with ever shorter steps).
ENERGY_RUNAWAY_FACTOR = 2.0


def total_energy(particles):
    """K + U = sum m (u + v^2 / 2)."""
    return float(_energy_sum(particles.mass, particles.internal_energy, particles.velocity))


@njit(cache=True)
def _energy_sum(mass, internal_energy, velocity):
    """sum m (u + v^2 / 2) in one pass (the runaway check runs it at every (sub)step)."""
    total = 0.0
    for i in range(mass.shape[0]):
        v2 = velocity[i, 0] ** 2 + velocity[i, 1] ** 2 + velocity[i, 2] ** 2
        total += mass[i] * (internal_energy[i] + 0.5 * v2)
    return total


def check_energy(state, initial_energy):
    """Raise NumericalBreakdown if the total energy exceeds ENERGY_RUNAWAY_FACTOR times its
    initial value, naming the particle with the largest specific energy."""
    p = state.particles
    energy = total_energy(p)
    if not energy > ENERGY_RUNAWAY_FACTOR * initial_energy:
        return energy
    specific = p.internal_energy + 0.5 * np.einsum("ij,ij->i", p.velocity, p.velocity)
    index = int(np.argmax(specific))
    message = (f"numerical breakdown at step {state.step}, t = {state.time:.6g}: the total "
               f"energy K + U = {energy:.6g} is {energy / initial_energy:.3g} times its initial "
               f"{initial_energy:.6g} in an energy-conserving run (a runaway); the largest "
               f"specific energy is particle {index}'s (id {int(p.ids[index])}): "
               f"u = {p.internal_energy[index]:.3g}, |v| = "
               f"{float(np.linalg.norm(p.velocity[index])):.3g}")
    raise NumericalBreakdown(message, quantity="total energy", particle=index,
                             particle_id=int(p.ids[index]), step=state.step,
                             time=float(state.time))
