"""Fixtures of the sweep tests: the release CLI, GearPump.fmu packaged from it, and one
LocalCluster of 2 single-threaded worker processes shared by the tests (the surface
tables each worker process builds for the reference pump are then reused)."""

import pathlib
import subprocess
import tempfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
GEARPUMP = ROOT / "target" / "release" / "gearpump"


@pytest.fixture(scope="session")
def gearpump():
    """The release CLI and cdylib (cargo does nothing when they are up to date)."""
    subprocess.run(["cargo", "build", "--release", "--lib", "--bin", "gearpump"], cwd=ROOT,
                   check=True)
    return GEARPUMP


@pytest.fixture(scope="session")
def fmu(gearpump, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmu")
    subprocess.run([str(gearpump), "fmu", "--out", str(out)], check=True, capture_output=True)
    path = out / "GearPump.fmu"
    assert path.is_file()
    return path


@pytest.fixture(scope="session")
def client():
    """The workers' scratch space (Dask's `dask-scratch-space`, the FMUs they unpack) is a
    temporary directory removed at the end of the session, not the system's temporary
    directory, where it would be left behind."""
    import dask
    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory(prefix="gearpump-dask-") as scratch, \
            dask.config.set({"temporary-directory": scratch}), \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                         dashboard_address=None, local_directory=scratch) as cluster, \
            Client(cluster) as c:
        yield c
