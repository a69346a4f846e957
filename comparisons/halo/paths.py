"""A clump's path through the halo, from the per-step records of cluster_infall: its core's
centre relative to the halo's (both shrinking spheres, spf.centres), the work the hydro forces
did on it, and the rows that carry them to the checks across runs.

The path is sampled every PATH_SAMPLE_GYR into info rows ("path x at t = 0.3 Gyr"), because the
checks across the seven runs (comparisons.halo.findings) see each run only through its rows.
"""

import numpy as np

from ..common import checks
from . import model

PATH_SAMPLE_GYR = 0.1  # the paths' separations grow smoothly over the Gyr; 11 samples hold them
AXES = ("x", "y", "z")


def relative_path(records):
    """(time, clump core - halo centre (T, 3), clump core velocity - halo velocity (T, 3))."""
    clump, halo = records["clump"], records["halo"]
    return (clump["time"], clump["centre"] - halo["centre"],
            clump["velocity"] - halo["velocity"])


def hydro_work(records, mass):
    """Cumulative work per unit mass done on the clump by the hydro forces in the halo's frame,
    W(t) = int F_hydro . (v_clump - v_halo) dt / M_clump [(km/s)^2], by the trapezoid rule over
    the steps (the forces and velocities are recorded after each step)."""
    force = records["drag"]["force"]
    _, _, velocity = relative_path(records)
    power = np.einsum("ij,ij->i", force, velocity) / mass
    time = records["drag"]["time"]
    return np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(time))])


def sample_times(t_end):
    step = PATH_SAMPLE_GYR * model.GYR
    count = int(np.floor(t_end / step * (1 + 1e-9)))
    return np.arange(count + 1) * step


def at(times, time, values):
    """values (T, ...) linearly interpolated to ``times``."""
    values = np.asarray(values, dtype=float)
    if values.ndim == 1:
        return np.interp(times, time, values)
    return np.stack([np.interp(times, time, values[:, k]) for k in range(values.shape[1])],
                    axis=1)


def path_row_name(axis, t_gyr):
    return f"path {axis} at t = {t_gyr:.1f} Gyr"


def work_row_name(t_gyr):
    return f"hydro work / (V0^2/2) at t = {t_gyr:.1f} Gyr"


def path_rows(records, clump_mass, velocity_kms):
    time, position, _ = relative_path(records)
    samples = sample_times(time[-1])
    where = at(samples, time, position)
    work = at(samples, time, hydro_work(records, clump_mass)) / (0.5 * velocity_kms ** 2)
    rows = []
    for k, t in enumerate(samples / model.GYR):
        for axis in range(3):
            rows.append(checks.info(path_row_name(AXES[axis], t), where[k, axis], "Mpc",
                                    "clump core - halo centre (shrinking spheres)"))
        rows.append(checks.info(work_row_name(t), work[k], "",
                                "int F_hydro . v dt / M, halo frame; negative: drag"))
    return rows


def energy_row_name(t_gyr):
    return f"orbital energy change / (V0^2/2) at t = {t_gyr:.1f} Gyr"


def spin_row_name(t_gyr):
    return f"angular momentum change / L0 at t = {t_gyr:.1f} Gyr"


def orbit_rows(time, energy_change, spin_change):
    """The orbit's specific energy and angular-momentum changes (already scaled by V0^2/2 and
    L0) sampled every PATH_SAMPLE_GYR, for the comparisons across runs."""
    samples = sample_times(time[-1])
    energy, spin = at(samples, time, energy_change), at(samples, time, spin_change)
    rows = []
    for k, t in enumerate(samples / model.GYR):
        rows.append(checks.info(energy_row_name(t), energy[k], "",
                                "model potential; halo frame"))
        rows.append(checks.info(spin_row_name(t), spin[k], "",
                                "|r x v| about the halo's centre; L0 = b V0"))
    return rows


def sampled_path(rows, case=None):
    """{t_gyr: (x, y, z)} from a run's rows (as dicts)."""
    out = {}
    for row in rows:
        name = row["check"]
        if not name.startswith("path ") or (case is not None and row["case"] != case):
            continue
        axis, t = name[5], float(name.split("t = ")[1].split(" ")[0])
        out.setdefault(t, [np.nan] * 3)[AXES.index(axis)] = row["measured"]
    return {t: np.array(v) for t, v in sorted(out.items())}


def sampled(rows, name_at):
    """{t_gyr: value} of the rows named name_at(t) (work_row_name, energy_row_name, ...)."""
    prefix = name_at(0.0).split("t = ")[0] + "t = "
    out = {}
    for row in rows:
        if row["check"].startswith(prefix):
            out[float(row["check"][len(prefix):].split(" ")[0])] = row["measured"]
    return dict(sorted(out.items()))


def sampled_work(rows):
    """{t_gyr: W / (V0^2/2)} from a run's rows."""
    return sampled(rows, work_row_name)
