"""Exceptions of the engine that callers tell apart from programming errors.

``NumericalBreakdown``: the run was stopped because its numerics broke down (a NaN or inf in
the state, a time step that collapsed, an energy that went negative, the step budget spent).
The command line maps it to exit code 3, distinct from 1 (a check failed) and 2 (bad input).

``InputError``: the input cannot be used (a parameter value, an initial-condition file, an
output folder). It carries every problem found, one line each, so that a user fixes them all in
one go; the command line prints each line and exits with code 2.
"""


class NumericalBreakdown(RuntimeError):
    """The numerics broke down; ``quantity``, ``particle``, ``step`` and ``time`` say where."""

    def __init__(self, message, *, quantity=None, particle=None, step=None, time=None):
        super().__init__(message)
        self.quantity = quantity
        self.particle = particle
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
