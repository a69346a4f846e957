"""A drag_decelerating snapshot series reduced to what ``spf score`` judges, stored and re-judged.

A SWIFT run of the decelerating clump is ~100 snapshots of 13,100 particles (~80 MB); what
comparisons.harness.score_drag.judged_rows reads of them is small: per snapshot the clump's
centre, velocity and half-mass radius; from the final snapshot h_clump, h_hot, h_ij and the
clump's densities; and spf's neighbourhood record (spf.terms.GroupNeighbourhoodMeasurement)
with only the neighbours the remora and shell rows read (kept_radii). The file (HDF5) also holds the
parameters the run was judged at and the code that made it, so ``score_reduced`` gives the rows
``spf score`` gave the snapshots, without them (reference/peers/drag/README.md).
"""

import json

import h5py
import numpy as np

from spf.errors import InputError

from .registry import get_scene
from .score import score_params

# Neighbours kept: the remora criterion reads those within remora_radius_hij h_ij of the clump
# (drag.remoras.count_remoras, captured_at_sample), and the last sample's shell count those in
# the peak bin, below SHELL_SEARCH_HIJ[1] h_ij plus a bin (drag.run_checks.remora_measurement);
# so every sample keeps the first radius and the last sample the second, each with
# KEEP_MARGIN so that float32 storage moves no neighbour across either edge. The pair counts
# (the stacked shell) are kept whole.
KEEP_MARGIN = 1.05
FORMAT = "spf drag_decelerating reduced series 1"
SERIES = ("time", "centre", "velocity", "half_mass_radius")
RECORD_WHOLE = ("time", "centre", "velocity", "pair_counts", "bins", "n_members", "n_others")


def kept_radii(p, h_clump, h_hot):
    """(radius kept at every sample, radius kept at the last) [Mpc]: see KEEP_MARGIN."""
    from ..drag import run_checks, setup

    h_ij = run_checks.arithmetic_h_ij(h_clump, h_hot)
    bins = np.asarray(setup.neighbourhood(p).bins)
    residence = p.remora_radius_hij * h_ij
    shell = run_checks.SHELL_SEARCH_HIJ[1] * h_ij + float(np.max(np.diff(bins)))
    return KEEP_MARGIN * residence, KEEP_MARGIN * max(residence, shell)


def trimmed(record, every, last):
    """The neighbourhood record with each sample's neighbours kept within ``every`` (the last
    sample's within ``last``), positions and velocities in float32, ids in int64."""
    r = np.linalg.norm(record["position"], axis=1)
    keep = r < every
    final = slice(record["offsets"][-2], record["offsets"][-1])
    keep[final] = r[final] < last
    counts = [int(keep[a:b].sum()) for a, b in zip(record["offsets"][:-1],
                                                   record["offsets"][1:])]
    out = {k: record[k] for k in RECORD_WHOLE}
    out["offsets"] = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    out["ids"] = record["ids"][keep].astype(np.int64)
    for k in ("position", "relative_velocity"):
        out[k] = record[k][keep].astype(np.float32)
    return out


def write_reduced(path, measured, p, code, provenance=None):
    """Store ``measured`` (score_drag.score_drag_series) of a run judged at ``p``."""
    from .runner import params_dict

    every, last = kept_radii(p, measured["h_clump"], measured["h_hot"])
    record = trimmed(measured["neighbourhood"], every, last)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = FORMAT
        f.attrs["parameters"] = json.dumps(params_dict(p), default=float)
        f.attrs["code"] = json.dumps(code)
        f.attrs["provenance"] = json.dumps(provenance or {})
        f.attrs["kept_radius_mpc"] = every
        f.attrs["kept_radius_last_sample_mpc"] = last
        for k in ("h_clump", "h_hot", "h_ij"):
            f.attrs[k] = float(measured[k])
        clump = f.create_group("clump")
        for k in SERIES:
            clump.create_dataset(k, data=measured[k])
        clump.create_dataset("density_end", data=measured["clump_density_end"])
        group = f.create_group("neighbourhood")
        for k, v in record.items():
            group.create_dataset(k, data=v, compression="gzip", shuffle=True)


def read_reduced(path):
    """(p, code, provenance, measured) of a reduced series file."""
    scene = get_scene("drag_decelerating")
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != FORMAT:
            raise InputError(f"{path}: not a reduced drag series ({FORMAT!r}); found format "
                             f"{f.attrs.get('format')!r}")
        parameters = json.loads(f.attrs["parameters"])
        code = json.loads(f.attrs["code"])
        provenance = json.loads(f.attrs["provenance"])
        measured = {k: float(f.attrs[k]) for k in ("h_clump", "h_hot", "h_ij")}
        measured.update({k: f["clump"][k][()] for k in SERIES})
        measured["clump_density_end"] = f["clump"]["density_end"][()]
        measured["neighbourhood"] = {k: v[()].astype(np.float64) if v.dtype == np.float32
                                     else v[()] for k, v in f["neighbourhood"].items()}
    overrides = {k: tuple(v) if isinstance(v, list) else v for k, v in parameters.items()}
    return score_params(scene, overrides, None, None), code, provenance, measured


def score_reduced(path):
    """(rows, summary) of a reduced series: the rows score_drag gave its snapshots."""
    from .score_drag import judged_rows, summarised

    p, code, provenance, measured = read_reduced(path)
    rows, fits, remora = judged_rows(get_scene("drag_decelerating"), p, measured)
    rows, summary = summarised(p, code, rows, fits, remora, measured,
                               [f"re-judged from the reduced series {path}"])
    summary["provenance"] = provenance
    return rows, summary
