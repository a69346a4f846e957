"""``spf compare``: one scene over a grid of parameter values, side by side.

``--vary KEY=V1,V2,...`` adds an axis; ``--vary KEY1,KEY2=V1,V2,...`` varies several keys
together (each takes the same value), e.g. ``--vary glass_seed,clump_seed=0,1,2`` for the
realisations. The grid is the product of the axes; every point runs once with the user's
``--set`` overrides. Outputs, in DIR:

- ``comparison.csv``: one row per check and grid point (the point's values as columns);
- ``comparison.md``: checks as rows, grid points as columns; when an axis varies only seeds
  (keys ending in ``seed``) the mean and standard error over it are added per point of the
  other axes;
- ``comparison.png``: each check's measured value per point, normalised to the first;
- when the scene judges runs across cases (its ``tier_checks``, e.g. the drag suite's ratios
  and realisation means, the ablation matrix), those rows over all the grid's runs, as point
  "across the grid" in comparison.csv and a section of comparison.md: a grid of a setting
  spf verify's tiers do not list (a combination of ablation options, say) is judged as a tier
  would judge it.

``spf compare-symmetrisation`` is the one-axis case ``--vary symmetrisation=...``.
"""

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from spf.symmetrisation import SYMMETRISATIONS
from spf.snapshot import git_revision

from ..common import cost
from ..common.checks import all_passed
from ..common.jsonio import write_atomic
from ..common.plotting import save_figure
from .contract import report_hook
from .outputs import RunFolder
from .progress import format_duration
from .registry import get_scene
from .runner import SceneError, estimate_cost, resolve_params, run_scene


@dataclass(frozen=True)
class Axis:
    keys: tuple
    values: tuple

    @property
    def is_seed(self):
        return all(key.endswith("seed") for key in self.keys)

    @property
    def label(self):
        return ",".join(self.keys)


def parse_axis(text):
    """``KEY[,KEY...]=V1,V2,...`` -> Axis; a malformed axis is a SceneError naming it."""
    if "=" not in text:
        raise SceneError(f"--vary expects KEY=V1,V2,... (or KEY1,KEY2=V1,V2), got {text!r}")
    keys, values = text.split("=", 1)
    keys = tuple(k.strip() for k in keys.split(",") if k.strip())
    values = tuple(v.strip() for v in values.split(",") if v.strip())
    if not keys or not values:
        raise SceneError(f"--vary {text!r} names no key or no value")
    return Axis(keys, values)


def grid(axes):
    """[(point label, overrides)] over the product of the axes."""
    points = []
    for combination in itertools.product(*(axis.values for axis in axes)):
        overrides, label = {}, []
        for axis, value in zip(axes, combination):
            overrides.update({key: value for key in axis.keys})
            label.append(f"{axis.label}={value}")
        points.append((" ".join(label) or "default", overrides))
    return points


def _folder(label):
    return "".join(c if c.isalnum() or c in "._=-" else "_" for c in label)


def compare(scene_name, axes, overrides=None, out_dir=None, log=print, overwrite=False,
            force=True, owner="compare"):
    """Run the grid; write comparison.csv, comparison.md and comparison.png. Returns
    (every judged row passed, out folder). Everything is checked before the first run: the axes
    against the overrides, every point's parameters and (unless ``force``) its cost, and the
    output folder (refused when it holds another run's files, unless ``overwrite``)."""
    scene = get_scene(scene_name)
    overrides = dict(overrides or {})
    keys = [key for axis in axes for key in axis.keys]
    clash = sorted(set(keys) & set(overrides)) or sorted({k for k in keys if keys.count(k) > 1})
    if clash:
        raise SceneError(f"parameter(s) {', '.join(clash)} appear in more than one --vary/--set")
    points = grid(axes)
    refusals, work = [], []
    for _, point in points:  # reject bad keys, values and costs before running anything
        p = resolve_params(scene, {**overrides, **point})
        estimate = estimate_cost(scene, p)
        work.append(estimate.work if estimate is not None else 1.0)
        if estimate is not None and not force:
            refusals += [line for line in cost.refusals(estimate, scene.NAME)
                         if line not in refusals]
    if refusals:
        raise SceneError(refusals)
    out = Path(out_dir or Path("runs") / f"compare_{scene_name}")
    rows, walls, ok, summaries = [], {}, True, []
    with RunFolder(out, {"scene": scene.NAME, "case": owner},
                   "clear" if overwrite else "refuse") as folder:
        for done, (label, point) in enumerate(points):
            log(f"[spf compare] {scene_name} {label} (point {done + 1} of {len(points)}) ...")
            folder.log(f"{scene_name} {label}")
            _, checks, summary = run_scene(scene, {**overrides, **point}, out / _folder(label),
                                           case=label, write_snapshots=False)
            walls[label] = summary["wall_s"]
            line = points_left_line(done + 1, walls.values(), work)
            log(f"[spf compare] {scene_name} {label}: {summary['wall_s']:.1f} s; {line}")
            folder.log(f"{scene_name} {label}: {summary['wall_s']:.1f} s; {line}")
            ok = ok and all_passed(checks)
            for c in checks:
                rows.append({"point": label, **point, **c.row()})
            summaries.append({**summary, "overrides": {**overrides, **point}})
        tier_checks, tier_markdown = (report_hook(scene, name)
                                      for name in ("tier_checks", "tier_markdown"))
        across = tier_checks(summaries) if tier_checks else []
        ok = ok and all_passed(across)
        rows += [{"point": ACROSS, **c.row()} for c in across]
        text = tier_markdown(summaries) if tier_markdown else ""
        _write(rows, points, axes, walls, ok, overrides, out, scene_name, text)
    return ok, out


def points_left_line(done, walls, work):
    """'2 of 5 points done, 3 left, ~40 s left': the time left from the wall time per unit of
    estimated work (common.cost: particle-steps) of the points done, so that a grid over
    resolution does not take its cheap first point for the rate."""
    left = len(work) - done
    text = f"{done} of {len(work)} points done, {left} left"
    if left and sum(work[:done]) > 0:
        seconds = sum(walls) / sum(work[:done]) * sum(work[done:])
        text += f", ~{format_duration(seconds)} left"
    return text


ACROSS = "across the grid"  # the point label of the scene's rows over all the grid's runs


def _write(rows, points, axes, walls, ok, overrides, out, scene_name, across_text=""):
    everything = pd.DataFrame(rows)
    write_atomic(out / "comparison.csv", everything.to_csv(index=False))
    table = everything[everything["point"] != ACROSS]
    across = everything[everything["point"] == ACROSS]
    labels = [label for label, _ in points]
    wide = table.pivot_table(index="check", columns="point", values="measured",
                             aggfunc="first", sort=False)[labels]
    status = table.pivot_table(index="check", columns="point", values="passed",
                               aggfunc="first", sort=False, dropna=False).reindex(
                                   index=wide.index, columns=labels)
    lines = [f"# {scene_name}: comparison over {', '.join(a.label for a in axes) or 'nothing'}",
             "", f"- git revision: `{git_revision()}`",
             f"- overrides: {overrides or 'none'}",
             "- wall time per point [s]: " + ", ".join(f"{k} {v:.1f}" for k, v in walls.items()),
             f"- verdict: {'every judged check passed' if ok else 'some checks FAILED'}",
             "", "| check | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for check, values in wide.iterrows():
        cells = []
        for label, value in zip(labels, values):
            verdict = status.loc[check, label]
            mark = "" if verdict is None or verdict != verdict else (
                " PASS" if verdict else " **FAIL**")
            cells.append(f"{value:.5g}{mark}")
        lines.append(f"| {check} | " + " | ".join(cells) + " |")
    lines += _seed_summary(table, axes)
    if len(across) or across_text:
        lines += ["", "## Across the grid (the scene's rows over all its runs, as spf verify "
                  "makes them for a tier)", ""]
        if len(across):
            lines += ["| check | measured | tolerance | result |", "|---|---|---|---|"]
            lines += [f"| {r.check} | {r.measured:.5g} | {r.tolerance:.3g} | "
                      f"{_verdict(r.passed, r.kind)} |" for r in across.itertuples()]
        if across_text:
            lines += ["", across_text]
    lines += ["", "![comparison](comparison.png)", ""]
    write_atomic(out / "comparison.md", "\n".join(lines))
    _figure(wide, labels, out / "comparison.png", scene_name)


def _verdict(passed, kind):
    if kind == "info" or passed is None or passed != passed:
        return "info"
    return "PASS" if passed else "**FAIL**"


def _seed_summary(table, axes):
    """Mean and standard error over the seed axis, per point of the other axes."""
    seeds = [axis for axis in axes if axis.is_seed]
    if len(seeds) != 1 or len(seeds[0].values) < 2:
        return []
    others = [key for axis in axes if not axis.is_seed for key in axis.keys]
    key = seeds[0].keys[0]
    groups = table.groupby(others, sort=False) if others else [((), table)]
    lines = ["", f"## Over the realisations ({seeds[0].label} = {', '.join(seeds[0].values)})",
             ""]
    for values, group in groups:
        values = values if isinstance(values, tuple) else (values,)
        title = ", ".join(f"{k}={v}" for k, v in zip(others, values)) or "all"
        lines += [f"### {title}", "", "| check | mean | standard error | n |", "|---|---|---|---|"]
        for check, rows in group.groupby("check", sort=False):
            measured = rows.drop_duplicates(key)["measured"].to_numpy(dtype=float)
            error = (np.std(measured, ddof=1) / np.sqrt(len(measured)) if len(measured) > 1
                     else float("nan"))
            lines.append(f"| {check} | {np.mean(measured):.5g} | {error:.3g} | {len(measured)} |")
        lines.append("")
    return lines


def compare_symmetrisations(scene_name, variants=None, overrides=None, out_dir=None,
                            log=print, overwrite=False, force=True):
    """The one-axis comparison over force symmetrisations (``spf compare-symmetrisation``):
    (out, passed), passed True only if every judged check of every variant passed."""
    variants = list(variants or SYMMETRISATIONS)
    bad = [v for v in variants if v not in SYMMETRISATIONS]
    if bad:
        raise SceneError(f"unknown symmetrisation(s) {bad}; valid: {', '.join(SYMMETRISATIONS)}")
    passed, out = compare(scene_name, [Axis(("symmetrisation",), tuple(variants))], overrides,
                          out_dir or Path("runs") / f"compare_symmetrisation_{scene_name}", log,
                          overwrite,
                          force, owner="compare-symmetrisation")
    return out, passed


def _figure(wide, labels, path, scene_name):
    import matplotlib.pyplot as plt

    finite = wide[wide[labels[0]].apply(lambda x: np.isfinite(x) and x != 0)]
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(finite) + 2), 4.5))
    width = 0.8 / len(labels)
    x = np.arange(len(finite))
    for k, label in enumerate(labels):
        ax.bar(x + k * width, finite[label] / finite[labels[0]], width, label=label)
    ax.set_xticks(x + 0.4 - width / 2, finite.index, rotation=30, ha="right", fontsize=8)
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set(ylabel=f"measured / {labels[0]}", title=f"{scene_name}: comparison")
    ax.legend(fontsize=7)
    fig.text(0.01, 0.005, f"spf {git_revision()}", fontsize=7, color="0.35")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    save_figure(fig, path)
    plt.close(fig)
