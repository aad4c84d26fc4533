"""`sweep`: a table of points run through GearPump.fmu on a Dask cluster, one task per
point. Dask does the scheduling and the resilience: the tasks of a worker that dies are
run again on the others (the FMU is carried by a worker plugin, so a replacement worker
has it too); each task's result is taken once, as it completes, written to the output
file and released, so every point appears exactly once."""

from __future__ import annotations

import hashlib
import math
import os
import pathlib
from typing import Callable

import pandas as pd
from dask.base import tokenize
from distributed import Client, as_completed
from distributed.scheduler import KilledWorker

from . import cluster, worker
from . import outputs as output_table
from .results import ResultFile

# The columns of a row after the point's own and `status` and the outputs.
META_COLUMNS = ["converged", "wall_time_s", "init_wall_time_s", "worker", "message"]


def read_description(fmu: pathlib.Path):
    from fmpy import read_model_description

    try:
        return read_model_description(str(fmu), validate=False)
    except Exception as e:  # noqa: BLE001 - any unreadable FMU is the same user error
        raise ValueError(f"{fmu}: not a readable FMU ({e})") from e


def _python(value):
    """numpy scalars as Python values (CSV cells and task arguments)."""
    return value.item() if hasattr(value, "item") else value


def prepare_points(points: pd.DataFrame, description) -> pd.DataFrame:
    """Check the point table against the FMU: `speed_rpm` and `p_out_bar` are required,
    `p_in_bar` defaults to 1.12 bar, every other column is a parameter or another input
    of the FMU by its FMU name (e.g. `fluid.T` [K], held over the point's run). Adds the
    `point` column (0..n-1) when there is none."""
    if not isinstance(points, pd.DataFrame):
        points = pd.DataFrame(points)
    points = points.copy()
    for required in ("speed_rpm", "p_out_bar"):
        if required not in points.columns:
            raise ValueError(f"points: column `{required}` is required (the operating point: "
                             "speed_rpm [rev/min], p_in_bar and p_out_bar [bar, absolute])")
    if "p_in_bar" not in points.columns:
        points["p_in_bar"] = worker.DEFAULT_P_IN_BAR
    driven = {worker.INPUTS[c][0] for c in worker.INPUTS}
    parameters = {v.name for v in description.modelVariables
                  if v.causality == "parameter"
                  or (v.causality == "input" and v.name not in driven)}
    for c in points.columns:
        if c not in worker.INPUTS and c != "point" and c not in parameters:
            raise ValueError(
                f"points: column `{c}` is not a parameter or input of {description.modelName} "
                f"(its parameters: {', '.join(sorted(parameters))}; inputs: "
                f"{', '.join(worker.INPUTS)})"
            )
    if "point" not in points.columns:
        points.insert(0, "point", range(len(points)))
    if points["point"].duplicated().any():
        dup = points["point"][points["point"].duplicated()].iloc[0]
        raise ValueError(f"points: `point` {dup} appears more than once")
    order = ["point", *worker.INPUTS, *[c for c in points.columns
                                         if c != "point" and c not in worker.INPUTS]]
    return points[order].reset_index(drop=True)


def _same_point(done: pd.Series, wanted: dict) -> bool:
    for k, v in wanted.items():
        d = _python(done[k])
        if isinstance(v, float) or isinstance(d, float):
            try:
                if not (float(d) == float(v) or (math.isnan(float(d)) and math.isnan(float(v)))):
                    return False
            except (TypeError, ValueError):
                return False
        elif str(d) != str(v):
            return False
    return True


def sweep(fmu: str | os.PathLike, points, client: Client | None = None,
          outputs: list[str] | None = None, steady_tolerance: float = 1e-4,
          max_revolutions: int = 30, out: str | os.PathLike | None = None,
          resume: bool = False, progress: bool = False,
          on_row: Callable[[dict], None] | None = None) -> pd.DataFrame:
    """Run every point of `points` (a DataFrame: `speed_rpm`, `p_in_bar`, `p_out_bar` and
    FMU parameters by their FMU names) to periodic steady state and return one row per
    point: the point's columns, `status`, the outputs (the keys of `gearpump simulate
    --json` that the FMU exposes, or the names given in `outputs`), `converged`, wall
    times, the worker that ran it and the FMU's messages for a refused point.

    `client`: a distributed.Client; None: a LocalCluster (one process per core) for this
    call. `out`: a CSV file each row is appended to as it arrives; with `resume`, the
    points already in it are not run again. `on_row(row)` is called for each new row."""
    if not (0.0 <= steady_tolerance <= 0.1):
        raise ValueError(f"steady_tolerance = {steady_tolerance}: allowed [0, 0.1] (relative)")
    if not (2 <= int(max_revolutions) <= 10000):
        raise ValueError(f"max_revolutions = {max_revolutions}: allowed [2, 10000] (the rule "
                         "compares two consecutive revolutions)")
    fmu = pathlib.Path(fmu)
    if not fmu.is_file():
        raise FileNotFoundError(f"{fmu}: no such FMU (build it with `gearpump fmu`)")
    description = read_description(fmu)
    table = prepare_points(points, description)
    fmu_outputs = {v.name for v in description.modelVariables if v.causality == "output"}
    chosen = output_table.select(outputs, fmu_outputs)
    columns = [(o.key, o.variables) for o in chosen]
    header = [*table.columns, "status", *[k for k, _ in columns],
              *[c for c in META_COLUMNS if c not in {k for k, _ in columns}]]

    rows: dict[int, dict] = {}
    todo = table
    file = ResultFile(out, header) if out is not None else None
    if file is not None:
        done = file.existing(resume)
        if done is not None and len(done):
            by_id = table.set_index("point", drop=False)
            for _, d in done.iterrows():
                pid = _python(d["point"])
                if pid not in by_id.index:
                    raise ValueError(f"{file.path}: point {pid} is not a point of this sweep: "
                                     "resume it with the same points, or use another file")
                wanted = {k: _python(v) for k, v in by_id.loc[pid].items()}
                if not _same_point(d, wanted):
                    raise ValueError(f"{file.path}: point {pid} there is {dict(d[list(wanted)])}, "
                                     f"here {wanted}: resume it with the same points, or use "
                                     "another file")
                rows[pid] = {k: _python(v) for k, v in d.items()}
            todo = table[~table["point"].isin(list(rows))]
    try:
        if len(todo):
            if client is None:
                with cluster.connect() as c:
                    _run(c, fmu, todo, columns, steady_tolerance, max_revolutions, file,
                         rows, progress, on_row)
            else:
                _run(client, fmu, todo, columns, steady_tolerance, max_revolutions, file,
                     rows, progress, on_row)
    finally:
        if file is not None:
            file.close()
    ran = len(rows) - (len(table) - len(todo))
    result = pd.DataFrame([rows[p] for p in sorted(rows)], columns=header)
    result.attrs["ran"] = ran  # points run by this call (the others were in `out` already)
    return result


def _run(client, fmu, todo, columns, steady_tolerance, max_revolutions, file, rows,
         progress, on_row):
    from tqdm import tqdm

    data = fmu.read_bytes()
    plugin = worker.FmuPlugin(data)
    client.register_plugin(plugin, name=plugin.name)
    points = [{k: _python(v) for k, v in r.items()} for r in todo.to_dict("records")]
    keys = [f"gearpump-point-{p['point']}-"
            f"{tokenize(plugin.sha, p, columns, steady_tolerance, max_revolutions)}"
            for p in points]
    by_key = dict(zip(keys, points))
    futures = client.map(worker.run_point, points, key=keys, sha=plugin.sha, columns=columns,
                         steady_tolerance=steady_tolerance, max_revolutions=max_revolutions)
    bar = tqdm(total=len(points), unit="point", disable=not progress, dynamic_ncols=True)
    try:
        for future in as_completed(futures):
            point = by_key[future.key]
            try:
                row = future.result()
            except KilledWorker as e:
                row = {**point, "status": worker.WORKER_DIED,
                       "message": f"its worker died each time it ran this point ({e})"}
            except Exception as e:  # noqa: BLE001 - the task itself catches FMU errors
                row = {**point, "status": worker.FAILED, "message": f"{type(e).__name__}: {e}"}
            future.release()
            pid = point["point"]
            if pid in rows:  # a result is taken once per future; never write a point twice
                continue
            rows[pid] = row
            if file is not None:
                file.append(row)
            if on_row is not None:
                on_row(row)
            bar.update(1)
    finally:
        bar.close()
        for f in futures:
            f.release()
