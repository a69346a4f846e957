"""The peer snapshots (reference/peers) before they judge spf: scored by the scenes' own
functions, they reproduce the values reference/peers/README.md publishes."""

import numpy as np
import pytest

from comparisons.scenes import sedov, sod
from reference import peers
from reference import sedov as sedov_reference

# The README prints three significant figures (two for the energy changes); 1 % covers the
# former's rounding (issue 13), 5 % the latter's.
README_RELATIVE_TOLERANCE = 0.01
README_ENERGY_RELATIVE_TOLERANCE = 0.05
# reference/peers/README.md: (L1 density, L1 v_x, L1 pressure) in 0.6 < x < 1.5 per
# (scheme, resolution).
SOD = {("minimal", 32): (0.0222, 0.0553, 0.0251), ("sphenix", 32): (0.0232, 0.0579, 0.0254),
       ("minimal", 64): (0.0133, 0.0368, 0.0162), ("sphenix", 64): (0.0142, 0.0409, 0.0162)}
# reference/peers/README.md: (binned peak radius / R, binned peak density, L1 density in the
# shell) and |E_end/E_0 - 1| per (scheme, resolution).
SEDOV = {("minimal", 16): ((0.907, 1.56, 0.479), 1.2e-3),
         ("sphenix", 16): ((0.935, 1.44, 0.433), 2.6e-3),
         ("minimal", 32): ((0.935, 2.35, 0.444), 5.1e-4),
         ("sphenix", 32): ((0.964, 1.95, 0.446), 3.6e-4)}
# Sedov's ambient gas, beyond AMBIENT_RADII shock radii, is at rest; the same particles moved by
# less than SAME_PARTICLE_MOVE of the spacing (another glass: a good fraction of it).
AMBIENT_RADII = 1.5
SAME_PARTICLE_MOVE = 1e-3
# The SWIFT build that made each resolution's files (README.md: the same source revision; the
# resolution-32 build was made from a checkout git called dirty).
REVISION = {32: "v2026.04-57-g8a8f0d79-dirty", 16: "v2026.04-57-g8a8f0d79",
            64: "v2026.04-57-g8a8f0d79"}


def test_every_kept_peer_has_both_schemes_its_initial_particles_and_readme_values():
    assert set(peers.SNAPSHOTS) == ({("sod", r) for _, r in SOD} | {("sedov", r) for _, r in SEDOV})
    for problem, resolution in peers.SNAPSHOTS:
        for scheme in peers.SCHEMES:
            assert peers.path(problem, resolution, scheme).is_file()
        assert peers.initial_path(problem, resolution).is_file()


@pytest.mark.parametrize("scheme, resolution", list(SOD))
def test_sod_peer_l1_matches_the_readme(scheme, resolution):
    values, _, _ = sod.peer_l1(resolution)
    measured = tuple(values[scheme][field] for field in sod.FIELDS)
    assert measured == pytest.approx(SOD[scheme, resolution], rel=README_RELATIVE_TOLERANCE)


@pytest.mark.parametrize("scheme", list(peers.SCHEMES))
def test_the_tabulated_sod_64_values_are_the_snapshots(scheme):
    # peers.SOD_L1_64 (the README's rounded values, still used for Sod 128's spread) against
    # the snapshots kept since
    values, _, _ = sod.peer_l1(64)
    assert values[scheme] == pytest.approx(peers.SOD_L1_64[scheme], rel=README_RELATIVE_TOLERANCE)


@pytest.mark.parametrize("scheme, resolution", list(SEDOV))
def test_sedov_peer_blast_matches_the_readme(scheme, resolution):
    value = sedov.peer_blast(resolution)[scheme]
    measured = (value["peak radius"], value["peak density"], value["L1 density"])
    readme, energy_change = SEDOV[scheme, resolution]
    assert measured == pytest.approx(readme, rel=README_RELATIVE_TOLERANCE)
    assert value["energy change"] == pytest.approx(energy_change,
                                                   rel=README_ENERGY_RELATIVE_TOLERANCE)


@pytest.mark.parametrize("problem, resolution", list(peers.SNAPSHOTS))
def test_peer_snapshots_say_which_code_made_them(problem, resolution):
    for scheme, configured in (("minimal", "'--with-hydro=minimal'"), ("sphenix", "''")):
        snapshot = peers.load(peers.path(problem, resolution, scheme))
        assert snapshot["code"]["Code"] == "SWIFT"
        assert snapshot["code"]["Code Version"] == "2026.04"
        assert snapshot["code"]["Git Revision"] == REVISION[resolution]
        assert snapshot["code"]["Configuration options"] == configured
        assert snapshot["time"] == pytest.approx({"sod": 0.2, "sedov": 0.05}[problem])


@pytest.mark.parametrize("problem, resolution", list(peers.INITIAL))
def test_peer_initial_particles_are_the_ones_swift_ran_from(problem, resolution):
    start = peers.load(peers.initial_path(problem, resolution))
    assert start["time"] == 0.0
    for scheme in peers.SCHEMES:
        end = peers.load(peers.path(problem, resolution, scheme))
        assert np.array_equal(np.sort(start["ids"]), np.sort(end["ids"]))
        assert sum(start["mass"]) == pytest.approx(sum(end["mass"]), rel=1e-6)  # float32 in SWIFT
        if problem == "sedov":
            # beyond 1.5 shock radii the ambient particles have not moved: measured at most
            # 5e-6 (16^3) and 3e-9 (32^3) of the box, where another glass would place them a
            # good fraction of the spacing 1/resolution away
            order_start, order_end = np.argsort(start["ids"]), np.argsort(end["ids"])
            r = np.linalg.norm(start["position"][order_start] - 0.5, axis=1)
            ambient = r > AMBIENT_RADII * sedov_reference.shock_radius(
                sedov.ENERGY, sedov.DENSITY, end["time"], sedov.GAMMA)
            moved = np.abs(end["position"][order_end][ambient]
                           - start["position"][order_start][ambient])
            assert ambient.sum() > 0 and moved.max() < SAME_PARTICLE_MOVE / resolution
