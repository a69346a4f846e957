"""The scenes spf knows, by name. A scene is added here and nowhere else."""

import importlib

SCENE_MODULES = {  # in the order spf verify runs them and the report lists them
    "soundwave": "comparisons.scenes.soundwave",
    "sod": "comparisons.scenes.sod",
    "sedov": "comparisons.scenes.sedov",
    "cold_clump": "comparisons.scenes.cold_clump",
    "noisy_glass": "comparisons.scenes.noisy_glass",
    "gravity_forces": "comparisons.scenes.gravity_forces",
    "gravity_periodic": "comparisons.scenes.gravity_periodic",
    "gravity_orbits": "comparisons.scenes.gravity_orbits",
    "glass": "comparisons.scenes.glass",
    "clump_relax": "comparisons.scenes.clump_relax",
    "clump_stability": "comparisons.scenes.clump_stability",
    "drag_fixed": "comparisons.scenes.drag_fixed",
    "drag_decelerating": "comparisons.scenes.drag_decelerating",
    "cluster_halo_relax": "comparisons.scenes.cluster_halo_relax",
    "cluster_halo": "comparisons.scenes.cluster_halo",
    "infall_clump": "comparisons.scenes.infall_clump",
    "cluster_infall": "comparisons.scenes.cluster_infall",
}


def scene_names():
    return list(SCENE_MODULES)


def get_scene(name):
    from .runner import SceneError

    try:
        return importlib.import_module(SCENE_MODULES[name])
    except KeyError:
        raise SceneError(f"unknown scene {name!r}; scenes: {', '.join(SCENE_MODULES)}") from None
