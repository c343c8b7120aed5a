"""A worker's FMU copies: in a directory private to its process, their
SHA-256 checked before the first use; a directory another user can reach is
refused. And the summary of the broken runs."""

import hashlib
import os
import stat
import tempfile

import pytest

from heli_cosim.campaign import worker
from heli_cosim.campaign.worker import FmuFile, fmu_path, private_dir
from heli_cosim.cli.campaign import why_broken
from heli_cosim.errors import RunnerError

BLOB = b"PK\x05\x06 the campaign's bytes"
SHA = hashlib.sha256(BLOB).hexdigest()


@pytest.fixture
def fresh_process(monkeypatch):
    """The worker module as a new process finds it: no private directory yet."""
    monkeypatch.setattr(worker, "_PRIVATE", None)
    monkeypatch.setattr(worker, "_VERIFIED", {})


def test_a_file_planted_where_copies_used_to_go_is_not_loaded(fresh_process):
    f = FmuFile("controller", "HeliController.fmu", SHA)
    # where the copies went before: a path any local user can create first
    planted_dir = os.path.join(tempfile.gettempdir(), f"heli-campaign-{os.getuid()}", SHA)
    os.makedirs(planted_dir, exist_ok=True)
    planted = os.path.join(planted_dir, f.name)
    with open(planted, "wb") as out:
        out.write(b"another FMU")
    try:
        path = fmu_path(f, BLOB)
        assert os.path.dirname(os.path.dirname(path)) != os.path.dirname(planted_dir)
        with open(path, "rb") as got:
            assert got.read() == BLOB
        assert worker.LOADED[path] == SHA
        root = os.path.dirname(os.path.dirname(path))
        st = os.lstat(root)
        assert stat.S_IMODE(st.st_mode) == 0o700 and st.st_uid == os.geteuid()
        assert fmu_path(f, BLOB) == path  # checked once per process
    finally:
        os.remove(planted)


def test_a_copy_that_does_not_match_is_written_anew(fresh_process, monkeypatch):
    f = FmuFile("plant", "HeliPlant.fmu", SHA)
    path = fmu_path(f, BLOB)
    with open(path, "wb") as out:
        out.write(b"changed since")
    monkeypatch.setattr(worker, "_VERIFIED", {})  # the next first use checks the bytes again
    assert fmu_path(f, BLOB) == path
    with open(path, "rb") as got:
        assert got.read() == BLOB
    # bytes that are not the campaign's are never loaded
    wrong = FmuFile("plant", "Other.fmu", hashlib.sha256(b"other").hexdigest())
    with pytest.raises(RunnerError, match=r"the plant FMU Other.fmu the worker received has SHA-256 " + SHA):
        fmu_path(wrong, BLOB)


def test_a_directory_others_can_reach_is_refused(tmp_path, monkeypatch):
    d = tmp_path / "copies"
    d.mkdir(mode=0o700)
    os.chmod(d, 0o700)
    assert private_dir(str(d)) == str(d)
    os.chmod(d, 0o755)
    with pytest.raises(RunnerError, match=r"copies is open to other users \(mode 755\); refusing to use it"):
        private_dir(str(d))
    os.chmod(d, 0o700)
    link = tmp_path / "link"
    link.symlink_to(d)
    with pytest.raises(RunnerError, match="is not a directory"):
        private_dir(str(link))
    owner = os.lstat(d).st_uid
    monkeypatch.setattr(os, "geteuid", lambda: owner + 1)
    with pytest.raises(RunnerError, match=f"belongs to uid {owner}, not to this user"):
        private_dir(str(d))


def test_broken_runs_grouped_by_their_message():
    assert why_broken([]) == []
    messages = ["plant: turb_tau = 0 is invalid"] * 3 + ["non-finite values in the results"] + [""]
    assert why_broken(messages) == [
        "why 5 runs broke:",
        "  3 x plant: turb_tau = 0 is invalid",
        "  1 x non-finite values in the results",
        "  1 x (no message)",
    ]
    assert why_broken([f"m{i}" for i in range(7)], most=5)[-1] == "  2 x one of 2 other messages"
