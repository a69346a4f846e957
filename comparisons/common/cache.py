"""A disk cache of scene end states (relaxed glasses, relaxed clumps), keyed by parameters.

A cached state is a snapshot named after the scene and a hash of its resolved parameters, the
scene's ``CACHE_VERSION`` and the content hash of the code that makes it, so changing any
parameter, the relaxation recipe or the engine makes a new entry, and no scene ever recomputes a
state it already has.
"""

import hashlib
import json
import os
import sys
from pathlib import Path

from spf.errors import InputError
from spf.snapshot import read_snapshot, write_snapshot


def cache_dir():
    """$SPF_CACHE_DIR, else ~/.cache/spf."""
    return Path(os.environ.get("SPF_CACHE_DIR") or Path.home() / ".cache" / "spf")


def cache_key(scene, p):
    """Hash of the scene, its CACHE_VERSION, its resolved parameters and the content hash of the
    code that makes the state (harness/provenance.py): a state made by other code is not reused."""
    from ..harness.provenance import code_hash

    text = json.dumps({"scene": scene.NAME, "version": getattr(scene, "CACHE_VERSION", 0),
                       "code_hash": code_hash(scene.__name__),
                       **{k: getattr(p, k) for k in p.__dataclass_fields__}},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def cached_end_state(scene, overrides, progress=None):
    """The particles at the end of ``scene`` run with ``overrides``: (particles, box, hit)."""
    from ..harness.progress import log
    from ..harness.runner import params_dict, resolve_params, run_scene

    p = resolve_params(scene, overrides)
    path = cache_dir() / scene.NAME / f"{scene.NAME}_{cache_key(scene, p)}.hdf5"
    if path.exists():
        try:
            particles, box, _, _ = read_snapshot(path)
            return particles, box, True
        except InputError as error:  # a damaged entry is made again, not trusted
            log(f"spf: cache entry unusable, made again: {error.problems[0]}", sys.stderr)
    result, _, _ = run_scene(scene, overrides, progress=progress, case="for the cache")
    _, box, units = scene.initial_conditions(p)
    write_snapshot(path, result.particles, box, result.time, units=units,
                   parameters=params_dict(p), code={"purpose": f"cached {scene.NAME} end state"})
    return result.particles, box, False
