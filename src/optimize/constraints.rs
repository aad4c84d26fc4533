//! The constraints of the simulation stage: no short circuit outlet -> inlet through the
//! chambers and the backlash pockets, checked on the design's own surface tables at every
//! table angle, and grooves that fit the wear plate.
//!
//! Short circuit: at one shaft angle the connections wider than [`SHORT_CIRCUIT_AREA`]
//! m_n^2 (port openings, grooves, mesh links) form a graph whose nodes are the 2 z chambers
//! and the two ports. A path outlet -> chamber(s) -> inlet exists when one connected set of
//! chambers (joined by the mesh links: with backlash, G chamber -> gap -> N chamber, issue
//! 11 point 5) touches both ports. The design short-circuits at that angle when the path
//! exists with its grooves and not with the ports and gears alone (the grooves opened it):
//! at the few angles where the gears and ports alone connect outlet and inlet (0 on the
//! reference pump; 3.5 deg per revolution at 1e-3 m_n^2 on the 0.1 mm backlash pump, at
//! the cusps) no groove can open or close anything; they are counted apart
//! ([`ShortCircuit::intrinsic`]). Every table angle of one revolution is checked (chamber
//! k of a gear at phi is chamber 0 at phi - k pitch, tables.rs); the result is the longest
//! run of consecutive angles with a path, as a shaft angle. By default no overlap is
//! allowed: any angle with a path makes the design infeasible.
//!
//! Why 1e-3 m_n^2 and not the films' 1e-6 m_n^2 of the geometric stage: the helical
//! mesh's links between G and N chambers (tip clearance, the contact line not spanning the
//! face width) are never narrower than 1.96e-3 mm2 (1.9e-4 m_n^2) on the reference pump
//! while open; below 3e-4 m_n^2 they join outlet and inlet at every angle, whatever the
//! grooves (measured: 1440 of 1440 table angles), which is the mesh's leakage, not a
//! short circuit. 1e-3 m_n^2 (0.0106 mm2 on the reference pump) at 200 bar passes
//! 0.6 A sqrt(2 dp / rho) = 1.4e-6 m3/s, 0.36 % of the pump's flow at 1500 rev/min.
//!
//! Plate: the wear plates are figure-eights fitting the two housing bores, so a groove's
//! far edge (distance + height from the line of centres, across the whole width) must stay
//! inside both bores' union: at x = a/2 the union ends at the cusp height
//! sqrt(R_bore^2 - (a/2)^2). And it must stay clear of the shaft bores (radius of the
//! shaft, `housing.shaft_diameter_mm / 2`, about each gear centre): the groove's nearest
//! corner to a gear centre is (a/2 -/+ W/2, d).

use super::parametrisation::{Design, PlateDesign};
use crate::config::{PortSide, PumpDefinition};
use crate::geometry::{Gear, SurfaceTables};

/// Narrowest connection of a short circuit [m_n^2] (module docs).
pub const SHORT_CIRCUIT_AREA: f64 = 1e-3;

/// Where the design opens an outlet -> inlet path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortCircuit {
    /// Longest run of consecutive table angles with a path, times the table step \[rad\]
    /// (0: no angle has one).
    pub longest: f64,
    /// Table angles with a path over one revolution.
    pub angles: usize,
    /// The first angle of the longest run \[rad\] (0 when there is none).
    pub at: f64,
    /// Table angles where the ports and gears alone (no groove) connect outlet and inlet:
    /// not the grooves' doing, not counted above.
    pub intrinsic: usize,
}

/// Union-find with path halving over a few dozen nodes.
fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// The outlet -> inlet paths the grooves of `pump` (whose grooves the tables were built
/// from) open, at every table angle (module docs).
pub fn short_circuit(pump: &PumpDefinition, tables: &SurfaceTables) -> ShortCircuit {
    let with = paths(pump, tables, SHORT_CIRCUIT_AREA, true);
    let without = paths(pump, tables, SHORT_CIRCUIT_AREA, false);
    let open: Vec<bool> = with.iter().zip(&without).map(|(w, o)| *w && !o).collect();
    let mut sc = longest_run(&open, tables.dphi);
    sc.intrinsic = without.iter().filter(|&&o| o).count();
    sc
}

/// Per table angle: is there an outlet -> inlet path through connections wider than
/// `area` [m_n^2] (ports, mesh links, and the grooves if `grooves`)?
pub fn paths(pump: &PumpDefinition, tables: &SurfaceTables, area: f64, grooves: bool) -> Vec<bool> {
    let n = tables.samples();
    let z = tables.summary.teeth;
    let m = n / z;
    let module = pump.gears.normal_module_mm * 1e-3;
    let tiny = area * module * module;
    let gears = [&tables.drive, &tables.driven];
    let gear_index = |g: Gear| match g {
        Gear::Drive => 0,
        Gear::Driven => 1,
    };
    let mut open = vec![false; n];
    let mut parent = vec![0; 2 * z];
    let mut touches = vec![[false; 2]; 2 * z];
    for (i, is_open) in open.iter_mut().enumerate() {
        for (p, x) in parent.iter_mut().enumerate() {
            *x = p;
        }
        // sample of chamber k's reference table at angle i
        let at = |k: usize| (i + n - (k * m) % n) % n;
        for (gi, t) in gears.iter().enumerate() {
            for k in 0..z {
                let s = at(k);
                let mut port = [
                    t.outlet.area.values[s] > tiny,
                    t.inlet.area.values[s] > tiny,
                ];
                for (g, groove) in pump.grooves.iter().zip(&t.grooves) {
                    if grooves && groove.area.values[s] > tiny {
                        port[usize::from(g.port == PortSide::Inlet)] = true;
                    }
                }
                touches[gi * z + k] = port;
            }
        }
        for link in &tables.mesh {
            let (a, b) = (gear_index(link.from) * z, gear_index(link.to) * z);
            for k in 0..z {
                if link.orifice.area.values[at(k)] > tiny {
                    let (ra, rb) = (
                        root(&mut parent, a + k),
                        root(&mut parent, b + (link.to_index + k) % z),
                    );
                    parent[ra] = rb;
                }
            }
        }
        let mut set = vec![[false; 2]; 2 * z];
        for (c, t) in touches.iter().enumerate() {
            let r = root(&mut parent, c);
            set[r][0] |= t[0];
            set[r][1] |= t[1];
        }
        *is_open = set.iter().any(|s| s[0] && s[1]);
    }
    open
}

/// The longest periodic run of `open` angles, `dphi` apart.
fn longest_run(open: &[bool], dphi: f64) -> ShortCircuit {
    let n = open.len();
    let angles = open.iter().filter(|&&o| o).count();
    if angles == n {
        return ShortCircuit {
            longest: n as f64 * dphi,
            angles,
            at: 0.0,
            intrinsic: 0,
        };
    }
    // Longest periodic run: start the walk just after a closed angle.
    let start = open.iter().position(|&o| !o).unwrap_or(0) + 1;
    let (mut best, mut best_at, mut run, mut run_at) = (0, 0, 0, 0);
    for j in 0..n {
        let i = (start + j) % n;
        if open[i] {
            if run == 0 {
                run_at = i;
            }
            run += 1;
            if run > best {
                best = run;
                best_at = run_at;
            }
        } else {
            run = 0;
        }
    }
    ShortCircuit {
        longest: best as f64 * dphi,
        angles,
        at: best_at as f64 * dphi,
        intrinsic: 0,
    }
}

/// The room a groove has on a wear plate, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateLimits {
    pub module: f64,
    pub center_distance: f64,
    /// Height of the bores' cusp above the line of centres (the plate's edge at x = a/2).
    pub cusp_height: f64,
    pub shaft_radius: f64,
}

impl PlateLimits {
    /// From the pump's gears (the tables' summary: bore radius and centre distance).
    pub fn new(pump: &PumpDefinition, tables: &SurfaceTables) -> Self {
        let s = &tables.summary;
        let half = 0.5 * s.center_distance_m;
        PlateLimits {
            module: pump.gears.normal_module_mm * 1e-3,
            center_distance: s.center_distance_m,
            cusp_height: (s.bore_radius_m.powi(2) - half * half).max(0.0).sqrt(),
            shaft_radius: 0.5 * pump.housing.shaft_diameter_mm * 1e-3,
        }
    }

    /// How far the plate's grooves reach beyond the plate or into a shaft bore \[m_n\]
    /// (0: they fit).
    pub fn plate_violation(&self, p: &PlateDesign) -> f64 {
        let m = self.module;
        let x = 0.5 * self.center_distance - 0.5 * p.width * m;
        let mut v = 0.0;
        for d in [p.delivery_distance, p.suction_distance] {
            let top = (d + p.height) * m;
            v += (top - self.cusp_height).max(0.0) / m;
            let near = x.hypot(d * m);
            v += (self.shaft_radius - near).max(0.0) / m;
        }
        v
    }

    /// [`Self::plate_violation`] of both plates.
    pub fn violation(&self, d: &Design) -> f64 {
        self.plate_violation(&d.front) + self.plate_violation(&d.rear)
    }
}
