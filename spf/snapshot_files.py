"""The files of a snapshot: whether a path is a readable HDF5 file, and which files a split
snapshot is made of (NumFilesPerSnapshot > 1: GADGET and SWIFT write BASE.0.hdf5, BASE.1.hdf5, ...).
"""

import re
from pathlib import Path

import h5py
import numpy as np

HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def file_problem(path):
    """Why the path is not a readable HDF5 file (None if it looks like one)."""
    if not path.exists():
        return "does not exist"
    if not path.is_file():
        return "is not a regular file"
    try:
        size = path.stat().st_size
        with open(path, "rb") as f:
            if size == 0:
                return "is empty (0 bytes), not an HDF5 file"
            offset = 0
            while offset + len(HDF5_SIGNATURE) <= size:
                f.seek(offset)
                if f.read(len(HDF5_SIGNATURE)) == HDF5_SIGNATURE:
                    return None
                offset = 512 if offset == 0 else 2 * offset
    except OSError as error:
        return f"cannot be read: {error.strerror or error}"
    return "is not an HDF5 file (no HDF5 signature)"


PART_NAME = re.compile(r"^(?P<base>.+)\.(?P<index>\d+)\.hdf5$")


def snapshot_parts(path):
    """(files, problems): the files of the snapshot that ``path`` names. One file unless its
    Header says NumFilesPerSnapshot = n > 1; then BASE.0.hdf5 ... BASE.(n-1).hdf5, named by
    any one of them or by BASE.hdf5 (GADGET's and SWIFT's naming of split snapshots)."""
    path = Path(path)
    if not path.exists():
        stem = path.name[:-5] if path.name.endswith(".hdf5") else path.name
        first = path.with_name(f"{stem}.0.hdf5")
        if not first.exists():
            return [path], []  # the file reader says that it does not exist
        path = first
    count = _num_files(path)
    if count is None or count == 1:
        return [path], []
    if count < 1:
        return [path], [f"{path}: Header NumFilesPerSnapshot = {count} must be >= 1"]
    match = PART_NAME.match(path.name)
    if match is None:
        return [path], [f"{path}: Header NumFilesPerSnapshot = {count}, but the name is not of "
                        "the form BASE.N.hdf5 by which the other parts are found; give one of "
                        "the parts"]
    files = [path.with_name(f"{match['base']}.{i}.hdf5") for i in range(count)]
    absent = [str(f) for f in files if not f.exists()]
    if absent:
        return files, [f"{path}: NumFilesPerSnapshot = {count}, but {len(absent)} parts do not "
                       f"exist ({', '.join(absent[:3])}{', ...' if len(absent) > 3 else ''})"]
    return files, []


def _num_files(path):
    """NumFilesPerSnapshot of a file's Header (None if it cannot be read or is not there)."""
    if file_problem(path):
        return None
    try:
        with h5py.File(path, "r") as f:
            value = f["Header"].attrs.get("NumFilesPerSnapshot") if "Header" in f else None
            return None if value is None else int(np.ravel(value)[0])
    except (OSError, KeyError, TypeError, ValueError):
        return None
