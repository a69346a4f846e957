"""Scene ``drag_mechanism``: set 5's clump held at constant velocity, as drag_fixed runs it, with
the diagnostics of the drag mechanism recorded (issue 24 items 1-3; docs/mechanism_plan.md).

Each run measures what drag_fixed measures (the drag, R_eff, h_ij, remoras, the shell; here
every row is info: drag_fixed judges them) and, from the hot particles around the clump
(comparisons.drag.diagnostics), the void's edge and its ratio to each mean's nominal 2 h_ij
and to 2 h_hot, the hot h and neighbour count at the edge, and the forces by kind on the
remoras. Its cases (comparisons.drag.cases.mechanism_tiers) are the h-response settings and the
engine options the ablation had not tried (eta^2, the Balsara switch), each in all four means
and three realisations; the report companion (comparisons.report_hooks.drag_mechanism) applies
the pinning rule fixed before the runs.

A separate scene, not rows added to drag_fixed, because drag_fixed's run code is hashed with
its stored runs: recording the diagnostics there would remake all of its and drag_decelerating's
runs (about 8.6 h of run time, benchmarks/results/drag_speed.md) for claims that concern set 5.
"""

from dataclasses import dataclass, replace

import numpy as np

from spf.physics import Hydro

from ..common import checks
from ..common.parameters import parameter
from ..drag import analysis
from ..drag import diagnostics
from ..drag import run_checks
from ..drag import setup
from . import drag_fixed

NAME = "drag_mechanism"
DESCRIPTION = ("set 5's fixed-velocity clump with the mechanism's diagnostics: the hot gas's "
               "void edge, h and neighbour count there, remora forces by kind (issue 24)")
MEANS = ("kernel", "arithmetic", "geometric", "harmonic")


@dataclass(frozen=True)
class Params(drag_fixed.Params):
    eta2: float = parameter(Hydro.eta2, "softening of mu_ij in the viscosity, in units of "
                            "h_ij^2 (Monaghan 1992)", minimum=0.0)
    balsara: bool = parameter(False, "Balsara (1995) switch on the viscosity")


initial_conditions = drag_fixed.initial_conditions
case_is_judged = drag_fixed.case_is_judged
parameter_problems, cost, box = drag_fixed.parameter_problems, drag_fixed.cost, drag_fixed.box
reference = drag_fixed.reference


def hot_neighbourhood(p):
    """The hot particles around the clump at the neighbourhood record's times and radius."""
    spec = setup.neighbourhood(p)
    return diagnostics.HotNeighbourhood(setup.CLUMP, spec.times, spec.radius)


def physics(p):
    hydro = replace(setup.hydro(p, split_viscosity=True), eta2=p.eta2, balsara=p.balsara)
    return [hydro, setup.gravity(p), *setup.repulsion(p), setup.constraint(p),
            *setup.measurements(), setup.neighbourhood(p), hot_neighbourhood(p)]


def figure(result, p, out_dir):
    """drag_fixed's top row (temperature, flow, correlation), and below it the hot gas about
    the clump after the transient: n/n0 with the void edge and each mean's nominal 2 h_ij, the
    median h / h_hot with the floor, the median neighbour count with N_SPH."""
    from ..drag.figures import drag_figure

    s = drag_fixed.summary(result, p)
    d = measure(result, p, s)
    record = result.records["hot_neighbourhood"]
    samples = steady_samples(record, p)
    bins = edge_bins()
    r_kpc = 0.5 * (bins[1:] + bins[:-1]) / setup.KPC

    def bottom(axes):
        profile = diagnostics.density_profile(record, samples, bins, p.box_mpc ** 3)
        panels = ((axes[0], profile.n_over_n0, "n / n0 of hot particles", diagnostics.EDGE_LEVEL),
                  (axes[1], diagnostics.radial_medians(record, samples, bins, "h")
                   / s["h_hot_mpc"], "median h / h_hot", p.h_min_kpc * setup.KPC / s["h_hot_mpc"]),
                  (axes[2], diagnostics.radial_medians(record, samples, bins, "n_neigh"),
                   "median neighbour count", p.n_sph))
        for ax, values, label, level in panels:
            ax.plot(r_kpc, values, "k-", lw=1.2)
            ax.axhline(level, color="0.5", ls=":", lw=0.8)
            ax.axvline(d["edge_mpc"] / setup.KPC, color="C3", lw=1.0, label="void edge")
            for k, name in enumerate(MEANS):
                ax.axvline(d["nominal_2hij_mpc"][name] / setup.KPC, color=f"C{k}", ls="--",
                           lw=0.8, label=f"2 h_ij {name} (nominal)")
            ax.set(xlabel="r from the clump centre [kpc]", ylabel=label, xlim=(0, 300))
        axes[0].legend(fontsize=7)
        axes[0].set_title("(a) the hot gas's void, stacked after the transient")
        axes[1].set_title("(b) hot h against distance (dotted: the h floor)")
        axes[2].set_title("(c) hot neighbour count (dotted: N_SPH)")

    return drag_figure(result, p, physics(p), out_dir, bottom=bottom)


def steady_samples(record, p):
    """Indices of the samples after the start-up transient (the drag average's)."""
    return np.flatnonzero(record["time"] >= p.transient_fraction * p.t_end)


def edge_bins():
    """Radial bins about the clump centre: the neighbourhood record's (4 kpc), from the centre."""
    return np.concatenate([[0.0], np.asarray(setup.CORRELATION_BINS_KPC) * setup.KPC])


def measure(result, p, s):
    """The diagnostics of one run (dict), given drag_fixed's summary ``s``."""
    record = result.records["hot_neighbourhood"]
    samples = steady_samples(record, p)
    bins = edge_bins()
    profile = diagnostics.density_profile(record, samples, bins, p.box_mpc ** 3)
    edge, holding = diagnostics.void_edge(profile)
    h_edge, n_edge, at_edge = (diagnostics.edge_state(record, samples, bins, holding)
                               if holding >= 0 else (float("nan"), float("nan"), 0))
    nominal = {name: 2.0 * analysis.pair_length(s["h_hot_mpc"], s["h_clump_mpc"], name)
               for name in MEANS}
    _, count = run_checks.remora_measurement(result, p, s["h_clump_mpc"], s["h_hot_mpc"],
                                             p.transient_fraction)
    window = (range(count.window.first, count.window.last + 1) if count is not None else ())
    forces = diagnostics.forces_by_kind(record, window, count.ids if count is not None else ())
    return {"edge_mpc": edge, "nominal_2hij_mpc": nominal, "h_edge_mpc": h_edge,
            "n_neigh_edge": n_edge, "particles_at_edge": at_edge, "forces": forces,
            "remoras": len(count.ids) if count is not None else 0}


def _as_info(row):
    return checks.unjudged(row, "drag_fixed judges it; this scene measures the mechanism")


def metrics(result, p):
    s = drag_fixed.summary(result, p)
    d = measure(result, p, s)
    kpc = setup.KPC
    edge = d["edge_mpc"]
    where = ("stacked n/n0 of hot particles about the clump centre after the transient, "
             f"first reaching {diagnostics.EDGE_LEVEL:g} (docs/mechanism_plan.md)")
    rows = [_as_info(row) for row in drag_fixed.metrics(result, p)]
    rows += [
        checks.info("void edge", edge / kpc, "kpc", where),
        checks.info("void edge / 2 h_hot", edge / (2.0 * s["h_hot_mpc"]), "",
                    "h_hot: the unperturbed medium's (median > 0.5 Mpc from the clump)"),
        *(checks.info(f"void edge / 2 h_ij ({name})", edge / d["nominal_2hij_mpc"][name], "",
                      f"nominal {name} h_ij of the unperturbed h_hot and h_clump "
                      f"(2 h_ij = {d['nominal_2hij_mpc'][name] / kpc:.1f} kpc)")
          for name in MEANS),
        checks.info("hot h at the void edge", d["h_edge_mpc"] / kpc, "kpc",
                    f"median over the {d['particles_at_edge']} particle-samples in the bin "
                    "holding the edge"),
        checks.info("hot h at the void edge / h_hot", d["h_edge_mpc"] / s["h_hot_mpc"], "",
                    f"h_min / h_hot = {p.h_min_kpc * kpc / s['h_hot_mpc']:.3g}"),
        checks.info("hot neighbour count at the void edge", d["n_neigh_edge"], "particles",
                    f"median in the same bin; N_SPH = {p.n_sph}"),
    ]
    forces = d["forces"]
    for kind in ("pressure", "viscous", "gravity"):
        rows.append(checks.info(
            f"remora force along the motion: {kind}", forces[kind], "(km/s)^2/Mpc",
            f"mean over all {d['remoras']} remoras x the window's samples "
            f"({forces['n']} particle-samples); > 0 pulls along with the clump"))
    return rows


def tiers():
    """{tier: {case: overrides}}: comparisons.drag.cases.mechanism_tiers (outside the hash)."""
    from ..drag import cases

    return cases.mechanism_tiers(Params)
