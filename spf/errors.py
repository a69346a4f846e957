"""Exceptions of the engine that callers tell apart from programming errors.

``NumericalBreakdown``: the run was stopped because its numerics broke down (a NaN or inf in
the state, a time step that collapsed, an energy that went negative, the step budget spent).
The command line maps it to exit code 3, distinct from 1 (a check failed) and 2 (bad input).
"""


class NumericalBreakdown(RuntimeError):
    """The numerics broke down; ``quantity``, ``particle``, ``step`` and ``time`` say where."""

    def __init__(self, message, *, quantity=None, particle=None, step=None, time=None):
        super().__init__(message)
        self.quantity = quantity
        self.particle = particle
        self.step = step
        self.time = time
