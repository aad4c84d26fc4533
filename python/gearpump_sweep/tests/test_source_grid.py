"""The source table of a grid run node by node on Dask and merged, against one `gearpump
source` run over the whole grid (rayon), and parts of another pump refused by the merge."""

import json
import subprocess

import pytest

from gearpump_sweep.source_grid import source_grid

# 2 x 2 nodes, 1 harmonic: 4 x (2 + 2 x 1) full-model runs each way.
SPEEDS = [1500.0, 2000.0]
PRESSURES = [80.0, 160.0]
HARMONICS = 1


def test_dask_merged_table_is_the_whole_grid_run(gearpump, client, tmp_path):
    """Each node is identified independently of the others, and the merge recomputes what
    depends on the neighbours (the static conductance and its residual), so the table
    from 4 single-node runs on 2 Dask workers must be the table of one run over the grid:
    source.json equal as JSON (every float to the last bit: serde_json writes round-trip
    decimals) and source.csv equal byte for byte."""
    paths = source_grid(SPEEDS, PRESSURES, tmp_path / "dask", gearpump=gearpump,
                        harmonics=HARMONICS, client=client)
    parts = sorted(paths["parts"].glob("*/source.json"))
    assert len(parts) == 4
    direct = tmp_path / "direct"
    subprocess.run([str(gearpump), "source", "--speeds", ",".join(map(str, SPEEDS)),
                    "--pressures", ",".join(map(str, PRESSURES)), "--harmonics",
                    str(HARMONICS), "--no-centre-check", "--out", str(direct)],
                   check=True, capture_output=True)
    merged = json.loads(paths["source.json"].read_text())
    whole = json.loads((direct / "source.json").read_text())
    assert len(merged["points"]) == 4 and merged["centre_checks"] == []
    # Not a trivial equality: the static conductance of a node comes from its neighbour,
    # which the single-node part did not have (there it is the node's own fit).
    one = json.loads(parts[0].read_text())["points"][0]["fit"]
    assert one["static_conductance"] == one["conductance"]
    assert merged["points"][0]["fit"]["static_conductance"] != one["conductance"]
    assert merged == whole
    assert paths["source.csv"].read_bytes() == (direct / "source.csv").read_bytes()


def test_merge_refuses_a_part_of_another_pump(gearpump, tmp_path):
    """`gearpump source --merge --pump FILE` refuses a part identified for another pump
    definition (the reference pump with a 25 um tip gap instead of 20 um), naming the
    part, and accepts it with the pump it was identified for."""
    text = subprocess.run([str(gearpump), "check"], check=True, capture_output=True,
                          text=True).stdout
    assert "tip_gap_um = 20.0" in text
    ref, wide = tmp_path / "ref.toml", tmp_path / "wide.toml"
    ref.write_text(text)
    wide.write_text(text.replace("tip_gap_um = 20.0", "tip_gap_um = 25.0"))
    part = tmp_path / "a" / "source.json"
    subprocess.run([str(gearpump), "source", "--pump", str(wide), "--speeds", "1500",
                    "--pressures", "80", "--harmonics", "1", "--no-centre-check", "--out",
                    str(part.parent)], check=True, capture_output=True)
    r = subprocess.run([str(gearpump), "source", "--merge", str(part), "--pump", str(ref),
                        "--out", str(tmp_path / "m")], capture_output=True, text=True)
    assert r.returncode != 0 and str(part) in r.stderr, r.stderr
    assert "another pump definition" in r.stderr
    r = subprocess.run([str(gearpump), "source", "--merge", str(part), "--pump", str(wide),
                        "--out", str(tmp_path / "m")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
