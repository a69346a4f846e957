"""``spf run --checkpoint-every SECONDS|STEPS`` and ``--resume``: the integrator keywords.

Restart files go to OUT/checkpoints/checkpoint_<step>.hdf5 (format: spf.checkpoint; the two
newest are kept). A resume continues from the newest readable one, provided it was written by
the same scene with the same parameters and initial conditions (otherwise a CheckpointError
names what differs); with no checkpoint yet, the run starts from the beginning and says so.
A finished run keeps its last checkpoints; a second ``--resume`` replays the tail after the
newest one and rewrites the same outputs.
"""

import sys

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
        if path is None:
            say(f"spf: no checkpoint in {directory}; starting {scene_name} from the beginning")
        else:
            try:  # the scene's part of the record, before any work (the rest: spf.integrator)
                check_fingerprint(path, options["fingerprint"], only=options["fingerprint"])
            except CheckpointError as error:
                raise SceneError(str(error)) from None
            say(f"spf: resuming {scene_name} from {path}")
            options["resume"] = path
    return options
