"""The centre of a group's densest part by a shrinking sphere (Power et al. 2003, MNRAS 338,
14, sec. 2.2), and the measurement that records it each step (spf.physics.GroupCore).

Start from the sphere about the group's centre of mass that holds every member; then, again and
again, shrink the radius by ``shrink`` and move the centre to the centre of mass of the members
inside. Stop before the sphere would hold fewer than ``minimum`` members: the centre is that of
the last sphere holding at least ``minimum``. A bound clump that loses a tail (or a halo whose
outskirts are disturbed) keeps its centre on its densest part, where the centre of mass of all
members would follow the tail. Open boxes only (the cluster-halo scenes); O(N) per iteration on
the members still inside.
"""

import numpy as np

SHRINK = 0.9  # radius factor per iteration: 10 % steps (Power et al. use 2.5 %; their halos
# hold 1e6 particles, a clump here 30: coarser steps lose nothing at these counts)


def shrinking_sphere(position, mass, minimum, shrink=SHRINK):
    """(centre, radius, members inside) of the last sphere holding >= ``minimum`` members."""
    if not 0.0 < shrink < 1.0:
        raise ValueError(f"shrink must lie in (0, 1), got {shrink!r}")
    n = len(mass)
    if n == 0:
        raise ValueError("shrinking_sphere: the group has no members")
    minimum = max(1, min(int(minimum), n))
    inside = np.arange(n)
    centre = (mass[:, None] * position).sum(axis=0) / mass.sum()
    d = position - centre
    radius = float(np.sqrt(np.einsum("ij,ij->i", d, d).max())) * (1.0 + 1e-12)
    while True:
        trial_radius = shrink * radius
        d = position[inside] - centre
        within = inside[np.einsum("ij,ij->i", d, d) < trial_radius * trial_radius]
        if len(within) < minimum or trial_radius <= 0.0:
            return centre, radius, inside
        m = mass[within]
        centre = (m[:, None] * position[within]).sum(axis=0) / m.sum()
        radius, inside = trial_radius, within


class GroupCoreMeasurement:
    """The shrinking-sphere centre of the particles of some groups, its velocity (mass-weighted
    over the final sphere), radius and count, every ``every`` steps."""

    role = "measurement"

    def __init__(self, spec, state):
        if state.box.periodic:
            raise ValueError("GroupCore measures open boxes only (the shrinking sphere takes "
                             "no minimum image)")
        self.spec = spec
        self.name = spec.name or "core_groups" + "_".join(str(g) for g in spec.groups)
        self.calls = 0
        self.rows = []

    def record(self, state):
        self.calls += 1
        if (self.calls - 1) % self.spec.every:
            return
        p = state.particles
        members = np.flatnonzero(np.isin(p.group, self.spec.groups))
        if members.size == 0:
            raise ValueError(f"GroupCore: no particles in groups {self.spec.groups}")
        minimum = max(self.spec.minimum_count,
                      int(np.ceil(self.spec.minimum_fraction * members.size)))
        centre, radius, inside = shrinking_sphere(p.position[members], p.mass[members], minimum,
                                                  self.spec.shrink)
        core = members[inside]
        m = p.mass[core]
        velocity = (m[:, None] * p.velocity[core]).sum(axis=0) / m.sum()
        self.rows.append((state.time, *centre, *velocity, radius, len(core), m.sum()))

    def result(self):
        a = np.array(self.rows).reshape(-1, 10)
        return {"time": a[:, 0], "centre": a[:, 1:4], "velocity": a[:, 4:7], "radius": a[:, 7],
                "count": a[:, 8].astype(np.int64), "mass": a[:, 9]}
