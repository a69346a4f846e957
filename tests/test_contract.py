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


# ---------------------------------------- report companions: report hooks outside the code hash

def _fake_scene(monkeypatch, scene_hooks, companion_hooks):
    """A scene module named fake_scene and its report companion, registered in sys.modules."""
    import importlib.machinery
    import sys
    import types

    from comparisons.harness.contract import COMPANIONS

    modules = {}
    for name, hooks in (("fake_scene", scene_hooks), (f"{COMPANIONS}.fake_scene",
                                                       companion_hooks)):
        module = types.ModuleType(name)
        module.__spec__ = importlib.machinery.ModuleSpec(name, None)
        module.NAME = "fake_scene"
        for hook in hooks:
            setattr(module, hook, lambda *a, _hook=hook, _where=name: (_hook, _where))
        monkeypatch.setitem(sys.modules, name, module)
        modules[name] = module
    return modules["fake_scene"]


def test_a_report_hook_is_found_in_the_scene_or_its_companion(monkeypatch):
    from comparisons.harness.contract import report_hook

    scene = _fake_scene(monkeypatch, ["discussion"], ["tier_figure"])
    assert report_hook(scene, "discussion")() == ("discussion", "fake_scene")
    assert report_hook(scene, "tier_figure")() == ("tier_figure",
                                                   "comparisons.report_hooks.fake_scene")
    assert report_hook(scene, "claims") is None
    # a stand-in without a NAME (tests build scenes from SimpleNamespace) has no companion
    from types import SimpleNamespace

    assert report_hook(SimpleNamespace(discussion=print), "discussion") is print


def test_a_hook_in_both_or_a_run_hook_in_the_companion_is_refused(monkeypatch):
    from comparisons.harness.contract import report_hook

    scene = _fake_scene(monkeypatch, ["claims"], ["claims"])
    with pytest.raises(TypeError, match="both define claims"):
        report_hook(scene, "claims")
    with pytest.raises(ValueError, match="'metrics' is not a report hook"):
        report_hook(scene, "metrics")  # run code stays in the scene, inside its hash


@pytest.mark.parametrize("name", scene_names())
def test_report_companions_are_report_code_only(name):
    """No registered scene defines a hook twice, and a companion is never part of its scene's
    code hash (so a hook added there re-judges stored runs instead of invalidating them)."""
    from comparisons.harness import provenance
    from comparisons.harness.contract import report_companion, report_hook

    scene = get_scene(name)
    for hook in provenance.REPORT_HOOKS:
        report_hook(scene, hook)
    companion = report_companion(scene)
    if companion is not None:
        relative = companion.__file__.split("/comparisons/", 1)[1]
        assert f"comparisons/{relative}" not in provenance.scene_files(scene.__name__)
        assert not set(vars(companion)) & {"Params", "metrics", "physics", "initial_conditions"}


def test_the_decelerating_companion_draws_the_peer_figures(tmp_path):
    from comparisons.drag import cross_code, remora_sensitivity
    from comparisons.harness.contract import report_hook

    draw = report_hook(get_scene("drag_decelerating"), "tier_figure")
    drawn = draw([], tmp_path)  # from the stored SWIFT and spf records alone
    paths = [path for path, caption in drawn]
    assert [p.name for p in paths] == [cross_code.FIGURE, remora_sensitivity.FIGURE]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_tier_figures_accept_paths_and_captioned_pairs_and_refuse_the_rest(tmp_path):
    from types import SimpleNamespace

    from comparisons.harness.verify import tier_figures

    scene = SimpleNamespace(NAME="fake")
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert tier_figures(scene, None) == []
    assert tier_figures(scene, a) == [(a, None)]
    assert tier_figures(scene, [a, (b, "b's caption"), None]) == [(a, None), (b, "b's caption")]
    with pytest.raises(TypeError, match="fake's tier_figure returned"):
        tier_figures(scene, (a, b))  # two paths in a tuple: ambiguous with (path, caption)
