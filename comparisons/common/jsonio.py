"""Strict JSON for every file spf writes: no bare NaN or Infinity (they are not JSON), numpy
scalars and arrays as plain numbers and lists, and atomic writes (a temporary file renamed)."""

import json
import math
from pathlib import Path

import numpy as np

from spf.atomic import atomic_path


def plain(value):
    """A JSON-safe copy: NaN and +-inf become None; numpy types become Python ones."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if value is None or isinstance(value, (int, str)):
        return value
    return str(value)


def dumps(value):
    """Strict, indented JSON text (json.dumps with allow_nan=False after ``plain``)."""
    return json.dumps(plain(value), indent=2, allow_nan=False)


def write_atomic(path, text):
    """Write text to ``path`` through a temporary file in the same folder and a rename, so a
    kill leaves the previous complete file or none. Files are world-readable (0644)."""
    with atomic_path(path) as temporary:
        Path(temporary).write_text(text)
    return Path(path)


def write_json(path, value):
    return write_atomic(path, dumps(value) + "\n")

