"""Whether a report's stored runs were made by the code checked out now, and since when not.

A run records the code hash of its scene's run code (harness/provenance.py) in its params.json.
A run is stale when that hash differs from the current one: the engine, a reference or the
scene's run code changed after it ran. This module only reads files and hashes code; it runs
nothing, so a test can hold the committed reports to it (tests/test_readme.py) and the
README's generated blocks (tools/update_readme.py) and a report's first line can say it.

"Since which revision" is the first commit after the run's revision that changed one of the
files the scene's hash covers (``git log``), or the working tree's uncommitted changes.
"""

import functools
import json
from dataclasses import dataclass
from pathlib import Path

from . import provenance
from .registry import SCENE_MODULES


@dataclass(frozen=True)
class StoredRun:
    scene: str
    case: str
    code_hash: str  # as recorded by the run ("" when none was)
    revision: str  # the git revision the run was made at ("" when none was recorded)


@dataclass(frozen=True)
class Stale:
    scene: str
    runs: int  # stale runs of the scene
    revisions: tuple  # the revisions the stale runs were made at
    since: str  # the first change after them: a commit, "uncommitted changes" or ""


def stored_runs(folder):
    """Every run stored in a report folder: the runs its summary.json lists (``out_dir``), or,
    without one, every ``SCENE/CASE/params.json`` below it."""
    folder = Path(folder)
    summary = folder / "summary.json"
    if summary.exists():
        entries = [(r["scene"], r.get("case", ""), folder / r["out_dir"] / "params.json")
                   for r in json.loads(summary.read_text()).get("runs", [])
                   if not r.get("figure_only") and r.get("out_dir")]
    else:
        entries = [(p.parent.parent.name, p.parent.name, p)
                   for p in sorted(folder.glob("*/*/params.json"))]
    runs = []
    for scene, case, path in entries:
        code = json.loads(path.read_text()).get("code", {}) if path.exists() else {}
        runs.append(StoredRun(scene, case, code.get("code_hash") or "",
                              code.get("revision") or code.get("git_revision") or ""))
    return runs


def current_hash(scene):
    """The code hash the scene's runs would record now."""
    return provenance.code_hash(SCENE_MODULES[scene])


REMOVED = "removed"  # Stale.since of a scene the registry no longer has


def stale(runs):
    """Per scene, in the order of the runs, its runs whose hash is not the current one (every
    run of a scene that is no longer registered)."""
    by_scene = {}
    for run in runs:
        if run.scene not in SCENE_MODULES or run.code_hash != current_hash(run.scene):
            by_scene.setdefault(run.scene, []).append(run)
    return [Stale(scene, len(group), tuple(sorted({r.revision for r in group if r.revision})),
                  first_change(scene, [r.revision for r in group])
                  if scene in SCENE_MODULES else REMOVED)
            for scene, group in by_scene.items()]


def first_change(scene, revisions):
    """The commit since which the scene's hashed run code differs from its content at the runs'
    revision (the oldest of them), 12 hex digits: the first commit of the last stretch of
    HEAD's first-parent history, walked from that revision (or from the merge that brought it
    in), in which it differs (a change later undone byte for byte does not count). "uncommitted
    changes" when no commit changed them but the working tree does; "" outside git or when the
    revision is unknown to it."""
    files = provenance.scene_files(SCENE_MODULES[scene])
    known = [r for r in set(revisions) if r and _tree(r) is not None]
    if not known:
        return ""
    base = min(known, key=lambda r: int((provenance._git("show", "-s", "--format=%ct", r)
                                          or "0").strip() or 0))
    before = _tree(base)
    after = (provenance._git("rev-list", "--first-parent", "--ancestry-path", "--reverse",
                             f"{base}..HEAD") or "").split()
    # a comparisons file the run's revision lacked counts only through the edit of a file that
    # imports it (which is seen); a new engine or reference file counts itself
    files = [f for f in files if f in before or f.startswith(provenance.WHOLE_PACKAGES)]
    since = None
    for commit in after:
        tree = _tree(commit)
        if tree is None:
            continue
        if any(tree.get(f) != before.get(f) for f in files):
            since = since or commit
        else:
            since = None
    if since is not None:
        return since[:12]
    return "uncommitted changes" if provenance.clean(SCENE_MODULES[scene]) is False else ""


@functools.lru_cache(maxsize=None)
def _tree_text(commit):
    return provenance._git("ls-tree", "-r", commit, "--", *provenance.WHOLE_PACKAGES,
                           "comparisons")


def _tree(commit):
    """{path: blob id} of the hashed folders at a commit, or None when git does not know it."""
    text = _tree_text(commit)
    if text is None:
        return None
    return {line.split("\t", 1)[1]: line.split()[2] for line in text.splitlines()
            if "\t" in line}


def stale_line(stale_scenes, total_runs, kept=True):
    """One sentence for a report's first line or a README block, "" when nothing is stale;
    ``kept``: the stale runs' verdicts are in the report (else: left out of it)."""
    if not stale_scenes:
        return ""
    count = sum(s.runs for s in stale_scenes)
    groups = {}
    for s in stale_scenes:
        groups.setdefault(s.since, []).append(f"{s.scene} ({s.runs})")
    parts = [", ".join(names) + (" (the scene no longer exists)" if since == REMOVED
                                 else f" since `{since}`" if since
                                 and since != "uncommitted changes"
                                 else " in uncommitted changes" if since else "")
             for since, names in groups.items()]
    made = ", ".join(f"`{r}`" for r in sorted({r for s in stale_scenes for r in s.revisions}))
    return (f"STALE: {count} of {total_runs} runs were made by code other than this "
            f"revision's{f' (they were made at {made})' if made else ''}; run code changed for "
            + "; ".join(parts) + (". Their verdicts describe the code that made them, not this "
                                  "one; rebuild the runs to judge it." if kept else
                                  ". They are left out of the verdicts."))


def folder_stale_line(folder):
    """stale_line for the runs stored in a report folder."""
    runs = stored_runs(folder)
    return stale_line(stale(runs), len(runs))


STAGING = ".rebuild"  # reports/.rebuild/NAME: a rebuild of reports/NAME under way (docs/reports.md)


def staged_line(report_folder):
    """One sentence on a rebuild of ``report_folder`` staged beside it (reports/.rebuild/NAME):
    how many of its finished runs the code checked out made; "" when there is none. In the
    repository only the committed runs count (a rebuild running here changes nothing until its
    runs are committed)."""
    folder = Path(report_folder)
    staged = folder.parent / STAGING / folder.name
    if not staged.is_dir():
        return ""
    finished = [p.parent for p in sorted(staged.glob("*/*/metrics.json"))
                if (p.parent / "params.json").exists()]
    tracked = _tracked(staged)
    if tracked is not None:
        finished = [run for run in finished if run / "metrics.json" in tracked]
    current = 0
    for run in finished:
        code = json.loads((run / "params.json").read_text()).get("code", {})
        scene = run.parent.name
        current += scene in SCENE_MODULES and code.get("code_hash") == current_hash(scene)
    return (f"A rebuild is under way: {current} of the {len(finished)} finished runs "
            f"staged in reports/{STAGING}/{folder.name} were made by this code (docs/reports.md, "
            "\"A rebuild longer than a sitting\").")


def _tracked(folder):
    """The files git tracks under ``folder`` (absolute paths), or None outside the repository."""
    try:
        relative = Path(folder).resolve().relative_to(provenance.REPOSITORY)
    except ValueError:
        return None
    text = provenance._git("ls-files", "--", str(relative))
    if text is None:
        return None
    return {provenance.REPOSITORY / line for line in text.splitlines()}
