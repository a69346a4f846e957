"""Which particles a term acts on: the gas among collisionless particles.

The hydro term acts on gas only (``Particles.particle_type`` 0); collisionless particles
(type 1, dark matter) take part in gravity only, so their hydro acceleration and du/dt are zero
and they never limit the hydro time step. ``GasSubset`` is the one place that knows this: the
hydro term takes the gas's arrays from it, passes them unchanged to the numba loops (which
know nothing of species) and puts the results back.

When every particle is gas (every scene before the cluster halo) the subset is the identity:
``take`` returns the very array it is given and ``put`` does nothing, so the gas-only path does
no copying and gives the same results bit for bit. When the gas is the first N_gas particles
(as it is after the integrator's first re-sort by this term's cell order, ``full_order``),
``take`` returns views of that prefix, again without copying. Otherwise ``take`` gathers by an
index array (a copy of the gas rows, O(N_gas) per field per step: measured ~5 % of a hydro step
for 30,000 gas particles among 30,000 collisionless ones) and ``put`` scatters back.
"""

import numpy as np

from .particles import PARTICLE_TYPE_GAS


class GasSubset:
    """The gas particles of a Particles, by index (None: every particle is gas)."""

    def __init__(self, particles):
        gas = particles.particle_type == PARTICLE_TYPE_GAS
        self.n = particles.n
        self.rows = None if gas.all() else np.flatnonzero(gas)  # gas particle indices
        self.others = None if self.rows is None else np.flatnonzero(~gas)
        self.n_gas = self.n if self.rows is None else len(self.rows)
        # index: None (all gas), a slice (the gas is a prefix: views) or the rows (copies)
        if self.rows is None:
            self.index = None
        elif self.n_gas == 0 or self.rows[-1] == self.n_gas - 1:
            self.index = slice(0, self.n_gas)
        else:
            self.index = self.rows

    @property
    def all_gas(self):
        return self.index is None

    def take(self, array):
        """The gas rows of a per-particle array (the array itself when every particle is gas)."""
        return array if self.index is None else array[self.index]

    def put(self, full, values):
        """Write the gas rows ``values`` into the per-particle array ``full`` (in place)."""
        if self.index is None:
            if values is not full:
                full[...] = values
            return full
        full[self.index] = values
        return full

    def add(self, full, values):
        """full[gas] += values (in place)."""
        if self.index is None:
            full += values
        else:
            full[self.index] += values
        return full

    def expand(self, values, fill=0.0):
        """A per-particle array holding ``values`` on the gas and ``fill`` elsewhere (``values``
        itself when every particle is gas)."""
        if self.index is None:
            return values
        full = np.full((self.n,) + np.shape(values)[1:], fill, dtype=np.asarray(values).dtype)
        full[self.index] = values
        return full

    def full_order(self, gas_order):
        """A permutation of all particles from a permutation of the gas (a cell order): the gas
        in that order first, then the others in their present order; gas_order itself when
        every particle is gas."""
        if self.index is None:
            return gas_order
        return np.concatenate([self.rows[gas_order], self.others])
