"""Shared figure helpers: every figure carries its provenance (SWIFT stamps its Sod plots so)."""

from spf.physics import Hydro
from spf.snapshot import git_revision


def provenance_text(result, specs):
    """spf's revision, scheme and run length; a scored snapshot of another code (harness/score.py)
    carries its own ``stamp`` naming that code instead."""
    if getattr(result, "stamp", None):
        return result.stamp
    hydro = next((s for s in specs if isinstance(s, Hydro)), None)
    parts = [f"spf {git_revision()}", f"N = {result.particles.n}", f"t = {result.time:.4g}",
             f"steps = {result.steps}"]
    if hydro is not None:
        parts[1:1] = [f"kernel {hydro.kernel}", f"N_SPH {hydro.n_sph}",
                      f"{hydro.symmetrisation} symmetrisation",
                      f"alpha {hydro.alpha:g} beta {hydro.beta:g}"
                      + (" Balsara" if hydro.balsara else ""),
                      f"Courant {hydro.courant:g} energy factor {hydro.energy_factor:g}"]
    return " | ".join(parts)


def stamp_figure(fig, result, specs):
    fig.text(0.01, 0.005, provenance_text(result, specs), fontsize=7, color="0.35",
             ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.03, 1, 1))


def save_figure(fig, path, **kwargs):
    """fig.savefig through a temporary file in the same folder and a rename (0644), so a kill
    leaves the previous complete figure or none."""
    from pathlib import Path

    from spf.atomic import atomic_path

    with atomic_path(path, suffix=Path(path).suffix) as temporary:
        fig.savefig(temporary, dpi=kwargs.pop("dpi", 110), **kwargs)
    return Path(path)
