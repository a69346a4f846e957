"""Progress of long work, wherever it runs: a one-line record every ``INTERVAL_S`` seconds.

``ProgressReporter`` is the callable that ``spf.integrator.run`` calls after every step (its
``progress`` argument accepts a callable ``progress(state)``; the callable's truth value says
whether the integrator's own tqdm bar shows too). It writes

    [spf] sod res32: t = 0.0812/0.2 (41%), step 27, wall 12 s, ~17 s left

to stderr when stderr is not a terminal (a terminal has the tqdm bar instead), and always to the
run.log of the run's output folder. Runs started inside another run (a cached glass made for a
Sod tube) write to the outer run's log.

``compile_notice()`` is the line said once per process when numba's cache holds none of the hot
kernels yet: the first run of a fresh install spends most of its start compiling them.
"""

import math
import sys
import time

# 10-30 s asked by issue 10: often enough to see a run is alive, rare enough for a log.
INTERVAL_S = 15.0
# The time left is extrapolated from the steps after the first one (the first loads or compiles
# the kernels: a Sod case whose first record came 15 s in, most of it loading, said '~63.6 min
# left' and ended 4 s later), and only once this many have been timed: a few steps' rate is
# noise (dt adapts over the first steps).
ESTIMATE_AFTER_STEPS = 10
# Measured on this machine (2 cores, load ~7): a tiny glass run took 26.5 s with an empty numba
# cache and 4.2 s with a warm one; the gravity solvers add their own kernels.
COMPILE_NOTICE = ("spf: compiling the numba kernels on first use (about half a minute for the "
                  "hydro kernels, longer with gravity); later runs load them from numba's cache")
_logs = []  # run.log writers of the runs in progress, innermost last
_noticed = []


def push_log(write):
    _logs.append(write)


def pop_log(write):
    if write in _logs:
        _logs.remove(write)


def log(line, stream=None):
    """Write a line to the innermost run.log and, when given, to ``stream``."""
    if _logs:
        _logs[-1](line)
    if stream is not None:
        print(line, file=stream, flush=True)


def _is_terminal(stream):
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


class ProgressReporter:
    """Called after every step with the integrator's state; see the module docstring.

    show: None shows records on ``stream`` when it is not a terminal (and the tqdm bar when it
    is); False shows nothing on ``stream`` (records still go to run.log); True shows the bar.
    """

    def __init__(self, label, t_end, show=None, stream=None, interval=None,
                 clock=time.monotonic):
        self.label = label
        self.t_end = float(t_end)
        self.stream = sys.stderr if stream is None else stream
        terminal = _is_terminal(self.stream)
        self.bar = bool(show) if show is not None else terminal
        self.records_to_stream = show is None and not terminal
        self.interval = INTERVAL_S if interval is None else interval
        self.clock = clock
        self.start = clock()
        self.last = self.start
        self.steps = 0
        self.base = None  # (clock, t, step) after the first step: the rate is measured from it

    def __bool__(self):
        """Whether the integrator shows its tqdm bar."""
        return self.bar

    def __call__(self, state):
        self.steps = state.step
        now = self.clock()
        if self.base is None:
            self.base = (now, state.time, state.step)
        if now - self.last >= self.interval:
            self.last = now
            self.emit(state.time, state.step, now)

    def record(self, t, step, now=None):
        """The one-line record at time t after ``step`` steps."""
        now = self.clock() if now is None else now
        wall = now - self.start
        if self.t_end > 0:
            fraction = min(max(t / self.t_end, 0.0), 1.0)
            since, t_since, step_since = self.base or (self.start, 0.0, 0)
            timed = step - step_since >= ESTIMATE_AFTER_STEPS and t > t_since
            left = ((now - since) * max(self.t_end - t, 0.0) / (t - t_since) if timed
                    else math.inf)
            where = f"t = {t:.4g}/{self.t_end:.4g} ({fraction:.0%})"
        else:
            left, where = math.nan, f"t = {t:.4g}"
        remaining = f", ~{format_duration(left)} left" if math.isfinite(left) else ""
        return f"[spf] {self.label}: {where}, step {step}, wall {format_duration(wall)}{remaining}"

    def emit(self, t, step, now=None):
        log(self.record(t, step, now), self.stream if self.records_to_stream else None)

    def finish(self, t, step):
        """A last record when the run ends (to run.log; to the stream if records go there and
        the run was long enough to have shown any)."""
        line = self.record(t, step) + " (done)"
        long = self.clock() - self.start >= self.interval
        log(line, self.stream if self.records_to_stream and long else None)


def format_duration(seconds):
    if not math.isfinite(seconds):
        return "?"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


# Kernels every hydro run calls (the pair list), compiled with cache=True at module level: their
# cache index files say whether numba's cache (NUMBA_CACHE_DIR, else __pycache__) is warm. The
# density and force loops themselves are closures made per choice of symmetrisation and kernel
# (spf.density._density_loop), so they are not attributes to look at; hydro_forces and
# density_sum, looked at before, are plain functions, and the check was always False.
CACHE_PROBES = (("spf.neighbours", "build_cell_list"), ("spf.neighbours", "_symmetric_completion"))


def numba_cache_is_cold():
    """True when numba's on-disk cache holds none of the engine's hot kernels (the first run
    of a fresh install); False when it does or when it cannot be told."""
    import importlib
    import os

    paths = []
    for module, name in CACHE_PROBES:
        try:  # numba's cache layout is not public API: unknown means not cold
            paths.append(getattr(importlib.import_module(module), name)
                         ._cache._cache_file._index_path)
        except (ImportError, AttributeError):
            return False
    return not any(os.path.exists(path) for path in paths)


def compile_notice(stream=None):
    """Say once per process, before the first run, that the kernels are being compiled."""
    if _noticed or not numba_cache_is_cold():
        return
    _noticed.append(True)
    log(COMPILE_NOTICE, sys.stderr if stream is None else stream)
