//! Building the network of a pump: its connections in their fixed order, laid out for the
//! right-hand side, with the smoothed tables and, per sample interval of the shaft angle,
//! the connections that can carry flow there.
#![forbid(unsafe_code)]

use super::super::eos_thermal::ThermalEos;
use super::super::leakage::{radial_leakage_conductance, side_leakage_conductance};
use super::super::orifice::OrificeLaw;
use super::smooth::{SmoothOrifice, SmoothTable, SmoothTip};
use super::{Compiled, Connection, Kind, Law, Network, Node, OrificeSource};
use crate::config::{PortSide, PumpDefinition};
use crate::fluid::Fluid;
use crate::geometry::table_files::groove_name;
use crate::geometry::{Gear, OrificeTable, SurfaceTables};
use std::sync::Arc;

impl Network {
    /// Build the network of a pump from its surface tables.
    pub fn new(pump: &PumpDefinition, tables: Arc<SurfaceTables>) -> Self {
        let z = tables.summary.teeth;
        let fluid = Fluid::from_config(&pump.fluid);
        let law = OrificeLaw {
            discharge_coefficient_max: pump.orifice.discharge_coefficient_max,
            critical_flow_number: pump.orifice.critical_flow_number,
        };
        let si = pump.si();
        let lateral_gap = si.housing.lateral_gap;
        let connections = connections_of(pump, &tables, lateral_gap, fluid.mu_0);
        let (compiled, sources) = compile(&connections, z);
        let dphi = tables.dphi;
        let orifices: Vec<SmoothOrifice> = sources
            .iter()
            .map(|&source| SmoothOrifice::new(Self::orifice_table_of(&tables, source), dphi))
            .collect();
        let tips = Arc::new([
            SmoothTip::new(&tables.drive, dphi),
            SmoothTip::new(&tables.driven, dphi),
        ]);
        let pitch_rotations = pitch_rotations(z, tables.pitch());
        let candidates = Self::flow_candidates(&compiled, &orifices, &tips, &tables);
        let suction_candidates = Arc::new(Self::suction_candidates(&compiled, &candidates, z));
        Self {
            pitch_rotations,
            candidates: Arc::new(candidates),
            suction_candidates,
            orifices: Arc::new(orifices),
            compiled,
            tips,
            tables,
            eos: ThermalEos::new(&fluid),
            mu_ref: fluid.mu_0,
            fluid,
            law,
            connections,
            teeth: z,
            drain_pressure: si.leakage.drain_pressure,
            lateral_gap,
            shaft_radius: si.housing.shaft_radius,
            centre_offsets: [[0.0; 2]; 2],
            groove_labels: (0..pump.grooves.len())
                .map(|i| groove_name(pump, i))
                .collect(),
        }
    }

    /// The connections that can carry flow while the shaft angle is in each sample interval:
    /// the leakage paths across the side faces and to the drain always; an orifice or a tip
    /// whose table (area, sealing length) is non-zero at one of the nodes of its own
    /// interval or of the two intervals beside it. Every chamber's phase is the shaft angle
    /// minus a whole number of pitches and a pitch is a whole number of samples, so a
    /// connection's interval follows from the shaft angle's; the neighbours cover a phase
    /// that rounding puts across a node. Most orifices are closed at any angle (a chamber
    /// faces one port at a time): the right-hand side visits only these candidates, in the
    /// connection order, so that its sums are the same as over all connections.
    fn flow_candidates(
        compiled: &[Compiled],
        orifices: &[SmoothOrifice],
        tips: &[SmoothTip; 2],
        tables: &SurfaceTables,
    ) -> Vec<Vec<u32>> {
        let n = tables.samples();
        let z = tables.summary.teeth;
        let per_pitch = n / z;
        let window_open = |table: &SmoothTable, interval: usize| {
            (0..4).any(|d| {
                let [y, m] = table.nodes()[(interval + n + d - 1) % n];
                y != 0.0 || m != 0.0
            })
        };
        (0..n)
            .map(|shaft| {
                compiled
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| {
                        let interval = (shaft + n - (c.phase as usize * per_pitch) % n) % n;
                        match c.kind {
                            Kind::Orifice(t) => window_open(&orifices[t as usize].area, interval),
                            Kind::Tip(g) => window_open(&tips[g as usize].sealing_length, interval),
                            Kind::Side(_) | Kind::Radial(_) => true,
                        }
                    })
                    .map(|(index, _)| index as u32)
                    .collect()
            })
            .collect()
    }

    /// Of each interval's candidates, the orifices between a chamber and the inlet port,
    /// in connection order (for [`Network::suction_dissipation`]; every orifice to a port
    /// runs from a chamber (a) to the port (b)).
    fn suction_candidates(
        compiled: &[Compiled],
        candidates: &[Vec<u32>],
        teeth: usize,
    ) -> Vec<Vec<u32>> {
        let inlet = 2 * teeth as u32;
        candidates
            .iter()
            .map(|interval| {
                interval
                    .iter()
                    .copied()
                    .filter(|&i| {
                        let c = &compiled[i as usize];
                        matches!(c.kind, Kind::Orifice(_)) && c.b == inlet
                    })
                    .collect()
            })
            .collect()
    }

    fn orifice_table_of(t: &SurfaceTables, source: OrificeSource) -> &OrificeTable {
        match source {
            OrificeSource::Inlet(g) => &t.chamber(g).inlet,
            OrificeSource::Outlet(g) => &t.chamber(g).outlet,
            OrificeSource::Groove(g, i) => &t.chamber(g).grooves[i],
            OrificeSource::Mesh(m) => &t.mesh[m].orifice,
        }
    }
}

/// Every connection of the pump, in the order the right-hand side sums them: per gear and
/// tooth space its openings to the ports and grooves and its leakage paths, then the
/// passages across the mesh.
fn connections_of(
    pump: &PumpDefinition,
    tables: &SurfaceTables,
    lateral_gap: f64,
    mu: f64,
) -> Vec<Connection> {
    let z = tables.summary.teeth;
    let side = side_leakage_conductance(
        tables.leakage.side_slices_width_over_length,
        lateral_gap,
        mu,
    );
    let radial =
        radial_leakage_conductance(tables.leakage.radial_width_over_length, lateral_gap, mu);
    let mut connections = Vec::new();
    for (gear, offset) in [(Gear::Drive, 0), (Gear::Driven, z)] {
        let grooves = tables.chamber(gear).grooves.len();
        for k in 0..z {
            chamber_connections(
                &mut connections,
                pump,
                (gear, offset, z, k),
                grooves,
                side,
                radial,
            );
        }
    }
    for (m, mesh) in tables.mesh.iter().enumerate() {
        let from = if mesh.from == Gear::Drive { 0 } else { z };
        let to = if mesh.to == Gear::Drive { 0 } else { z };
        for k in 0..z {
            connections.push(Connection {
                a: Node::Chamber(from + k),
                b: Node::Chamber(to + (mesh.to_index + k) % z),
                phase: k,
                law: Law::Orifice {
                    source: OrificeSource::Mesh(m),
                },
            });
        }
    }
    connections
}

/// The connections of tooth space `k` of `gear` (chamber `offset + k` of `z` per gear):
/// its openings to the inlet, the outlet and the grooves the tables hold, the tip and side
/// leakage across the tooth behind it, the radial leakage to the drain.
fn chamber_connections(
    connections: &mut Vec<Connection>,
    pump: &PumpDefinition,
    (gear, offset, z, k): (Gear, usize, usize, usize),
    grooves: usize,
    side: f64,
    radial: f64,
) {
    let c = Node::Chamber(offset + k);
    let ahead_of_next = Node::Chamber(offset + (k + 1) % z);
    connections.push(Connection {
        a: c,
        b: Node::Inlet,
        phase: k,
        law: Law::Orifice {
            source: OrificeSource::Inlet(gear),
        },
    });
    connections.push(Connection {
        a: c,
        b: Node::Outlet,
        phase: k,
        law: Law::Orifice {
            source: OrificeSource::Outlet(gear),
        },
    });
    for (g, groove) in pump.grooves.iter().enumerate() {
        if g < grooves {
            connections.push(Connection {
                a: c,
                b: match groove.port {
                    PortSide::Inlet => Node::Inlet,
                    PortSide::Outlet => Node::Outlet,
                },
                phase: k,
                law: Law::Orifice {
                    source: OrificeSource::Groove(gear, g),
                },
            });
        }
    }
    // Tooth k separates chamber k (ahead) from chamber k+1 (behind).
    connections.push(Connection {
        a: c,
        b: ahead_of_next,
        phase: k,
        law: Law::TipLeakage { gear },
    });
    if side > 0.0 {
        connections.push(Connection {
            a: c,
            b: ahead_of_next,
            phase: k,
            law: Law::SideLeakage { conductance: side },
        });
    }
    if radial > 0.0 {
        connections.push(Connection {
            a: c,
            b: Node::Drain,
            phase: k,
            law: Law::RadialLeakage {
                conductance: radial,
            },
        });
    }
}

/// The connections laid out for the right-hand side (ends as indices into the extended
/// node arrays: chambers 0..2z, then inlet, outlet, drain), and the orifice sources in the
/// order of their first use, which index the smoothed orifice tables.
fn compile(connections: &[Connection], z: usize) -> (Vec<Compiled>, Vec<OrificeSource>) {
    let mut sources: Vec<OrificeSource> = Vec::new();
    let node = |n: Node| match n {
        Node::Chamber(c) => c as u32,
        Node::Inlet => 2 * z as u32,
        Node::Outlet => 2 * z as u32 + 1,
        Node::Drain => 2 * z as u32 + 2,
    };
    let compiled = connections
        .iter()
        .map(|c| Compiled {
            a: node(c.a),
            b: node(c.b),
            phase: c.phase as u32,
            kind: match c.law {
                Law::Orifice { source } => Kind::Orifice(
                    sources
                        .iter()
                        .position(|s| *s == source)
                        .unwrap_or_else(|| {
                            sources.push(source);
                            sources.len() - 1
                        }) as u32,
                ),
                Law::TipLeakage { gear } => Kind::Tip(gear as u32),
                Law::SideLeakage { conductance } => Kind::Side(conductance),
                Law::RadialLeakage { conductance } => Kind::Radial(conductance),
            },
        })
        .collect();
    (compiled, sources)
}

/// (cos, sin) of k pitches, k in 0..z.
fn pitch_rotations(z: usize, pitch: f64) -> Vec<[f64; 2]> {
    (0..z)
        .map(|k| {
            let (s, c) = (k as f64 * pitch).sin_cos();
            [c, s]
        })
        .collect()
}
