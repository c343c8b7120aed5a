"""heli-campaign: many closed-loop runs of heli-cosim's loop on Dask, one table."""

from __future__ import annotations

import argparse
import os
import sys
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

from ..fmi import Interface
from .common import add_master, add_out, add_quiet, configure_logging, option, run, say_unless

#: the exit code of a campaign that flew every run, some of them broken
SOME_BROKEN = 3


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-campaign",
        description="Fly a campaign of closed-loop runs (heli-cosim's loop) on Dask distributed: a LocalCluster "
        "of worker processes by default, or an existing cluster with --scheduler. Writes one Parquet table "
        "(a row per run), campaign.json and figures into --out; --resume finishes an interrupted campaign.",
    )
    p.add_argument("campaign", help="the campaign file (TOML)")
    add_out(p, default=None)
    p.add_argument(
        "--scheduler", metavar="tls://HOST:PORT", help="run on this Dask scheduler (dask scheduler / dask worker, "
        "dask-jobqueue, dask-kubernetes, ...) instead of a local cluster; tls:// with certificates (--tls-* or "
        "the Dask configuration's distributed.comm.tls), tcp:// on a trusted network only: whoever reaches a "
        "plain-TCP scheduler runs code on its workers"
    )
    p.add_argument("--tls-ca-file", metavar="PEM", help="tls:// scheduler: the CA certificate(s) the cluster's "
                   "certificates are signed by (as dask scheduler / dask worker take it)")
    p.add_argument("--tls-cert", metavar="PEM", help="tls:// scheduler: this client's certificate (its key too, "
                   "unless --tls-key)")
    p.add_argument("--tls-key", metavar="PEM", help="tls:// scheduler: this client's private key")
    p.add_argument("--workers", type=int, help="local cluster: worker processes (default: one per core)")
    p.add_argument("--chunk-size", type=int, help="runs per task (default: about four tasks per worker, at most 16)")
    p.add_argument("--resume", action="store_true", help="run only the runs missing from --out, then merge")
    p.add_argument("--check", action="store_true", help="check the campaign file, print its runs' count, run nothing")
    p.add_argument("--no-plots", action="store_true", help="do not write the figures")
    add_master(p)
    add_quiet(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.scheduler is not None and args.workers is not None:
        parser.error("--workers sizes the local cluster; it cannot be given with --scheduler")
    tls = {o: getattr(args, o) for o in ("tls_ca_file", "tls_cert", "tls_key") if getattr(args, o) is not None}
    if tls:
        if args.scheduler is None or not args.scheduler.startswith("tls://"):
            parser.error("--tls-ca-file/--tls-cert/--tls-key are for a --scheduler tls://HOST:PORT (the local "
                         "cluster makes its own)")
        if args.tls_ca_file is None or args.tls_cert is None:
            parser.error("--tls-ca-file and --tls-cert go together (and --tls-key unless the key is in --tls-cert)")
        for opt, path in tls.items():
            if not os.path.isfile(path):
                parser.error(f"--{opt.replace('_', '-')} {path}: no such file")
    for opt in ("workers", "chunk_size"):
        v = getattr(args, opt)
        if v is not None and v < 1:
            parser.error(f"--{opt.replace('_', '-')} must be >= 1, got {v}")
    configure_logging(args.quiet)
    return run(
        "heli-campaign", lambda: _run(args, say_unless(args.quiet)),
        lambda: f"the finished chunks are in {args.out}/parts. Finish with:\n"
        f"  heli-campaign {args.campaign} --out {args.out} --resume",
    )


def _run(args: argparse.Namespace, say: Callable[..., Any]) -> int:
    from ..campaign import engine, validate
    from ..campaign.worker import BROKEN, OK
    from ..cosim import Master

    c = validate.load(args.campaign)
    varied = [a.name for a in c.axes if a.varied]
    e = c.experiment
    cs = ""
    if e.interface is Interface.CO_SIMULATION:
        cs = f", step {e.step:g} s, input derivatives {e.input_derivatives}, plant {e.plant_input_derivatives}"
    say(
        f"{args.campaign}: {c.n_runs} runs ({e.interface.value}, {e.start:g}-{e.stop:g} s{cs}), "
        f"varied: {', '.join(varied) or 'nothing'}"
    )
    if args.check:
        return 0
    with option("--scheduler", " ", about="scheduler"), option("--resume", about="resume"):
        outcome = engine.run(
            c, args.out, scheduler=args.scheduler, workers=args.workers, chunk_size=args.chunk_size,
            tls=engine.Tls(args.tls_ca_file, args.tls_cert, args.tls_key) if args.tls_ca_file else None,
            resume=args.resume, progress=not args.quiet, master=Master(args.master),
        )
    import pyarrow.parquet as pq

    table = pq.read_table(os.path.join(args.out, "results.parquet"))
    status = table.column("status").to_pylist()
    counts = {s: status.count(s) for s in [OK, BROKEN, *sorted(set(status) - {OK, BROKEN})]}
    if outcome.ran:
        say(f"flew {outcome.ran} runs in {outcome.wall_s:.1f} s ({outcome.ran / outcome.wall_s:.3g} runs/s) "
            f"on {outcome.workers} workers")
    say(f"{len(table)} of {c.n_runs} runs in {args.out}/results.parquet: "
        + ", ".join(f"{n} {s}" for s, n in counts.items()))
    written: list[str] = []
    broken = [m for s, m in zip(status, table.column("message").to_pylist()) if s == BROKEN]
    for line in why_broken(broken):
        say(line)
    if not args.no_plots and len(table):
        from ..campaign.figures import make_figures

        written = make_figures(c, table, os.path.join(args.out, "figures"))
        if written:
            say(f"figures: {len(written)} in {args.out}/figures")
        else:
            say(f"no figures: no run has a value of the campaign's metrics ({counts.get(OK, 0)} of {len(table)} "
                "runs ok)")
    if len(table):
        from ..campaign.report import write_report

        say(f"report: {write_report(c, table, args.out, written)}")
    if outcome.lost or len(table) < c.n_runs:
        print(
            f"heli-campaign: {c.n_runs - len(table)} runs missing (their workers died repeatedly); "
            f"run again with --resume to retry them",
            file=sys.stderr,
        )
        return 1
    if broken:
        print(f"heli-campaign: {len(broken)} of {len(table)} runs broken (their reasons: the table's message "
              "column)", file=sys.stderr)
        return SOME_BROKEN
    return 0


def why_broken(messages: list[str], most: int = 5) -> list[str]:
    """The broken runs' reasons, the same message once with its count, the
    commonest first."""
    if not messages:
        return []
    groups = Counter(messages).most_common()
    lines = [f"why {len(messages)} runs broke:"]
    lines += [f"  {n} x {m or '(no message)'}" for m, n in groups[:most]]
    if len(groups) > most:
        rest = sum(n for _, n in groups[most:])
        lines.append(f"  {rest} x one of {len(groups) - most} other messages")
    return lines


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
