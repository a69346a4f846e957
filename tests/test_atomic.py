"""spf.atomic: a file appears complete and world-readable, or not at all."""

import os
import stat

import pytest

from spf.atomic import atomic_path


def test_a_completed_block_renames_the_file_into_place_readable_by_all(tmp_path):
    target = tmp_path / "sub" / "out.txt"
    with atomic_path(target) as temporary:
        assert not target.exists()
        with open(temporary, "w") as f:
            f.write("done")
    assert target.read_text() == "done"
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o644
    assert os.listdir(target.parent) == ["out.txt"]


def test_a_failed_block_leaves_the_previous_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("previous")
    with pytest.raises(RuntimeError):
        with atomic_path(target, fsync=True) as temporary:
            with open(temporary, "w") as f:
                f.write("half")
            raise RuntimeError("killed")
    assert target.read_text() == "previous"
    assert os.listdir(tmp_path) == ["out.txt"]
