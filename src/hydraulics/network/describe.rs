//! `network.json`: every control volume and connection, with the table columns it reads
//! (named as `gearpump tables` writes them, [`crate::geometry::table_files`]) and its law.
#![forbid(unsafe_code)]

use super::{Connection, Law, Network, Node, OrificeSource};
use crate::geometry::table_files::{
    self, area_column, chamber_file, gear_name, hydraulic_diameter_column, mesh_stem,
};
use crate::geometry::Gear;
use serde::Serialize;

/// `network.json`: every control volume and connection.
#[derive(Debug, Clone, Serialize)]
pub struct NetworkDescription {
    pub convention: String,
    pub volumes: Vec<VolumeDescription>,
    pub connections: Vec<ConnectionDescription>,
}

#[derive(Debug, Clone, Serialize)]
pub struct VolumeDescription {
    pub name: String,
    pub kind: String,
    pub gear: Option<String>,
    pub phase_shift_deg: Option<f64>,
    pub tables: Vec<String>,
    pub pressure: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct ConnectionDescription {
    pub kind: String,
    pub from: String,
    pub to: String,
    pub phase_shift_deg: f64,
    pub tables: Vec<String>,
    pub parameters: serde_json::Value,
}

/// A column of a table file, as `network.json` names it.
fn column(file: &str, column: &str) -> String {
    format!("{file}:{column}")
}

impl Network {
    /// A description of every control volume and connection, for `network.json`.
    pub fn describe(&self) -> NetworkDescription {
        let connections = self
            .connections
            .iter()
            .map(|c| self.describe_connection(c))
            .collect();
        NetworkDescription {
            convention: "Flow is positive from `from` to `to`. A connection reads its tables at \
                         phi - phase_shift (phi = driving-shaft angle)."
                .into(),
            volumes: self.describe_volumes(),
            connections,
        }
    }

    /// The name of a node: G0.., N0.., inlet, outlet, drain.
    fn node_name(&self, node: Node) -> String {
        let z = self.teeth;
        match node {
            Node::Chamber(c) if c < z => format!("G{c}"),
            Node::Chamber(c) => format!("N{}", c - z),
            Node::Inlet => "inlet".to_string(),
            Node::Outlet => "outlet".to_string(),
            Node::Drain => "drain".to_string(),
        }
    }

    /// The chambers, then the three boundaries.
    fn describe_volumes(&self) -> Vec<VolumeDescription> {
        let z = self.teeth;
        let mut volumes = Vec::new();
        for c in 0..2 * z {
            let gear = if c < z { Gear::Drive } else { Gear::Driven };
            let file = chamber_file(gear);
            volumes.push(VolumeDescription {
                name: self.node_name(Node::Chamber(c)),
                kind: "chamber".into(),
                gear: Some(gear_name(gear).into()),
                phase_shift_deg: Some((c % z) as f64 * 360.0 / z as f64),
                tables: vec![
                    column(&file, table_files::VOLUME_COLUMN),
                    column(&file, table_files::DVOLUME_COLUMN),
                ],
                pressure: "state".into(),
            });
        }
        for (n, p) in [
            ("inlet", "input inlet.p"),
            ("outlet", "input outlet.p"),
            ("drain", "leakage.drain_pressure_bar"),
        ] {
            volumes.push(VolumeDescription {
                name: n.into(),
                kind: "boundary".into(),
                gear: None,
                phase_shift_deg: None,
                tables: vec![],
                pressure: p.into(),
            });
        }
        volumes
    }

    fn describe_connection(&self, c: &Connection) -> ConnectionDescription {
        let (kind, tables, parameters) = match c.law {
            Law::Orifice { source } => {
                let (kind, file, stem) = match source {
                    OrificeSource::Inlet(g) => (
                        "inlet_opening",
                        chamber_file(g),
                        table_files::INLET_STEM.to_string(),
                    ),
                    OrificeSource::Outlet(g) => (
                        "outlet_opening",
                        chamber_file(g),
                        table_files::OUTLET_STEM.to_string(),
                    ),
                    OrificeSource::Groove(g, i) => {
                        ("groove", chamber_file(g), self.groove_labels[i].clone())
                    }
                    OrificeSource::Mesh(m) => (
                        "mesh",
                        table_files::MESH_FILE.to_string(),
                        mesh_stem(&self.tables.mesh[m]),
                    ),
                };
                (
                    kind.to_string(),
                    vec![
                        column(&file, &area_column(&stem)),
                        column(&file, &hydraulic_diameter_column(&stem)),
                    ],
                    serde_json::json!({
                        "law": "turbulent orifice, Eq. 2-5",
                        "discharge_coefficient_max": self.law.discharge_coefficient_max,
                        "critical_flow_number": self.law.critical_flow_number,
                    }),
                )
            }
            Law::TipLeakage { gear } => (
                "tip_leakage".to_string(),
                vec![
                    column(&chamber_file(gear), table_files::TIP_GAP_COLUMN),
                    column(&chamber_file(gear), table_files::TIP_SEALING_LENGTH_COLUMN),
                ],
                serde_json::json!({
                    "law": "Couette-Poiseuille, Eq. 6",
                    "face_width_m": self.tables.summary.face_width_m,
                    "tip_land_width_m": self.tables.leakage.tip_land_width,
                    "tip_radius_m": self.tables.summary.tip_radius_m,
                }),
            ),
            Law::SideLeakage { conductance } => (
                "side_leakage".to_string(),
                vec![],
                serde_json::json!({"law": "Poiseuille, Eq. 7", "conductance_m3_per_s_pa": conductance}),
            ),
            Law::RadialLeakage { conductance } => (
                "radial_leakage".to_string(),
                vec![],
                serde_json::json!({"law": "Poiseuille, Eq. 8", "conductance_m3_per_s_pa": conductance}),
            ),
        };
        ConnectionDescription {
            kind,
            from: self.node_name(c.a),
            to: self.node_name(c.b),
            phase_shift_deg: c.phase as f64 * 360.0 / self.teeth as f64,
            tables,
            parameters,
        }
    }
}
