"""Ctrl-C ends any spf command with exit code 130 and the one line ``spf: interrupted``.

The command line (cli.main run as the program) installs ``on_interrupt`` as the SIGINT handler.
Two ways out, chosen when the signal arrives:

- unwinding (KeyboardInterrupt, as Python's own handler does): the runs in progress log that
  they stopped, release their folders and remove their temporary files on the way out; taken
  when the main thread is the only thread;
- exiting at once (``os._exit``), taken at a second Ctrl-C and where unwinding is unsafe
  (``unwinding_is_safe``): other threads alive, or numba / llvmlite code on the stack. Both
  crashed: scipy's cKDTree.query(workers=-1) runs its worker threads in C on buffers that the
  interrupted main thread frees as it unwinds, and a KeyboardInterrupt inside llvmlite's
  finalizer (numba loading the kernels from its cache) left a half-disposed LLVM object (SIGINT
  2-3 s into ``spf run sod`` ended in a segmentation fault in 6 of 17 tries). The innermost
  run.log still gets its "stopped" line, and child processes (spf verify --jobs) are
  terminated first.

After unwinding, cli.main also leaves through ``exit_now``: interpreter shutdown is skipped, so
nothing half-stopped (a thread, a half-imported module) runs again. KeyboardInterrupt can also
arrive wrapped: raised inside numba's dispatcher it surfaces as ``SystemError: CPUDispatcher(...)
returned a result with an exception set`` whose __context__ is the KeyboardInterrupt;
``is_interrupt`` recognises that chain.
"""

import os
import signal
import sys
import threading

MESSAGE = "spf: interrupted"
EXIT_INTERRUPTED = 130  # 128 + SIGINT, what shells report for a command stopped by Ctrl-C
_state = {"interrupted": False, "on_exit": []}


def install():
    """Make ``on_interrupt`` the process's SIGINT handler (main thread only)."""
    _state["interrupted"] = False
    signal.signal(signal.SIGINT, on_interrupt)


def at_hard_exit(callback):
    """Call ``callback()`` before an immediate exit (e.g. to log that a run stopped); returns
    a function that removes it again."""
    _state["on_exit"].append(callback)
    return lambda: _state["on_exit"].remove(callback) if callback in _state["on_exit"] else None


def on_interrupt(signum=None, frame=None):
    if _state["interrupted"] or not unwinding_is_safe(frame):
        hard_exit()
    _state["interrupted"] = True
    raise KeyboardInterrupt


# Packages whose Python code an exception must not cut through: numba loading or compiling a
# kernel, and llvmlite freeing its LLVM objects (an interrupt there left a half-disposed object
# and a segmentation fault later, measured).
UNSAFE_PACKAGES = tuple(f"{os.sep}{name}{os.sep}" for name in ("numba", "llvmlite"))


# Threads that only sleep and touch nothing of a run: tqdm's monitor (started with any bar,
# shown or not) wakes every 10 s to look at its bars' refresh times.
IDLE_THREADS = ("tqdm_monitor",)


def unwinding_is_safe(frame):
    """Whether raising KeyboardInterrupt in ``frame`` (the main thread's, where the signal
    arrived) unwinds cleanly: no other thread alive (one could be using memory the unwinding
    frees; IDLE_THREADS aside), no frame of numba or llvmlite on the stack, and no finalizer
    (``__del__``: Python ignores an exception there, and Ctrl-C would be lost)."""
    if any(thread is not threading.main_thread() and thread.name not in IDLE_THREADS
           for thread in threading.enumerate()):
        return False
    while frame is not None:
        code = frame.f_code
        if code.co_name == "__del__" or any(p in code.co_filename for p in UNSAFE_PACKAGES):
            return False
        frame = frame.f_back
    return True


def is_interrupt(error):
    """True if ``error`` is a KeyboardInterrupt or was raised while handling one (its
    __cause__ / __context__ chain holds one)."""
    seen = set()
    while error is not None and id(error) not in seen:
        if isinstance(error, KeyboardInterrupt):
            return True
        seen.add(id(error))
        error = error.__cause__ or error.__context__
    return False


def hard_exit():
    """Log, stop the child processes, print the one line and leave at once (no unwinding)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # a third Ctrl-C must not interrupt this
    for callback in list(_state["on_exit"]):
        try:
            callback()
        except Exception:  # the exit must happen whatever a log write does
            pass
    _terminate_children()
    try:
        os.write(2, (MESSAGE + "\n").encode())
    except OSError:
        pass
    exit_now(EXIT_INTERRUPTED)


def exit_now(code):
    """Flush the standard streams and end the process with ``code``, skipping shutdown."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:
            pass
    os._exit(code)


def _terminate_children():
    if "multiprocessing" not in sys.modules:
        return
    for child in sys.modules["multiprocessing"].active_children():
        try:
            child.terminate()
        except Exception:
            pass


def quiet_worker():
    """Initializer of worker processes: the parent handles Ctrl-C (and terminates them), so a
    worker ignores SIGINT rather than print a traceback of its own."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
