"""The unit system a snapshot states in its Units group, and converting particles between unit
systems (spf.units.UnitSystem: one code unit of length, mass and velocity in cgs)."""

import h5py
import numpy as np

from .particles import Box
from .units import UnitSystem


# The Units group's names: GADGET's (and spf's), then SWIFT's (whose velocity unit is U_L/U_t).
GADGET_UNITS = ("UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s")
SWIFT_UNITS = ("Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)")


def file_units(f):
    """(UnitSystem, stated, problem): the file's code units in cgs from its Units group (code
    units of 1 cm, 1 g, 1 cm/s when it has none, stated False), and what is wrong with them."""
    attrs = f["Units"].attrs if "Units" in f and isinstance(f["Units"], h5py.Group) else {}
    if all(name in attrs for name in GADGET_UNITS):
        values, names = [attrs[name] for name in GADGET_UNITS], GADGET_UNITS
    elif all(name in attrs for name in SWIFT_UNITS):
        names = SWIFT_UNITS
        length, mass, time = (attrs[name] for name in SWIFT_UNITS)
        values = [length, mass, np.ravel(length)[0] / np.ravel(time)[0]]
    else:
        return UnitSystem(1.0, 1.0, 1.0, "not stated"), False, None
    try:
        numbers = [float(np.ravel(v)[0]) for v in values]
    except (TypeError, ValueError, IndexError, ZeroDivisionError):
        numbers = [float("nan")] * 3
    if not all(np.isfinite(numbers)) or min(numbers) <= 0.0:
        return (UnitSystem(1.0, 1.0, 1.0, "not stated"), False,
                f"Units group: {', '.join(names)} = {numbers} must be positive finite numbers")
    return UnitSystem(*numbers, "from the file's Units group"), True, None


def in_units(particles, box, time, source, target):
    """(particles, box, time) converted from the unit system ``source`` to ``target``: lengths
    by L_s/L_t, velocities by V_s/V_t, masses by M_s/M_t, specific energies by (V_s/V_t)^2,
    densities by (M_s/M_t)/(L_s/L_t)^3, pressures by the density factor times (V_s/V_t)^2."""
    length = source.length_cm / target.length_cm
    velocity = source.velocity_cm_s / target.velocity_cm_s
    mass = source.mass_g / target.mass_g
    density = mass / length ** 3
    if (length, velocity, mass) == (1.0, 1.0, 1.0):
        return particles, box, time
    out = particles.copy()
    out.position *= length
    out.velocity *= velocity
    out.mass *= mass
    out.internal_energy *= velocity ** 2
    out.smoothing_length *= length
    out.density *= density
    out.pressure *= density * velocity ** 2
    size = None if box.size is None else tuple(length * s for s in box.size)
    return out, Box(size, periodic=box.periodic), time * length / velocity
