"""The drag suite's first-page claims come from the tier rows, with verdicts that follow them."""

import numpy as np

from comparisons.drag import cases
from comparisons.harness.verify import result_row
from comparisons.scenes import drag_decelerating, drag_fixed
from test_drag_tiers import (MACH1, MACH2, MACH3, deceleration, fixed_values, seeded, set5,
                             summary)


def as_rows(scene, summaries):
    rows = [result_row(scene, c, "tier") for c in scene.tier_checks(summaries)]
    return [{**r, "case": "tier"} for r in rows]


def test_fixed_claims_follow_the_rows():
    summaries = [set5(name, drag * 1e35, seed) for name, drags in
                 (("kernel", (14.0, 13.0, 15.0)), ("arithmetic", (10.0, 10.5, 9.5)),
                  ("harmonic", (6.0, 6.5, 5.5))) for seed, drag in enumerate(drags)]
    for mach in (0.2, 0.5, 1.0, 2.0):
        summaries.append(summary(drag_fixed, f"set1 {mach}", {
            "temperature_k": 1e7, "velocity_kms": cases.velocity(mach, 1e7)},
            fixed_values(1e35)))
    claims = {c.title: c for c in drag_fixed.claims(summaries, as_rows(drag_fixed, summaries))}
    drags = next(c for title, c in claims.items() if title.startswith("set 5: the drags"))
    assert drags.verdict == "PASS"  # means 14, 10, 6 e35 against 14, 10, 6 e35
    order = next(c for title, c in claims.items() if title.startswith("set 5: drag order"))
    assert order.verdict in ("PASS", "FAIL") and order.rows
    assert any(title.startswith("eq. 4") for title in claims)
    assert all(c.section == "paper" for c in claims.values())


def test_decelerating_claims_per_table_and_mach():
    summaries = []
    for label, overrides in (("1/3", MACH3), ("1", MACH1), ("2", MACH2)):
        for seed in (0, 1, 2):
            summaries.append(deceleration(f"M={label} {seed}", seeded(overrides, seed), 0.2,
                                          remoras=3.0))
        summaries.append(deceleration(f"M={label} n2", {**overrides, "number_density_factor": 2},
                                      0.18))
    claims = drag_decelerating.claims(summaries, as_rows(drag_decelerating, summaries))
    titles = [c.title for c in claims]
    assert "Table 1, Mach 1/3: R_eff against number density (set 2) x1, x2, x5" in titles
    remoras = next(c for c in claims if c.title.startswith("remoras"))
    assert remoras.verdict == "FAIL"  # 3 against 44
    assert all(c.rows for c in claims)
