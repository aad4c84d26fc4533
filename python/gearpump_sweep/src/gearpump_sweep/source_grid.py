"""`source_grid`: the ISO 10767-1 source table of `gearpump source` (docs/source.md) for a
large speed x pressure grid on a Dask cluster.

Each node of the grid is independent: one task per node runs `gearpump source --speeds S
--pressures P --no-centre-check` on a worker (one thread: RAYON_NUM_THREADS=1, the worker
is one core) and returns its source.json. The parts are then merged by `gearpump source
--merge`, not here: the merge recomputes what depends on the neighbours of a node (the
static conductance, the slope of the mean delivery flow between the neighbouring
pressures, and the fit's residual with it), refuses parts identified for another pump
(the pump definition's hash), inlet pressure, harmonic count or settings, and writes
source.json, source.csv and the plots exactly as a single run over the whole grid does;
doing it in Python would be a second implementation of the same physics. The merged table
is then the table of `gearpump source --no-centre-check` over the same grid, byte for byte
(python/gearpump_sweep/tests/test_source_grid.py).

The cell-centre check of the interpolation (a full-model run at each cell centre) is not
run by the parts: the merged table has no `centre_checks`.
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import subprocess
import tempfile
from typing import Sequence

from distributed import Client, as_completed

from . import cluster


def _number(x: float) -> str:
    # repr: the shortest text that reads back as the same double, so the worker's run
    # is at the node the whole-grid run has.
    return repr(float(x))


def run_node(gearpump: str, speed_rpm: float, p_out_bar: float, harmonics: int,
             p_in_bar: float, rtol: float, pump_toml: str | None) -> str:
    """One node on a worker: `gearpump source` in a scratch directory; returns its
    source.json text. The pump definition travels as text (the worker need not see the
    client's files); the executable must exist on the worker at `gearpump`."""
    with tempfile.TemporaryDirectory(prefix="gearpump-source-") as tmp:
        cmd = [gearpump, "source", "--speeds", _number(speed_rpm), "--pressures",
               _number(p_out_bar), "--harmonics", str(int(harmonics)), "--p-in",
               _number(p_in_bar), "--rtol", _number(rtol), "--no-centre-check",
               "--out", os.path.join(tmp, "out")]
        if pump_toml is not None:
            pump = os.path.join(tmp, "pump.toml")
            pathlib.Path(pump).write_text(pump_toml)
            cmd += ["--pump", pump]
        env = {**os.environ, "RAYON_NUM_THREADS": "1"}
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if r.returncode != 0:
            raise RuntimeError(
                f"`gearpump source` at {speed_rpm} rev/min, {p_out_bar} bar failed "
                f"(exit {r.returncode}): {r.stderr.strip() or r.stdout.strip()}")
        return pathlib.Path(tmp, "out", "source.json").read_text()


def _check_grid(name: str, values: Sequence[float], low: float, high: float, unit: str):
    if not values:
        raise ValueError(f"{name}: at least one value is needed")
    for v in values:
        if not (low <= float(v) <= high):
            raise ValueError(f"{name} = {v} {unit}: allowed [{low}, {high}] {unit}")
    if len(set(map(float, values))) != len(values):
        raise ValueError(f"{name}: a value appears more than once ({list(values)})")


def source_grid(speeds_rpm: Sequence[float], pressures_bar: Sequence[float],
                out: str | os.PathLike, *, gearpump: str | os.PathLike = "gearpump",
                pump: str | os.PathLike | None = None, harmonics: int = 10,
                p_in_bar: float = 1.12, rtol: float = 1e-6, client: Client | None = None,
                progress: bool = False) -> dict[str, pathlib.Path]:
    """Identify the source table over `speeds_rpm` x `pressures_bar` (outlet, absolute),
    one Dask task per node, and merge it into `out`: source.json, source.csv and the two
    plots, as `gearpump source --no-centre-check --out OUT` writes them. The parts are kept
    in `out/parts/<speed>rpm_<pressure>bar/source.json`.

    `gearpump`: the executable, on the workers and here (the merge runs here). `pump`: a
    pump definition (TOML), sent to the workers as text and given to the merge, which
    checks every part was identified for it. `client`: a distributed.Client; None: a
    LocalCluster of one process per core for this call. Returns the paths written by
    name ("source.json", "source.csv", "parts")."""
    _check_grid("speeds_rpm", speeds_rpm, 100.0, 6000.0, "rev/min")
    _check_grid("pressures_bar", pressures_bar, p_in_bar + 0.1, 500.0, "bar")
    if not (1 <= int(harmonics) <= 50):
        raise ValueError(f"harmonics = {harmonics}: allowed 1 to 50")
    exe = shutil.which(str(gearpump)) or str(gearpump)
    if not os.access(exe, os.X_OK):
        raise FileNotFoundError(f"{gearpump}: no such executable (cargo build --release)")
    exe = str(pathlib.Path(exe).resolve())
    pump_toml = None
    if pump is not None:
        pump = pathlib.Path(pump)
        if not pump.is_file():
            raise FileNotFoundError(f"{pump}: no such pump definition")
        pump_toml = pump.read_text()
    out = pathlib.Path(out)
    parts_dir = out / "parts"
    parts_dir.mkdir(parents=True, exist_ok=True)
    nodes = [(float(s), float(p)) for s in speeds_rpm for p in pressures_bar]
    if client is None:
        with cluster.connect() as c:
            parts = _run(c, exe, nodes, harmonics, p_in_bar, rtol, pump_toml, parts_dir,
                         progress)
    else:
        parts = _run(client, exe, nodes, harmonics, p_in_bar, rtol, pump_toml, parts_dir,
                     progress)
    hashes = {json.loads(p.read_text())["pump_hash"] for p in parts}
    if len(hashes) != 1:  # the merge refuses it too; say it before running it
        raise ValueError(f"the parts in {parts_dir} hold {len(hashes)} pump hashes: "
                         f"{sorted(hashes)}")
    cmd = [exe, "source", "--merge", ",".join(str(p) for p in parts), "--out", str(out)]
    if pump is not None:
        cmd += ["--pump", str(pump)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"`gearpump source --merge` failed (exit {r.returncode}): "
                           f"{r.stderr.strip() or r.stdout.strip()}")
    if progress:
        print(r.stdout, end="")
    return {"source.json": out / "source.json", "source.csv": out / "source.csv",
            "parts": parts_dir}


def _run(client, exe, nodes, harmonics, p_in_bar, rtol, pump_toml, parts_dir, progress):
    from tqdm import tqdm

    futures = {
        client.submit(run_node, exe, s, p, harmonics, p_in_bar, rtol, pump_toml,
                      key=f"gearpump-source-{s:g}rpm-{p:g}bar-{i}", pure=False): (s, p)
        for i, (s, p) in enumerate(nodes)
    }
    bar = tqdm(total=len(nodes), unit="node", disable=not progress, dynamic_ncols=True)
    parts = []
    try:
        for future in as_completed(futures):
            s, p = futures[future]
            text = future.result()  # a failed node raises here, naming the node
            future.release()
            path = parts_dir / f"{s:g}rpm_{p:g}bar" / "source.json"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
            parts.append(path)
            bar.update(1)
    finally:
        bar.close()
        for f in futures:
            f.release()
    # The order of the files does not matter to the merge (it sorts the nodes); a fixed
    # order keeps its messages reproducible.
    return sorted(parts)


def main(argv: list[str] | None = None) -> int:
    """`python -m gearpump_sweep.source_grid`: the command line of `source_grid`."""
    import argparse
    import sys
    import time

    from .cli import comma_floats as floats

    p = argparse.ArgumentParser(
        prog="python -m gearpump_sweep.source_grid",
        description="The source table of `gearpump source` (ISO 10767-1: source flow "
                    "ripple and impedance) over a speed x pressure grid, one Dask task per "
                    "node, merged by `gearpump source --merge` into OUT/source.json and "
                    "OUT/source.csv (no cell-centre check).")
    p.add_argument("--speeds", type=floats, required=True, help="rev/min, comma separated")
    p.add_argument("--pressures", type=floats, required=True,
                   help="outlet pressures, bar absolute, comma separated")
    p.add_argument("--harmonics", type=int, default=10, help="[default: %(default)s]")
    p.add_argument("--p-in", type=float, default=1.12,
                   help="inlet pressure, bar absolute [default: %(default)s]")
    p.add_argument("--rtol", type=float, default=1e-6,
                   help="relative tolerance of the full model [default: %(default)s]")
    p.add_argument("--pump", type=pathlib.Path, help="pump definition (TOML) [default: the "
                   "reference pump]")
    p.add_argument("--gearpump", default="target/release/gearpump",
                   help="the gearpump executable, here and on the workers "
                        "[default: %(default)s]")
    p.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out/source"),
                   help="output directory [default: %(default)s]")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing Dask scheduler [default: DASK_SCHEDULER_ADDRESS, else "
                        "a LocalCluster]")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the LocalCluster [default: one per core]")
    args = p.parse_args(argv)
    # The package's module, not __main__: the tasks then name `run_node` by its module,
    # which the workers import.
    from gearpump_sweep import source_grid as module

    try:
        with cluster.connect(args.scheduler, args.workers) as client:
            print(cluster.describe(client), flush=True)
            start = time.perf_counter()
            paths = module.source_grid(args.speeds, args.pressures, args.out,
                                gearpump=args.gearpump, pump=args.pump,
                                harmonics=args.harmonics, p_in_bar=args.p_in,
                                rtol=args.rtol, client=client, progress=True)
        n = len(args.speeds) * len(args.pressures)
        print(f"{n} nodes on Dask in {time.perf_counter() - start:.1f} s; parts in "
              f"{paths['parts']}")
    except (ValueError, FileNotFoundError, RuntimeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
