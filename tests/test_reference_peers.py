"""The peer snapshots (reference/peers) before they judge spf: scored by the scenes' own
functions, they reproduce the values reference/peers/README.md publishes."""

import pytest

from comparisons.scenes import sedov, sod
from reference import peers

# The README prints three significant figures; 1 % covers its rounding (issue 13).
README_RELATIVE_TOLERANCE = 0.01
SOD_32 = {"minimal": (0.0222, 0.0553, 0.0251), "sphenix": (0.0232, 0.0579, 0.0254)}
SEDOV_32 = {"minimal": (0.935, 2.35, 5.1e-4), "sphenix": (0.964, 1.95, 3.6e-4)}


@pytest.mark.parametrize("scheme", list(peers.SCHEMES))
def test_sod_peer_l1_matches_the_readme(scheme):
    values, _ = sod.peer_l1(32)
    measured = tuple(values[scheme][field] for field in sod.FIELDS)
    assert measured == pytest.approx(SOD_32[scheme], rel=README_RELATIVE_TOLERANCE)


@pytest.mark.parametrize("scheme", list(peers.SCHEMES))
def test_sedov_peer_blast_matches_the_readme(scheme):
    value = sedov.peer_blast(32)[scheme]
    measured = (value["peak radius"], value["peak density"], value["energy change"])
    assert measured == pytest.approx(SEDOV_32[scheme], rel=README_RELATIVE_TOLERANCE)


def test_peer_snapshots_say_which_code_made_them():
    snapshot = peers.load(peers.path("sod", 32))
    assert snapshot["code"]["Code"] == "SWIFT"
    assert snapshot["code"]["Code Version"] == "2026.04"
    assert snapshot["time"] == pytest.approx(0.2)


def test_peer_initial_particles_are_the_ones_swift_ran_from():
    start = peers.load(peers.initial_path("sedov", 32))
    end = peers.load(peers.path("sedov", 32))
    assert sorted(start["ids"]) == sorted(end["ids"])
    assert sum(start["mass"]) == pytest.approx(sum(end["mass"]), rel=1e-6)  # SWIFT stores float32
