"""``spf run --checkpoint-every SECONDS|STEPS`` and ``--resume``: the integrator keywords.

Restart files go to OUT/checkpoints/checkpoint_<step>.hdf5 (format: spf.checkpoint; the two
newest are kept). A resume continues from the newest readable one, provided it was written by
the same scene with the same parameters and initial conditions (otherwise a CheckpointError
names what differs). With no checkpoint, ``--resume`` never replaces another run
(``no_checkpoint_problem``): it starts from the beginning (and says so) only in an empty folder
or one holding the same run, unfinished (killed before its first checkpoint); a folder holding
another run, or this run finished, is refused as a busy folder is (``--overwrite`` replaces it).
A finished run keeps its last checkpoints; a second ``--resume`` replays the tail after the
newest one and rewrites the same outputs.
"""

import json
import sys
from pathlib import Path

from spf.checkpoint import Checkpointing, check_fingerprint, latest_checkpoint, parse_interval
from spf.errors import CheckpointError

from ..common.jsonio import plain

CHECKPOINT_FOLDER = "checkpoints"


def restart_options(out, checkpoint_every, resume, scene_name, parameters, ic, log=None):
    """spf.integrator.run keywords (checkpoint, resume, fingerprint); {} when neither is asked."""
    from .runner import SceneError

    if checkpoint_every is None and not resume:
        return {}
    if out is None:
        raise SceneError("--checkpoint-every and --resume need an output folder (--out)")
    directory = out / CHECKPOINT_FOLDER
    options = {"fingerprint": {"scene": scene_name, "parameters": plain(parameters),
                               "initial_conditions": str(ic) if ic else "generated"}}
    if checkpoint_every is not None:
        try:
            steps, seconds = parse_interval(checkpoint_every)
        except ValueError as error:
            raise SceneError(str(error)) from None
        options["checkpoint"] = Checkpointing(directory, every_steps=steps, every_seconds=seconds)
    if resume:
        path = latest_checkpoint(directory)
        say = log or (lambda text: print(text, file=sys.stderr))
        if path is None:  # said once the folder is claimed (run_scene): it may be refused
            options["no_checkpoint"] = (f"spf: no checkpoint in {directory}; starting "
                                        f"{scene_name} from the beginning")
        else:
            try:  # the scene's part of the record, before any work (the rest: spf.integrator)
                check_fingerprint(path, options["fingerprint"], only=options["fingerprint"])
            except CheckpointError as error:
                raise SceneError(str(error)) from None
            say(f"spf: resuming {scene_name} from {path}")
            options["resume"] = path
    return options


# What may be in a folder that a resume without a checkpoint starts over in: a run killed before
# it wrote params.json leaves only these (its log and an empty checkpoint folder).
NOTHING_OF_VALUE = ("run.log", CHECKPOINT_FOLDER)


def no_checkpoint_problem(folder, fingerprint):
    """Why ``--resume`` with no checkpoint must not start over in ``folder`` (None if it may):
    the folder holds another run (scene, parameters or initial conditions differ) or this run
    already finished (its metrics.json), and starting over would replace it."""
    from .outputs import MARKER

    folder = Path(folder)
    try:
        stored = json.loads((folder / "params.json").read_text())
    except FileNotFoundError:
        others = sorted(p.name for p in folder.iterdir()
                        if p.name not in NOTHING_OF_VALUE + (MARKER,))
        if not others:
            return None
        listed = ", ".join(others[:4]) + (", ..." if len(others) > 4 else "")
        return (f"output folder {folder} holds another run's files ({listed}) and no checkpoint "
                "to resume from; use --overwrite to replace them, or choose another --out")
    except (OSError, ValueError):
        stored = {}
    differences = _differences(stored, fingerprint)
    finished = (folder / "metrics.json").exists()
    if differences:
        return (f"output folder {folder} holds another {stored.get('scene', 'unknown')} run "
                f"({'finished' if finished else 'unfinished'}; {differences}) and no checkpoint "
                "to resume from; use --overwrite to replace it, or choose another --out")
    if finished:
        return (f"output folder {folder} holds this {fingerprint['scene']} run already finished "
                "(metrics.json) and no checkpoint to resume from: nothing to resume; use "
                "--overwrite to run it again")
    return None


def _differences(stored, fingerprint):
    """What differs between a folder's params.json and this run, in words ('' if nothing)."""
    if stored.get("scene") != fingerprint["scene"]:
        return f"scene {stored.get('scene')!r}, not {fingerprint['scene']!r}"
    theirs, ours = stored.get("parameters") or {}, json.loads(json.dumps(
        fingerprint["parameters"]))
    keys = [k for k in sorted(set(theirs) | set(ours)) if theirs.get(k) != ours.get(k)]
    if keys:
        shown = ", ".join(f"{k} {theirs.get(k)!r} there, {ours.get(k)!r} asked"
                          for k in keys[:3])
        return shown + (f" and {len(keys) - 3} more" if len(keys) > 3 else "")
    if stored.get("initial_conditions") != fingerprint["initial_conditions"]:
        return (f"initial conditions {stored.get('initial_conditions')!r} there, "
                f"{fingerprint['initial_conditions']!r} asked")
    return ""
