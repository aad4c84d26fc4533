"""The soak of scripts/soak.py in the test command (docs/fmu-states.md): GearPump.fmu alone
and with DeliveryLine.fmu in TLM, random inputs over the envelope, states taken before
every step and restored at random (one and several steps back; in memory, through bytes,
in a fresh instance), every replay bit for bit, no fmi2Error, finite outputs, the mass
balance. The release soak (`scripts/soak.py --seconds 60`) also bounds the memory growth.

Simulated span: 0.25 s per system, not 2 s. On the 2-core CI machine one simulated second
of this walk costs some 45 s of wall time (steps down to 1e-5 s, speeds up to 3500 rev/min,
a BDF restart at every input change, 20 % of the steps rolled back and replayed), so 2 s
per system would take three minutes; 0.25 s (about 170 steps and 40 rollbacks each) keeps
the test near 25 s. The seed is printed and fixed."""

import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SEED = 2027
SECONDS = 0.25


def load_soak():
    spec = importlib.util.spec_from_file_location("soak", ROOT / "scripts" / "soak.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_soak_pump_alone_and_coupled_in_tlm(fmu):
    soak = load_soak()
    print(f"soak seed {SEED}, {SECONDS} s simulated per system")
    for coupled in (False, True):
        f = soak.soak(fmu.parent, SECONDS, SEED, coupled)
        print(f"coupled={coupled}: {f}")
        assert f["steps"] > 50 and f["rollbacks"] > 5
        assert f["replayed_steps"] >= f["rollbacks"]
        assert f["bytes"] > 0 and f["memory"] > 0 and f["fresh"] > 0
