"""Peer outputs: what another SPH code gives on spf's own initial conditions (README.md here).

SWIFT 2026.04 snapshots, minimal SPH and SPHENIX, of spf's Sod (resolutions 32 and 64) and Sedov
(16^3 and 32^3) initial conditions, and the peer values the README tabulates where only the
numbers, not the snapshots, are kept (Sod 128 and Sedov 64^3: their files exceed the ~5 MB a
tracked file may take). ``load`` reads a snapshot in either naming convention
(SWIFT's plural ``Densities``, ``Pressures``, ... or GADGET's singular ``Density``, ...).
Like every reference, it imports nothing from spf.
"""

from pathlib import Path

import h5py
import numpy as np

FOLDER = Path(__file__).resolve().parent
SCHEMES = {"minimal": "swift", "sphenix": "swift-sphenix"}
SOURCE = ("SWIFT 2026.04 (git v2026.04-57-g8a8f0d79) from spf's own initial conditions, "
          "reference/peers/README.md")
SNAPSHOTS = {("sod", 32): "sod_res32_t0.2.hdf5", ("sod", 64): "sod_res64_t0.2.hdf5",
             ("sedov", 16): "sedov_res16_t0.05.hdf5", ("sedov", 32): "sedov_res32_t0.05.hdf5"}
# The initial particles SWIFT ran from: spf's own snapshot_0000 of `spf run sod --set
# resolution=N` and `spf run sedov --set resolution=N` (README.md), kept here so that spf is
# judged on the very same particles whatever its glass code becomes.
INITIAL = {("sod", 32): "initial/sod_res32_t0.hdf5", ("sod", 64): "initial/sod_res64_t0.hdf5",
           ("sedov", 16): "initial/sedov_res16_t0.hdf5", ("sedov", 32): "initial/sedov_res32_t0.hdf5"}
# Measured by the same L1 (per particle, 0.6 < x < 1.5, exact Riemann solution) on the same
# particles, at resolution 64 (README.md table, rounded; the snapshots, kept since, reproduce
# them: tests/test_reference_peers.py).
SOD_L1_64 = {"minimal": {"density": 0.0133, "velocity": 0.0368, "pressure": 0.0162},
             "sphenix": {"density": 0.0142, "velocity": 0.0409, "pressure": 0.0162}}
# The runs whose files are not kept (README.md, "not kept": over the ~5 MB a tracked file may
# take), on spf's own particles at spf b85bc54, scored by the scenes' own functions. Sod 128:
# L1 as SOD_L1_64's. Sedov 64^3: binned peak radius / R, binned peak
# density, L1 per particle in 0.2 < r/R < 1.2, |E_end/E_0 - 1| (keys as
# comparisons.scenes.sedov.blast's).
SOD_L1_128 = {"minimal": {"density": 0.00828, "velocity": 0.0264, "pressure": 0.0106},
              "sphenix": {"density": 0.00908, "velocity": 0.0324, "pressure": 0.0107}}
SEDOV_64 = {"minimal": {"peak radius": 0.964, "peak density": 2.84, "L1 density": 0.382,
                        "L1 radial velocity": 0.416, "L1 pressure": 1.07,
                        "energy change": 3.7e-4},
            "sphenix": {"peak radius": 0.993, "peak density": 2.52, "L1 density": 0.393,
                        "L1 radial velocity": 0.349, "L1 pressure": 0.605,
                        "energy change": 1.2e-3}}

FIELD_NAMES = {  # ours: (SWIFT's, GADGET's)
    "position": ("Coordinates", "Coordinates"), "velocity": ("Velocities", "Velocities"),
    "mass": ("Masses", "Masses"), "density": ("Densities", "Density"),
    "pressure": ("Pressures", "Pressure"), "internal_energy": ("InternalEnergies",
                                                               "InternalEnergy"),
    "smoothing_length": ("SmoothingLengths", "SmoothingLength"), "ids": ("ParticleIDs",
                                                                       "ParticleIDs"),
}


def path(problem, resolution, scheme="minimal"):
    """The peer snapshot of a problem at a resolution, or None when there is none."""
    name = SNAPSHOTS.get((problem, resolution))
    return None if name is None else FOLDER / SCHEMES[scheme] / name


def initial_path(problem, resolution):
    """The initial particles of the peer runs of a problem, or None when there are none."""
    name = INITIAL.get((problem, resolution))
    return None if name is None else FOLDER / name


def load(filename):
    """Gas fields of a snapshot as float64 arrays, its time, box and code description."""
    with h5py.File(filename, "r") as f:
        gas = f["PartType0"]
        fields = {}
        for ours, names in FIELD_NAMES.items():
            for name in names:
                if name in gas:
                    fields[ours] = np.asarray(gas[name][...], dtype=np.float64)
                    break
        header = f["Header"].attrs
        fields["time"] = float(np.atleast_1d(header["Time"])[0])
        fields["box"] = np.broadcast_to(np.asarray(header["BoxSize"], dtype=float), (3,)).copy()
        code = dict(f["Code"].attrs) if "Code" in f else {}
        fields["code"] = {k: (v.decode() if isinstance(v, bytes) else str(v))
                          for k, v in code.items()}
    return fields
