"""heli-campaign on a TLS cluster: `dask scheduler` and two `dask worker`
processes on 127.0.0.1 that take only connections with a certificate of the
test's own CA (made here, Security.temporary()). A short campaign flies with
--tls-ca-file/--tls-cert/--tls-key; without certificates, or with ones of
another CA, the command fails with a message, within its connect timeout.
heli-campaign's own LocalCluster takes no client without its certificate.

Measured on the 2-core development machine: the module takes about 30 s.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

from tests.python.test_campaign import BIN, SHORT, campaign, campaign_file, finish, free_port, rows, stop


def write_pems(d: Path) -> dict[str, str]:
    """A self-signed certificate and its key (it is its own CA), as PEM files."""
    from distributed.security import Security

    s = Security.temporary()
    d.mkdir()
    files = {"ca": d / "ca.pem", "cert": d / "cert.pem", "key": d / "key.pem"}
    files["ca"].write_text(s.tls_ca_file)
    files["cert"].write_text(s.tls_client_cert)
    files["key"].write_text(s.tls_client_key)
    return {k: str(v) for k, v in files.items()}


def tls_args(pems: dict[str, str]) -> list[str]:
    return ["--tls-ca-file", pems["ca"], "--tls-cert", pems["cert"], "--tls-key", pems["key"]]


@pytest.fixture(scope="module")
def tls_cluster(tmp_path_factory):
    from distributed import Client
    from distributed.security import Security

    d = tmp_path_factory.mktemp("tls")
    pems = write_pems(d / "pems")
    address = f"tls://127.0.0.1:{free_port()}"
    procs = []

    def start(name: str, args: list[str]) -> None:
        log = open(d / f"{name}.log", "w")
        procs.append(subprocess.Popen([str(BIN / "dask"), *args, *tls_args(pems)], stdout=log,
                                      stderr=subprocess.STDOUT))

    try:
        start("scheduler", ["scheduler", "--protocol", "tls", "--host", "127.0.0.1", "--port",
                            address.rsplit(":", 1)[1], "--no-dashboard"])
        for i in range(2):
            start(f"worker{i}", ["worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                 "--host", "127.0.0.1", "--death-timeout", "60"])
        security = Security(tls_ca_file=pems["ca"], tls_client_cert=pems["cert"], tls_client_key=pems["key"],
                            require_encryption=True)
        with Client(address, timeout="30s", security=security) as client:
            client.wait_for_workers(2, timeout=60)
        yield address, pems, d
    finally:
        for p in reversed(procs):
            stop(p)


def test_a_campaign_flies_on_a_tls_cluster(tls_cluster, controller_fmu, plant_fmu, tmp_path):
    address, pems, _ = tls_cluster
    path = campaign_file(tmp_path / "short.toml", controller_fmu, plant_fmu, SHORT)
    rc, stdout, stderr = finish(campaign([path, "--out", str(tmp_path / "out"), "--scheduler", address,
                                          *tls_args(pems)]))
    assert rc == 0, stderr
    assert f"dask scheduler {address}, 2 workers" in stdout
    assert [r["status"] for r in rows(tmp_path / "out")] == ["ok", "ok"]
    assert json.loads((tmp_path / "out" / "campaign.json").read_text())["sessions"][0]["scheduler"] == address
    # the same certificates from the Dask configuration (here: its environment variables)
    env = {**os.environ, "DASK_DISTRIBUTED__COMM__TLS__CA_FILE": pems["ca"],
           "DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT": pems["cert"],
           "DASK_DISTRIBUTED__COMM__TLS__CLIENT__KEY": pems["key"]}
    rc, _, stderr = finish(campaign([path, "--out", str(tmp_path / "config"), "--scheduler", address], env=env))
    assert rc == 0, stderr
    assert [r["status"] for r in rows(tmp_path / "config")] == ["ok", "ok"]


def test_the_local_cluster_takes_no_client_without_its_certificate(tmp_path):
    """heli-campaign's own LocalCluster listens on 127.0.0.1, where every user
    of the machine can reach it: over TLS, with a certificate only it holds."""
    from distributed import Client
    from distributed.security import Security

    from heli_cosim.campaign.engine import local_cluster

    other = write_pems(tmp_path / "other")
    with local_cluster(1) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tls://127.0.0.1:")
        with Client(cluster) as client:
            assert client.submit(sum, [1, 2]).result() == 3
        security = Security(tls_ca_file=other["ca"], tls_client_cert=other["cert"], tls_client_key=other["key"])
        with pytest.raises(OSError, match="TLS certificate does not match"):
            Client(address, timeout="10s", security=security)
        with pytest.raises(OSError):
            Client(address.replace("tls://", "tcp://"), timeout="10s")


def test_without_the_clusters_certificates_nothing_is_flown(tls_cluster, controller_fmu, plant_fmu, tmp_path):
    address, _, d = tls_cluster
    path = campaign_file(tmp_path / "short.toml", controller_fmu, plant_fmu, SHORT)
    rc, _, stderr = finish(campaign([path, "--out", str(tmp_path / "none"), "--scheduler", address]), timeout=60)
    assert rc == 2
    assert f"--scheduler {address}: no TLS certificates: give the client's CA file and certificate" in stderr
    # certificates of another CA: the scheduler does not take them (nor they it)
    other = write_pems(tmp_path / "other")
    rc, _, stderr = finish(campaign([path, "--out", str(tmp_path / "other-ca"), "--scheduler", address,
                                     *tls_args(other)]), timeout=90)
    assert rc == 2
    assert f"--scheduler {address}: cannot connect" in stderr and "signed by the CA file given" in stderr
    assert "Traceback" not in stderr
    # the plain-TCP address of a TLS scheduler
    rc, _, stderr = finish(campaign([path, "--out", str(tmp_path / "tcp"), "--scheduler",
                                     address.replace("tls://", "tcp://")]), timeout=90)
    assert rc == 2
    assert "cannot connect" in stderr and "tls://" in stderr
    for out in ("none", "other-ca", "tcp"):
        assert not (tmp_path / out / "results.parquet").exists()
