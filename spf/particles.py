"""Particles as a structure of contiguous float64 arrays, validated on construction.

``Box`` describes the domain: a periodic rectangular box [0, L_x) x [0, L_y) x [0, L_z), or an
open domain (``size=None``), where the cell grid is fitted to the particles each step.
"""

from dataclasses import dataclass, field

import numpy as np
from numba import njit

PARTICLE_TYPE_GAS = 0
PARTICLE_TYPE_COLLISIONLESS = 1


@dataclass(frozen=True)
class Box:
    """Simulation domain. ``size`` is the three edge lengths, or None for open boundaries."""

    size: tuple = None
    periodic: bool = True

    def __post_init__(self):
        if self.size is None:
            if self.periodic:
                raise ValueError("a periodic Box needs a size (three edge lengths)")
            return
        size = np.broadcast_to(np.asarray(self.size, dtype=np.float64), (3,))
        if not np.all(np.isfinite(size)) or np.any(size <= 0.0):
            raise ValueError(f"Box.size must be three positive finite lengths, got {self.size!r}")
        object.__setattr__(self, "size", tuple(float(s) for s in size))

    @property
    def lengths(self):
        """Edge lengths as a float64 array (zeros for an open box)."""
        if self.size is None:
            return np.zeros(3)
        return np.array(self.size, dtype=np.float64)

    @property
    def is_cubic(self):
        return self.size is not None and self.size[0] == self.size[1] == self.size[2]

    def volume(self):
        return float(np.prod(self.lengths)) if self.size is not None else float("nan")


_VECTOR_FIELDS = ("position", "velocity")
_SCALAR_FIELDS = ("mass", "internal_energy", "smoothing_length", "density", "pressure")


@dataclass(eq=False)
class Particles:
    """Structure of arrays for N particles (all float64 except ids, group and particle_type).

    position, velocity: (N, 3); mass, internal_energy (specific, per unit mass),
    smoothing_length, density, pressure: (N,); ids: int64; group: int32 tag
    (``group_names`` maps tag -> name, e.g. {0: "medium", 1: "clump"});
    particle_type: 0 gas, 1 collisionless (GADGET PartType numbering).
    """

    position: np.ndarray
    velocity: np.ndarray
    mass: np.ndarray
    internal_energy: np.ndarray
    smoothing_length: np.ndarray = None
    density: np.ndarray = None
    pressure: np.ndarray = None
    ids: np.ndarray = None
    group: np.ndarray = None
    particle_type: np.ndarray = None
    group_names: dict = field(default_factory=dict)

    def __post_init__(self):
        position = _numeric("position", self.position)
        n = position.shape[0] if position.ndim >= 1 else 0
        for name in _VECTOR_FIELDS:
            value = np.ascontiguousarray(_numeric(name, getattr(self, name)), dtype=np.float64)
            if value.ndim != 2 or value.shape[1] != 3:
                raise ValueError(f"Particles.{name} must have shape (N, 3), got {value.shape}")
            if value.shape[0] != n:
                raise ValueError(
                    f"Particles.{name} has {value.shape[0]} rows but position has {n}"
                )
            setattr(self, name, value)
        defaults = {"smoothing_length": 0.0, "density": 0.0, "pressure": 0.0}
        for name in _SCALAR_FIELDS:
            value = getattr(self, name)
            value = np.full(n, defaults[name]) if value is None else _numeric(name, value)
            value = np.ascontiguousarray(np.broadcast_to(value, (n,)) if np.ndim(value) == 0
                                         else value, dtype=np.float64)
            if value.shape != (n,):
                raise ValueError(
                    f"Particles.{name} has shape {value.shape}, expected ({n},) to match position"
                )
            setattr(self, name, value)
        self.ids = _int_field("ids", self.ids, n, np.int64, np.arange(n, dtype=np.int64))
        self.group = _int_field("group", self.group, n, np.int32, np.zeros(n, dtype=np.int32))
        self.particle_type = _int_field("particle_type", self.particle_type, n, np.int32,
                                        np.zeros(n, dtype=np.int32))
        if not (isinstance(self.group_names, dict) and
                all(isinstance(k, (int, np.integer)) and isinstance(v, str)
                    for k, v in self.group_names.items())):
            raise ValueError("Particles.group_names must map integer tags to names, got "
                             f"{self.group_names!r}")
        self.validate()

    def __len__(self):
        return self.position.shape[0]

    @property
    def n(self):
        return self.position.shape[0]

    def validate(self, box=None):
        """Raise ValueError naming the first bad field and particle index."""
        for name in _VECTOR_FIELDS + _SCALAR_FIELDS:
            value = getattr(self, name)
            bad = ~np.isfinite(value)
            if bad.any():
                index = int(np.argwhere(bad)[0][0])
                raise ValueError(f"Particles.{name}[{index}] is not finite: {value[index].tolist()}")
        _require(self.mass > 0.0, "mass", self.mass, "must be > 0")
        _require(self.internal_energy >= 0.0, "internal_energy", self.internal_energy,
                 "must be >= 0")
        _require(self.smoothing_length >= 0.0, "smoothing_length", self.smoothing_length,
                 "must be >= 0")
        _require(np.isin(self.particle_type, (PARTICLE_TYPE_GAS, PARTICLE_TYPE_COLLISIONLESS)),
                 "particle_type", self.particle_type, "must be 0 (gas) or 1 (collisionless)")
        if len(np.unique(self.ids)) != self.n:
            raise ValueError("Particles.ids must be unique")
        if box is not None and box.periodic:
            lengths = box.lengths
            outside = np.any((self.position < 0.0) | (self.position >= lengths), axis=1)
            if outside.any():
                index = int(np.argmax(outside))
                raise ValueError(
                    f"Particles.position[{index}] = {self.position[index].tolist()} lies outside "
                    f"the periodic box [0, {list(box.size)}); call wrap_positions first"
                )

    def copy(self):
        return Particles(**{name: (np.copy(getattr(self, name)) if name != "group_names"
                                   else dict(self.group_names)) for name in _ALL_FIELDS})

    def take(self, order):
        """A new Particles with every array permuted (or subset) by the index array ``order``."""
        return Particles(**{name: (getattr(self, name)[order] if name != "group_names"
                                   else dict(self.group_names)) for name in _ALL_FIELDS})

    def group_mask(self, group):
        """Boolean mask of a group given by tag or by name."""
        if isinstance(group, str):
            tags = [tag for tag, name in self.group_names.items() if name == group]
            if not tags:
                raise ValueError(f"no group named {group!r}; groups: {self.group_names}")
            group = tags[0]
        return self.group == group


_ALL_FIELDS = _VECTOR_FIELDS + _SCALAR_FIELDS + ("ids", "group", "particle_type", "group_names")


def _numeric(name, value):
    """value as a real numeric array; strings, booleans, complex numbers and objects that are
    not arrays of numbers are refused rather than converted (numpy would parse '1.5' and drop
    an imaginary part without a word)."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError) as error:
        raise ValueError(f"Particles.{name} is not an array of numbers: {error}") from None
    if array.dtype.kind not in "fiu":
        raise ValueError(f"Particles.{name} must hold real numbers, got dtype {array.dtype}")
    return array


def _int_field(name, value, n, dtype, default):
    if value is None:
        return default
    try:
        value = np.asarray(value)
    except (TypeError, ValueError) as error:
        raise ValueError(f"Particles.{name} is not an array of integers: {error}") from None
    if value.shape != (n,):
        raise ValueError(f"Particles.{name} has shape {value.shape}, expected ({n},)")
    if not np.issubdtype(value.dtype, np.integer):
        raise ValueError(f"Particles.{name} must be integers, got dtype {value.dtype}")
    limits = np.iinfo(dtype)
    if value.size and (value.min() < limits.min or value.max() > limits.max):
        raise ValueError(f"Particles.{name} must fit in {np.dtype(dtype).name}, got values in "
                         f"[{value.min()}, {value.max()}]")
    return np.ascontiguousarray(value, dtype=dtype)


def _require(ok, name, value, what):
    if not np.all(ok):
        index = int(np.argmin(ok))
        raise ValueError(f"Particles.{name}[{index}] = {value[index].item()} {what}")


def wrap_positions(position, box):
    """Wrap positions into the periodic box in place (no-op for open boxes)."""
    if box.periodic:
        _wrap(position, np.ascontiguousarray(box.lengths, dtype=np.float64))
    return position


@njit(cache=True)
def _wrap(position, lengths):
    """x mod L into [0, L) in place, as np.mod computes it (fmod, then + L if negative; bit
    for bit, also the sign of a zero), where exactly L (a tiny negative x) folds back to 0;
    coordinates inside are left untouched (fmod returns them exactly). One pass without
    temporaries: it runs at every (sub)step over every particle."""
    for i in range(position.shape[0]):
        for a in range(3):
            x = position[i, a]
            length = lengths[a]
            if 0.0 < x < length:
                continue
            m = np.fmod(x, length)
            if m < 0.0:
                m += length
            elif m == 0.0:
                m = 0.0  # np.mod's zero is +0
            if m >= length:
                m = 0.0
            position[i, a] = m
