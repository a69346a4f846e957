"""The force terms, constraints and measurements a scene can switch on.

A scene's ``physics(p)`` returns a list of these frozen specs; ``spf.integrator.run`` builds one
implementation per spec from ``spf.terms.TERMS`` and the step loop calls only those. Defaults are
the paper's hydra settings where the paper gives them, and a careful practitioner's choice where it
is silent (marked "inferred"); the run records every value.
"""

from dataclasses import dataclass, field

import numpy as np

from .centres import SHRINK
from .density import DENSITY_ESTIMATES, NEIGHBOUR_COUNTS
from .hydro import EQUATIONS, VISCOSITY_DENSITIES
from .kernels import kernel_id
from .symmetrisation import symmetrisation_id


@dataclass(frozen=True)
class Hydro:
    """SPH hydrodynamics: density, smoothing lengths, pressure and viscous forces, of the gas
    (particle_type 0); collisionless particles take part in gravity only (spf.species).

    symmetrisation: kernel | arithmetic (paper default) | harmonic | geometric.
    smoothing: ``hydra`` (Thacker et al. 2000 per-step update) or ``exact`` (count solve).
    n_sph: target neighbours inside 2h (52 reproduces the paper's h_hot, see docs/design.md).
    alpha, beta: Monaghan viscosity (1, 2: the standard values; the paper does not print them).
    eta2: the 0.01 h_ij^2 softening of mu_ij (Monaghan 1992).
    courant: dt <= courant h_i / v_sig,i (0.3, inferred; hydra's own factor is unpublished).
    energy_factor: dt <= energy_factor u_i/|du_i/dt| where u falls (keeps u > 0; inferred);
        inf switches this limit off.
    adiabatic: False holds u fixed (isothermal relaxation of glasses and clumps).
    neighbour_skin: the pair list is built to 2h (1 + skin) and reused while the particles'
        motion stays inside the skin (0 rebuilds every step; results agree to round-off).

    Choices the paper does not state (defaults: spf's original ones, which hydra's own are
    believed to be):
    neighbour_count: N_neigh of the h update, i included: ``support`` (particles within 2 h_i)
        or ``interacting`` (pairs with W_ij > 0 under the run's symmetrisation).
    density_estimate: ``symmetrised`` (rho_i = sum_j m_j W_ij, the paper's eq. 2 read with the
        force symmetrisation) or ``gather`` (rho_i = sum_j m_j W(r_ij, h_i)).
    viscosity_density: rhobar_ij in Pi_ij: ``arithmetic`` (rho_i + rho_j)/2 (Monaghan 1992),
        ``geometric`` sqrt(rho_i rho_j) or ``harmonic`` 2 rho_i rho_j/(rho_i + rho_j).
    tc92_group: with kernel ``cubic_spline_tc92``, -1 applies the Thomas & Couchman gradient to
        every pair; a group tag g >= 0 (Particles.group) only to pairs with both particles in
        group g, every other pair taking the plain M4 gradient.
    equations: ``hydra`` (the pair kernel W_ij in the pressure terms, Thacker et al. 2000: no
        grad-h terms) or ``grad_h`` (each particle's own kernel with its grad-h factor, the
        form of modern codes such as SWIFT's minimal SPH; spf.hydro).

    Experiments on how h responds (off by default; spf.density):
    h_min_groups: ((group tag, floor), ...): these groups' particles take this floor instead of
        h_min (a medium's floor changed while a clump in it keeps h_min).
    h_change_limit: the largest fractional change of h in one hydra update, h_new / h_old kept
        within [1 / (1 + limit), 1 + limit] before the floor; inf (the default) leaves Thacker
        et al.'s relaxation as it is. ``smoothing = "hydra"`` only.
    """

    symmetrisation: str = "arithmetic"
    kernel: str = "cubic_spline"
    n_sph: int = 52
    smoothing: str = "hydra"
    h_min: float = 0.0
    alpha: float = 1.0
    beta: float = 2.0
    eta2: float = 0.01
    balsara: bool = False
    gamma: float = 5.0 / 3.0
    courant: float = 0.3
    energy_factor: float = 0.5
    adiabatic: bool = True
    split_viscosity: bool = False
    neighbour_skin: float = 0.1
    neighbour_count: str = "support"
    density_estimate: str = "symmetrised"
    viscosity_density: str = "arithmetic"
    tc92_group: int = -1
    equations: str = "hydra"
    h_min_groups: tuple = ()
    h_change_limit: float = float("inf")

    def __post_init__(self):
        symmetrisation_id(self.symmetrisation)
        kernel_id(self.kernel)
        for name, valid in (("neighbour_count", NEIGHBOUR_COUNTS),
                            ("density_estimate", DENSITY_ESTIMATES),
                            ("viscosity_density", VISCOSITY_DENSITIES),
                            ("equations", EQUATIONS)):
            if getattr(self, name) not in valid:
                raise ValueError(f"unknown Hydro.{name} {getattr(self, name)!r}; valid: "
                                 f"{', '.join(valid)}")
        if (isinstance(self.tc92_group, bool) or not isinstance(self.tc92_group, (int, np.integer))
                or self.tc92_group < -1):
            raise ValueError(f"Hydro.tc92_group must be -1 (every pair) or a group tag >= 0, "
                             f"got {self.tc92_group!r}")
        if self.tc92_group >= 0 and self.kernel != "cubic_spline_tc92":
            raise ValueError(f"Hydro.tc92_group = {self.tc92_group} selects where the Thomas & "
                             f"Couchman gradient applies; it needs kernel 'cubic_spline_tc92', "
                             f"got {self.kernel!r}")
        if self.equations == "grad_h" and self.tc92_group >= 0:
            raise ValueError("Hydro.equations = 'grad_h' uses each particle's own kernel, which "
                             "has no pair to restrict the Thomas & Couchman gradient to: use "
                             "tc92_group = -1")
        if self.smoothing not in ("hydra", "exact"):
            raise ValueError(f"unknown smoothing {self.smoothing!r}; valid: hydra, exact")
        if not (int(self.n_sph) == self.n_sph and self.n_sph >= 2):
            raise ValueError(f"n_sph must be an integer >= 2, got {self.n_sph!r}")
        for entry in self.h_min_groups:
            if (len(entry) != 2 or isinstance(entry[0], bool)
                    or not isinstance(entry[0], (int, np.integer)) or entry[0] < 0
                    or not float(entry[1]) >= 0.0):
                raise ValueError("Hydro.h_min_groups must hold (group tag >= 0, floor >= 0) "
                                 f"pairs, got {entry!r}")
        if not self.h_change_limit > 0.0:
            raise ValueError(f"Hydro.h_change_limit must be > 0 (inf: no limit), got "
                             f"{self.h_change_limit!r}")
        if np.isfinite(self.h_change_limit) and self.smoothing != "hydra":
            raise ValueError(f"Hydro.h_change_limit = {self.h_change_limit!r} limits the hydra "
                             f"update of h; smoothing {self.smoothing!r} has none")
        for name in ("h_min", "alpha", "beta", "eta2"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"Hydro.{name} must be >= 0, got {getattr(self, name)!r}")
        if not self.gamma > 1.0:
            raise ValueError(f"Hydro.gamma must be > 1, got {self.gamma!r}")
        if not 0.0 <= self.neighbour_skin <= 1.0:
            raise ValueError(f"Hydro.neighbour_skin must be in [0, 1], got {self.neighbour_skin!r}")
        # Above ~1 an explicit step outruns the signal across h and the run is expected to
        # break down; such values are allowed for the stability stress tier, which shows it.
        if not (0.0 < self.courant < float("inf")):
            raise ValueError(f"Hydro.courant must be positive and finite, got {self.courant!r}")
        if not self.energy_factor > 0.0:
            raise ValueError(f"Hydro.energy_factor must be > 0 (inf switches the limit off), "
                             f"got {self.energy_factor!r}")


@dataclass(frozen=True)
class Gravity:
    """Self-gravity of all particles through ``spf.gravity.accelerations``.

    background_group: None (every pair), or a group tag (Particles.group) whose pairs among
    themselves are left out, every pair with another particle kept (method "p3m" only): a
    uniform medium whose self-gravity the problem does not need, e.g. one whose Jeans length
    exceeds the box.
    """

    softening: float
    method: str = "direct"
    softening_kernel: str = "plummer"
    G: float = 1.0
    options: dict = field(default_factory=dict)
    background_group: int = None

    def __post_init__(self):
        if not self.softening >= 0.0:
            raise ValueError(f"Gravity.softening must be >= 0, got {self.softening!r}")
        if self.background_group is not None and self.method != "p3m":
            raise ValueError(f"Gravity.background_group needs method 'p3m', got "
                             f"{self.method!r}")


@dataclass(frozen=True)
class GroupRepulsion:
    """Short-range repulsion among a group's particles (Tittley et al. 2001 set 6; spf.repulsion)."""

    group: int
    length: float
    G: float = 1.0
    strength: float = 1.0

    def __post_init__(self):
        if not self.length > 0.0:
            raise ValueError(f"GroupRepulsion.length must be > 0, got {self.length!r}")


@dataclass(frozen=True)
class ConstantVelocity:
    """Hold the centre-of-mass velocity of a group at ``velocity`` after every kick.

    The momentum the constraint injects is accumulated (``RunResult.constraint_impulse``) so that
    momentum budgets close.
    """

    group: int
    velocity: tuple

    def __post_init__(self):
        if len(self.velocity) != 3:
            raise ValueError(f"ConstantVelocity.velocity needs 3 components, got {self.velocity!r}")


@dataclass(frozen=True)
class Damping:
    """Velocity damping dv/dt = -v / timescale (applied exactly per half-kick), to relax ICs."""

    timescale: float
    group: int = None

    def __post_init__(self):
        if not self.timescale > 0.0:
            raise ValueError(f"Damping.timescale must be > 0, got {self.timescale!r}")


@dataclass(frozen=True)
class GroupForce:
    """Measurement: total force of a term ("hydro", "viscous" or "gravity") on a group per step."""

    group: int
    term: str = "hydro"
    name: str = None


@dataclass(frozen=True)
class Conservation:
    """Measurement: total momentum, kinetic and thermal energy per step."""

    name: str = "conservation"


@dataclass(frozen=True)
class Track:
    """Measurement: position, velocity and hydro/viscous accelerations of chosen particle ids."""

    ids: tuple
    name: str = "track"


@dataclass(frozen=True)
class GroupMotion:
    """Measurement: a group's centre of mass (minimum image about one member in periodic boxes),
    centre-of-mass velocity, half-mass and rms radius, each step."""

    group: int
    name: str = None


@dataclass(frozen=True)
class Samples:
    """Measurement: copies of the particles at the first step at or after each of ``times``."""

    times: tuple
    name: str = "samples"


@dataclass(frozen=True)
class GroupNeighbourhood:
    """Measurement: the other particles around a group, at the first step at or after each of
    ``times``.

    Each sample holds the group's centre of mass (minimum image in a periodic box) and its mean
    velocity; the ids, positions and velocities relative to them of every particle of another
    group within ``radius`` of the centre; and the number of (member, other) pairs in each
    distance bin of ``bins`` (edges, ascending), the raw counts of a cross-correlation function
    (Tittley et al. 2001 Fig. 6) that can be stacked over samples.
    """

    group: int
    times: tuple
    radius: float
    bins: tuple
    name: str = "neighbourhood"

    def __post_init__(self):
        if not self.radius > 0.0:
            raise ValueError(f"GroupNeighbourhood.radius must be > 0, got {self.radius!r}")
        if len(self.bins) < 2 or any(b <= a for a, b in zip(self.bins, self.bins[1:])):
            raise ValueError("GroupNeighbourhood.bins must be at least two ascending edges, "
                             f"got {self.bins!r}")


@dataclass(frozen=True)
class GroupCore:
    """Measurement: the centre of the densest part of the particles of ``groups`` by a shrinking
    sphere (Power et al. 2003; spf.centres), its velocity, radius and count, every ``every``
    steps. The sphere shrinks by ``shrink`` per iteration and stops before it would hold fewer
    than max(minimum_count, minimum_fraction x members). Open boxes only."""

    groups: tuple
    minimum_count: int = 1
    minimum_fraction: float = 0.5
    shrink: float = SHRINK
    every: int = 1
    name: str = None

    def __post_init__(self):
        if not self.groups:
            raise ValueError("GroupCore.groups must name at least one group tag")
        if not 0.0 <= self.minimum_fraction <= 1.0:
            raise ValueError(f"GroupCore.minimum_fraction must lie in [0, 1], got "
                             f"{self.minimum_fraction!r}")
        if not 0.0 < self.shrink < 1.0:
            raise ValueError(f"GroupCore.shrink must lie in (0, 1), got {self.shrink!r}")
        if not (int(self.every) == self.every and self.every >= 1):
            raise ValueError(f"GroupCore.every must be a whole number >= 1, got {self.every!r}")
