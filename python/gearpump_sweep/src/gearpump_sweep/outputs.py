"""The result columns of a sweep: the keys of `gearpump simulate --json` that GearPump.fmu
exposes, each computed from the FMU's outputs at the end of a run with the unit conversion
of the CLI. The reported outputs come from the generated `catalogue.REPORTED` (the output
catalogue of src/variables/pump_outputs.rs: key, FMU variable, factor to the key's unit,
type, and when the value is a figure of the pump); the three keys the CLI derives from
several variables are written here. The worker reads the variables this table lists, the
sweep writes the columns in this order.

Left out: `speed_rpm`, `p_in_bar`, `p_out_bar` (the point's own input columns),
`micromotion` (a parameter), `bearing_error` (the film columns are empty instead when
no film carries the load), `torque_terms_neglected` and `mean_churning_torque_n_m`
(constants), `converged`, `wall_time_s` and `rtol` (the sweep's own columns, see
`sweep.META_COLUMNS`, and the parameter `solver.rtol`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from .catalogue import Q_MEAN, REPORTED, REVOLUTIONS  # noqa: F401 (Q_MEAN, REVOLUTIONS: the worker's)

NAN = float("nan")


def _rpm(w: float) -> float:
    return w * 60.0 / math.tau


@dataclass(frozen=True)
class Output:
    key: str
    variables: tuple[str, ...]
    compute: Callable[..., float]


def _same(v):
    return v


def _reported(key: str, variable: str, factor: float, ty: str, shown: str,
              film: str) -> Output:
    """A reported output of the catalogue: its value in the key's unit, NaN (null in the
    CLI) where it is no figure of the pump."""
    def convert(v):
        if ty == "Real":
            return v * factor
        return int(v) if ty == "Integer" else bool(v)

    if shown == "always":
        return Output(key, (variable,), convert)
    if shown == "pumping":
        # Delivering, as the CLI says it: pumping against the pressure difference and
        # delivering more than the leakage (eta_v > 0).
        return Output(key, (variable, "inlet.p", "outlet.p", "eta_v"),
                      lambda v, p_in, p_out, eta_v: convert(v)
                      if p_out > p_in and eta_v > 0 else NAN)
    if shown == "film":
        return Output(key, (variable, film), lambda v, c: convert(v) if c else NAN)
    if shown == "micromotion":
        return Output(key, (variable, "micromotion"), lambda v, on: convert(v) if on else NAN)
    raise ValueError(f"catalogue.REPORTED: `{key}` has the unknown condition `{shown}`")


OUTPUTS: tuple[Output, ...] = tuple([
    Output("theoretical_flow_l_min", ("displacement", "shaft.w"), lambda d, w: d * _rpm(w) * 1e3),
    *(_reported(*row) for row in REPORTED),
    Output("steps_per_revolution", ("solver.steps", "revolutions"), lambda s, r: s / r if r else NAN),
    Output("rhs_per_step", ("solver.rhs_evaluations", "solver.steps"), lambda n, s: n / max(s, 1)),
])

BY_KEY = {o.key: o for o in OUTPUTS}



def select(names: list[str] | None, fmu_outputs: set[str]) -> list[Output]:
    """The outputs a sweep returns: `names` are keys of this table or names of FMU output
    variables (their value at the end of the run, SI); None: the whole table."""
    if names is None:
        return list(OUTPUTS)
    chosen = []
    for name in names:
        if name in BY_KEY:
            chosen.append(BY_KEY[name])
        elif name in fmu_outputs:
            chosen.append(Output(name, (name,), _same))
        else:
            raise ValueError(
                f"output `{name}` is neither a key of `gearpump simulate --json` that the FMU "
                f"exposes ({', '.join(BY_KEY)}) nor an output variable of the FMU"
            )
    return chosen
