"""A campaign's output directory: `campaign.json` (what was flown, with what),
one Parquet part per finished chunk (written atomically, so a part is whole or
absent), and at the end `results.parquet` (one row per run, by run id) and
`traces.parquet`.

    DIR/campaign.json
    DIR/parts/part-<uuid>.parquet       rows of one chunk
    DIR/parts/traces-<uuid>.parquet     its traces (when the campaign keeps them)
    DIR/results.parquet, DIR/traces.parquet
"""

from __future__ import annotations

import fcntl
import json
import os
import platform
import uuid
from datetime import datetime, timezone
from typing import IO, Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import RunnerError
from ..files import sha256_of
from ..summary import metric_kind
from .spec import Campaign, CampaignError
from .worker import ChunkResult, FmuFile, owned_dir

ARROW_TYPES = {"Real": pa.float64(), "Integer": pa.int64(), "Boolean": pa.bool_(), "String": pa.string()}


def schema(c: Campaign) -> pa.Schema:
    """The table's columns: run id, seed, every parameter, every kept metric,
    status and message, wall time, worker, the SHA-256 of the FMUs flown."""
    fields = [pa.field("run_id", pa.int64()), pa.field("seed", pa.int64())]
    fields += [pa.field(a.name, ARROW_TYPES[a.type]) for a in c.axes]
    fields += [pa.field(m, pa.bool_() if metric_kind(m) == "bool" else pa.float64()) for m in c.metrics]
    fields += [
        pa.field("status", pa.string()),
        pa.field("message", pa.string()),
        pa.field("wall_time_s", pa.float64()),
        pa.field("worker", pa.string()),
        # the SHA-256 of the FMU bytes the worker loaded (campaign.json's, checked by the worker)
        pa.field("controller_sha256", pa.string()),
        pa.field("plant_sha256", pa.string()),
    ]
    return pa.schema(fields)


def fmu_files(c: Campaign) -> tuple[FmuFile, FmuFile]:
    return (
        FmuFile("controller", os.path.basename(c.controller), sha256_of(c.controller)),
        FmuFile("plant", os.path.basename(c.plant), sha256_of(c.plant)),
    )


def versions() -> dict[str, str]:
    import dask
    import distributed
    import fmpy

    from .. import __version__

    return {
        "heli_cosim": __version__,
        "fmpy": fmpy.__version__,
        "dask": dask.__version__,
        "distributed": distributed.__version__,
        "pyarrow": pa.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }


def _atomic_write(path: str, write: Any) -> None:
    tmp = os.path.join(os.path.dirname(path), f".{os.path.basename(path)}.{os.getpid()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


class Store:
    def __init__(self, out: str):
        self.out = out
        self.parts = os.path.join(out, "parts")
        self.manifest = os.path.join(out, "campaign.json")
        self._lock: IO[str] | None = None

    # -- the directory -------------------------------------------------------

    def open(self, c: Campaign, fmus: tuple[FmuFile, FmuFile], resume: bool) -> dict[str, Any]:
        """Create (or, with `resume`, reopen) the directory for campaign `c`;
        refuses a directory of another campaign or one in use, and one that
        another user owns or every user may write to (parts planted there
        would be merged as this campaign's runs)."""
        for d in (self.out, self.parts):
            os.makedirs(d, exist_ok=True)
            try:
                owned_dir(os.path.realpath(d), "output directory", closed=0o002)
            except RunnerError as e:
                raise CampaignError(str(e)) from None
        self._lock = open(os.path.join(self.out, ".lock"), "w")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise CampaignError(f"{self.out}: another heli-campaign is writing to this directory") from None
        # a directory whose campaign flew nothing (its cluster was never reached) starts anew
        exists = os.path.isfile(self.manifest) and (resume or bool(self.part_files()))
        if exists and not resume:
            raise CampaignError(
                f"{self.out} already holds a campaign (campaign.json): resume it to finish it, "
                "or choose another output directory"
            )
        if resume and not os.path.isfile(self.manifest):
            raise CampaignError(f"{self.out} holds no campaign.json to resume", about="resume")
        if exists:
            with open(self.manifest) as f:
                m: dict[str, Any] = json.load(f)
            if m["columns"] != schema(c).names:
                raise CampaignError(
                    f"{self.out} was started by a heli-campaign that wrote other columns "
                    f"({', '.join(sorted(set(m['columns']) ^ set(schema(c).names)))}): start a new output directory",
                    about="resume",
                )
            if m["campaign_sha256"] != c.sha256:
                raise CampaignError(
                    f"{c.path} is not the campaign file {self.out} was started with "
                    f"(SHA-256 {c.sha256[:12]}… against {m['campaign_sha256'][:12]}…)",
                    about="resume",
                )
            for f_ in fmus:
                was = m["fmus"][f_.role]["sha256"]
                if was != f_.sha256:
                    raise CampaignError(
                        f"the {f_.role} FMU changed since the campaign started "
                        f"(SHA-256 {f_.sha256[:12]}… against {was[:12]}…): start a new output directory",
                        about="resume",
                    )
            return m
        sides = c.sides
        m = {
            "campaign_file": c.path,
            "campaign_sha256": c.sha256,
            "campaign": c.text,
            "name": c.name,
            "runs": c.n_runs,
            "fmus": {
                f_.role: {
                    "path": path,
                    "sha256": f_.sha256,
                    "guid": side.md.guid if side else None,
                    "model_name": side.md.modelName if side else None,
                }
                for f_, path, side in zip(fmus, (c.controller, c.plant), sides or (None, None))
            },
            # resolved from the campaign file and both FMUs' declarations (co-simulation)
            "input_derivatives": c.experiment.input_derivatives,
            "plant_input_derivatives": c.experiment.plant_input_derivatives,
            "versions": versions(),
            "columns": schema(c).names,
            "sessions": [],
        }
        self.write_manifest(m)
        return m

    def write_manifest(self, m: dict[str, Any]) -> None:
        def write(tmp: str) -> None:
            with open(tmp, "w") as f:
                json.dump(m, f, indent=2)
                f.write("\n")

        _atomic_write(self.manifest, write)

    def add_session(self, m: dict[str, Any], **info: Any) -> None:
        info["started"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
        m["sessions"].append(info)
        self.write_manifest(m)

    def close(self) -> None:
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    # -- parts ---------------------------------------------------------------

    def part_files(self, kind: str = "part") -> list[str]:
        if not os.path.isdir(self.parts):
            return []
        return sorted(
            os.path.join(self.parts, n)
            for n in os.listdir(self.parts)
            if n.startswith(kind + "-") and n.endswith(".parquet")
        )

    def done(self) -> set[int]:
        """Run ids in the parts written so far."""
        ids: set[int] = set()
        for p in self.part_files():
            ids.update(pq.read_table(p, columns=["run_id"]).column("run_id").to_pylist())
        return ids

    def write_part(self, c: Campaign, result: ChunkResult) -> str:
        """The chunk's rows (and traces) as parts; the rows' part last, so a
        run counts as done only once everything of it is on disk."""
        name = uuid.uuid4().hex
        if result.traces:
            tables = []
            for run_id, (cols, values) in result.traces.items():
                arrays = [pa.array(np.full(len(values), run_id, dtype=np.int64))]
                arrays += [pa.array(values[:, j]) for j in range(len(cols))]
                tables.append(pa.table(arrays, names=["run_id"] + cols))
            traces = pa.concat_tables(tables)
            _atomic_write(os.path.join(self.parts, f"traces-{name}.parquet"), lambda t: pq.write_table(traces, t))
        table = pa.Table.from_pylist(result.rows, schema=schema(c))
        path = os.path.join(self.parts, f"part-{name}.parquet")
        _atomic_write(path, lambda t: pq.write_table(table, t))
        return path

    def merge(self, c: Campaign) -> pa.Table:
        """Every part into results.parquet (and traces.parquet), sorted by run id;
        a run id written twice is an error."""
        sch = schema(c)
        parts = [pq.read_table(p, schema=sch) for p in self.part_files()]
        table = pa.concat_tables(parts) if parts else sch.empty_table()
        table = table.sort_by("run_id")
        ids = table.column("run_id").to_numpy()
        if len(np.unique(ids)) != len(ids):
            dup = sorted({int(i) for i in ids[np.r_[False, ids[1:] == ids[:-1]]]})
            raise CampaignError(f"{self.parts}: run ids written twice: {dup[:10]}")
        _atomic_write(os.path.join(self.out, "results.parquet"), lambda t: pq.write_table(table, t))
        # the traces of the chunks whose rows landed (a chunk cut short between
        # its two files is flown again, with new names)
        landed = {os.path.basename(p)[len("part-") :] for p in self.part_files()}
        traces = [p for p in self.part_files("traces") if os.path.basename(p)[len("traces-") :] in landed]
        if traces:
            tt = pa.concat_tables([pq.read_table(p) for p in traces])
            tt = tt.sort_by([("run_id", "ascending"), ("t", "ascending")])
            _atomic_write(os.path.join(self.out, "traces.parquet"), lambda t: pq.write_table(tt, t))
        return table
