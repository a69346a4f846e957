"""benchmarks/hot_h_probes.py's patches of the neighbour count (docs/mechanism_plan.md, "The
clump-blind h probe" and "The frozen hot h bracket"): a hot particle's N_neigh must lose exactly
the clump particles within its 2 h_i, periodic images included, or be N_SPH, so that hydra's
update keeps its h; nothing else may change."""

import copy
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from spf.density import density_sum, hydra_update
from spf.kernels import KERNEL_CUBIC_SPLINE
from spf.neighbours import kernel_lengths, neighbour_list
from spf.particles import Box
from spf.symmetrisation import SYMMETRISATION_ARITHMETIC

N_SPH = 32
BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _tool():
    spec = importlib.util.spec_from_file_location("hot_h_probes", BENCHMARKS / "hot_h_probes.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


def _brute_counts(position, h, length, keep):
    d = position[:, None, :] - position[None, :, :]
    d -= length * np.round(d / length)
    r2 = np.einsum("ijk,ijk->ij", d, d)
    return ((r2 < 4.0 * h[:, None] ** 2) & keep[None, :]).sum(axis=1)


def _particles(seed=1, n_hot=300, n_clump=20, length=1.0):
    rng = np.random.default_rng(seed)
    hot = rng.uniform(0.0, length, (n_hot, 3))
    clump = (np.array([0.02, 0.5, 0.5]) + rng.normal(0.0, 0.03, (n_clump, 3))) % length
    position = np.vstack([hot, clump])  # the clump straddles the box's x = 0 face
    mass = np.r_[np.full(n_hot, 1.0), np.full(n_clump, 0.3)]
    h = np.r_[rng.uniform(0.08, 0.14, n_hot), np.full(n_clump, 0.03)]
    return position, mass, h, Box((length,) * 3)


def _counts(function, position, mass, h, box):
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    density, counts = np.empty(len(h)), np.empty(len(h))
    function(position, mass, h, offsets, index, kernel_lengths(box), SYMMETRISATION_ARITHMETIC,
             KERNEL_CUBIC_SPLINE, density, counts)
    return density, counts


def test_a_hot_particle_counts_no_clump_particle_and_the_rest_is_unchanged():
    position, mass, h, box = _particles()
    plain_density, plain = _counts(density_sum, position, mass, h, box)
    density, blind = _counts(_tool().probed(density_sum, "clump_blind", N_SPH), position, mass,
                             h, box)
    clump = mass == 0.3
    everything = _brute_counts(position, h, 1.0, np.ones(len(h), bool))
    hot_only = _brute_counts(position, h, 1.0, ~clump)
    assert np.array_equal(plain, everything)  # the count the patch starts from: spf's
    assert np.array_equal(blind[~clump], hot_only[~clump])
    assert (blind[~clump] < plain[~clump]).sum() > 10  # the test has hot particles near it
    assert np.array_equal(blind[clump], plain[clump])
    assert np.array_equal(density, plain_density)


def test_particles_of_one_mass_are_left_alone_and_three_masses_refused():
    position, mass, h, box = _particles()
    blind = _tool().probed(density_sum, "clump_blind", N_SPH)
    _, plain = _counts(density_sum, position, np.ones(len(h)), h, box)
    _, same = _counts(blind, position, np.ones(len(h)), h, box)
    assert np.array_equal(same, plain)
    mass[:5] = 2.0
    with pytest.raises(ValueError, match="3 particle masses"):
        _counts(blind, position, mass, h, box)


def test_a_frozen_hot_h_is_kept_by_hydras_update_and_the_clumps_is_not():
    position, mass, h, box = _particles()
    _, plain = _counts(density_sum, position, mass, h, box)
    _, frozen = _counts(_tool().probed(density_sum, "frozen_hot", N_SPH), position, mass, h, box)
    clump = mass == 0.3
    updated = hydra_update(h, frozen, N_SPH, 0.0)
    assert np.array_equal(updated[~clump], h[~clump])
    assert np.array_equal(frozen[clump], plain[clump])
    assert not np.allclose(hydra_update(h, plain, N_SPH, 0.0)[~clump], h[~clump])


@pytest.mark.parametrize("arm", ["clump_blind", "frozen_hot", "h_limit"])
def test_each_committed_record_is_its_scripts_output_of_the_committed_runs(arm):
    tool = _tool()
    record = json.loads(tool.record_path(arm, "json").read_text())
    assert tool.record_path(arm, "md").read_text() == tool.markdown(record)
    stored = sorted(tool.stored_runs(arm).glob("*/metrics.json"))
    assert len(stored) == record["runs"] == 12
    again = {q: list(v) for q, v in
             tool.measured(tool.stored_runs(arm), tool.SETTING.get(arm)).items()
             if q in record["probe"]}
    assert json.dumps(record["probe"], sort_keys=True) == json.dumps(again, sort_keys=True)


def test_the_rules_say_no_for_a_probe_equal_to_the_defaults_and_yes_for_a_separated_one():
    # a control: the defaults read as the probe must give "stay together" and "does not
    # restore"; the same record with E and K/H moved up by 3 standard errors must say yes
    tool = _tool()
    record = json.loads(tool.record_path("frozen_hot", "json").read_text())
    same = copy.deepcopy(record)
    same["probe"] = copy.deepcopy(record["defaults"])
    _, edges, separation, spread = tool.verdicts(same)
    assert edges == "the edges stay together" and separation == 0.0
    assert spread == "a frozen hot h does not restore the spread"
    moved = copy.deepcopy(same)
    for quantity in ("E", "K/H"):
        value, error = moved["probe"][quantity]
        moved["probe"][quantity] = [value + 3.0 * np.hypot(error, error), error]
    _, edges, _, spread = tool.verdicts(moved)
    assert edges == "the edges separate when the hot h is frozen"
    assert spread == "a frozen hot h restores the spread"
