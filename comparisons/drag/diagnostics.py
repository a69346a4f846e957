"""The drag mechanism's diagnostics (issue 24 item 1; definitions fixed in docs/mechanism_plan.md
before any judged run): what the hot gas around the clump does, sample by sample.

- ``HotNeighbourhood``: a measurement (registered in spf.terms.TERMS, so a scene lists it like
  any other spec) of every hot particle within ``radius`` of the clump's centre at chosen times:
  its offset from the centre, smoothing length, neighbour count and accelerations by kind
  (hydro, its viscous part, gravity; pressure = hydro - viscous).
- ``void_edge``: the radius where the stacked number density of hot particles about the clump's
  centre, over the mean density n0, first reaches EDGE_LEVEL, interpolated linearly between the
  centres of the bins.
- ``edge_state``: the median h and neighbour count of the hot particles in the two bins the
  edge lies between, over the same samples.
- ``forces_by_kind``: the acceleration by kind, averaged over every remora and every sample of
  the remora window, projected on the clump's direction of motion (positive: along it, a pull
  that keeps the remora with the clump).

Every drag scene records it (``hot_neighbourhood``) and reports ``rows`` of ``measure``.
"""

from dataclasses import dataclass

import numpy as np

from spf import terms as spf_terms

from ..common import checks
from . import analysis
from . import run_checks
from . import setup

EDGE_LEVEL = 0.5  # n/n0 at the void's edge: half the mean density, the midpoint between the
# empty void (0) and the undisturbed medium (1); docs/mechanism_plan.md fixed it before the runs
KINDS = ("hydro", "viscous", "gravity")  # as recorded; "pressure" = hydro - viscous
MEANS = ("kernel", "arithmetic", "geometric", "harmonic")  # each one's nominal 2 h_ij
ACCELERATION_KEYS = {"hydro": "hydro_acceleration", "viscous": "viscous_acceleration",
                     "gravity": "gravity_acceleration"}


@dataclass(frozen=True)
class HotNeighbourhood:
    """Measurement: every particle outside ``group`` within ``radius`` of the group's centre at
    the first step at or after each of ``times``: offset from the centre, h, neighbour count
    and the accelerations of ACCELERATION_KEYS (the Hydro term needs ``split_viscosity``)."""

    group: int
    times: tuple
    radius: float
    name: str = "hot_neighbourhood"

    def __post_init__(self):
        if not self.radius > 0.0:
            raise ValueError(f"HotNeighbourhood.radius must be > 0, got {self.radius!r}")


class HotNeighbourhoodMeasurement:
    """spf measurement of HotNeighbourhood; O(N) per sample."""

    role = spf_terms.MEASUREMENT

    def __init__(self, spec, state):
        self.spec = spec
        self.name = spec.name
        self.times = sorted(float(t) for t in spec.times)
        self.rows = []

    def record(self, state):
        if not self.times or state.time < self.times[0]:
            return
        while self.times and state.time >= self.times[0]:
            self.times.pop(0)
        missing = [key for key in (*ACCELERATION_KEYS.values(), "n_neigh")
                   if key not in state.per_particle]
        if missing:
            raise ValueError(f"HotNeighbourhood needs {', '.join(missing)}: list Hydro (with "
                             "split_viscosity=True) and Gravity before it")
        p = state.particles
        periodic = state.box.periodic
        lengths = state.box.lengths if periodic else None
        members = p.group == self.spec.group
        centre = spf_terms.minimum_image_centre(p.position[members], p.mass[members], lengths,
                                                periodic)
        velocity = ((p.mass[members, None] * p.velocity[members]).sum(axis=0)
                    / p.mass[members].sum())
        others = np.flatnonzero(~members)
        d = p.position[others] - centre
        if periodic:
            d -= lengths * np.round(d / lengths)
        inside = np.einsum("ij,ij->i", d, d) < self.spec.radius ** 2
        near, d = others[inside], d[inside]
        row = {"time": state.time, "centre": centre, "velocity": velocity, "ids": p.ids[near],
               "offset": d, "h": p.smoothing_length[near],
               "n_neigh": np.asarray(state.per_particle["n_neigh"])[near],
               "n_others": int(others.size)}
        for kind, key in ACCELERATION_KEYS.items():
            row[kind] = np.array(state.per_particle[key][near])
        self.rows.append(row)

    def result(self):
        """Arrays over the S samples: time, centre, velocity (S, 3), n_others; and per particle
        of sample k at offsets[k]:offsets[k + 1]: ids, offset (3), h, n_neigh, and one (3)
        array per KINDS."""
        sizes = [len(row["ids"]) for row in self.rows]
        out = {"offsets": np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
               "time": np.array([row["time"] for row in self.rows]),
               "centre": np.array([row["centre"] for row in self.rows]).reshape(-1, 3),
               "velocity": np.array([row["velocity"] for row in self.rows]).reshape(-1, 3),
               "n_others": np.array([row["n_others"] for row in self.rows], dtype=np.int64)}
        for key, width in (("ids", 0), ("offset", 3), ("h", 0), ("n_neigh", 0),
                           *((kind, 3) for kind in KINDS)):
            parts = [row[key] for row in self.rows]
            shape = (-1, width) if width else (-1,)
            out[key] = (np.concatenate(parts).reshape(shape) if parts
                        else np.zeros((0, width) if width else 0))
        return out


spf_terms.TERMS[HotNeighbourhood] = HotNeighbourhoodMeasurement


def sample(record, k):
    """Slice of the per-particle arrays of sample k."""
    return slice(record["offsets"][k], record["offsets"][k + 1])


@dataclass(frozen=True)
class DensityProfile:
    """n/n0 of the hot particles about the clump's centre, stacked over samples, per radial bin
    (edges ``bins``), with the counts behind it."""

    bins: np.ndarray
    counts: np.ndarray
    expected: np.ndarray  # counts a uniform medium at n0 would give over the same samples
    n_over_n0: np.ndarray


def density_profile(record, samples, bins, box_volume):
    """The stacked profile over the sample indices ``samples`` (n0 = the others over the box
    volume, sample by sample)."""
    bins = np.asarray(bins, dtype=float)
    counts = np.zeros(len(bins) - 1)
    expected = np.zeros(len(bins) - 1)
    shell = 4.0 / 3.0 * np.pi * np.diff(bins ** 3)
    for k in samples:
        r = np.linalg.norm(record["offset"][sample(record, k)], axis=1)
        counts += np.histogram(r, bins)[0]
        expected += shell * record["n_others"][k] / box_volume
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = counts / expected
    return DensityProfile(bins, counts, expected, ratio)


def void_edge(profile, level=EDGE_LEVEL):
    """(the radius where n/n0 first reaches ``level``, linear between bin centres; j, the first
    bin at or above it); (nan, -1) when it never does. A profile already at ``level`` in its
    first bin has no void: its edge is that bin's centre."""
    centres = 0.5 * (profile.bins[1:] + profile.bins[:-1])
    ratio = profile.n_over_n0
    above = np.flatnonzero(ratio >= level)
    if not len(above):
        return float("nan"), -1
    j = int(above[0])
    if j == 0:
        return float(centres[0]), 0
    r0, r1, y0, y1 = centres[j - 1], centres[j], ratio[j - 1], ratio[j]
    return float(r0 + (level - y0) / (y1 - y0) * (r1 - r0)), j


def edge_state(record, samples, bins, j):
    """(median h, median neighbour count, particle-samples) of the hot particles at the edge:
    in bins j - 1 and j of ``bins``, the two the edge was interpolated between (void_edge's j),
    over the samples; nans when none is there. (Bin j - 1 alone, the one the edge falls in half
    the time, can be empty at a sharp edge.)"""
    h, n = [], []
    lo, hi = bins[max(j - 1, 0)], bins[j + 1]
    for k in samples:
        s = sample(record, k)
        r = np.linalg.norm(record["offset"][s], axis=1)
        inside = (r >= lo) & (r < hi)
        h.append(record["h"][s][inside])
        n.append(record["n_neigh"][s][inside])
    h, n = np.concatenate(h) if h else np.zeros(0), np.concatenate(n) if n else np.zeros(0)
    if not len(h):
        return float("nan"), float("nan"), 0
    return float(np.median(h)), float(np.median(n)), int(len(h))


def forces_by_kind(record, samples, ids):
    """{kind: mean acceleration along the clump's direction of motion} over every particle of
    ``ids`` at every sample of ``samples`` where it was recorded, kinds KINDS plus "pressure"
    (hydro - viscous), and "n" (the particle-samples averaged); nans when there are none."""
    wanted = np.asarray(sorted(ids), dtype=np.int64)
    sums = {kind: 0.0 for kind in KINDS}
    n = 0
    for k in samples:
        s = sample(record, k)
        speed = np.linalg.norm(record["velocity"][k])
        if not len(wanted) or speed == 0.0:
            continue
        direction = record["velocity"][k] / speed
        chosen = np.isin(record["ids"][s], wanted)
        for kind in KINDS:
            sums[kind] += float((record[kind][s][chosen] @ direction).sum())
        n += int(chosen.sum())
    if n == 0:
        return {**{kind: float("nan") for kind in (*KINDS, "pressure")}, "n": 0}
    out = {kind: sums[kind] / n for kind in KINDS}
    out["pressure"] = out["hydro"] - out["viscous"]
    out["n"] = n
    return out


def radial_medians(record, samples, bins, key):
    """The median of per-particle ``key`` (h or n_neigh) in each radial bin about the centre,
    over the samples; nan in an empty bin."""
    r = np.concatenate([np.linalg.norm(record["offset"][sample(record, k)], axis=1)
                        for k in samples]) if len(samples) else np.zeros(0)
    values = (np.concatenate([record[key][sample(record, k)] for k in samples])
              if len(samples) else np.zeros(0))
    which = np.digitize(r, bins) - 1
    return np.array([np.median(values[which == j]) if np.any(which == j) else np.nan
                     for j in range(len(bins) - 1)])


def hot_neighbourhood(p):
    """The hot particles around the clump at the neighbourhood record's times and radius
    (the Hydro term must split the viscosity: setup.hydro(p, split_viscosity=True))."""
    spec = setup.neighbourhood(p)
    return HotNeighbourhood(setup.CLUMP, spec.times, spec.radius)


def edge_bins():
    """Radial bins about the clump centre: the neighbourhood record's (4 kpc), from the centre."""
    return np.concatenate([[0.0], np.asarray(setup.CORRELATION_BINS_KPC) * setup.KPC])


def steady_samples(record, p):
    """Indices of the samples after the start-up transient (``p.transient_fraction``)."""
    return np.flatnonzero(record["time"] >= p.transient_fraction * p.t_end)


def measure(result, p, h_clump, h_hot):
    """The diagnostics of one run (dict; lengths in Mpc) from its hot_neighbourhood record, the
    measured h of the clump and of the unperturbed medium, and the run's remoras."""
    record = result.records["hot_neighbourhood"]
    samples = steady_samples(record, p)
    bins = edge_bins()
    profile = density_profile(record, samples, bins, p.box_mpc ** 3)
    edge, first = void_edge(profile)
    h_edge, n_edge, at_edge = (edge_state(record, samples, bins, first)
                               if first >= 0 else (float("nan"), float("nan"), 0))
    nominal = {name: 2.0 * analysis.pair_length(h_hot, h_clump, name) for name in MEANS}
    _, count = run_checks.remora_measurement(result, p, h_clump, h_hot, p.transient_fraction)
    window = range(count.window.first, count.window.last + 1) if count is not None else ()
    forces = forces_by_kind(record, window, count.ids if count is not None else ())
    return {"edge_mpc": edge, "nominal_2hij_mpc": nominal, "h_edge_mpc": h_edge,
            "n_neigh_edge": n_edge, "particles_at_edge": at_edge, "forces": forces,
            "remoras": len(count.ids) if count is not None else 0, "h_hot_mpc": h_hot}


def rows(d, p):
    """The info rows of ``measure``'s dict."""
    kpc = setup.KPC
    edge, h_hot = d["edge_mpc"], d["h_hot_mpc"]
    out = [
        checks.info("void edge", edge / kpc, "kpc",
                    "stacked n/n0 of hot particles about the clump centre after the transient, "
                    f"first reaching {EDGE_LEVEL:g} (docs/mechanism_plan.md)"),
        checks.info("void edge / 2 h_hot", edge / (2.0 * h_hot), "",
                    "h_hot: the unperturbed medium's (median > 0.5 Mpc from the clump)"),
        *(checks.info(f"void edge / 2 h_ij ({name})", edge / d["nominal_2hij_mpc"][name], "",
                      f"nominal {name} h_ij of the unperturbed h_hot and h_clump "
                      f"(2 h_ij = {d['nominal_2hij_mpc'][name] / kpc:.1f} kpc)")
          for name in MEANS),
        checks.info("hot h at the void edge", d["h_edge_mpc"] / kpc, "kpc",
                    f"median over the {d['particles_at_edge']} particle-samples in the two "
                    "bins about the edge"),
        checks.info("hot h at the void edge / h_hot", d["h_edge_mpc"] / h_hot, "",
                    f"the medium's floor / h_hot = "
                    f"{setup.medium_h_floor(p) / h_hot:.3g}"),
        checks.info("hot neighbour count at the void edge", d["n_neigh_edge"], "particles",
                    f"median in the same bin; N_SPH = {p.n_sph}"),
    ]
    forces = d["forces"]
    for kind in ("pressure", "viscous", "gravity"):
        out.append(checks.info(
            f"remora force along the motion: {kind}", forces[kind], "(km/s)^2/Mpc",
            f"mean over all {d['remoras']} remoras x the window's samples "
            f"({forces['n']} particle-samples); > 0 pulls along with the clump"))
    return out
