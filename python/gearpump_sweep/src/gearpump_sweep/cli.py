"""`python -m gearpump_sweep map|tolerance`: the command lines of the sweeps."""

from __future__ import annotations

import argparse
import itertools
import pathlib
import sys
import time

import pandas as pd

from . import cluster, tolerance, worker
from .sweep import read_description, sweep

TABLE6_SPEEDS = [1000.0, 1500.0, 1800.0, 2200.0]  # rev/min, as `gearpump map`
TABLE6_PRESSURES = [20.0, 50.0, 100.0, 150.0, 200.0, 240.0]  # bar absolute
PRINTED_ROWS = 60


def comma_floats(text: str) -> list[float]:
    """An argparse type: numbers separated by commas (`1000,1500`), at least one."""
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{text}`: expected numbers separated by commas")
    if not values:
        raise argparse.ArgumentTypeError("expected at least one number")
    return values


def _param(text: str) -> tuple[str, list[str]]:
    name, sep, values = text.partition("=")
    if not sep or not name or not values:
        raise argparse.ArgumentTypeError(f"`{text}`: expected NAME=V1[,V2...] (an FMU parameter or input, e.g. fluid.T)")
    return name.strip(), [v.strip() for v in values.split(",")]


def _value(text: str):
    try:
        return float(text)
    except ValueError:
        return text  # String parameters (pumpFile) and Booleans as written


def _common(p: argparse.ArgumentParser, default_out: str):
    p.add_argument("--fmu", default="out/fmu/GearPump.fmu", type=pathlib.Path,
                   help="GearPump.fmu (from `gearpump fmu`) [default: %(default)s]")
    p.add_argument("--out", default=default_out, type=pathlib.Path,
                   help="CSV file, one row per point, appended as points finish [default: %(default)s]")
    p.add_argument("--resume", action="store_true",
                   help="run only the points missing from --out (an interrupted sweep)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing Dask scheduler, e.g. tcp://HOST:8786 [default: "
                        "DASK_SCHEDULER_ADDRESS, else a LocalCluster]")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the LocalCluster [default: one per core]")
    p.add_argument("--steady-tolerance", type=float, default=1e-4,
                   help="periodic steady state: the mean delivery flow of two consecutive "
                        "revolutions differs by less than this, relative [default: %(default)s]")
    p.add_argument("--max-revolutions", type=int, default=30,
                   help="largest number of revolutions per point [default: %(default)s]")


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(
        prog="python -m gearpump_sweep",
        description="Operating maps and tolerance studies of GearPump.fmu on Dask distributed.")
    sub = top.add_subparsers(dest="command", required=True)
    m = sub.add_parser("map", help="a speed x pressure grid (x any FMU parameters)",
                       description="Every combination of --speeds, --pressures and --param "
                                   "values, each point to periodic steady state.")
    m.add_argument("--speeds", type=comma_floats, default=TABLE6_SPEEDS,
                   help="rev/min, comma separated [default: thesis Table 6: 1000,1500,1800,2200]")
    m.add_argument("--pressures", type=comma_floats, default=TABLE6_PRESSURES,
                   help="outlet pressures, bar absolute [default: Table 6: 20,50,100,150,200,240]")
    m.add_argument("--p-in", type=float, default=worker.DEFAULT_P_IN_BAR,
                   help="inlet pressure, bar absolute [default: %(default)s]")
    m.add_argument("--param", type=_param, action="append", default=[], metavar="NAME=V1,V2",
                   help="an FMU parameter (or input, e.g. fluid.T in K) by its FMU name and its values (SI; a path for "
                        "pumpFile); repeatable: the grid is the product of all")
    _common(m, "out/sweep/map.csv")
    t = sub.add_parser("tolerance", help="a Monte Carlo study of parameter spreads",
                       description="Samples drawn from the spreads of --spec (TOML, see "
                                   "docs/sweeps.md), run to periodic steady state; prints "
                                   "percentiles "
                                   "and writes PNG histograms next to --out.")
    t.add_argument("--spec", type=pathlib.Path, required=True, help="tolerance spec (TOML)")
    t.add_argument("--samples", type=int, required=True, metavar="N")
    t.add_argument("--seed", type=int, default=0, help="[default: %(default)s]")
    _common(t, "out/sweep/tol.csv")
    return top


def map_points(args) -> pd.DataFrame:
    names = [n for n, _ in args.param]
    grids = [[_value(v) for v in values] for _, values in args.param]
    rows = []
    for speed, p_out, *values in itertools.product(args.speeds, args.pressures, *grids):
        rows.append({"speed_rpm": speed, "p_in_bar": args.p_in, "p_out_bar": p_out,
                     **dict(zip(names, values))})
    return pd.DataFrame(rows)


def _print_rows(rows: pd.DataFrame, out: pathlib.Path, parameters: list[str]):
    shown = rows.head(PRINTED_ROWS)
    print(f"{'point':>6} {'rev/min':>8} {'bar':>7}" + "".join(f" {p:>12}" for p in parameters)
          + f" {'Q [L/min]':>11} {'eta_v':>9} {'T [N m]':>9} {'revs':>5}  status")
    for _, r in shown.iterrows():
        head = f"{int(r['point']):6d} {r['speed_rpm']:8.0f} {r['p_out_bar']:7.1f}" + "".join(
            f" {r[p]:>12.6g}" if isinstance(r[p], float) else f" {str(r[p]):>12}"
            for p in parameters)
        if r["status"] in worker.WITH_VALUES:
            note = "" if r["status"] == worker.CONVERGED else \
                "not yet periodic: raise --max-revolutions"
            print(f"{head} {r['mean_delivery_flow_l_min']:11.4f} "
                  f"{r['volumetric_efficiency']:9.5f} {r['mean_torque_n_m']:9.3f} "
                  f"{int(r['revolutions']):5d}  {note}")
        else:
            print(f"{head} {'':>11} {'':>9} {'':>9} {'':>5}  {r['status']}: {r['message']}")
    if len(rows) > len(shown):
        print(f"... {len(rows) - len(shown)} more rows in {out}")


def _statuses(rows: pd.DataFrame) -> str:
    counts = rows["status"].value_counts()
    return ", ".join(f"{n} {s}" for s, n in counts.items())


def run(args, points: pd.DataFrame):
    with cluster.connect(args.scheduler, args.workers) as client:
        print(cluster.describe(client), flush=True)
        start = time.perf_counter()
        rows = sweep(args.fmu, points, client=client, steady_tolerance=args.steady_tolerance,
                     max_revolutions=args.max_revolutions, out=args.out, resume=args.resume,
                     progress=True)
        wall = time.perf_counter() - start
        n_workers = len(client.scheduler_info().get("workers", {}))
    ran = rows.attrs["ran"]
    if args.resume:
        print(f"--resume: {len(rows) - ran} of the {len(rows)} points were in {args.out} already")
    print(f"{ran} points run in {wall:.1f} s on {n_workers} workers "
          f"({len(rows)} rows: {_statuses(rows)}); wrote {args.out}")
    return rows


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        if args.command == "map":
            rows = run(args, map_points(args))
            _print_rows(rows, args.out, [n for n, _ in args.param])
        else:
            description = read_description(args.fmu) if args.fmu.is_file() else None
            if description is None:
                raise FileNotFoundError(f"{args.fmu}: no such FMU (build it with `gearpump fmu`)")
            operating, varied = tolerance.read_spec(args.spec, description)
            points = tolerance.samples(operating, varied, args.samples, args.seed)
            rows = run(args, points)
            stats = tolerance.summary(rows)
            excluded = len(rows) - int(stats["n"].iloc[0])
            print(f"spread over {int(stats['n'].iloc[0])} converged samples"
                  + (f" ({excluded} others left out: {_statuses(rows)})" if excluded else "")
                  + ":")
            with pd.option_context("display.width", 200, "display.float_format", "{:.6g}".format):
                print(stats.to_string())
            title = f"{args.spec.name}, seed {args.seed}: " + ", ".join(
                f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                for k, v in operating.items())
            stem = args.out.with_suffix("")
            for path in tolerance.histograms(rows, stem, title):
                print(f"wrote {path}")
    except KeyboardInterrupt:
        print(f"interrupted: the points finished so far are in {args.out}; run the same "
              "command with --resume to run the others", file=sys.stderr)
        return 130
    except (ValueError, FileNotFoundError, FileExistsError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # the scheduler cannot be reached (distributed's timeout)
        address = cluster.scheduler_address(args.scheduler)
        print(f"error: cannot use the Dask scheduler {address or '(LocalCluster)'}: {e}",
              file=sys.stderr)
        return 2
    return 0
