"""Exceptions of the engine that callers tell apart from programming errors.

``NumericalBreakdown``: the run was stopped because its numerics broke down (a NaN or inf in
the state, a time step that collapsed, an energy that went negative, the step budget spent).
The command line maps it to exit code 3, distinct from 1 (a check failed) and 2 (bad input).
``CheckpointError``: a restart file that cannot be used for the run asked for (exit code 2).

``InputError``: the input cannot be used (a parameter value, an initial-condition file, an
output folder). It carries every problem found, one line each, so that a user fixes them all in
one go; the command line prints each line and exits with code 2.
"""


class NumericalBreakdown(RuntimeError):
    """The numerics broke down; ``quantity``, ``particle`` (index in the state's current order),
    ``particle_id``, ``step`` and ``time`` say where."""

    def __init__(self, message, *, quantity=None, particle=None, step=None, time=None,
                 particle_id=None):
        super().__init__(message)
        self.quantity = quantity
        self.particle = particle
        self.particle_id = particle_id
        self.step = step
        self.time = time


class InputError(ValueError):
    """Unusable input; ``problems`` lists one line per problem (each naming the parameter,
    value or file and what would be valid)."""

    def __init__(self, problems):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = [str(p) for p in problems] or ["unusable input"]
        super().__init__("; ".join(self.problems))


class CheckpointError(InputError):
    """A restart file that cannot be used: unreadable, of another format version, or made by a
    different run (other physics, parameters, particle count or output times). The command
    line treats it as an input error (exit code 2); the message names the file and the
    mismatch."""
