"""The README's generated blocks are the committed reports' own words (tools/update_readme.py)."""

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("update_readme", ROOT / "tools" / "update_readme.py")
update_readme = importlib.util.module_from_spec(spec)
spec.loader.exec_module(update_readme)


def test_the_readme_holds_a_block_for_each_committed_tier_report():
    readme = (ROOT / "README.md").read_text()
    tiers = {m.group("tier") for m in update_readme.BLOCK.finditer(readme)}
    assert {"quick", "full"} <= tiers


def test_the_readme_blocks_match_the_committed_reports():
    readme = (ROOT / "README.md").read_text()
    assert update_readme.updated(readme) == readme, "run python tools/update_readme.py"


def test_a_changed_report_changes_the_block(tmp_path):
    summary = {"headline": "3 of 4 checks passed", "provenance": ["runs: 2"],
               "claims": [{"title": "Sod | L1", "reference": "SWIFT", "measured": "0.02",
                           "verdict": "FAIL"}]}
    (tmp_path / "quick").mkdir()
    (tmp_path / "quick" / "summary.json").write_text(json.dumps(summary))
    begin = update_readme.MARKER.format(tier="quick", edge="begin")
    end = update_readme.MARKER.format(tier="quick", edge="end")
    readme = f"intro\n{begin}\nold text\n{end}\nrest\n"
    new = update_readme.updated(readme, tmp_path)
    assert "old text" not in new and "**3 of 4 checks passed**" in new
    assert "| Sod \\| L1 | SWIFT | 0.02 | FAIL |" in new
    assert new.startswith("intro\n") and new.endswith("rest\n")
    summary["headline"] = "4 of 4 checks passed"
    (tmp_path / "quick" / "summary.json").write_text(json.dumps(summary))
    assert update_readme.updated(new, tmp_path) != new
