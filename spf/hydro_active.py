"""SPH density and forces for a subset of active particles (individual time steps).

With individual time steps (spf.individual) only the particles ending a step need new forces.
Their density, h and forces are computed exactly as the global step computes them, from the
current positions of all particles and the predicted velocities and internal energies of all
(v_j + a_j (t - t_mid,j), u_j + (du/dt)_j (t - t_mid,j), the KDK predictor at each
neighbour's own point in its step). What an inactive neighbour carries from its last force
evaluation (at t_j), and why:
- its density is *predicted* by the continuity equation, rho_j exp(-(div v)_j (t - t_j)), with
  the div v of that evaluation (as GADGET-2 and SWIFT drift it): kept unpredicted, the
  densities of a Sedov blast's inactive neighbours lag the flow and its energy error at 32^3
  was 9.1e-4, 2.5x the global step's 3.6e-4 and beyond the peer rule's 6.7e-4; predicted, 6.5e-5
  (benchmarks/results/individual_steps_sedov32.md). The cost is one more pair loop over the
  active particles' pairs (div v; the Balsara switch's when it is on);
- its smoothing length h_j (hydra's h is updated once per step of the particle from its
  previous neighbour count, so it is lagged by design), grad-h factor and Balsara factor are
  *kept*: a particle is inactive only while its own step, set by its signal speed, holds; the
  limiter and the wake-up make any particle whose neighbourhood changes fast active;
- its pressure P_j = (gamma - 1) rho_j u_j and sound speed are recomputed from the predicted
  rho_j and u_j (a cheap O(N) pass), so that an inactive particle being compressed or heated
  still pushes with its predicted pressure.

The loops (spf.density, spf.hydro) are the global step's, unchanged: they run over a pair list
in which only the active particles have rows (``neighbours.row_pairs``, found afresh at each
substep from the current positions: a Verlet-skin list of all particles would be rebuilt every
few substeps at O(N pairs), which measured half of a Sedov run's time), into scratch arrays
whose active rows are kept; the inactive rows they produce (a bare self-density, zero forces)
are discarded: O(N) per substep on top of the active particles' pairs, which keeps one copy of
each loop. Gas-only runs (spf.individual refuses collisionless particles).
"""
import numpy as np

from .density import (density_sum, exact_smoothing_lengths, grad_h_factors, hydra_update,
                      velocity_divergence_curl)
from .hydro import balsara_factor, hydro_forces
from .neighbours import kernel_lengths


def subset_forces(term, state, velocity, internal_energy, active):
    """HydroTerm.add_forces for the particles ``active`` (sorted indices) only: their h, density
    and forces into the state's rows of them; see the module docstring for the others."""
    spec = term.spec
    p = state.particles
    per_particle = state.per_particle
    n = p.n
    h = p.smoothing_length
    floor = term.floor(p)
    floor = floor if np.ndim(floor) == 0 else floor[active]
    if spec.smoothing == "hydra":
        h[active] = hydra_update(h[active], per_particle["n_neigh"][active], spec.n_sph,
                                 floor, spec.h_change_limit)
    else:
        h[active] = exact_smoothing_lengths(p.position, spec.n_sph, state.box, floor,
                                            queries=active)
    sub_offsets, sub_index = term.neighbours(state, active)
    lengths = kernel_lengths(state.box)
    density = np.empty(n)
    n_neigh = np.empty(n)
    density_dh = np.empty(n) if spec.equations == "grad_h" else None
    density_sum(p.position, p.mass, h, sub_offsets, sub_index, lengths, term.symmetrisation,
                term.kernel, density, n_neigh, spec.neighbour_count, spec.density_estimate,
                density_dh)
    p.density[active] = density[active]
    per_particle["n_neigh"][active] = n_neigh[active]
    # the densities the pair terms see: the active particles' new ones, the others predicted
    # from their last evaluation by the continuity equation (module docstring)
    since = state.since_force
    if since is None:  # every neighbour evaluated at this time (a test's direct call)
        seen = p.density
    else:
        seen = p.density * np.exp(-per_particle["div_v"] * since)
        seen[active] = density[active]
    factors = None
    if density_dh is not None:
        factors = per_particle["grad_h_factor"]
        factors[active] = grad_h_factors(h[active], p.density[active], density_dh[active])
    gamma = spec.gamma
    p.pressure = (gamma - 1.0) * seen * internal_energy
    sound_speed = np.sqrt(gamma * (gamma - 1.0) * internal_energy)
    divergence = np.empty(n)
    curl = np.empty(n)
    velocity_divergence_curl(p.position, velocity, p.mass, seen, h, sub_offsets, sub_index,
                             lengths, term.symmetrisation, term.kernel, divergence, curl, p.group,
                             spec.tc92_group)
    per_particle["div_v"][active] = divergence[active]
    balsara = None
    if spec.balsara:
        balsara = per_particle["balsara"]
        balsara[active] = balsara_factor(divergence[active], curl[active], sound_speed[active],
                                         h[active])
    acceleration = np.empty((n, 3))
    dudt = np.empty(n)
    signal_speed = np.empty(n)
    viscous = np.empty((n, 3)) if spec.split_viscosity else np.empty((0, 3))
    hydro_forces(p.position, velocity, p.mass, h, seen, p.pressure, sound_speed, balsara,
                 sub_offsets, sub_index, lengths, term.symmetrisation, term.kernel, spec.alpha,
                 spec.beta, spec.eta2, acceleration, dudt, signal_speed, viscous,
                 spec.split_viscosity, spec.viscosity_density, p.group, spec.tc92_group, factors)
    state.acceleration[active] += acceleration[active]
    if spec.adiabatic:
        state.dudt[active] += dudt[active]
    per_particle["hydro_acceleration"][active] = acceleration[active]
    if spec.split_viscosity:
        per_particle["viscous_acceleration"][active] = viscous[active]
    per_particle["signal_speed"][active] = signal_speed[active]
    per_particle["hydro_dudt"][active] = dudt[active]
    state.neighbour_pairs = int(sub_offsets[-1])
    return int(sub_offsets[-1])


def start_divergence(term, state):
    """div v of every particle at the start of an individual-step run (the first force
    evaluation is the global step's, which computes it only for the Balsara switch), into
    ``state.per_particle["div_v"]``: what the continuity prediction of the first substeps uses."""
    p = state.particles
    n = p.n
    offsets, index = term._pair_list(state, p.position, p.smoothing_length)
    divergence = np.empty(n)
    curl = np.empty(n)
    velocity_divergence_curl(p.position, p.velocity, p.mass, p.density, p.smoothing_length,
                             offsets, index, kernel_lengths(state.box), term.symmetrisation,
                             term.kernel, divergence, curl, p.group, term.spec.tc92_group)
    state.per_particle["div_v"] = divergence
