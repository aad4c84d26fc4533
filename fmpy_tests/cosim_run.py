"""Run FMUs in OSP libcosim (through libcosimpy) and print the result as JSON on a line
starting with "RESULT " (libcosim logs to stdout too). Run in a subprocess: a crash of the
native library must not take the test session down.

Usage:
  cosim_run.py FMU STOP_TIME STEP SPEED_RAD_S P_OUT P_IN
      GearPump.fmu alone: the mean of outlet.Q over the run and the final Q_mean.
  cosim_run.py --osp OSP_FILE STOP_TIME SIMULATOR.VARIABLE...
      The system of an OSP system structure file (its step and algorithm), stepped to
      STOP_TIME: the trace of every named Real variable after each step, with the times."""

import json
import sys

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave


def run_osp(osp_file, stop, observed):
    execution = CosimExecution.from_osp_config_file(osp_path=osp_file)
    infos = {info.name.decode(): info.index for info in execution.slave_infos()}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    refs = []
    for item in observed:
        simulator, variable = item.split(".", 1)
        index = infos[simulator]
        names = {v.name.decode(): v.reference for v in execution.slave_variables(slave_index=index)}
        refs.append((item, index, names[variable]))
    traces = {item: [] for item in observed}
    times = []
    t = 0.0
    while True:
        assert execution.step(), "libcosim step failed"
        status = execution.status()
        t = status.current_time * 1e-9
        times.append(t)
        for item, index, ref in refs:
            traces[item].append(observer.last_real_values(slave_index=index, variable_references=[ref])[0])
        if t >= stop - 1e-12:
            break
    print("RESULT " + json.dumps({"steps": len(times), "time": times, "traces": traces}))


def main():
    if sys.argv[1] == "--osp":
        run_osp(sys.argv[2], float(sys.argv[3]), sys.argv[4:])
        return
    fmu, stop, step, omega, p_out, p_in = sys.argv[1], *map(float, sys.argv[2:7])
    step_ns = int(round(step * 1e9))
    n = int(round(stop / step))
    execution = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=fmu, instance_name="pump")
    index = execution.add_local_slave(local_slave=slave)
    names = {v.name.decode(): v.reference for v in execution.slave_variables(slave_index=index)}
    for name, value in (("inlet.p", p_in), ("outlet.p", p_out), ("shaft.w", omega)):
        assert execution.real_initial_value(slave_index=index, variable_reference=names[name], value=value)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    q_ref = names["outlet.Q"]
    flows = []
    for _ in range(n):
        assert execution.step(), "libcosim step failed"
        flows.append(observer.last_real_values(slave_index=index, variable_references=[q_ref])[0])
    q_mean = observer.last_real_values(slave_index=index, variable_references=[names["Q_mean"]])[0]
    print("RESULT " + json.dumps({"steps": n, "mean_outlet_Q": sum(flows) / len(flows), "Q_mean": q_mean}))


if __name__ == "__main__":
    main()
