"""Rewrite the generated blocks (between their markers) of README.md and docs/reports.md from
the committed reports' summary.json files, so that their numbers are the reports' and cannot go
stale.

    python tools/update_readme.py            # every block, from reports/TIER/summary.json
    python tools/update_readme.py --check    # exit 1 if a block differs (tests run this)

When the report's stored runs were made by code other than the checked-out one (their code
hashes, comparisons/harness/staleness.py), the block opens with a STALE line saying so and since
which revision: computed here, at generation time, so the README test fails until the block says
it.

A block is opened by ``<!-- generated from reports/TIER/summary.json by tools/update_readme.py:
begin -->`` and closed by the same marker ending in ``end -->``; TIER names the report. A
marker that says ``summary.json (headline)`` makes a short block: the STALE line, the headline
and the provenance, without the claims table (the README's full and set-4 blocks; their tables
are in docs/reports.md).
"""

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from a checkout: the repository's packages
    sys.path.insert(0, str(ROOT))
FILES = ("README.md", "docs/reports.md")  # the files holding generated blocks
HEADLINE_ONLY = " (headline)"
MARKER = ("<!-- generated from reports/{tier}/summary.json{style} by tools/update_readme.py: "
          "{edge} -->")


def _pattern(edge, first):
    text = re.escape(MARKER.format(tier="TIER", style="STYLE", edge=edge))
    if first:
        return (text.replace("TIER", r"(?P<tier>[A-Za-z0-9_-]+)")
                .replace("STYLE", f"(?P<style>(?:{re.escape(HEADLINE_ONLY)})?)"))
    return text.replace("TIER", r"(?P=tier)").replace("STYLE", r"(?P=style)")


BLOCK = re.compile(_pattern("begin", True) + r".*?" + _pattern("end", False), re.S)


def _cell(text):
    return str(text).replace("\n", " ").replace("|", "\\|")


def block(summary, tier, stale="", style="", staged=""):
    """A README block: whether its runs are stale (``stale``, a staleness.stale_line), the
    report's headline, its provenance and (unless ``style`` is HEADLINE_ONLY) its claims with
    verdicts."""
    lines = [MARKER.format(tier=tier, style=style, edge="begin"), ""]
    if stale:
        lines += [f"**{stale}**", ""]
    if staged and stale:
        lines += [staged, ""]
    if summary.get("incomplete"):  # cases of the tier without a run (verify.incomplete_line)
        lines += [f"**{summary['incomplete']}**", ""]
    headline = summary["headline"]
    if style == HEADLINE_ONLY:  # its claims table is elsewhere (docs/reports.md)
        headline = headline.replace("in the table below", "in docs/reports.md")
    lines += [f"**{headline}**", ""]
    lines += [f"- {line}" for line in summary["provenance"]]
    if summary.get("claims") and style != HEADLINE_ONLY:
        lines += ["", "| claim | paper or reference | spf | verdict |", "|---|---|---|---|"]
        lines += [f"| {_cell(c['title'])} | {_cell(c['reference'])} | {_cell(c['measured'])} "
                  f"| {_verdict(c)} |" for c in summary["claims"]]
    return "\n".join(lines + ["", MARKER.format(tier=tier, style=style, edge="end")])


def _verdict(claim):
    """A claim's verdict as the report prints it: a negative control's FAIL is its expected
    outcome (comparisons/harness/report.py)."""
    if claim.get("section") == "control":
        return {"FAIL": "FAIL (as it must)",
                "PASS": "**PASS: the judge misses a known fault**"}.get(claim["verdict"],
                                                                      claim["verdict"])
    return claim["verdict"]


def updated(readme, reports=ROOT / "reports"):
    """The README with every generated block rebuilt from reports/TIER/summary.json and the
    code hashes of the runs stored beside it."""
    from comparisons.harness.staleness import folder_stale_line, staged_line

    def rebuild(match):
        tier = match.group("tier")
        folder = Path(reports) / tier
        summary = json.loads((folder / "summary.json").read_text())
        return block(summary, tier, folder_stale_line(folder), match.group("style"),
                     staged_line(folder))

    return BLOCK.sub(rebuild, readme)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reports", default=ROOT / "reports", help="the reports folder")
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 if the README's blocks are stale")
    args = parser.parse_args()
    stale = []
    for name in FILES:
        path = ROOT / name
        text = path.read_text()
        new = updated(text, args.reports)
        if new != text:
            stale.append(name)
            if not args.check:
                path.write_text(new)
    if args.check and stale:
        print(f"{', '.join(stale)}: a generated block differs from its report; run "
              "python tools/update_readme.py", file=sys.stderr)
    sys.exit(1 if args.check and stale else 0)

if __name__ == "__main__":
    main()
