"""Rewrite the README's generated block (between the headline markers) from a committed
report's summary.json, so that the README's numbers are the report's and cannot go stale.

    python tools/update_readme.py            # from reports/full/summary.json
    python tools/update_readme.py --check    # exit 1 if the README differs (tests run this)
"""

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BEGIN = "<!-- generated from reports/full/summary.json by tools/update_readme.py: begin -->"
END = "<!-- generated from reports/full/summary.json by tools/update_readme.py: end -->"


def block(summary):
    """The README's headline block: the report's headline, provenance and paper claims."""
    lines = [BEGIN, "", f"**{summary['headline']}**", ""]
    lines += [f"- {line}" for line in summary["provenance"]]
    paper = [c for c in summary["claims"] if c["section"] == "paper"]
    if paper:
        lines += ["", "| the paper's claim | paper | spf | verdict |", "|---|---|---|---|"]
        lines += [f"| {c['title']} | {c['reference']} | {c['measured']} | {c['verdict']} |"
                  .replace("\n", " ") for c in paper]
    return "\n".join(lines + ["", END])


def updated(readme, summary):
    start, end = readme.index(BEGIN), readme.index(END) + len(END)
    return readme[:start] + block(summary) + readme[end:]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--summary", default=ROOT / "reports" / "full" / "summary.json")
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    summary = json.loads(Path(args.summary).read_text())
    readme_path = ROOT / "README.md"
    readme = readme_path.read_text()
    new = updated(readme, summary)
    if args.check:
        sys.exit(0 if new == readme else 1)
    readme_path.write_text(new)


if __name__ == "__main__":
    main()
