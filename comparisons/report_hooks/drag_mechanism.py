"""Report hooks of scene ``drag_mechanism`` kept out of its code hash (the package's docstring):
the pinning rule and the table of comparisons.drag.mechanism, and the prose read from them."""

from ..drag import mechanism
from ..drag import runs
from ..scenes import drag_mechanism as scene


def _measured(summaries):
    return mechanism.measure(runs.models_of(runs.runs_from(summaries, scene.Params)), scene.Params)


def tier_checks(summaries):
    """Per setting: K/H, S, the void edge in each mean and the pinning verdict (info rows)."""
    return mechanism.rows(runs.models_of(runs.runs_from(summaries, scene.Params)), scene.Params)


def tier_markdown(summaries):
    text = mechanism.markdown(_measured(summaries))
    return f"### The drag mechanism, set 5 per setting (issue 24)\n\n{text}\n" if text else ""


def discussion(summaries, rows):
    """What the pinning rule found at each setting, every number from the measurements."""
    found = _measured(summaries)
    if not found:
        return ""
    lines = []
    for label, f in found.items():
        edges = ", ".join(f"{m} {f[f'edge {m}'][0]:.0f}" for m in mechanism.MEANS)
        nominal = ", ".join(f"{f[f'nominal {m}'][0]:.0f}" for m in mechanism.MEANS)
        lines.append(
            f"- **{label}**: void edges {edges} kpc against nominal 2 h_ij {nominal} kpc; "
            f"E = {f['E'][0]:.3f} ± {f['E'][1]:.2g} (pinned 1, following the mean "
            f"{f['E nominal'][0]:.3f}): **{f['pinning']}**; K/H = {f['K/H'][0]:.2f} ± "
            f"{f['K/H'][1]:.2g} (paper 2.4); hot h at the edge / h_hot "
            f"{f['h_edge/h_hot arithmetic'][0]:.2f} (arithmetic).")
    return ("The void edge is where the stacked density of hot particles about the clump "
            f"first reaches {scene.diagnostics.EDGE_LEVEL:g} of the mean; the pinning rule "
            "and these definitions were fixed before the runs (docs/mechanism_plan.md).\n\n"
            + "\n".join(lines) + "\n")
