//! The geometry oracles of docs/design.md on the reference pump and four other geometries: continuity,
//! virtual work, zero net load at uniform pressure, rotational and mirror symmetry,
//! displacement bounds, kinematic integral; and the measured ripple figures.
mod geometry_common;

use gearpump::geometry::kinematics::*;
use gearpump::geometry::*;
use std::f64::consts::PI;

const DPHI: f64 = 0.25 * PI / 180.0;

fn spur_section(pump: &gearpump::PumpDefinition) -> SurfaceTables {
    build_tables_with(pump, DPHI, BuildOptions { helical: false }).unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, &b| a.max(b.abs()))
}

/// Total length-area of the mesh connections of chamber 0 of `gear` at sample i [m2].
fn mesh_area(t: &SurfaceTables, gear: Gear, i: usize) -> f64 {
    let n = t.samples();
    let z = t.summary.teeth;
    let m = n / z;
    t.mesh
        .iter()
        .map(|c| match gear {
            Gear::Drive => c.orifice.area.values[i],
            // N chamber 0 is reached from G chamber k = -to_index (mod z): its copy is the
            // reference table delayed by k pitches.
            Gear::Driven => {
                let k = (z - c.to_index) % z;
                c.orifice.area.values[(i + n - k * m) % n]
            }
        })
        .sum()
}

#[test]
fn every_chamber_table_is_continuous() {
    // No step of V between samples above 3 max|dV/dphi| dphi (docs/design.md, geometry oracles).
    for case in geometry_common::cases() {
        for t in [
            build_tables(&case.pump, DPHI).unwrap(),
            spur_section(&case.pump),
        ] {
            for ch in [&t.drive, &t.driven] {
                let v = &ch.volume.values;
                let n = v.len();
                let slope = max_abs(&ch.dvolume_dphi.values);
                let worst = (0..n)
                    .map(|i| (v[(i + 1) % n] - v[i]).abs())
                    .fold(0.0, f64::max);
                let ratio = worst / (slope * t.dphi);
                assert!(
                    ratio < 3.0,
                    "{}: volume step {ratio:.2} x max|dV/dphi| dphi",
                    case.name
                );
                // The areas connecting it to the ports, grooves and the other gear too.
                let mut tables: Vec<&PeriodicTable> = vec![&ch.inlet.area, &ch.outlet.area];
                tables.extend(ch.grooves.iter().map(|g| &g.area));
                for (j, a) in tables.into_iter().enumerate() {
                    let a = &a.values;
                    let d = gearpump::geometry::build::spline_derivative(a, t.dphi);
                    let slope = max_abs(&d).max(1e-30);
                    let worst = (0..n)
                        .map(|i| (a[(i + 1) % n] - a[i]).abs())
                        .fold(0.0, f64::max);
                    assert!(
                        worst <= 3.0 * slope * t.dphi + 1e-12 * slope,
                        "{}: area table {j} steps",
                        case.name
                    );
                }
            }
            for c in &t.mesh {
                let a = &c.orifice.area.values;
                let d = gearpump::geometry::build::spline_derivative(a, t.dphi);
                let slope = max_abs(&d).max(1e-30);
                let worst = (0..a.len())
                    .map(|i| (a[(i + 1) % a.len()] - a[i]).abs())
                    .fold(0.0, f64::max);
                assert!(
                    worst <= 3.0 * slope * t.dphi,
                    "{}: mesh connection {} steps",
                    case.name,
                    c.to_index
                );
            }
        }
    }
}

#[test]
fn virtual_work_holds_for_sealed_chambers() {
    // dV/dphi = sum over gears of M dtheta/dphi with theta counter-clockwise: G turns
    // clockwise (dtheta_G/dphi = -1), N counter-clockwise (+1): dV/dphi = -M_G + M_N.
    // (docs/design.md writes -(M_G + (dtheta_N/dphi) M_N) with theta_N counted in G's sense.)
    // Sealed: no port opening, no mesh connection longer than 2 um (contact points of the
    // polygons are a fraction of a micrometre apart), two samples away from the ends of a
    // sealed interval (the spline derivative is local to a few samples).
    let mut trapped_checked = 0;
    for case in geometry_common::cases() {
        let t = spur_section(&case.pump);
        let n = t.samples();
        let b = t.summary.face_width_m;
        for gear in [Gear::Drive, Gear::Driven] {
            let ch = t.chamber(gear);
            let scale = max_abs(&ch.dvolume_dphi.values);
            let sealed: Vec<bool> = (0..n)
                .map(|i| {
                    ch.inlet.area.values[i] == 0.0
                        && ch.outlet.area.values[i] == 0.0
                        && mesh_area(&t, gear, i) < 2e-6 * b
                })
                .collect();
            let mut worst: f64 = 0.0;
            for i in 0..n {
                if !(-2..=2).all(|d: i64| sealed[(i as i64 + d).rem_euclid(n as i64) as usize]) {
                    continue;
                }
                let w = -ch.load_on_drive.moment.values[i] + ch.load_on_driven.moment.values[i];
                let r = (ch.dvolume_dphi.values[i] - w).abs() / scale;
                worst = worst.max(r);
                if ch.volume.values[i] < 0.5 * ch.volume.max() {
                    trapped_checked += 1;
                }
                assert!(
                    r < 0.005,
                    "{} {gear:?}: sample {i}: dV/dphi {:e} vs moments {w:e} ({r:.4})",
                    case.name,
                    ch.dvolume_dphi.values[i]
                );
            }
            println!(
                "{} {gear:?}: worst virtual-work residual {:.2e} of max|dV/dphi|",
                case.name, worst
            );
        }
    }
    // The identity must have been checked on trapped pockets, not only at the bore.
    assert!(
        trapped_checked > 20,
        "only {trapped_checked} trapped samples checked"
    );
}

#[test]
fn uniform_pressure_gives_zero_net_load() {
    for case in geometry_common::cases() {
        let t = build_tables(&case.pump, DPHI).unwrap();
        let n = t.samples();
        let z = t.summary.teeth;
        let m = n / z;
        for on_drive in [true, false] {
            let pick = |c: &ChamberTables| {
                if on_drive {
                    c.load_on_drive.clone()
                } else {
                    c.load_on_driven.clone()
                }
            };
            let (gl, nl) = (pick(&t.drive), pick(&t.driven));
            let ports = if on_drive {
                [&t.inlet_load_on_drive, &t.outlet_load_on_drive]
            } else {
                [&t.inlet_load_on_driven, &t.outlet_load_on_driven]
            };
            let scale = [
                max_abs(&gl.force_x.values),
                max_abs(&gl.force_y.values),
                max_abs(&gl.moment.values),
            ];
            for i in (0..n).step_by(7) {
                let mut tot = [0.0; 4];
                for k in 0..z {
                    let j = (i + n - k * m) % n;
                    for l in [&gl, &nl] {
                        tot[0] += l.force_x.values[j];
                        tot[1] += l.force_y.values[j];
                        tot[2] += l.moment.values[j];
                        tot[3] += l.force_axial.values[j];
                    }
                }
                for p in ports {
                    tot[0] += p.force_x.values[i];
                    tot[1] += p.force_y.values[i];
                    tot[2] += p.moment.values[i];
                    tot[3] += p.force_axial.values[i];
                }
                for c in 0..3 {
                    assert!(
                        tot[c].abs() < 1e-9 * scale[c],
                        "{}: component {c} sums to {:e} (scale {:e})",
                        case.name,
                        tot[c],
                        scale[c]
                    );
                }
                assert!(
                    tot[3].abs() < 1e-9 * scale[0],
                    "{}: axial sums to {:e}",
                    case.name,
                    tot[3]
                );
            }
        }
    }
}

#[test]
fn every_chamber_is_the_reference_chamber_shifted_by_pitches() {
    // Decompose at an angle off the sample grid and compare chamber k with chamber 0
    // decomposed k pitches earlier: the fixed lens and cusps must not break the symmetry.
    for case in geometry_common::cases() {
        let lay = layout(&case.pump).unwrap();
        let pitch = lay.pair.profile.pitch();
        let phi = 0.2345;
        let s = lay.snapshot(phi, false);
        for k in 1..lay.pair.teeth {
            let r = lay.snapshot(phi - k as f64 * pitch, false);
            for (a, b) in [(&s.drive[k], &r.drive[0]), (&s.driven[k], &r.driven[0])] {
                assert!(
                    (a.area - b.area).abs() < 1e-12,
                    "{}: chamber {k} area {} vs {}",
                    case.name,
                    a.area,
                    b.area
                );
                assert!((a.outlet_length - b.outlet_length).abs() < 1e-12);
                assert!((a.inlet_length - b.inlet_length).abs() < 1e-12);
                for c in 0..3 {
                    assert!(
                        (a.load_drive[c] - b.load_drive[c]).abs()
                            < 1e-10 * (1.0 + b.load_drive[c].abs())
                    );
                    assert!(
                        (a.load_driven[c] - b.load_driven[c]).abs()
                            < 1e-10 * (1.0 + b.load_driven[c].abs())
                    );
                }
            }
        }
    }
}

#[test]
fn dual_flank_pair_is_mirror_symmetric() {
    // At zero backlash the pair is symmetric about x = a/2: N's chamber is G's chamber half
    // a pitch later (mod a pitch), with mirrored loads (Fx and M change sign).
    for case in geometry_common::cases()
        .into_iter()
        .filter(|c| c.pump.gears.backlash_mm == 0.0)
    {
        let t = build_tables(&case.pump, DPHI).unwrap();
        let n = t.samples();
        let m = n / t.summary.teeth;
        let vg = &t.drive.volume.values;
        let vn = &t.driven.volume.values;
        let err = |s: usize| {
            (0..n)
                .map(|i| (vn[i] - vg[(i + s) % n]).abs())
                .fold(0.0, f64::max)
        };
        let best = (0..n)
            .min_by(|&a, &b| err(a).partial_cmp(&err(b)).unwrap())
            .unwrap();
        assert_eq!(
            best % m,
            m / 2,
            "{}: mirror shift {best} samples",
            case.name
        );
        assert!(
            err(best) < 1e-6 * t.drive.volume.max(),
            "{}: mirror mismatch {:e}",
            case.name,
            err(best)
        );
        let scale = max_abs(&t.drive.load_on_drive.moment.values);
        let fscale = max_abs(&t.drive.load_on_drive.force_y.values);
        let (mut em, mut ef): (f64, f64) = (0.0, 0.0);
        for i in 0..n {
            let j = (i + best) % n;
            em = em.max(
                (t.driven.load_on_driven.moment.values[i] + t.drive.load_on_drive.moment.values[j])
                    .abs()
                    / scale,
            );
            ef = ef.max(
                (t.driven.load_on_drive.force_y.values[i]
                    - t.drive.load_on_driven.force_y.values[j])
                    .abs()
                    / fscale,
            );
            assert!((t.driven.outlet.area.values[i] - t.drive.outlet.area.values[j]).abs() < 1e-12);
        }
        println!(
            "{}: mirror shift {best}, moment mismatch {em:.2e}, force mismatch {ef:.2e}",
            case.name
        );
        // Loads follow the link end points, which a mirrored tie may place a fraction of a
        // vertex apart: looser than the volumes.
        assert!(
            em < 1e-2 && ef < 1e-2,
            "{}: mirrored loads differ: moment {em:e}, force {ef:e}",
            case.name
        );
    }
}

#[test]
fn displacement_bounds_and_kinematic_integral() {
    for case in geometry_common::cases() {
        let pair = layout(&case.pump).unwrap().pair;
        let formula = pair.displacement_single_flank_formula();
        let upper = pair.displacement_upper_bound();
        for (label, t) in [
            ("3D", build_tables(&case.pump, DPHI).unwrap()),
            ("section", spur_section(&case.pump)),
        ] {
            let d = t.displacement_m3;
            let excess = d / formula - 1.0;
            println!(
                "{} [{label}]: D = {:.4} cm3, formula {:.4} ({:+.2} %), upper {:.4}",
                case.name,
                d * 1e6,
                formula * 1e6,
                excess * 100.0,
                upper * 1e6
            );
            if label == "section" {
                // The bounds of docs/design.md (geometry oracles) hold for the transverse section (a spur pump);
                // a helical chamber's 3D swing is the section's averaged (checked below).
                assert!(
                    d > formula && d < upper,
                    "{}: D {d:e} outside [{formula:e}, {upper:e}]",
                    case.name
                );
                // Chamber swings count the trapped pocket's swing: a few per cent above the
                // single-flank formula, with backlash too (the gap is cut at its throat; the
                // pockets between driving contacts give the formula: geometry_backlash.rs).
                assert!(
                    (0.02..0.08).contains(&excess),
                    "{}: excess {excess}",
                    case.name
                );
            }
            // q_kin integrates to D (each chamber has one maximum and one minimum).
            let q = kinematic_flow(&t);
            let total = integral(&q, t.dphi);
            assert!(
                (total / d - 1.0).abs() < 0.005,
                "{} [{label}]: integral {total:e} vs D {d:e}",
                case.name
            );
        }
    }
    // A helical chamber spans the helix window: its 3D volume swing is the section's swing
    // averaged, never larger (equal for spur).
    for case in geometry_common::cases() {
        let d3 = build_tables(&case.pump, DPHI).unwrap().displacement_m3;
        let d2 = spur_section(&case.pump).displacement_m3;
        assert!(d3 <= d2 * (1.0 + 1e-12), "{}: {d3:e} > {d2:e}", case.name);
        if case.pump.gears.helix_angle_deg == 0.0 {
            assert!((d3 / d2 - 1.0).abs() < 1e-12);
        }
    }
    // Reference spur section: about +4.5 % (docs/design.md, geometry oracles).
    let r = geometry_common::reference();
    let t = spur_section(&r.pump);
    let f = layout(&r.pump)
        .unwrap()
        .pair
        .displacement_single_flank_formula();
    let excess = t.displacement_m3 / f - 1.0;
    assert!(
        (0.035..0.06).contains(&excess),
        "reference spur section excess {excess}"
    );
}

#[test]
fn measured_ripple_figures() {
    // Spur, single flank: non-uniformity of q_kin against Manring & Kasaragadda (2003).
    let c = &geometry_common::cases()[4];
    assert!(c.pump.gears.backlash_mm >= 0.05 && c.pump.gears.helix_angle_deg == 0.0);
    let pair = layout(&c.pump).unwrap().pair;
    let t = spur_section(&c.pump);
    let q = kinematic_flow(&t);
    let delta = nonuniformity(&q);
    let mk = pair.nonuniformity_single_flank_formula();
    println!(
        "{}: q_kin non-uniformity {delta:.4} vs Manring-Kasaragadda {mk:.4}",
        c.name
    );
    // The chamber-based q_kin counts the trapped pocket's shrinkage while the formula lets
    // it flow back through the gap: not the formula's figure (printed only; the hydraulic
    // model's delivery against the formula is in hydraulics_ideal.rs).
    // Counting each pocket between driving contacts as one volume (the gap without
    // resistance, the formula's assumption) gives the formula's figure (measured +0.97 %;
    // more backlash values in geometry_backlash.rs).
    let pocket = nonuniformity(&kinematic_flow_single_flank(&t));
    println!(
        "{}: single-flank pockets: non-uniformity {pocket:.4}",
        c.name
    );
    assert!((pocket / mk - 1.0).abs() < 0.015, "{pocket} against {mk}");

    // Helical. A 3D chamber is one control volume across the face width: its volume is
    // the section's averaged over the helix window Delta = eps_beta pitch (thesis Eq. 9-11,
    // V3(phi) = 1/Delta int_0^Delta V(phi + s) ds), and q_kin counts its net shrinkage,
    // max(0, -dV3/dphi) with dV3/dphi = (V(phi + Delta) - V(phi)) / Delta. That is the
    // oracle here, computed from the spur section's tables (an implementation of Eq. 9-11
    // independent of the builder's). The reduction of the line of order N by
    // |sin(x) / x|, x = pi eps_beta N / z, holds for another machine: one whose slices vent
    // independently, each to the port its own section faces, whose delivery is the running
    // mean of the section's q_kin (asserted as the identity it is). The chambers' q_kin is
    // not reduced so (a chamber's shrinking slices feed its growing ones where they
    // straddle its minimum): measured relative to the mean, the reference's 2 z line 1.051
    // times its section's (sinc 0.352), the z15 pump's z and 2 z lines 1.052 and 1.019
    // times (sinc 0.144, 0.132). The reference's z line, whose ratio was once compared with
    // the sinc (0.854 against 0.804), is 2e-9 of the mean in both: zero by the dual-flank
    // symmetry, a ratio of round-off.
    for case in geometry_common::cases()
        .into_iter()
        .filter(|c| c.pump.gears.helix_angle_deg > 0.0)
    {
        let pair = layout(&case.pump).unwrap().pair;
        let section = spur_section(&case.pump);
        let spur = kinematic_flow(&section);
        let t3 = build_tables(&case.pump, DPHI).unwrap();
        let hel = kinematic_flow(&t3);
        let z = pair.teeth;
        let n = section.samples();
        let m = n / z;
        let delta = pair.helix_shift();
        let eb = pair.overlap_ratio();
        assert!((delta / section.pitch() - eb).abs() < 1e-9);
        // One chamber volume per control volume, averaged over the window.
        let slope3 = |c: &ChamberTables| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let phi = i as f64 * DPHI;
                    (c.volume.hermite(&c.dvolume_dphi, DPHI, phi + delta).0 - c.volume.values[i])
                        / delta
                })
                .collect()
        };
        let (dg, dn) = (slope3(&section.drive), slope3(&section.driven));
        let oracle: Vec<f64> = (0..n)
            .map(|i| {
                (0..z)
                    .map(|k| {
                        let j = (i + n - k * m) % n;
                        (-dg[j]).max(0.0) + (-dn[j]).max(0.0)
                    })
                    .sum()
            })
            .collect();
        // Independent venting of the slices: the running mean of the section's q_kin.
        let vented: Vec<f64> = {
            let table = PeriodicTable::new(spur.clone());
            let k = 64;
            (0..n)
                .map(|i| {
                    let phi = i as f64 * DPHI;
                    (0..k)
                        .map(|j| table.linear(DPHI, phi + (j as f64 + 0.5) * delta / k as f64))
                        .sum::<f64>()
                        / k as f64
                })
                .collect()
        };
        let mean_of = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let relative = |v: &[f64], order: usize| harmonic_amplitude(v, order) / mean_of(v);
        let (d3, d_oracle) = (nonuniformity(&hel), nonuniformity(&oracle));
        println!(
            "{}: non-uniformity helical {d3:.4} (oracle {d_oracle:.4}) vs section {:.4} (eps_beta {eb:.3})",
            case.name,
            nonuniformity(&spur)
        );
        // The builder's 3D q_kin (its spline derivative of the averaged table) against the
        // oracle's derivative of the average.
        assert!(
            (d3 / d_oracle - 1.0).abs() < 0.01,
            "{}: non-uniformity {d3} against {d_oracle}",
            case.name
        );
        assert!(d3 < nonuniformity(&spur));
        // The tooth-frequency lines z n and 2 z n (a dual-flank pair of identical gears has
        // none at z n: G <-> N with half a pitch is a symmetry; amplitudes below 1e-6 of
        // the mean are that zero and not compared).
        for order in [z, 2 * z] {
            let (h_spur, h3, h_oracle, h_vented) = (
                relative(&spur, order),
                relative(&hel, order),
                relative(&oracle, order),
                relative(&vented, order),
            );
            let x = PI * eb * order as f64 / z as f64;
            let sinc = (x.sin() / x).abs();
            println!(
                "{}: line {order}: section {h_spur:.4e}, helical {h3:.4e}, oracle {h_oracle:.4e} of the mean: ratio {:.3} (oracle {:.3}); independently vented slices {:.3}, |sinc| {sinc:.3}",
                case.name,
                h3 / h_spur,
                h_oracle / h_spur,
                h_vented / h_spur
            );
            if h_spur < 1e-6 {
                assert!(h3 < 1e-6, "{}: line {order} {h3:e}", case.name);
                continue;
            }
            assert!(
                (h3 / h_oracle - 1.0).abs() < 0.01,
                "{}: line {order}: {h3} against {h_oracle}",
                case.name
            );
            // The sinc holds for the machine it describes (the midpoint rule's error in
            // the running mean below 1e-3).
            assert!(
                (h_vented / h_spur - sinc).abs() < 2e-3,
                "{}: line {order}: vented slices {} against sinc {sinc}",
                case.name,
                h_vented / h_spur
            );
        }
        // The same with single-flank pockets (printed only).
        let pocket = |t: &SurfaceTables| kinematic_flow_single_flank(t);
        let (hp, sp) = (pocket(&t3), pocket(&section));
        println!(
            "{}: single-flank pockets: first harmonic ratio {:.3}, non-uniformity helical {:.4} vs section {:.4}",
            case.name,
            harmonic_amplitude(&hp, z) / harmonic_amplitude(&sp, z),
            nonuniformity(&hp),
            nonuniformity(&sp)
        );
    }
}

#[test]
fn virtual_work_holds_for_chamber_pairs_joined_by_a_backlash_gap() {
    // With backlash the pocket under a tooth is open to the other gear's chamber through
    // the coast-side gap: the identity holds for the two together (docs/design.md, geometry oracles).
    let mut checked = 0;
    for case in geometry_common::cases()
        .into_iter()
        .filter(|c| c.pump.gears.backlash_mm >= 0.05)
    {
        let t = spur_section(&case.pump);
        let n = t.samples();
        let z = t.summary.teeth;
        let m = n / z;
        let b = t.summary.face_width_m;
        let tiny = 2e-6 * b;
        let (g, nn) = (&t.drive, &t.driven);
        let scale = max_abs(&g.dvolume_dphi.values);
        let work = |c: &ChamberTables, i: usize| {
            -c.load_on_drive.moment.values[i] + c.load_on_driven.moment.values[i]
        };
        let closed = |c: &ChamberTables, i: usize| {
            c.inlet.area.values[i] == 0.0 && c.outlet.area.values[i] == 0.0
        };
        let mut ok_run = vec![false; n];
        let mut partner = vec![0usize; n];
        for i in 0..n {
            // G chamber 0 joined to exactly one N chamber j through a gap ...
            let open: Vec<&MeshConnection> = t
                .mesh
                .iter()
                .filter(|c| c.orifice.area.values[i] > tiny)
                .collect();
            if open.len() != 1 || !closed(g, i) {
                continue;
            }
            let j = open[0].to_index;
            let ij = (i + n - j * m) % n; // N chamber j at phi_i is N chamber 0 at sample ij
            if !closed(nn, ij) {
                continue;
            }
            // ... and that N chamber joined to nothing else.
            let others: f64 = (1..z)
                .map(|k| {
                    let offset = (j + z - k) % z;
                    t.mesh
                        .iter()
                        .filter(|c| c.to_index == offset)
                        .map(|c| c.orifice.area.values[(i + n - k * m) % n])
                        .sum::<f64>()
                })
                .sum();
            if others < tiny {
                ok_run[i] = true;
                partner[i] = ij;
            }
        }
        // The pair still has the tip-gap cuts of its outer teeth where those tips are under
        // the bore (outside the lens): a ray through a tooth centre moving with its gear
        // sweeps (R^2 - r_a^2)/2 per radian of the tip-gap fluid into or out of the chamber.
        let lay = layout(&case.pump).unwrap();
        let theta_c = lay.cusp_angle;
        let sweep = 0.5 * (t.summary.bore_radius_m.powi(2) - t.summary.tip_radius_m.powi(2)) * b;
        let outside = |a: f64| {
            let w = (a + PI).rem_euclid(2.0 * PI) - PI;
            if w.abs() > theta_c {
                1.0
            } else {
                0.0
            }
        };
        let mut worst: f64 = 0.0;
        for i in 0..n {
            if !(-2..=2).all(|d: i64| ok_run[(i as i64 + d).rem_euclid(n as i64) as usize]) {
                continue;
            }
            let ij = partner[i];
            let phi = i as f64 * t.dphi;
            let j = (i + n - ij) % n / m;
            // G chamber 0 lies between G teeth z-1 (trailing side, gains) and 0 (loses).
            let g_sweep = sweep
                * (outside(t.tooth_angle(Gear::Drive, z - 1, phi))
                    - outside(t.tooth_angle(Gear::Drive, 0, phi)));
            // N chamber j lies between N teeth j (loses) and j-1 (gains), angles about N
            // mirrored (pi - gamma) to compare with the cusp angle.
            let mu = |k: usize| PI - t.tooth_angle(Gear::Driven, k, phi);
            let n_sweep = sweep * (outside(mu((j + z - 1) % z)) - outside(mu(j)));
            let dv = g.dvolume_dphi.values[i] + nn.dvolume_dphi.values[ij] - g_sweep - n_sweep;
            let w = work(g, i) + work(nn, ij);
            let r = (dv - w).abs() / scale;
            worst = worst.max(r);
            checked += 1;
            assert!(
                r < 0.005,
                "{}: sample {i}: pair dV/dphi {dv:e} vs moments {w:e}",
                case.name
            );
        }
        println!(
            "{}: worst pair residual {worst:.2e} of max|dV/dphi|",
            case.name
        );
    }
    assert!(checked > 20, "only {checked} samples checked");
}
