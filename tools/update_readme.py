"""Rewrite the README's generated blocks (between their markers) from the committed reports'
summary.json files, so that the README's numbers are the reports' and cannot go stale.

    python tools/update_readme.py            # every block, from reports/TIER/summary.json
    python tools/update_readme.py --check    # exit 1 if the README differs (tests run this)

When the report's stored runs were made by code other than the checked-out one (their code
hashes, comparisons/harness/staleness.py), the block opens with a STALE line saying so and since
which revision: computed here, at generation time, so the README test fails until the block says
it.

A block is opened by ``<!-- generated from reports/TIER/summary.json by tools/update_readme.py:
begin -->`` and closed by the same marker ending in ``end -->``; TIER names the report.
"""

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from a checkout: the repository's packages
    sys.path.insert(0, str(ROOT))
MARKER = "<!-- generated from reports/{tier}/summary.json by tools/update_readme.py: {edge} -->"
BLOCK = re.compile(re.escape(MARKER.format(tier="TIER", edge="begin"))
                   .replace("TIER", r"(?P<tier>[A-Za-z0-9_-]+)")
                   + r".*?" + re.escape(MARKER.format(tier="TIER", edge="end"))
                   .replace("TIER", r"(?P=tier)"), re.S)


def _cell(text):
    return str(text).replace("\n", " ").replace("|", "\\|")


def block(summary, tier, stale=""):
    """A README block: whether its runs are stale (``stale``, a staleness.stale_line), the
    report's headline, its provenance and its claims with verdicts."""
    lines = [MARKER.format(tier=tier, edge="begin"), ""]
    if stale:
        lines += [f"**{stale}**", ""]
    lines += [f"**{summary['headline']}**", ""]
    lines += [f"- {line}" for line in summary["provenance"]]
    if summary.get("claims"):
        lines += ["", "| claim | paper or reference | spf | verdict |", "|---|---|---|---|"]
        lines += [f"| {_cell(c['title'])} | {_cell(c['reference'])} | {_cell(c['measured'])} "
                  f"| {c['verdict']} |" for c in summary["claims"]]
    return "\n".join(lines + ["", MARKER.format(tier=tier, edge="end")])


def updated(readme, reports=ROOT / "reports"):
    """The README with every generated block rebuilt from reports/TIER/summary.json and the
    code hashes of the runs stored beside it."""
    from comparisons.harness.staleness import folder_stale_line

    def rebuild(match):
        tier = match.group("tier")
        folder = Path(reports) / tier
        summary = json.loads((folder / "summary.json").read_text())
        return block(summary, tier, folder_stale_line(folder))

    return BLOCK.sub(rebuild, readme)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reports", default=ROOT / "reports", help="the reports folder")
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 if the README's blocks are stale")
    args = parser.parse_args()
    readme_path = ROOT / "README.md"
    readme = readme_path.read_text()
    new = updated(readme, args.reports)
    if args.check:
        if new != readme:
            print("README.md: a generated block differs from its report; run "
                  "python tools/update_readme.py", file=sys.stderr)
        sys.exit(0 if new == readme else 1)
    readme_path.write_text(new)


if __name__ == "__main__":
    main()
