//! `gearpump tables` writes network.json: every control volume and connection, with the
//! CSV columns each one reads. Check that it describes the network the model builds and
//! that every referenced column exists, so it can be rebuilt outside this program.

use gearpump::geometry::build_tables;
use gearpump::hydraulics::Network;
use gearpump::PumpDefinition;
use std::collections::HashMap;
use std::process::Command;
use std::sync::Arc;

#[test]
fn network_json_matches_the_model_and_references_existing_columns() {
    let tmp = tempfile::Builder::new()
        .prefix("gearpump-network-")
        .tempdir()
        .unwrap();
    let dir = tmp.path().to_path_buf();
    let status = Command::new(env!("CARGO_BIN_EXE_gearpump"))
        .args(["tables", "--dphi", "0.5", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let text = std::fs::read_to_string(dir.join("network.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();

    let pump = PumpDefinition::reference();
    let tables = Arc::new(build_tables(&pump, 0.5f64.to_radians()).unwrap());
    let network = Network::new(&pump, tables);
    let z = network.teeth;
    let volumes = json["volumes"].as_array().unwrap();
    let connections = json["connections"].as_array().unwrap();
    assert_eq!(volumes.len(), 2 * z + 3);
    assert_eq!(connections.len(), network.connections.len());

    let mut headers: HashMap<String, Vec<String>> = HashMap::new();
    let mut check = |reference: &str| {
        let (file, column) = reference.split_once(':').expect("file:column");
        let header = headers.entry(file.to_string()).or_insert_with(|| {
            let csv = std::fs::read_to_string(dir.join(file))
                .unwrap_or_else(|_| panic!("{file} missing"));
            csv.lines()
                .next()
                .unwrap()
                .split(',')
                .map(str::to_string)
                .collect()
        });
        assert!(
            header.iter().any(|h| h == column),
            "{file} has no column {column}"
        );
    };
    let mut kinds = HashMap::new();
    for c in connections {
        *kinds
            .entry(c["kind"].as_str().unwrap().to_string())
            .or_insert(0) += 1;
        for t in c["tables"].as_array().unwrap() {
            check(t.as_str().unwrap());
        }
    }
    for v in volumes {
        for t in v["tables"].as_array().unwrap() {
            check(t.as_str().unwrap());
        }
    }
    // Every chamber has its two port openings, one tip, side and radial leakage.
    for kind in [
        "inlet_opening",
        "outlet_opening",
        "tip_leakage",
        "side_leakage",
        "radial_leakage",
    ] {
        assert_eq!(kinds[kind], 2 * z, "{kind}");
    }
    assert_eq!(kinds["groove"], 2 * z * pump.grooves.len());
    assert_eq!(kinds["mesh"], z * network.tables.mesh.len());
}
