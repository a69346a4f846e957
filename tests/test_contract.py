"""Every registered scene has the pieces of the scene contract (comparisons/harness/contract.py)."""

import dataclasses

import pytest

from comparisons.harness.contract import missing_pieces
from comparisons.harness.registry import get_scene, scene_names
from comparisons.harness.verify import scene_tiers


@pytest.mark.parametrize("name", scene_names())
def test_scene_has_the_contract(name):
    scene = get_scene(name)
    assert missing_pieces(scene) == []
    assert scene.NAME == name
    assert dataclasses.is_dataclass(scene.Params)
    assert scene.Params.__dataclass_params__.frozen
    tiers = scene_tiers(scene)
    if tiers is not None:
        assert set(tiers) <= {"quick", "full", "stress", "ablation"}
