"""A small co-simulation master on fmpy's FMU2Slave: GearPump.fmu and DeliveryLine.fmu
stepped together at a fixed communication step, with plain pressure coupling
(pump outlet.p <- line pump.p) or transmission-line coupling (pump outlet.c, outlet.Zc <-
line pump.c, pump.Zc; outlet.tlm = true; line tlm.horizon = the step). In both the line
takes the pump's outlet.Q_avg (the flow it delivered over the step, so the line receives
the pump's volume exactly).

Order within a step: "gauss-seidel" (the pump steps first, the line then steps with the
pump's flow of that same step: what `gearpump rig` and `fmu::run_coupled` do) or "jacobi"
(both step from the values of the previous communication point, the line with the pump's
flow of the previous step: what libcosim's fixed-step algorithm does).

run_coupled(...) returns a dict of numpy arrays: time, tap_p, pump_p, pump_Q (recorded
after `settle` seconds), and failure (None or the message of the first failing call)."""

import math

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


class Fmu:
    """One instance of an FMU, with value references looked up by name."""

    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate()

    def set(self, **values):
        for name, value in values.items():
            self.set_one(name, value)

    def set_one(self, name, value):
        vr = [self.vr[name]]
        if isinstance(value, bool):
            self.slave.setBoolean(vr, [value])
        elif name == "line.reaches":
            self.slave.setInteger(vr, [int(value)])
        else:
            self.slave.setReal(vr, [float(value)])

    def get(self, *names):
        return self.slave.getReal([self.vr[n] for n in names])

    def close(self):
        try:
            self.slave.terminate()
        except Exception:  # a failed instance cannot terminate; free it anyway
            pass
        self.slave.freeInstance()


def run_coupled(pump_fmu, line_fmu, line_start, mode, step, settle, record,
                omega, p_inlet, p_tank, order="gauss-seidel", start="steady", line_jacobi=None):
    """line_start: DeliveryLine start values by name (parameters and pump.Q), e.g. the
    `line_fmu_start_values` of `gearpump rig --json`.

    start="steady": both FMUs start from the line's steady state of pump.Q (the pump's
    outlet.p, outlet.c, outlet.Zc are the line's values after its initialisation).
    start="connected": what libcosim does with the OSP file: the pump's outlet.p is the
    steady pump-end pressure (an initial value of the file), but the connections are
    applied during initialisation, so the line's pump.Q is the pump's outlet.Q_avg before
    any step (0): the line starts at rest at tank.p and the pump's outlet.c is that of the
    line at rest.

    line_jacobi: the line's tlm.jacobi (default: true with order="jacobi")."""
    assert start in ("steady", "connected")
    if line_jacobi is None:
        line_jacobi = order == "jacobi"
    assert mode in ("plain", "tlm") and order in ("gauss-seidel", "jacobi")
    tlm = mode == "tlm"
    pump = Fmu(pump_fmu, "pump")
    line = Fmu(line_fmu, "line")
    try:
        line.slave.setupExperiment(startTime=0.0)
        pump.slave.setupExperiment(startTime=0.0)
        line.set(**{k: v for k, v in line_start.items()})
        line.set(**{"tank.p": p_tank})
        if tlm:
            line.set(**{"tlm.horizon": step})
        line.set(**{"tlm.jacobi": bool(line_jacobi)})
        line.slave.enterInitializationMode()
        (p0,) = line.get("pump.p")
        if start == "connected":
            line.set(**{"pump.Q": 0.0})
        line.slave.exitInitializationMode()
        _, c, zc = line.get("pump.p", "pump.c", "pump.Zc")
        pump.set(**{"outlet.tlm": tlm, "inlet.p": p_inlet, "outlet.p": p0, "shaft.w": omega,
                    "outlet.c": c, "outlet.Zc": zc})
        pump.slave.enterInitializationMode()
        pump.slave.exitInitializationMode()
        n_settle = int(round(settle / step))
        n = n_settle + int(round(record / step))
        out = {"time": [], "tap_p": [], "pump_p": [], "pump_Q": [], "failure": None}
        q_prev = line_start["pump.Q"] if start == "steady" else 0.0
        for k in range(n):
            t = k * step
            try:
                if tlm:
                    pump.set(**{"outlet.c": c, "outlet.Zc": zc})
                else:
                    pump.set(**{"outlet.p": p0})
                if order == "jacobi":
                    line.set(**{"pump.Q": q_prev})
                    line.slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                    pump.slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                    (q_prev,) = pump.get("outlet.Q_avg")
                    q = q_prev
                else:
                    pump.slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                    (q,) = pump.get("outlet.Q_avg")
                    line.set(**{"pump.Q": q})
                    line.slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                p0, tap, c, zc = line.get("pump.p", "tap.p", "pump.c", "pump.Zc")
            except Exception as e:  # fmpy raises on any status above fmi2Warning
                out["failure"] = f"t = {t:.6f} s: {e}"
                break
            if not all(math.isfinite(x) for x in (p0, tap, c, q)):
                out["failure"] = f"t = {t:.6f} s: non-finite value"
                break
            if k >= n_settle:
                out["time"].append(t + step)
                out["tap_p"].append(tap)
                out["pump_p"].append(p0)
                out["pump_Q"].append(q)
        for key in ("time", "tap_p", "pump_p", "pump_Q"):
            out[key] = np.array(out[key])
        return out
    finally:
        pump.close()
        line.close()


def amplitude(time, x, f):
    """Amplitude of x at frequency f [Hz] by a direct Fourier sum about the mean (the same
    estimator as `rig::harmonic_amplitude`)."""
    w = 2.0 * math.pi * f
    d = x - np.mean(x)
    return 2.0 * abs(np.sum(d * np.exp(-1j * w * time))) / len(x)
