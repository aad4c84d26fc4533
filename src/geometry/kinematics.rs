//! Kinematic delivery and the displacement and ripple figures.

use super::tables::{ChamberTables, SurfaceTables};
use rustfft::{num_complex::Complex, FftPlanner};

/// Kinematic delivery q_kin(phi) = sum over every chamber of both gears of
/// max(0, -dV_k/dphi) [m3/rad], at the table samples.
pub fn kinematic_flow(t: &SurfaceTables) -> Vec<f64> {
    let n = t.samples();
    let z = t.summary.teeth;
    let m = n / z;
    let mut q = vec![0.0; n];
    let add = |q: &mut Vec<f64>, c: &ChamberTables| {
        for (i, qi) in q.iter_mut().enumerate() {
            for k in 0..z {
                let d = c.dvolume_dphi.values[(i + n - k * m) % n];
                *qi += (-d).max(0.0);
            }
        }
    };
    add(&mut q, &t.drive);
    add(&mut q, &t.driven);
    q
}

/// Integral over one revolution of a periodic table sampled every `dphi` (trapezoid rule,
/// exact for the linear interpolant).
pub fn integral(v: &[f64], dphi: f64) -> f64 {
    v.iter().sum::<f64>() * dphi
}

/// (max - min) / mean.
pub fn nonuniformity(v: &[f64]) -> f64 {
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (max - min) / mean
}

/// Amplitude of harmonic `order` (cycles per revolution) of a periodic sample vector.
pub fn harmonic_amplitude(v: &[f64], order: usize) -> f64 {
    let n = v.len();
    let mut buf: Vec<Complex<f64>> = v.iter().map(|&x| Complex::new(x, 0.0)).collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut buf);
    2.0 * buf[order % n].norm() / n as f64
}

/// Index offset o of the N chamber that G chamber 0 is joined to across the coast-side
/// (backlash) gap: G chamber k and N chamber k + o (mod z) form the pocket between two
/// driving-flank contacts.
///
/// G drives: in the mesh the teeth move from the outlet (+y) to the inlet (-y), and each G
/// tooth pushes the N tooth ahead of it (below it), so the N tooth inside a G tooth space
/// has its driving contact on its outlet side and the backlash gap on its inlet side. When
/// G chamber 0 is centred on the line of centres (phi0 = -pitch/2), the N tooth j inside it
/// points at -x (fixed angle pi about N); the N chamber on its inlet side is the one between
/// N teeth j and j-1, N chamber j.
pub fn coast_partner(t: &SurfaceTables) -> usize {
    let z = t.summary.teeth as i64;
    let p = t.pitch();
    let phi0 = -0.5 * p;
    let gamma0 = t.summary.driven_rotation_offset_rad + phi0 - std::f64::consts::PI;
    // tooth j at gamma0 - j p is nearest to pi: j = round(gamma0 / p)
    (gamma0 / p).round().rem_euclid(z as f64) as i64 as usize
}

/// Volume of the single-flank pocket of G chamber 0 \[m3\]: V_G0(phi) + V_N,o(phi), the two
/// chambers that the backlash gap joins (see [`coast_partner`]).
pub fn single_flank_pocket_volume(t: &SurfaceTables) -> Vec<f64> {
    let n = t.samples();
    let m = n / t.summary.teeth;
    let o = coast_partner(t);
    let (vg, vn) = (&t.drive.volume.values, &t.driven.volume.values);
    (0..n).map(|i| vg[i] + vn[(i + n - o * m) % n]).collect()
}

/// Single-flank displacement from the tables [m3/rev]: z (Smax - Smin) with S the pocket
/// volume of [`single_flank_pocket_volume`], i.e. the displacement of a pump whose only
/// separating elements in the mesh are the driving contacts (the backlash gap open without
/// resistance). Outside the mesh S = Vmax_G + Vmax_N; its minimum is the pocket between two
/// driving contacts placed symmetrically about the pitch point, which the single-flank
/// formula 2 pi b (r_a^2 - r_w^2 - p_bt^2/12) assumes carried back to the inlet.
pub fn single_flank_displacement(t: &SurfaceTables) -> f64 {
    let s = single_flank_pocket_volume(t);
    let max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    t.summary.teeth as f64 * (max - min)
}

/// Kinematic delivery with single-flank contact [m3/rad]: sum over the z pockets of
/// max(0, -dS_k/dphi), S_k = V_G,k + V_N,k+o (the delivery of Manring & Kasaragadda 2003,
/// b (r_a^2 - r_w^2 - s^2) per radian for equal gears, s the distance of the active driving
/// contact from the pitch point).
pub fn kinematic_flow_single_flank(t: &SurfaceTables) -> Vec<f64> {
    let n = t.samples();
    let z = t.summary.teeth;
    let m = n / z;
    let o = coast_partner(t);
    let (dg, dn) = (&t.drive.dvolume_dphi.values, &t.driven.dvolume_dphi.values);
    (0..n)
        .map(|i| {
            (0..z)
                .map(|k| {
                    let ig = (i + n - k * m) % n;
                    let in_ = (i + 2 * n - (k + o) * m) % n;
                    (-(dg[ig] + dn[in_])).max(0.0)
                })
                .sum()
        })
        .collect()
}
