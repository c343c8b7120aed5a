"""A campaign on Dask distributed: the runs still missing from the output
directory, in chunks, one task per chunk, each part written as its chunk
completes. A worker that dies has its chunk run again on another worker by
the scheduler (up to distributed's `allowed-failures`); a chunk that kills
workers that often is reported and left for --resume."""

from __future__ import annotations

import logging
import math
import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from ..cosim import Master
from .spec import Campaign, CampaignError, Run
from .store import Store, fmu_files
from .worker import Chunk, run_chunk

log = logging.getLogger(__name__)


@dataclass
class Outcome:
    total: int
    already_done: int
    ran: int
    #: run ids of chunks given up after their workers died
    lost: list[int] = field(default_factory=list)
    wall_s: float = 0.0
    #: from the first chunk submitted to the last part written (no cluster start-up)
    fly_s: float = 0.0
    workers: int = 0
    dashboard: str | None = None


@dataclass(frozen=True)
class Tls:
    """The client's side of a tls:// scheduler: PEM files as `dask worker --tls-*` takes them (or their text)."""

    ca_file: str
    cert: str
    key: str | None = None


def client_security(scheduler: str, tls: Tls | None) -> Any:
    """The distributed.Security for `scheduler`: `tls`, else for a tls://
    address the Dask configuration's (distributed.comm.tls), and without
    certificates there an error that says where to give them."""
    from distributed.security import Security

    if tls is not None:
        return Security(tls_ca_file=tls.ca_file, tls_client_cert=tls.cert, tls_client_key=tls.key,
                        require_encryption=True)
    if not scheduler.startswith("tls://"):
        return None  # distributed's own default
    security = Security()  # the Dask configuration's (attributes set from it at run time)
    if not (getattr(security, "tls_ca_file", None) and getattr(security, "tls_client_cert", None)):
        raise CampaignError(
            f"{scheduler}: no TLS certificates: give the client's CA file and certificate (and key), "
            "or distributed.comm.tls.ca-file and distributed.comm.tls.client.cert in the Dask configuration",
            about="scheduler",
        )
    return security


def local_cluster(n: int) -> Any:
    """A LocalCluster of `n` worker processes with one thread each, over TLS
    with a certificate made for it (Security.temporary(), in memory): its
    ports on 127.0.0.1 take tasks only from this process and its workers, not
    from any other user of the machine."""
    from distributed import LocalCluster
    from distributed.security import Security

    return LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0",
        protocol="tls://", security=Security.temporary(),
        # a worker's own log (heartbeats failing while the cluster closes) is noise
        # here: a chunk's errors come back through its future
        silence_logs=logging.CRITICAL,
    )


@contextmanager
def dask_client(scheduler: str | None, workers: int | None, tls: Tls | None = None) -> Iterator[Any]:
    """A client of `scheduler` (over TLS with `tls` or Dask's configured
    certificates), or of a LocalCluster of worker processes with one thread
    each (default: one per core)."""
    from distributed import Client

    if scheduler is not None:
        security = client_security(scheduler, tls)
        try:
            client = Client(scheduler, timeout="20s", security=security)
        except (OSError, TimeoutError) as e:
            hint = ""
            if scheduler.startswith("tls://"):
                hint = " (is it a TLS scheduler, and are its certificates signed by the CA file given?)"
            elif scheduler.startswith("tcp://"):
                hint = " (a scheduler that wants TLS is reached at tls://)"
            raise CampaignError(f"{scheduler}: cannot connect: {e}{hint}", about="scheduler") from None
        try:
            yield client
        finally:
            client.close()
        return
    cluster = local_cluster(workers or os.cpu_count() or 1)
    try:
        client = Client(cluster)  # with the cluster's certificate
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


def default_chunk_size(n_runs: int, n_workers: int) -> int:
    """About four chunks per worker (load balance; little lost when one dies),
    at most 16 runs each."""
    return max(1, min(16, math.ceil(n_runs / (4 * max(1, n_workers)))))


class Bar:
    """Runs done, runs/s and ETA: a tqdm bar on a terminal, else a line per tenth."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.n, self.t0 = total, 0, time.perf_counter()
        self.bar = None
        self.next_line = max(1, total // 10)
        self.enabled = enabled
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="run", dynamic_ncols=True)

    def update(self, k: int) -> None:
        self.n += k
        if self.bar is not None:
            self.bar.update(k)
        elif self.enabled and (self.n >= self.next_line or self.n == self.total):
            dt = time.perf_counter() - self.t0
            rate = self.n / dt if dt > 0 else math.inf
            eta = (self.total - self.n) / rate if rate > 0 else math.inf
            log.info(f"  {self.n}/{self.total} runs, {rate:.3g} runs/s, ETA {eta:.0f} s")
            self.next_line = self.n + max(1, self.total // 10)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run(
    c: Campaign,
    out: str,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk_size: int | None = None,
    resume: bool = False,
    progress: bool = True,
    tls: Tls | None = None,
    master: Master = Master.NATIVE,
) -> Outcome:
    """Fly the campaign's missing runs into `out` with `master`, then merge the
    table (what it does, logged at INFO; a chunk given up, at WARNING)."""
    store = Store(out)
    fmus = fmu_files(c)
    manifest = store.open(c, fmus, resume)
    try:
        done = store.done()
        todo = [r for r in c.runs() if r.run_id not in done]
        outcome = Outcome(total=c.n_runs, already_done=len(done), ran=0)
        log.info(f"{c.name}: {c.n_runs} runs, {len(done)} already in {out}, {len(todo)} to run")
        if todo:
            t0 = time.perf_counter()
            _fly(c, store, manifest, fmus, todo, outcome, scheduler, workers, chunk_size, progress, tls, master)
            outcome.wall_s = time.perf_counter() - t0
        store.merge(c)
        return outcome
    finally:
        store.close()


def _check_flown(manifest: dict[str, Any], rows: list[dict[str, Any]]) -> None:
    """Rows flown on other FMU bytes than campaign.json names are not kept."""
    for role, f in manifest["fmus"].items():
        other = {r[f"{role}_sha256"] for r in rows} - {f["sha256"]}
        if other:
            raise CampaignError(
                f"a worker flew a {role} FMU of SHA-256 {sorted(other)[0]}, not campaign.json's {f['sha256']}"
            )


def _fly(
    c: Campaign,
    store: Store,
    manifest: dict[str, Any],
    fmus: Any,
    todo: list[Run],
    outcome: Outcome,
    scheduler: str | None,
    workers: int | None,
    chunk_size: int | None,
    progress: bool,
    tls: Tls | None,
    master: Master,
) -> None:
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    with dask_client(scheduler, workers, tls) as client:
        outcome.dashboard = client.dashboard_link
        outcome.workers = len(client.scheduler_info(n_workers=-1)["workers"])
        log.info(
            f"dask scheduler {client.scheduler.address}, {outcome.workers} workers; dashboard {client.dashboard_link}"
        )
        size = chunk_size or default_chunk_size(len(todo), outcome.workers)
        chunks = [todo[i : i + size] for i in range(0, len(todo), size)]
        store.add_session(
            manifest, scheduler=client.scheduler.address, workers=outcome.workers, chunk_size=size,
            runs_scheduled=len(todo), resumed=outcome.already_done > 0, master=master.value,
        )
        blobs = {}
        for f, path in zip(fmus, (c.controller, c.plant)):
            with open(path, "rb") as fh:
                blobs[f.sha256] = fh.read()
        # the FMUs travel once per worker, not once per task
        [blob_future] = client.scatter([blobs], broadcast=True)
        by_key = {}
        t_submit = time.perf_counter()
        for runs in chunks:
            task = Chunk(runs, fmus, c.experiment, c.metrics, c.limits, c.traces, master)
            fut = client.submit(run_chunk, task, blob_future, pure=False, retries=0)
            by_key[fut.key] = (fut, runs)
        bar = Bar(len(todo), progress)
        pending = as_completed([f for f, _ in by_key.values()])
        try:
            for fut in pending:
                runs = by_key[fut.key][1]
                try:
                    result = fut.result()
                except KilledWorker as e:
                    outcome.lost += [r.run_id for r in runs]
                    log.warning(f"runs {runs[0].run_id}-{runs[-1].run_id} given up: {e}")
                    continue
                except Exception as e:
                    raise CampaignError(
                        f"a chunk (runs {runs[0].run_id}-{runs[-1].run_id}) failed on its worker: "
                        f"{type(e).__name__}: {e}"
                    ) from e
                _check_flown(manifest, result.rows)
                store.write_part(c, result)
                outcome.ran += len(result.rows)
                outcome.fly_s = time.perf_counter() - t_submit
                bar.update(len(result.rows))
        finally:
            bar.close()
            for fut, _ in by_key.values():
                if not fut.done():
                    fut.cancel()
