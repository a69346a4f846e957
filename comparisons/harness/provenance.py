"""Provenance that proves which code ran: a content hash of the code behind a scene's results.

A stored result (a run's metrics.json, a cached glass or clump) is reused only by the code that
made it. "The code" of a scene is:
- every Python file of the engine (``spf/``) and of the references (``reference/``);
- the scene's module and every ``comparisons`` module it imports to build, run and measure a
  case, found by reading the import statements (also those inside functions), transitively;
- ``comparisons/harness/runner.py``, which drives every run.
Imports made only inside the scene's report hooks (``tier_checks``, ``tier_markdown``,
``tier_figure``, ``discussion``, ``claims``) are report code: they turn stored metrics into tables, so
changing them re-judges stored runs without re-running them. Imports inside its ``tiers()`` hook
are case lists (comparisons/drag/cases.py): a case only chooses parameters, and every run
records its parameters (a stored run is reused only when they match), so adding or changing a
case re-runs only that case.

The hash is SHA-256 over the files' paths (relative to the repository) and contents, in sorted
order; it does not depend on git, so it also proves identity for an installed copy. Whether the
tree was clean (no hashed file differs from the git revision) and the revision are recorded
beside it.
"""

import ast
import functools
import hashlib
import importlib.util
import subprocess
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[2]
WHOLE_PACKAGES = ("spf", "reference")
ALWAYS = ("comparisons/harness/runner.py",)
REPORT_HOOKS = frozenset({"tier_checks", "tier_markdown", "tier_figure", "discussion", "claims"})
CASE_LIST_HOOKS = frozenset({"tiers"})
NOT_RUN_CODE = REPORT_HOOKS | CASE_LIST_HOOKS


def _module_file(name):
    """The source file of a module or package name, or None when it is not ours."""
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None or spec.origin is None or not spec.origin.endswith(".py"):
        return None
    path = Path(spec.origin).resolve()
    try:
        path.relative_to(REPOSITORY)
    except ValueError:
        return None
    return path


def _imported_names(path, package):
    """Module names imported by a source file, skipping the bodies of report and case-list
    hooks."""
    tree = ast.parse(path.read_text(), filename=str(path))
    names = []

    def visit(node):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name in NOT_RUN_CODE:
            return
        if isinstance(node, ast.Import):
            names.extend(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            names.append(module)
            # "from package import module" imports the module too
            names.extend(f"{module}.{alias.name}" for alias in node.names)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return names


def scene_files(module_name):
    """Repository-relative paths of the files that make up a scene's run code (sorted)."""
    files = set()
    for package in WHOLE_PACKAGES:
        files.update(p for p in (REPOSITORY / package).rglob("*.py"))
    files.update(REPOSITORY / path for path in ALWAYS)
    pending, seen = [module_name], set()
    while pending:
        name = pending.pop()
        if name in seen or not name.startswith("comparisons"):
            continue
        seen.add(name)
        path = _module_file(name)
        if path is None:
            continue
        files.add(path)
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        pending.extend(_imported_names(path, package))
        parent = name.rpartition(".")[0]
        if parent:
            pending.append(parent)  # a package's __init__ runs before its modules
    return sorted(str(Path(f).relative_to(REPOSITORY)) for f in files if Path(f).exists())


@functools.lru_cache(maxsize=None)
def code_hash(module_name):
    """SHA-256 (hex, 16 characters) of the run code of a scene module (see module docstring)."""
    digest = hashlib.sha256()
    for relative in scene_files(module_name):
        digest.update(relative.encode() + b"\0")
        digest.update((REPOSITORY / relative).read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _git(*arguments):
    try:
        result = subprocess.run(["git", *arguments], cwd=REPOSITORY, capture_output=True,
                                text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return result.stdout if result.returncode == 0 else None


@functools.lru_cache(maxsize=None)
def revision():
    """The git revision (12 hex digits) of the repository, or "unknown" outside git."""
    out = _git("rev-parse", "--short=12", "HEAD")
    return out.strip() if out else "unknown"


def clean(module_name):
    """True when none of the scene's hashed files differs from the git revision (or is
    untracked); None outside git."""
    files = scene_files(module_name)
    out = _git("status", "--porcelain", "--", *files)
    if out is None:
        return None
    return out.strip() == ""


def provenance(module_name):
    """What a run records about the code that made it."""
    return {"revision": revision(), "clean": clean(module_name),
            "code_hash": code_hash(module_name), "hashed_files": len(scene_files(module_name))}
