#!/usr/bin/env python3
"""Soak of GearPump.fmu, alone and coupled to DeliveryLine.fmu in TLM, as a master that
rolls back uses them (docs/fmu-states.md), on fmpy's low-level FMU2Slave API.

A random walk of the inputs over the envelope - shaft speed 0-3500 rev/min with stops and
start-ups, outlet pressure 1-300 bar (the pump alone: outlet.p; coupled: the line's tank.p),
inlet pressure 0.5-3 bar - stepped with communication steps drawn log-uniformly in
[1e-5, 1e-2] s. Before every step the states of all FMUs are taken (a ring of the last
RING states is kept). At random, the master rolls back one or several steps: it restores
a state (in memory; through bytes in the same instance; or through bytes in a fresh
instance) and replays the steps it had taken, which must give the recorded outputs bit for
bit. A step that returns fmi2Discard (documented: the solver cannot meet its tolerance, or
the line leaves the physical range) is rolled back and retried with half the step, as a
variable-step master does. Checked at every step: no fmi2Error, finite outputs, the pump's
per-revolution mass balance, bit-for-bit replays; over the run: the heap in use (malloc'd,
not freed; its smallest reading in the second half of the run after the warm-up, the first
quarter, against the first half's) grows by less than 1 MB; the resident memory, trimmed
before each reading, is printed the same way.

    .venv/bin/python scripts/soak.py --seconds 60 --seed 27      # the release soak
    .venv/bin/python scripts/soak.py --seconds 2 --seed 2027 --only coupled  # the test's

The FMUs are packaged from target/release (cargo build --release first) unless --fmus DIR
names a directory with GearPump.fmu and DeliveryLine.fmu. Prints the seed, and at the end
steps, rollbacks by kind, discards, memory in both halves of the run, and wall time.
"""

import argparse
import ctypes
import math
import pathlib
import random
import subprocess
import sys
import tempfile
import time

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parent.parent
BAR = 1e5
RPM = 2.0 * math.pi / 60.0
RING = 8
# Warm-up before the memory baseline: a quarter of the run (as tests/c_master/soak.c), at
# least WARMUP_S [simulated s]. Surface, EOS and bearing tables are built and cached on first
# use, and the states grow with the revolution traces of the first revolutions: with seed
# 2027 the heap in use still rose from 14.0 to 18.9 MB over t = 0.17-0.19 s, then stayed
# within 18.8-19.2 MB (the ring full) to 2 s, so a baseline taken at 0.15 s reported a
# growth of 4.9 MB that was no leak.
WARMUP_S = 0.15
MAX_GROWTH_KB = 1024
# Mass balance of a completed revolution, relative to the delivered mass.
MASS_BALANCE = 1e-6


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in
                "arena ordblks smblks hblks hblkhd usmblks fsmblks uordblks fordblks "
                "keepcost".split()]


_LIBC = ctypes.CDLL("libc.so.6")
_LIBC.mallinfo2.restype = _Mallinfo2


def heap_kb():
    """Bytes allocated through malloc and not freed [kB]: what a leak of the FMU (or of
    ctypes) grows. The resident memory also holds memory freed but kept by the allocator."""
    return _LIBC.mallinfo2().uordblks // 1024


def rss_kb():
    """The resident memory [kB] after the allocator returned what it can (malloc_trim).
    Untrimmed, it swings by several MB from step to step with the freed memory glibc keeps
    (measured with tests/c_master/soak.c: 15.8 and 25.1 MB 100 steps apart, the heap in use
    within 0.2 MB), so a growth between two instants says nothing about a leak."""
    _LIBC.malloc_trim(0)
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise RuntimeError("no VmRSS in /proc/self/status")


class Fmu:
    def __init__(self, path):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.outputs = [v.valueReference for v in self.md.modelVariables
                        if v.causality == "output" and v.type == "Real"]
        self.count = 0

    def instance(self, name=None):
        self.count += 1
        s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                      modelIdentifier=self.md.coSimulation.modelIdentifier,
                      instanceName=name or f"{self.md.modelName}-{self.count}")
        s.instantiate()
        return s


class Walk:
    """The inputs' random walk: speed with stops and start-ups, pressures bounded."""

    def __init__(self, rng):
        self.rng = rng
        self.w = 1500 * RPM
        self.p_out = 100 * BAR
        self.p_in = 1.0 * BAR
        self.stopped = 0.0

    def advance(self, h):
        r = self.rng
        if self.stopped > 0.0:
            self.stopped -= h
            self.w = 0.0 if self.stopped > 0.0 else r.uniform(50, 3500) * RPM
        elif r.random() < 0.01:
            self.stopped = r.uniform(0.005, 0.05)
            self.w = 0.0
        else:
            self.w = min(max(self.w + r.gauss(0, 50 * RPM), 0.0), 3500 * RPM)
        self.p_out = min(max(self.p_out * math.exp(r.gauss(0, 0.05)), 1 * BAR), 300 * BAR)
        self.p_in = min(max(self.p_in + r.gauss(0, 0.02 * BAR), 0.5 * BAR), 3 * BAR)
        return self.w, self.p_out, self.p_in


class System:
    """The pump alone, or the pump and the line in TLM (Gauss-Seidel: pump, then line)."""

    def __init__(self, pump, line):
        self.pump_fmu, self.line_fmu = pump, line
        self.pump = self.start_pump(pump.instance())
        self.line = self.start_line(line.instance()) if line else None

    def start_pump(self, s):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        if self.line_fmu:
            s.setBoolean([self.pump_fmu.vr["outlet.tlm"]], [True])
        s.exitInitializationMode()
        return s

    def start_line(self, s):
        vr = self.line_fmu.vr
        s.setupExperiment(startTime=0.0)
        s.setReal([vr["tlm.horizon"]], [0.0])
        s.enterInitializationMode()
        s.setReal([vr["pump.Q"]], [0.0])
        s.exitInitializationMode()
        return s

    def instances(self):
        return [self.pump] + ([self.line] if self.line else [])

    def step(self, t, h, inputs):
        """One communication step; the outputs of both FMUs."""
        w, p_out, p_in = inputs
        pv = self.pump_fmu.vr
        if self.line:
            lv = self.line_fmu.vr
            c, zc = self.line.getReal([lv["pump.c"], lv["pump.Zc"]])
            self.pump.setReal([pv["shaft.w"], pv["inlet.p"], pv["outlet.c"], pv["outlet.Zc"]],
                              [w, p_in, c, zc])
        else:
            self.pump.setReal([pv["shaft.w"], pv["inlet.p"], pv["outlet.p"]], [w, p_in, p_out])
        self.pump.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out = self.pump.getReal(self.pump_fmu.outputs)
        if self.line:
            (q,) = self.pump.getReal([pv["outlet.Q_avg"]])
            self.line.setReal([lv["pump.Q"], lv["tank.p"]], [q, p_out])
            self.line.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            out = out + self.line.getReal(self.line_fmu.outputs)
        return out

    def take(self, states=None):
        if states is None:
            return [s.getFMUstate() for s in self.instances()]
        # fmi2GetFMUstate into existing states (overwritten in place).
        for s, st in zip(self.instances(), states):
            s.fmi2GetFMUstate(s.component, ctypes.byref(st))
        return states

    def restore(self, states, kind):
        if kind == "memory":
            for s, st in zip(self.instances(), states):
                s.setFMUstate(st)
            return
        blobs = [s.serializeFMUstate(st) for s, st in zip(self.instances(), states)]
        if kind == "fresh":
            old = self.instances()
            self.pump = self.start_pump(self.pump_fmu.instance())
            if self.line:
                self.line = self.start_line(self.line_fmu.instance())
            for s in old:
                s.terminate()
                s.freeInstance()
        for s, b in zip(self.instances(), blobs):
            st = s.deSerializeFMUstate(b)
            s.setFMUstate(st)
            s.freeFMUstate(st)

    def free(self, states):
        for s, st in zip(self.instances(), states):
            s.freeFMUstate(st)

    def close(self):
        for s in self.instances():
            s.terminate()
            s.freeInstance()


def check_outputs(out, fmu, where):
    bad = [i for i, x in enumerate(out) if not math.isfinite(x)]
    if bad:
        raise AssertionError(f"{where}: non-finite outputs at indices {bad}")


def soak(fmus, seconds, seed, coupled, log=print, trace=0.0):
    rng = random.Random(seed)
    pump = Fmu(fmus / "GearPump.fmu")
    line = Fmu(fmus / "DeliveryLine.fmu") if coupled else None
    sysm = System(pump, line)
    walk = Walk(rng)
    mb = pump.outputs.index(pump.vr["mass_balance_error"])
    qm = pump.outputs.index(pump.vr["Q_mean"])
    # history[k] = (t, h, inputs, outputs after the step); ring of (k, states) before step k
    history, ring = [], []
    figures = dict(steps=0, rollbacks=0, memory=0, bytes=0, fresh=0, replayed_steps=0,
                   discards=0)
    t, k = 0.0, 0
    base = 0  # step index of history[0]
    next_trace = 0.0
    heap_floor, rss_max = [math.inf, math.inf], [0, 0]
    start = time.time()
    spare = []  # freed states' slots reused in place
    warmup = max(WARMUP_S, seconds / 4)
    while t < seconds:
        # Memory is read with the same number of states alive (RING in the ring, one
        # spare; each holds some 0.8 MB, and right after a rollback into a fresh instance
        # the ring is empty), and compared as the smallest reading of the first and of the
        # second half of the run after the warm-up: a state's size follows the revolution
        # in progress, so the readings swing by MBs with the states the ring holds, while a
        # leak raises every reading, the smallest too.
        if t >= warmup and len(ring) == RING and len(spare) == 1:
            half = 1 if t >= warmup + (seconds - warmup) / 2 else 0
            heap_floor[half] = min(heap_floor[half], heap_kb())
            rss_max[half] = max(rss_max[half], rss_kb())
        if trace and t >= next_trace:
            log(f"  t = {t:.3f} s: {k} steps, resident memory {rss_kb()} kB, heap in use "
                f"{heap_kb()} kB")
            next_trace += trace
        h = math.exp(rng.uniform(math.log(1e-5), math.log(1e-2)))
        h = min(h, seconds - t) if seconds - t > 1e-9 else h
        inputs = walk.advance(h)
        states = sysm.take(spare.pop() if spare else None)
        ring.append((k, states))
        if len(ring) > RING:
            spare.append(ring.pop(0)[1])
        while True:
            try:
                out = sysm.step(t, h, inputs)
                break
            except FMICallException as e:
                if e.status != 2:  # fmi2Discard
                    raise AssertionError(f"t = {t:.6e} s, h = {h:.3e} s: {e}") from e
                figures["discards"] += 1
                sysm.restore(states, "memory")
                h /= 2.0
                if h < 1e-9:
                    raise AssertionError(f"t = {t:.6e} s: discarded down to h = {h:e} s")
        check_outputs(out, pump, f"t = {t:.6e} s")
        if out[qm] > 1e-6 and abs(out[mb]) > MASS_BALANCE:
            raise AssertionError(f"t = {t:.6e} s: mass balance error {out[mb]:e}")
        history.append((t, h, inputs, out))
        if len(history) > RING + 1:
            history.pop(0)
            base += 1
        t += h
        k += 1
        figures["steps"] += 1
        # Roll back at random: one or several steps, in memory, through bytes, or fresh.
        if rng.random() < 0.2 and ring:
            back = 1 if rng.random() < 0.5 else rng.randint(1, len(ring))
            kk, st = ring[-back]
            # The first three rollbacks are one of each kind, so a short run has all three.
            kinds = ["memory", "bytes", "fresh"]
            n = figures["rollbacks"]
            kind = kinds[n] if n < 3 else rng.choices(kinds, [0.6, 0.35, 0.05])[0]
            sysm.restore(st, kind)
            figures["rollbacks"] += 1
            figures[kind] += 1
            if kind == "fresh":
                # The old states went with their instances (fmi2FreeInstance frees them).
                ring, spare = [], []
            for j in range(kk, k):
                tj, hj, inj, outj = history[j - base]
                again = sysm.step(tj, hj, inj)
                figures["replayed_steps"] += 1
                if again != outj:
                    n = sum(1 for a, b in zip(again, outj) if a != b)
                    raise AssertionError(
                        f"replay of step {j} (t = {tj:.6e} s) after a {kind} rollback of "
                        f"{k - kk} steps: {n} outputs differ")
            # The states of the ring after kk were taken in the run being replayed, which
            # is the same run bit for bit: they stay valid.
    for _, st in ring:
        sysm.free(st)
    for st in spare:
        sysm.free(st)
    sysm.close()
    figures.update(rss_start_kb=rss_max[0], rss_end_kb=rss_max[1], heap_start_kb=heap_floor[0] if heap_floor[0] < math.inf else 0,
                   heap_end_kb=heap_floor[1] if heap_floor[1] < math.inf else 0,
                   wall_s=time.time() - start,
                   simulated_s=t)
    return figures


def package(out):
    subprocess.run([str(ROOT / "target" / "release" / "gearpump"), "fmu", "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    return pathlib.Path(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated time per run [s]")
    ap.add_argument("--seed", type=int, default=27)
    ap.add_argument("--fmus", type=pathlib.Path, help="directory with both FMUs")
    ap.add_argument("--trace", type=float, default=0.0,
                    help="print the resident memory every TRACE simulated seconds")
    ap.add_argument("--only", choices=["pump", "coupled"], help="run one of the two systems")
    a = ap.parse_args()
    fmus = a.fmus or package(tempfile.mkdtemp(prefix="gearpump-soak-"))
    print(f"soak: seed {a.seed}, {a.seconds} s simulated per system, FMUs in {fmus}")
    ok = True
    for coupled in [False, True]:
        name = "GearPump + DeliveryLine (TLM)" if coupled else "GearPump alone"
        if a.only and (a.only == "coupled") != coupled:
            continue
        try:
            f = soak(fmus, a.seconds, a.seed, coupled, trace=a.trace)
        except AssertionError as e:
            print(f"{name}: FAILED: {e}")
            ok = False
            continue
        growth = f["rss_end_kb"] - f["rss_start_kb"]
        heap = f["heap_end_kb"] - f["heap_start_kb"]
        print(f"{name}: {f['steps']} steps, {f['rollbacks']} rollbacks ({f['memory']} in "
              f"memory, {f['bytes']} through bytes, {f['fresh']} into fresh instances; "
              f"{f['replayed_steps']} steps replayed bit for bit), {f['discards']} discards; "
              f"smallest heap in use {f['heap_start_kb']} kB in the first half after the "
              f"warm-up, {f['heap_end_kb']} kB in the second ({heap:+d} kB); resident memory "
              f"(trimmed) {f['rss_start_kb']} kB, {f['rss_end_kb']} kB ({growth:+d} kB); wall "
              f"time {f['wall_s']:.1f} s")
        if heap >= MAX_GROWTH_KB:
            print(f"{name}: FAILED: the heap in use grew by {heap} kB (limit {MAX_GROWTH_KB})")
            ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
