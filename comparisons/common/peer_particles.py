"""The initial particles a peer code ran from (reference/peers), as spf Particles."""

import numpy as np

from reference import peers
from spf.particles import Box, Particles

INITIAL_PARTICLES = ("glass", "peer")  # a scene's own glass, or the peer runs' particles


def peer_problems(problem, resolution):
    """Why initial_particles='peer' cannot be had at this resolution ([] if it can)."""
    if peers.initial_path(problem, resolution) is not None:
        return []
    known = sorted(r for p, r in peers.INITIAL if p == problem)
    return [f"initial_particles='peer' needs the peer runs' particles, which exist for {problem} "
            f"at resolution {', '.join(map(str, known)) or 'none'}, not {resolution}"]


def peer_initial_particles(problem, resolution, group=None, group_names=None):
    """(particles, box) of the stored initial state of the peer runs of ``problem`` at
    ``resolution``; ValueError naming what exists when there is none. ``group`` maps the
    positions to a group tag per particle (e.g. Sod's left and right states)."""
    path = peers.initial_path(problem, resolution)
    if path is None:
        known = sorted(r for p, r in peers.INITIAL if p == problem)
        raise ValueError(f"initial_particles='peer' needs the peer runs' particles, which exist "
                         f"for {problem} at resolution {', '.join(map(str, known)) or 'none'}, "
                         f"not {resolution}")
    state = peers.load(path)
    n = len(state["mass"])
    tags = (np.zeros(n, dtype=np.int32) if group is None
            else np.asarray(group(state["position"]), dtype=np.int32))
    particles = Particles(state["position"], state["velocity"], state["mass"],
                          state["internal_energy"], smoothing_length=state["smoothing_length"],
                          ids=state["ids"].astype(np.int64), group=tags,
                          group_names=dict(group_names or {}))
    return particles, Box(tuple(state["box"]))
