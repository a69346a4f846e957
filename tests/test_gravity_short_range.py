"""P3M's short-range pair sum against a direct O(N^2) sum of the same pair law, and its table.

The pair law (spf.gravity.periodic_short_range): a_i = -G sum_j m_j [F_soft(r) - F_long(r)] x_ij
and phi_i = -G sum_j m_j [P_soft(r) - P_long(r)] over j != i with r_ij < r_cut (minimum image),
with F_long = [1 - S(x)]/r^3, P_long = erf(x)/r, x = r/(2 r_s). The reference below evaluates
it pair by pair with scipy's erf and the softening shapes of spf.gravity.softening.
"""

import numpy as np
import pytest

from spf.gravity.periodic_short_range import (_interpolate, long_range_shapes, long_range_table,
                                              short_range)
from spf.gravity.softening import KERNEL_PLUMMER, KERNEL_SPLINE, softened_shapes

# The table interpolates a factor smooth on the scale r_s with 4096 cubics over [0, 6 r_s]:
# the interpolation error (step/r_s)^4 ~ 1e-14 leaves round-off.
TABLE_TOLERANCE = 1e-12
# Near r_cut, F_soft - F_long = S(x)/r^3 keeps 4.4e-4 of 1/r^3: the table's 1e-13 and the
# subtraction's round-off become ~2e-10 of that pair's force (measured 2.2e-10 with Plummer).
PAIR_SUM_TOLERANCE = 1e-9
# Potentials cancel less (erfc(3) = 2.2e-5 of 1/r at r_cut): round-off of the sums only.
POTENTIAL_TOLERANCE = 1e-10
# With and without potentials the force sums are vectorised differently: round-off only.
ROUND_OFF = 1e-12

BOX = 1.0
SPLIT_RADIUS = 1.25 * BOX / 64  # the solver's defaults: r_s = 1.25 mesh cells of a 64^3 mesh
R_CUT = 6.0 * SPLIT_RADIUS
SOFTENINGS = [(KERNEL_PLUMMER, 0.0), (KERNEL_PLUMMER, 0.002), (KERNEL_SPLINE, 0.0084),
              (KERNEL_SPLINE, 0.1)]


def test_long_range_table_matches_its_formula():
    table, inv_step = long_range_table(SPLIT_RADIUS, R_CUT)
    r = np.concatenate([np.linspace(0.0, R_CUT * (1 - 1e-12), 20001),
                        np.random.default_rng(1).uniform(0.0, R_CUT, 20000)])
    force, potential = long_range_shapes(r, SPLIT_RADIUS)
    force_table = np.array([_interpolate(x, table, inv_step, 0) for x in r])
    potential_table = np.array([_interpolate(x, table, inv_step, 4) for x in r])
    assert np.max(np.abs(force_table / force - 1.0)) < TABLE_TOLERANCE
    assert np.max(np.abs(potential_table / potential - 1.0)) < TABLE_TOLERANCE


def direct_short_range(pos, mass, kernel_id, length):
    d = pos[:, None, :] - pos[None, :, :]
    d -= BOX * np.round(d / BOX)
    r = np.sqrt(np.einsum("ijk,ijk->ij", d, d))
    pairs = ~np.eye(len(mass), dtype=bool) & (r < R_CUT)
    if length == 0.0:
        pairs &= r > 0.0  # a coincident Newtonian pair has no defined force: the solver skips it
    safe = np.where(pairs, r, 1.0)
    f_long, p_long = long_range_shapes(safe, SPLIT_RADIUS)
    if length > 0.0:
        f_soft, p_soft = softened_shapes(safe.ravel(), kernel_id, length)
        f_soft, p_soft = f_soft.reshape(safe.shape), p_soft.reshape(safe.shape)
    else:
        f_soft, p_soft = safe ** -3.0, 1.0 / safe
    force = np.where(pairs, f_soft - f_long, 0.0) * mass[None, :]
    potential = np.where(pairs, p_soft - p_long, 0.0) * mass[None, :]
    acc = -np.einsum("ij,ijk->ik", force, d)
    return acc, -potential.sum(axis=1), np.einsum("ij,ij->i", np.abs(force), r)


@pytest.fixture(scope="module")
def clustered():
    rng = np.random.default_rng(3)
    pos = rng.random((1200, 3))
    pos[:250] = (0.5 + 0.01 * rng.standard_normal((250, 3))) % BOX  # a clump inside one cell
    # on faces and corners, pairs across them (1e-9 apart, round-off of the image arithmetic
    # would dominate the Newtonian 1/r^2; at 1e-3 it does not)
    pos[250:260] = rng.choice([0.0, 1e-3, BOX - 1e-3], size=(10, 3))
    pos[pos >= BOX] = 0.0
    return pos, rng.uniform(0.5, 1.5, 1200)


@pytest.mark.parametrize("kernel_id, length", SOFTENINGS)
def test_short_range_matches_direct_pair_sum(clustered, kernel_id, length):
    pos, mass = clustered
    acc, pot = short_range(pos, mass, BOX, SPLIT_RADIUS, R_CUT, 1.0, kernel_id, length, True)
    acc_ref, pot_ref, scale = direct_short_range(pos, mass, kernel_id, length)
    error = np.max(np.abs(acc - acc_ref), axis=1)
    assert np.all(error <= PAIR_SUM_TOLERANCE * scale), np.max(error / scale)
    assert np.max(np.abs(pot - pot_ref)) <= POTENTIAL_TOLERANCE * np.max(np.abs(pot_ref))
    assert np.count_nonzero(scale) > 0.99 * len(mass)  # nearly all have partners inside r_cut


@pytest.mark.parametrize("kernel_id, length", SOFTENINGS)
def test_potentials_are_skipped_when_not_asked_for(clustered, kernel_id, length):
    pos, mass = clustered
    acc, pot = short_range(pos, mass, BOX, SPLIT_RADIUS, R_CUT, 1.0, kernel_id, length, True)
    acc_only, none = short_range(pos, mass, BOX, SPLIT_RADIUS, R_CUT, 1.0, kernel_id, length,
                                 False)
    assert none is None
    np.testing.assert_allclose(acc_only, acc, rtol=0.0, atol=ROUND_OFF * np.abs(acc).max())
