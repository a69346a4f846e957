"""``spf compare-symmetrisation``: one scene under several force symmetrisations, side by side.

Runs the scene once per variant (``--set symmetrisation=VARIANT`` plus the user's overrides) and
writes ``comparison.csv`` (one row per check and variant), ``comparison.md`` (checks as rows,
variants as columns) and ``comparison.png`` (each check's measured value per variant, normalised
to the first variant).
"""

from pathlib import Path

import numpy as np
import pandas as pd

from spf.symmetrisation import SYMMETRISATIONS
from spf.snapshot import git_revision

from ..common.plotting import save_figure

from ..common import cost
from ..common.jsonio import write_atomic
from .outputs import RunFolder
from .registry import get_scene
from .runner import SceneError, estimate_cost, resolve_params, run_scene


def compare_symmetrisations(scene_name, variants=None, overrides=None, out_dir=None,
                            log=print, overwrite=False, force=True):
    """Run the scene per variant; returns (out, passed) with passed True only if every judged
    check of every variant passed. Everything is checked before the first run: the variants,
    the overrides (per variant), each variant's cost (unless ``force``) and the output folder
    (refused when it holds another comparison's files, unless ``overwrite``)."""
    scene = get_scene(scene_name)
    variants = list(variants or SYMMETRISATIONS)
    bad = [v for v in variants if v not in SYMMETRISATIONS]
    if bad:
        raise SceneError(f"unknown symmetrisation(s) {bad}; valid: {', '.join(SYMMETRISATIONS)}")
    overrides = dict(overrides or {})
    refusals = []
    for variant in variants:  # reject bad overrides before running anything
        p = resolve_params(scene, {**overrides, "symmetrisation": variant})
        estimate = estimate_cost(scene, p)
        if estimate is not None and not force:
            refusals += [line for line in cost.refusals(estimate, scene.NAME)
                         if line not in refusals]
    if refusals:
        raise SceneError(refusals)
    out = Path(out_dir or Path("runs") / f"compare_{scene_name}")
    rows, walls, verdicts = [], {}, []
    with RunFolder(out, {"scene": scene.NAME, "case": "compare-symmetrisation"},
                   "clear" if overwrite else "refuse") as folder:
        for variant in variants:
            log(f"[spf compare] {scene_name} with {variant} symmetrisation ...")
            folder.log(f"{scene_name} with {variant} symmetrisation")
            _, checks, summary = run_scene(scene, {**overrides, "symmetrisation": variant},
                                           out / variant, case=variant, write_snapshots=False)
            walls[variant] = summary["wall_s"]
            verdicts.append(summary["passed"])
            for c in checks:
                rows.append({"variant": variant, **c.row()})
        table = pd.DataFrame(rows)
        write_atomic(out / "comparison.csv", table.to_csv(index=False))
        wide = table.pivot_table(index="check", columns="variant", values="measured",
                                 aggfunc="first", sort=False)[variants]
        passed = all(v is not False for v in verdicts)
        lines = [f"# {scene_name}: symmetrisation comparison", "",
                 f"- git revision: `{git_revision()}`",
                 f"- overrides: {overrides or 'none'}",
                 "- wall time per variant [s]: " + ", ".join(f"{v} {walls[v]:.1f}"
                                                            for v in variants),
                 f"- verdict: {'every judged check passed' if passed else 'some checks FAILED'}"
                 " (per variant: " + ", ".join(
                     f"{v} {dict(zip((True, False, None), ('PASS', 'FAIL', 'INFO')))[s]}"
                     for v, s in zip(variants, verdicts)) + ")",
                 "", "| check | " + " | ".join(variants) + " |",
                 "|---|" + "---|" * len(variants)]
        for check, values in wide.iterrows():
            lines.append(f"| {check} | " + " | ".join(f"{x:.5g}" for x in values) + " |")
        lines += ["", "![comparison](comparison.png)", ""]
        write_atomic(out / "comparison.md", "\n".join(lines))
        _figure(wide, variants, out / "comparison.png", scene_name)
    return out, passed


def _figure(wide, variants, path, scene_name):
    import matplotlib.pyplot as plt

    finite = wide[wide[variants[0]].apply(lambda x: np.isfinite(x) and x != 0)]
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(finite) + 2), 4.5))
    width = 0.8 / len(variants)
    x = np.arange(len(finite))
    for k, variant in enumerate(variants):
        ax.bar(x + k * width, finite[variant] / finite[variants[0]], width, label=variant)
    ax.set_xticks(x + 0.4 - width / 2, finite.index, rotation=30, ha="right", fontsize=8)
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set(ylabel=f"measured / {variants[0]}", title=f"{scene_name}: symmetrisations")
    ax.legend(fontsize=8)
    fig.text(0.01, 0.005, f"spf {git_revision()}", fontsize=7, color="0.35")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    save_figure(fig, path)
    plt.close(fig)
