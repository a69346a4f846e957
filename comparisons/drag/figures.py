"""Figures of one clump-drag run, after Tittley et al. 2001 figs 4-9 (six panels):

4 temperature change of the hot gas in a slice through the clump's path; 5 the flow in the
clump's frame with circles of radius 2 h_clump and 2 h_hot; 6 the correlation function of hot
particles about clump particles (and of hot about hot, dashed); 7 the paths of tracked hot
particles in the clump's frame; 8 the pressure and viscous forces perpendicular to the motion on
the tracked particle that ends closest to the clump; 9 the momentum each force gave it.
Panels 7-9 need the run to track particles (drag_fixed ``track_grazers`` > 0); the
decelerating scene draws V(t) and its fits in the lower row instead.
"""

from pathlib import Path

import numpy as np

from spf.units import temperature_from_internal_energy

from . import analysis
from . import setup
from ..common.plotting import stamp_figure

CORRELATION_BINS_KPC = np.asarray(setup.CORRELATION_BINS_KPC)


def clump_frame(particles, centre, box):
    return analysis.minimum_image(particles.position - centre, box)


def temperature_k(particles, p):
    u = particles.internal_energy * setup.UNITS.velocity_cm_s ** 2
    return temperature_from_internal_energy(u, p.mu, p.gamma)


def correlation(particles, p):
    """xi(r) of hot particles about clump particles, and of hot about hot (kpc bins)."""
    hot = particles.group == setup.MEDIUM
    clump = ~hot
    bins = CORRELATION_BINS_KPC * setup.KPC
    density = hot.sum() / p.box_mpc ** 3
    r, xi_clump = analysis.correlation_about(particles.position[hot], particles.position[clump],
                                             p.box_mpc, bins, density)
    sample = particles.position[hot][:: max(1, int(hot.sum() // 2000))]
    _, xi_hot = analysis.correlation_about(particles.position[hot], sample, p.box_mpc, bins,
                                           density)
    return r / setup.KPC, xi_clump, xi_hot


def drag_figure(result, p, specs, out_dir, name="drag_run.png", bottom=None):
    """The six panels; ``bottom(axes)``, if given, draws the lower row instead of figs 7-9."""
    import matplotlib.pyplot as plt

    particles = result.particles
    motion = result.records["clump"]
    centre = motion["centre"][-1]
    velocity = motion["velocity"][-1]
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(particles, centre, p)
    d = clump_frame(particles, centre, p.box_mpc)
    hot = particles.group == setup.MEDIUM
    slab = hot & (np.abs(d[:, 2]) < 0.5 * h_hot)
    fig, axes = plt.subplots(2, 3, figsize=(15, 9))

    ax = axes[0, 0]
    t0 = temperature_k(particles, p)[slab] / p.temperature_k - 1.0
    sc = ax.scatter(d[slab, 0], d[slab, 1], c=t0, s=6, cmap="coolwarm",
                    vmin=-np.abs(t0).max(), vmax=np.abs(t0).max())
    fig.colorbar(sc, ax=ax, label="T / T_medium - 1")
    ax.set(xlabel="x - x_clump [Mpc]", ylabel="y [Mpc]", title="(4) hot-gas temperature change",
           aspect="equal")

    ax = axes[0, 1]
    near = slab & (np.abs(d[:, 0]) < 0.4) & (np.abs(d[:, 1]) < 0.4)
    rel = particles.velocity[near] - velocity
    ax.quiver(d[near, 0], d[near, 1], rel[:, 0], rel[:, 1], angles="xy", width=0.003)
    cl = ~hot
    ax.plot(d[cl, 0], d[cl, 1], "r.", ms=3)
    for radius, style in ((2 * h_clump, "r--"), (2 * h_hot, "b--")):
        phi = np.linspace(0, 2 * np.pi, 200)
        ax.plot(radius * np.cos(phi), radius * np.sin(phi), style, lw=1)
    ax.set(xlim=(-0.4, 0.4), ylim=(-0.4, 0.4), aspect="equal", xlabel="x - x_clump [Mpc]",
           ylabel="y [Mpc]", title="(5) flow in the clump frame; 2h_clump, 2h_hot")

    ax = axes[0, 2]
    r, xi_clump, xi_hot = correlation(particles, p)
    ax.semilogy(r, 1.0 + xi_clump, color="0.6", lw=0.8, label="hot about clump, final state")
    ax.semilogy(r, 1.0 + xi_hot, "--", label="hot about hot, final state")
    stacked = _stacked(result, p, h_clump, h_hot)
    if stacked is not None:
        ax.errorbar(stacked.radius / setup.KPC, stacked.one_plus_xi, stacked.error, fmt="-",
                    color="C3", lw=1.2, elinewidth=0.6,
                    label=f"hot about clump, {stacked.samples} samples stacked")
    ax.axvline(2 * (h_clump + h_hot) / 2 / setup.KPC, color="k", ls=":", lw=0.8,
               label="2 h_ij (arithmetic)")
    ax.set(xlabel="r [kpc]", ylabel="1 + xi(r)", title="(6) correlation function")
    ax.legend(fontsize=8)

    track = result.records.get("grazers")
    if bottom is not None:
        bottom(axes[1])
    elif track is not None and len(track["time"]) and track["position"].shape[1] > 0:
        _grazer_panels(axes[1], track, motion, p)
    else:
        remora_panel(axes[1, 0], result, p, h_clump, h_hot)
        if "hot_neighbourhood" in result.records:
            hot_gas_panels(axes[1, 1:], result, p, h_clump, h_hot)
        else:
            for ax in axes[1, 1:]:
                ax.text(0.5, 0.5, "no tracked particles in this run (figs 7-9: track_grazers)",
                        ha="center", transform=ax.transAxes)
                ax.set_axis_off()
    stamp_figure(fig, result, specs)
    path = Path(out_dir) / name
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def hot_gas_panels(axes, result, p, h_clump, h_hot):
    """The hot gas about the clump after the transient (comparisons.drag.diagnostics): n/n0
    with the void edge and each mean's nominal 2 h_ij; the median h / h_hot with the medium's
    floor and the median neighbour count / N_SPH."""
    from . import diagnostics

    d = diagnostics.measure(result, p, h_clump, h_hot)
    record = result.records["hot_neighbourhood"]
    samples = diagnostics.steady_samples(record, p)
    bins = diagnostics.edge_bins()
    r_kpc = 0.5 * (bins[1:] + bins[:-1]) / setup.KPC
    profile = diagnostics.density_profile(record, samples, bins, p.box_mpc ** 3)
    h = diagnostics.radial_medians(record, samples, bins, "h") / h_hot
    n = diagnostics.radial_medians(record, samples, bins, "n_neigh") / p.n_sph
    ax = axes[0]
    ax.plot(r_kpc, profile.n_over_n0, "k-", lw=1.2)
    ax.axhline(diagnostics.EDGE_LEVEL, color="0.5", ls=":", lw=0.8)
    ax.set(ylabel="n / n0 of hot particles", title="(a) the hot gas's void, stacked after the "
           "transient")
    ax = axes[1]
    ax.plot(r_kpc, h, "k-", lw=1.2, label="median h / h_hot")
    ax.plot(r_kpc, n, "C1-", lw=1.0, label="median N_neigh / N_SPH")
    ax.axhline(setup.medium_h_floor(p) / h_hot, color="0.5", ls=":", lw=0.8,
               label="the medium's h floor / h_hot")
    ax.set(ylabel="ratio", title="(b) hot h and neighbour count against distance")
    for ax in axes:
        ax.axvline(d["edge_mpc"] / setup.KPC, color="C3", lw=1.0, label="void edge")
        for k, name in enumerate(diagnostics.MEANS):
            ax.axvline(d["nominal_2hij_mpc"][name] / setup.KPC, color=f"C{k + 4}", ls="--",
                       lw=0.8, label=f"2 h_ij {name} (nominal)")
        ax.set(xlabel="r from the clump centre [kpc]", xlim=(0, 300))
        ax.legend(fontsize=7)


def _remora_count(result, p, h_clump, h_hot):
    from . import run_checks

    transient = getattr(p, "transient_fraction", 0.0)
    return run_checks.remora_measurement(result, p, h_clump, h_hot, transient)[1]


def _stacked(result, p, h_clump, h_hot):
    """The stacked correlation over the remora window, or None if the run has no window."""
    from . import remoras

    count = _remora_count(result, p, h_clump, h_hot)
    if count is None:
        return None
    return remoras.stacked_correlation(result.records["neighbourhood"], p.box_mpc ** 3,
                                       count.window)


def _grazer_panels(axes, track, motion, p):
    t = track["time"]
    k = np.searchsorted(motion["time"], t).clip(0, len(motion["time"]) - 1)
    rel = analysis.minimum_image(track["position"] - motion["centre"][k][:, None, :], p.box_mpc)
    chosen = int(np.argmin(np.linalg.norm(rel[-1], axis=1)))  # ends closest to the clump
    ax = axes[0]
    for j in range(rel.shape[1]):
        ax.plot(rel[:, j, 0], np.hypot(rel[:, j, 1], rel[:, j, 2]), lw=2 if j == chosen else 0.7)
    ax.set(xlabel="x - x_clump [Mpc]", ylabel="distance from the path [Mpc]",
           title="(7) tracked hot particles, clump frame")
    total = track["hydro_acceleration"][:, chosen]
    viscous = track["viscous_acceleration"][:, chosen]
    parts = (("total", total, "-"), ("pressure", total - viscous, "--"),
             ("viscosity", viscous, "-."))
    # perpendicular to the motion, positive towards the clump's path
    offset = rel[:, chosen, 1:]
    inward = -offset / np.maximum(np.linalg.norm(offset, axis=1), 1e-30)[:, None]
    gyr = t / setup.GYR
    for label, series, style in parts:
        axes[1].plot(gyr, np.einsum("ij,ij->i", series[:, 1:], inward), style, label=label)
    axes[1].set(xlabel="t [Gyr]", ylabel="acceleration towards the path [(km/s)^2/Mpc]",
                title="(8) forces on the chosen particle")
    axes[1].legend(fontsize=8)
    dt = np.diff(t, prepend=t[0])
    for label, series, style in parts:
        axes[2].plot(gyr, np.cumsum(series[:, 0] * dt), style, label=label)
    axes[2].set(xlabel="t [Gyr]", ylabel="cumulative dv along the motion [km/s]",
                title="(9) momentum gained per unit mass")
    axes[2].legend(fontsize=8)


def deceleration_panels(axes, result, p, fits, fit_start, h_clump, h_hot):
    """V(t) of the clump with the drag-law curves of the fits (``fits``: [(label, R_eff in Mpc,
    fitted initial velocity in km/s, a0 in cm)], starting at code time ``fit_start``), the
    residuals of each fit, and the remora criterion (``remora_panel``)."""
    from reference import drag as drag_law

    motion = result.records["clump"]
    t_gyr = motion["time"] / setup.GYR
    v = motion["velocity"][:, 0]
    fitted = motion["time"] >= fit_start
    ax, res = axes[0], axes[1]
    ax.plot(t_gyr, v, "k-", lw=1.5, label="spf clump V(t)")
    mass = p.clump_mass_msun * drag_law.SOLAR_MASS
    rho = p.hot_density_gcc * p.mass_density_factor
    t_s = motion["time"][fitted] * setup.UNITS.time_s
    for (label, radius_mpc, v0_kms, a0), style in zip(fits, ("C3--", "C2:")):
        if not (np.isfinite(radius_mpc) and np.isfinite(v0_kms)):
            continue
        model = drag_law.decelerating_velocity(
            t_s, radius_mpc * drag_law.MEGAPARSEC, v0_kms * setup.UNITS.velocity_cm_s, mass,
            rho, p.temperature_k, particle_diameter=a0) / setup.UNITS.velocity_cm_s
        ax.plot(t_gyr[fitted], model, style, label=f"eq. 1 fit, {label}: R_eff = "
                f"{radius_mpc * 1e3:.0f} kpc")
        res.plot(t_gyr[fitted], v[fitted] - model, style, label=label)
    ax.axvline(fit_start / setup.GYR, color="0.6", lw=0.8, label="fit starts (transient skipped)")
    ax.set(xlabel="t [Gyr]", ylabel="V [km/s]", title="V(t) and the drag-law fits")
    ax.legend(fontsize=7)
    res.axhline(0.0, color="0.5", lw=0.8)
    res.set(xlabel="t [Gyr]", ylabel="V - V_fit [km/s]", title="fit residuals")
    res.legend(fontsize=7)
    remora_panel(axes[2], result, p, h_clump, h_hot)


def remora_panel(ax, result, p, h_clump, h_hot):
    """Every hot particle inside the residence radius at both ends of the remora window: its
    comoving ratio (displacement relative to the clump / the clump's displacement) against its
    final distance in h_ij, filled when it stayed inside throughout, with the criterion's box."""
    count = _remora_count(result, p, h_clump, h_hot)
    if count is None:
        ax.text(0.5, 0.5, "no remora window in this run", ha="center", transform=ax.transAxes)
        ax.set_axis_off()
        return
    h_ij = 0.5 * (h_clump + h_hot)
    x = count.final_radius / h_ij
    ax.plot(x[count.resident], count.comoving_ratio[count.resident], "o", ms=3, color="C3",
            label=f"resident throughout ({int(count.resident.sum())})")
    ax.plot(x[~count.resident], count.comoving_ratio[~count.resident], ".", ms=3, color="C0",
            label="inside at both ends only")
    ax.plot([0, p.remora_radius_hij, p.remora_radius_hij], [p.remora_comoving_fraction] * 2
            + [0], "r-", lw=1, label=f"remora: {len(count.ids)}")
    ax.axvline(2.0, color="0.5", ls=":", lw=0.8, label="2 h_ij")
    ax.set(xlabel="r / h_ij at the end (arithmetic h_ij)",
           ylabel="displacement relative to the clump / clump travel",
           title=f"remora window: clump travel {count.window.travel * 1e3:.0f} kpc, "
                 f"{count.window.samples} samples", ylim=(0, 1.2))
    ax.legend(fontsize=7)


def figure2(summaries, params_class, path):
    """Tittley+2001 Figure 2: R_eff/h_ij against Mach for the set-1 models (default setting),
    both readings, with eq. 4 and R_eff = 2 h_ij."""
    import matplotlib.pyplot as plt

    from . import fixed_rows, runs, setup, stats

    axes = setup.ABLATION_OPTIONS
    models = [m for m in runs.models_of(runs.runs_from(summaries, params_class))
              if runs.setting(m.params, axes) == runs.default_setting(params_class, axes)]
    set5 = fixed_rows.set5_models(models, params_class, axes)
    scatter, _, block = fixed_rows.drag_scatter(set5)
    excess = stats.excess_scatter(scatter, block)
    set1 = fixed_rows.set1_models(models, params_class, axes)
    if not set1:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    mach = np.logspace(-1.1, 0.4, 100)
    for printed, fill, label in ((True, "full", "printed a0 = 1e-9 cm"),
                                 (False, "none", "alternative a0 = 1e-10 cm")):
        data = fixed_rows.set1_points(set1, excess, printed)
        for temperature, marker in ((1e7, "o"), (1e8, "s")):
            pick = data[:, 3] == temperature
            ax.errorbar(data[pick, 0], data[pick, 1], data[pick, 2], fmt=marker,
                        fillstyle=fill, label=f"spf, {temperature:.0e} K, {label}")
        a, _ = fixed_rows.fit_eq4(data)
        if np.isfinite(a):
            ax.plot(mach, a * mach ** -0.5, "C2--" if printed else "C3:",
                    label=f"spf fit, {label}: {a:.2f} M^-1/2")
    ax.plot(mach, 2.4 * mach ** -0.5, "k-", label="paper eq. 4: 2.4 M^-1/2")
    ax.axhline(2.0, color="0.5", ls=":", label="R_eff = 2 h_ij")
    ax.set(xscale="log", yscale="log", xlabel="Mach", ylabel="R_eff / h_ij",
           title="Figure 2: effective radius against Mach number")
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
