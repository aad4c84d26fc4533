//! The chamber tables laid out for the load evaluation, and their pressure-weighted sums
//! at one shaft angle with the tip gaps and covered lands of every tooth.

use super::LoadModel;
use crate::geometry::{Gear, LoadCoefficients, PeriodicTable, SurfaceTables};
use crate::hydraulics::{Network, Operating, SmoothTable};

/// One sample of the chamber tables as the load evaluation reads them: the chamber of G's
/// coefficients on G then on N, each (fx, fy, M, fz), the chamber of N's the same way, then
/// the tip tables' cubic nodes (value, slope x dphi, as `SmoothTable` holds them) of the
/// gaps, (y_G, y_N, m_G, m_N), and of the sealing lengths the same way.
pub(super) type Block = [f64; 24];
/// Offset of the tip nodes in a [`Block`].
const TIP: usize = 16;

/// A block's own-gear part: chamber of G on G (fx, fy, M, fz), chamber of N on N, then the
/// tip nodes as in [`Block`].
pub(super) type Own = [f64; 16];
/// Offset of the tip nodes in an [`Own`].
const OWN_TIP: usize = 8;

/// A block's cross terms: its index in the row, chamber of G on N (fx, fy, M, fz), chamber
/// of N on G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cross {
    block: usize,
    coefficients: [f64; 8],
}

/// How the chambers' tables are laid out for the evaluation.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Layout {
    /// The pitch is `q` samples and the revolution z q samples (what `build_tables` makes),
    /// so chamber k, which reads the reference tables k pitches earlier, reads them at the
    /// same fraction as chamber 0, whole pitches back. Row r (0..=q) holds the z samples
    /// r, q + r, ..., (z - 1) q + r (modulo z q) contiguously: a load evaluation reads rows
    /// r and r + 1 (about 4.6 kB for z = 12), block (m - k) mod z for chamber k when the
    /// shaft is at sample m q + r.
    ///
    /// A chamber loads the other gear only near the mesh (on the reference pump 306 of
    /// 1440 samples): a row holds every block's own-gear part densely ([`Own`]) and the
    /// cross terms of the blocks that have any ([`Cross`], `cross[cross_rows[r]..
    /// cross_rows[r + 1]]`); a zero coefficient adds exactly nothing, so leaving it out
    /// changes no sum.
    Folded {
        q: usize,
        rows: Vec<Own>,
        cross: Vec<Cross>,
        cross_rows: Vec<usize>,
    },
    /// Any other sampling: every chamber locates its own position (the blocks indexed by
    /// sample).
    PerChamber { blocks: Vec<Block> },
}

impl Layout {
    /// The layout of `network`'s tables: folded when the pitch is a whole number of samples
    /// and `fold` allows it, else per chamber.
    pub(super) fn of(network: &Network, fold: bool) -> Self {
        let t: &SurfaceTables = &network.tables;
        let n = t.samples();
        let pitch_samples = {
            let q = t.pitch() / t.dphi;
            let r = q.round();
            (r >= 1.0 && (q - r).abs() < 1e-9 * r).then_some(r as usize)
        };
        let blocks = blocks(network);
        match pitch_samples {
            Some(q) if fold && q * network.teeth == n => {
                let (mut rows, mut cross, mut cross_rows) = (Vec::new(), Vec::new(), vec![0]);
                for r in 0..=q {
                    for j in 0..network.teeth {
                        let b = &blocks[(j * q + r) % n];
                        let mut own = [0.0; 16];
                        own[..4].copy_from_slice(&b[..4]);
                        own[4..8].copy_from_slice(&b[12..16]);
                        own[OWN_TIP..].copy_from_slice(&b[TIP..]);
                        rows.push(own);
                        let mut coefficients = [0.0; 8];
                        coefficients.copy_from_slice(&b[4..12]);
                        if coefficients.iter().any(|&c| c != 0.0) {
                            cross.push(Cross {
                                block: j,
                                coefficients,
                            });
                        }
                    }
                    cross_rows.push(cross.len());
                }
                Layout::Folded {
                    q,
                    rows,
                    cross,
                    cross_rows,
                }
            }
            _ => Layout::PerChamber { blocks },
        }
    }
}

/// Port load coefficients per sample (see `LoadModel::ports`); None when all are zero.
pub(super) fn port_rows(t: &SurfaceTables) -> Option<Vec<[f64; 16]>> {
    let n = t.samples();
    let ports: Vec<[f64; 16]> = (0..n)
        .map(|i| {
            let mut row = [0.0; 16];
            for (c, l) in [
                &t.inlet_load_on_drive,
                &t.inlet_load_on_driven,
                &t.outlet_load_on_drive,
                &t.outlet_load_on_driven,
            ]
            .into_iter()
            .enumerate()
            {
                row[4 * c..4 * c + 4].copy_from_slice(&four(l, i));
            }
            row
        })
        .collect();
    ports.iter().flatten().any(|&c| c != 0.0).then_some(ports)
}

/// The blocks of every sample of the revolution.
fn blocks(network: &Network) -> Vec<Block> {
    let t = &network.tables;
    let dphi = t.dphi;
    let tip = |table: &PeriodicTable| SmoothTable::new(table, dphi);
    let nodes = [
        tip(&t.drive.tip_gap),
        tip(&t.driven.tip_gap),
        tip(&t.drive.tip_sealing_length),
        tip(&t.driven.tip_sealing_length),
    ];
    let coefficients = [
        &t.drive.load_on_drive,
        &t.drive.load_on_driven,
        &t.driven.load_on_drive,
        &t.driven.load_on_driven,
    ];
    (0..t.samples())
        .map(|i| {
            let mut b = [0.0; 24];
            for (c, l) in coefficients.iter().enumerate() {
                b[4 * c..4 * c + 4].copy_from_slice(&four(l, i));
            }
            for (c, table) in nodes.iter().enumerate() {
                // Values and slopes of G and N side by side: (y_G, y_N, m_G, m_N).
                let [y, m] = table.nodes()[i];
                let o = TIP + 4 * (c / 2) + c % 2;
                (b[o], b[o + 2]) = (y, m);
            }
            b
        })
        .collect()
}

/// (fx, fy, M, fz) at sample `i`.
fn four(c: &LoadCoefficients, i: usize) -> [f64; 4] {
    [
        c.force_x.values[i],
        c.force_y.values[i],
        c.moment.values[i],
        c.force_axial.values[i],
    ]
}

/// The gears' displaced centres as their tip gaps need them, (G, N) side by side:
/// R - |e + r_a u_k| (as `Network::tip_gaps`, with the tooth directions of the evaluation).
#[derive(Debug, Clone, Copy)]
pub(super) struct Displaced {
    displaced: [bool; 2],
    /// e.u_0 and sigma e.perp(u_0) [m] (sigma +1 for G, -1 for N), |e|^2 [m2].
    along: [f64; 2],
    across: [f64; 2],
    e2: [f64; 2],
    r_a: f64,
    bore: f64,
}

impl Displaced {
    #[inline]
    pub(super) fn new(network: &Network, tooth0: [[f64; 2]; 2]) -> Self {
        let s = &network.tables.summary;
        let mut d = Self {
            displaced: [false; 2],
            along: [0.0; 2],
            across: [0.0; 2],
            e2: [0.0; 2],
            r_a: s.tip_radius_m,
            bore: s.bore_radius_m,
        };
        for (l, sigma) in [(0, 1.0), (1, -1.0)] {
            let e = network.centre_offsets[l];
            let [c0, s0] = tooth0[l];
            d.displaced[l] = e != [0.0, 0.0];
            d.along[l] = e[0] * c0 + e[1] * s0;
            d.across[l] = sigma * (e[1] * c0 - e[0] * s0);
            d.e2[l] = e[0] * e[0] + e[1] * e[1];
        }
        d
    }

    /// Replace the centred gaps of the displaced gears by their local gaps.
    #[inline]
    pub(super) fn apply(&self, rotations: &[[f64; 2]], gap: &mut [[f64; 2]]) {
        if !(self.displaced[0] || self.displaced[1]) {
            return;
        }
        for (g, &[ck, sk]) in gap.iter_mut().zip(rotations) {
            // e.u_k = cos(k pitch) e.u_0 + sigma sin(k pitch) e.perp(u_0).
            let reach2 = |l: usize| {
                self.r_a * self.r_a
                    + 2.0 * self.r_a * (ck * self.along[l] + sk * self.across[l])
                    + self.e2[l]
            };
            let local = [
                (self.bore - reach2(0).sqrt()).max(0.5e-6),
                (self.bore - reach2(1).sqrt()).max(0.5e-6),
            ];
            *g = [
                if self.displaced[0] { local[0] } else { g[0] },
                if self.displaced[1] { local[1] } else { g[1] },
            ];
        }
    }
}

impl LoadModel {
    /// The port pressures times their coefficients at sample `i`, (on G, on N) x (fx, fy,
    /// M, fz), added to `acc`.
    #[inline]
    pub(super) fn add_ports(&self, acc: &mut [f64; 8], i: usize, op: &Operating) {
        let Some(ports) = &self.ports else {
            return;
        };
        let row = &ports[i];
        for c in 0..8 {
            acc[c] += op.p_inlet * row[c] + op.p_outlet * row[8 + c];
        }
    }

    /// Pressure sums (on G, on N) x (fx, fy, M, fz), and the centred tip gaps and covered
    /// tip lands of every tooth (G's then N's) into `gap` and `seal`, with the folded
    /// layout. Linear interpolation is linear in the samples: sum_k p_k (a_k + f (b_k -
    /// a_k)) = A + f (B - A) with A, B the pressure-weighted sums over the two rows, so the
    /// fraction is applied once.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn gather_folded(
        &self,
        (rows, cross, cross_rows): (&[Own], &[Cross], &[usize]),
        q: usize,
        (i, j, f): (usize, usize, f64),
        p: &[f64],
        op: &Operating,
        gap: &mut [[f64; 2]],
        seal: &mut [[f64; 2]],
    ) -> [f64; 8] {
        let z = self.pitch_rotations.len();
        let (m, r) = (i / q, i % q);
        let (row_a, row_b) = (&rows[r * z..(r + 1) * z], &rows[(r + 1) * z..(r + 2) * z]);
        let (p, gap, seal) = (&p[..2 * z], &mut gap[..z], &mut seal[..z]);
        let (mut sa, mut sb) = ([0.0; 8], [0.0; 8]);
        self.add_ports(&mut sa, i, op);
        self.add_ports(&mut sb, j, op);
        // `SmoothTable::at`'s cubic, its basis functions once for all chambers.
        let t2 = f * f;
        let t3 = t2 * f;
        let h01 = 3.0 * t2 - 2.0 * t3;
        let (h10, h11) = (t3 - 2.0 * t2 + f, t3 - t2);
        // Block 0 of a row is read by chamber m, block b by chamber (m - b) mod z. Tooth k
        // reads its tip tables at chamber k's location (`Network::tip_gaps`).
        let mut k = m;
        for (a, b) in row_a.iter().zip(row_b) {
            let (pg, pn) = (p[k], p[z + k]);
            for c in 0..4 {
                sa[c] += pg * a[c];
                sa[4 + c] += pn * a[4 + c];
                sb[c] += pg * b[c];
                sb[4 + c] += pn * b[4 + c];
            }
            // G and N side by side.
            let lane = |o: usize| a[o] + h01 * (b[o] - a[o]) + h10 * a[o + 2] + h11 * b[o + 2];
            let cubic = |o: usize| [lane(o), lane(o + 1)];
            gap[k] = cubic(OWN_TIP);
            seal[k] = cubic(OWN_TIP + 4);
            k = if k == 0 { z - 1 } else { k - 1 };
        }
        // The cross terms of rows r and r + 1: N's chamber on G, G's on N.
        for (row, acc) in [(r, &mut sa), (r + 1, &mut sb)] {
            for x in &cross[cross_rows[row]..cross_rows[row + 1]] {
                let k = if m >= x.block {
                    m - x.block
                } else {
                    m + z - x.block
                };
                let (pg, pn) = (p[k], p[z + k]);
                for c in 0..4 {
                    acc[c] += pn * x.coefficients[4 + c];
                    acc[4 + c] += pg * x.coefficients[c];
                }
            }
        }
        let mut s = [0.0; 8];
        for c in 0..8 {
            s[c] = sa[c] + f * (sb[c] - sa[c]);
        }
        s
    }

    /// As [`Self::gather_folded`] for any sampling: every chamber locates itself; the gaps
    /// with displaced centres too.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn gather_per_chamber(
        &self,
        blocks: &[Block],
        network: &Network,
        phi: f64,
        (i, j, f): (usize, usize, f64),
        p: &[f64],
        op: &Operating,
        gap: &mut [[f64; 2]],
        seal: &mut [[f64; 2]],
    ) -> [f64; 8] {
        let t = &network.tables;
        let z = network.teeth;
        let (mut sa, mut sb) = ([0.0; 8], [0.0; 8]);
        self.add_ports(&mut sa, i, op);
        self.add_ports(&mut sb, j, op);
        let mut s = [0.0; 8];
        for c in 0..8 {
            s[c] = sa[c] + f * (sb[c] - sa[c]);
        }
        for k in 0..z {
            let loc @ (i, j, f) =
                PeriodicTable::locate(t.samples(), t.dphi, t.chamber_phase(phi, k));
            let (a, b) = (&blocks[i], &blocks[j]);
            let (pg, pn) = (p[k], p[z + k]);
            for c in 0..8 {
                s[c] +=
                    pg * (a[c] + f * (b[c] - a[c])) + pn * (a[8 + c] + f * (b[8 + c] - a[8 + c]));
            }
            for (gi, gear) in [Gear::Drive, Gear::Driven].into_iter().enumerate() {
                gap[k][gi] = network.tip_gap(gear, k, phi, loc);
                seal[k][gi] = network.tip_sealing_length(gear, loc);
            }
        }
        s
    }
}
