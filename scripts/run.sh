#!/usr/bin/env bash
# The main job on the embedded reference pump: build the release binary, write the surface
# tables (with network.json, plots and the meshing animation) to out/tables, and simulate
# the reference operating point (1500 rev/min, 1.12 bar inlet, 200 bar outlet) to its
# periodic steady state, with its plots in out/simulate; then package GearPump.fmu and run it
# once through the FMI 2.0 interface (loaded with the fmi crate), printing the same summary
# as simulate (DeliveryLine.fmu is packaged next to it); last, the thesis's test rig: the
# pump on a 1 m delivery line ending in the 1.72 mm orifice, tap-pressure ripple in out/rig.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release --bin gearpump
./target/release/gearpump tables --out out/tables --plot --animate
./target/release/gearpump simulate --speed 1500 --p-in 1.12 --p-out 200 --plot out/simulate --trace out/simulate/trace.csv
# Build GearPump.fmu and run it once through the FMI interface at the same point.
./target/release/gearpump fmu --out out/fmu --run
# The pump on the test rig's delivery line (TLM coupling), tap-pressure ripple.
./target/release/gearpump rig --plot out/rig
