"""The soak of scripts/soak.py in the test command (docs/fmu-states.md): random inputs over
the envelope, states taken before every step and restored at random (one and several steps
back; in memory, through bytes, in a fresh instance), every replay bit for bit, no
fmi2Error, finite outputs, the mass balance.

GearPump.fmu with DeliveryLine.fmu in TLM: 2 s of simulated time (seed 2027: 1400 steps,
270 rollbacks, 668 steps replayed), and the heap in use (its smallest reading with the ring
of states full, second half of the run after the warm-up against the first) grows by less
than 1 MB. GearPump.fmu alone: 0.25 s here (the heap is not judged over so short a run);
its 2 s soak with the heap bound is the C master's (tests/fmu_binary.rs,
tests/c_master/soak.c), without an interpreter in the process. Measured back to back on
the 2-core machine under a load average of 7-9: this file 34.6 s of wall time (11.8 s of
CPU; the coupled 2 s 27 s of it), against 11.5 s (3.6 s) for 0.25 s of both systems. The
release soak (`scripts/soak.py --seconds 60`) runs both systems for 60 s. The seed is fixed
and printed."""

import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SEED = 2027
MAX_HEAP_GROWTH_KB = 1024


def load_soak():
    spec = importlib.util.spec_from_file_location("soak", ROOT / "scripts" / "soak.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def check_soak(f):
    assert f["replayed_steps"] >= f["rollbacks"]
    assert f["bytes"] > 0 and f["memory"] > 0 and f["fresh"] > 0


def test_soak_pump_alone(fmu):
    soak = load_soak()
    print(f"soak seed {SEED}, GearPump alone, 0.25 s simulated")
    f = soak.soak(fmu.parent, 0.25, SEED, coupled=False)
    print(f)
    assert f["steps"] > 50 and f["rollbacks"] > 5
    check_soak(f)


def test_soak_coupled_in_tlm_for_2_s_keeps_the_heap_flat(fmu):
    soak = load_soak()
    print(f"soak seed {SEED}, GearPump + DeliveryLine (TLM), 2 s simulated")
    f = soak.soak(fmu.parent, 2.0, SEED, coupled=True)
    print(f)
    assert f["simulated_s"] >= 2.0 - 1e-9, f
    assert f["steps"] > 1000 and f["rollbacks"] > 150, f
    check_soak(f)
    assert f["heap_start_kb"] > 0 and f["heap_end_kb"] > 0, f
    growth = f["heap_end_kb"] - f["heap_start_kb"]
    assert growth < MAX_HEAP_GROWTH_KB, (
        f"the heap in use grew by {growth} kB over the second half of the run: {f}")
