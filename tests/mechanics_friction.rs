//! Teeth-contact friction (M_EHL of Eq. 12, src/mechanics/mesh_friction.rs): where the
//! contacts are, the power identity over a mesh cycle, and the pitch point (issue 16).

use gearpump::geometry::{build_tables, layout};
use gearpump::mechanics::mesh_friction::{benedict_kelley, Flank, MeshFriction};
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;

fn spur() -> PumpDefinition {
    let mut pump = PumpDefinition::reference();
    pump.gears.helix_angle_deg = 0.0;
    pump
}

/// The predicted contacts of both flanks (dual-flank reference pump made spur) lie where the
/// polygon geometry of the Surface Tool finds the two outlines touching: its mesh links of
/// (nearly) zero length, an independent construction (minimum-distance segments between
/// the placed tooth polygons, `geometry::chambers`). Along the line of action the two
/// agree to a fraction of a micrometre; across it, where two convex flanks touching leave
/// the polygon contact poorly defined (a gap of 0.5 um spans tens of micrometres of
/// flank), to 30 um.
#[test]
fn contacts_sit_where_the_tooth_outlines_touch() {
    let pump = spur();
    let mesh = MeshFriction::new(&pump).unwrap();
    let pair = gearpump::geometry::GearPair::from_definition(&pump).unwrap();
    let (sa, ca) = pair.working_pressure_angle.sin_cos();
    let r_w = pair.working_pitch_radius();
    let lay = layout(&pump).unwrap();
    let pitch = TAU / pump.gears.teeth as f64;
    let (mut matched, mut worst_along, mut worst_across) = (0, 0.0f64, 0.0f64);
    for i in 0..8 {
        let phi = 0.1 + i as f64 * pitch / 8.0;
        let snap = lay.snapshot(phi, false);
        let touching: Vec<[f64; 2]> = snap
            .links
            .iter()
            .filter(|l| l.length < 2e-6)
            .map(|l| [0.5 * (l.from[0] + l.to[0]), 0.5 * (l.from[1] + l.to[1])])
            .collect();
        for (flank, u) in [(Flank::Drive, [sa, -ca]), (Flank::Coast, [-sa, -ca])] {
            for c in mesh.contacts(phi, flank) {
                // The touching point nearest along the line: its offset along u and across.
                let offsets = touching.iter().map(|t| {
                    let d = [t[0] - c.point[0], t[1] - c.point[1]];
                    (d[0] * u[0] + d[1] * u[1], d[0] * u[1] - d[1] * u[0])
                });
                let (along, across) = offsets
                    .min_by(|a, b| a.0.hypot(a.1).total_cmp(&b.0.hypot(b.1)))
                    .unwrap_or((f64::INFINITY, f64::INFINITY));
                // The predicted point lies on its line, s from the pitch point.
                let on_line = [r_w + c.s * u[0], c.s * u[1]];
                assert!((on_line[0] - c.point[0]).hypot(on_line[1] - c.point[1]) < 1e-12);
                // Near the ends of the path a tooth tip meets the flank: the polygon's
                // rounded tip corner decides there, so only contacts inside 90 % are held.
                if c.s.abs() < 0.9 * mesh.half_path() {
                    assert!(
                        along.abs() < 1e-6 && across.abs() < 30e-6,
                        "{flank:?} phi {phi}: s {} off the touching point by {along:e} along, {across:e} across",
                        c.s
                    );
                    worst_along = worst_along.max(along.abs());
                    worst_across = worst_across.max(across.abs());
                    matched += 1;
                }
            }
        }
    }
    eprintln!(
        "{matched} contacts matched; worst offset {worst_along:e} m along the line, {worst_across:e} m across"
    );
    assert!(matched >= 16, "{matched}");
}

/// Sliding speed from the rigid-body velocities of the gears at the contact point is
/// 2 omega |s|: zero at the pitch point; the sliding reverses there, and with it the
/// friction moments on both gears, on both lines of action.
#[test]
fn sliding_vanishes_and_reverses_at_the_pitch_point() {
    let pump = spur();
    let mesh = MeshFriction::new(&pump).unwrap();
    let a_w = gearpump::geometry::GearPair::from_definition(&pump)
        .unwrap()
        .center_distance;
    let omega = 157.0;
    let pitch = TAU / pump.gears.teeth as f64;
    for flank in [Flank::Drive, Flank::Coast] {
        let mut nearest = f64::INFINITY;
        for i in 0..4000 {
            let phi = i as f64 * pitch / 4000.0;
            for c in mesh.contacts(phi, flank) {
                let [x, y] = c.point;
                // G turns clockwise about (0, 0), N counter-clockwise about (a_w, 0).
                let v_g = [omega * y, -omega * x];
                let v_n = [-omega * y, omega * (x - a_w)];
                let v = (v_g[0] - v_n[0]).hypot(v_g[1] - v_n[1]);
                let expected = 2.0 * omega * c.s.abs();
                assert!(
                    (v - expected).abs() < 1e-9 + 1e-9 * expected,
                    "{flank:?} phi {phi}: v_s {v} vs 2 omega |s| {expected}"
                );
                nearest = nearest.min(c.s.abs());
            }
        }
        // One pitch of rotation moves a contact by p_bt: some sample passes within
        // p_bt / 4000 of the pitch point, where the sliding is that small.
        assert!(nearest < 1e-5, "{flank:?}: {nearest}");
        // Before and after the pitch point: the moments on both gears reverse.
        let at = |target: f64| -> f64 {
            (0..20000)
                .map(|i| i as f64 * pitch / 20000.0)
                .min_by(|a, b| {
                    let d = |phi: f64| {
                        mesh.contacts(phi, flank)
                            .iter()
                            .map(|c| (c.s - target).abs())
                            .fold(f64::INFINITY, f64::min)
                    };
                    d(*a).total_cmp(&d(*b))
                })
                .unwrap()
        };
        let f_t = if flank == Flank::Drive {
            1000.0
        } else {
            -1000.0
        };
        // Single contact near the pitch point (contact ratio < 2): s = -+0.3 mm.
        let before = mesh.moments(at(-0.3e-3), f_t, omega, 0.0376);
        let after = mesh.moments(at(0.3e-3), f_t, omega, 0.0376);
        eprintln!("{flank:?}: s = -0.3 mm {before:?}, s = +0.3 mm {after:?}");
        // Near the pitch point one pair alone is in contact (contact ratio below 2).
        assert_eq!(mesh.contacts(at(0.3e-3), flank).len(), 1);
        assert_eq!(mesh.contacts(at(-0.3e-3), flank).len(), 1);
        assert!(before.on_drive * after.on_drive < 0.0);
        assert!(before.on_driven * after.on_driven < 0.0);
    }
}

/// The contact friction at one shaft angle asked for at several forces (`MeshFriction::at`,
/// what the force balance of the loads does: the contacts found once and kept) gives, bit
/// for bit, what a fresh search per force gives, including when the force changes sign and
/// the other flanks are loaded, and nothing at zero force or speed.
#[test]
fn contacts_kept_over_several_forces_are_those_of_a_fresh_search() {
    for pump in [PumpDefinition::reference(), spur()] {
        let mesh = MeshFriction::new(&pump).unwrap();
        let pitch = TAU / pump.gears.teeth as f64;
        for i in 0..97 {
            let phi = -3.0 + i as f64 * pitch / 13.0;
            let mut at = mesh.at(phi);
            for (f_t, omega) in [
                (4000.0, 157.0),
                (4000.5, 157.0),
                (-3000.0, 157.0),
                (-2999.0, -157.0),
                (0.0, 157.0),
                (2500.0, 0.0),
                (2500.0, 157.0),
            ] {
                let kept = at.moments(f_t, omega, 0.0376);
                let fresh = mesh.moments(phi, f_t, omega, 0.0376);
                assert_eq!(kept, fresh, "phi {phi}, F_t {f_t}, omega {omega}");
                if f_t == 0.0 || omega == 0.0 {
                    assert_eq!(fresh, Default::default());
                }
            }
        }
    }
}

/// Benedict & Kelley's correlation: the published form, its limits.
#[test]
fn benedict_kelley_coefficient() {
    // 0.0127 log10(29.66 W / (eta[mPa s] v_s v_sum^2)): W = 69 kN/m, 37.6 mPa s,
    // v_s = 0.94 m/s, v_sum = 2.74 m/s -> 0.0127 log10(7727) = 0.0493.
    let mu = benedict_kelley(69e3, 0.94, 2.74, 0.0376);
    let expected = 0.0127 * (29.66f64 * 69e3 / (37.6 * 0.94 * 2.74 * 2.74)).log10();
    assert!(
        (mu - expected).abs() < 1e-15 && (mu - 0.0493).abs() < 5e-4,
        "{mu}"
    );
    // Diverges at the pitch point: limited; no load, no friction.
    assert_eq!(benedict_kelley(69e3, 0.0, 2.74, 0.0376), 0.1);
    assert_eq!(benedict_kelley(0.0, 1.0, 2.74, 0.0376), 0.0);
    // Falls with sliding and sum speed, rises with load.
    assert!(benedict_kelley(69e3, 2.0, 2.74, 0.0376) < mu);
    assert!(benedict_kelley(2e5, 0.94, 2.74, 0.0376) > mu);
}

/// Over a revolution at periodic steady state (1500 rev/min, 200 bar), the power of the
/// teeth-friction torque in the shaft, M_EHL omega, equals sum mu F_n v_s over the contacts,
/// with v_s from the rigid-body velocities at the contact points (not from the moment
/// arms the torque uses), at every sample and integrated over the revolution (12 mesh
/// cycles); helical reference pump and spur.
#[test]
fn teeth_friction_power_is_mu_f_v_over_the_mesh_cycle() {
    for pump in [PumpDefinition::reference(), spur()] {
        let mesh = MeshFriction::new(&pump).unwrap();
        let inputs = Inputs {
            p_inlet: 1.12e5,
            p_outlet: 200e5,
            omega: 1500.0 * TAU / 60.0,
        };
        let mut model = PumpModel::with_tables(
            &pump,
            std::sync::Arc::new(
                build_tables(&pump, ModelParameters::default().table_step).unwrap(),
            ),
            ModelParameters::default(),
            inputs,
        )
        .unwrap();
        model.run_to_periodic_steady_state(6, 1e-4).unwrap();
        let tr = model.last_revolution_trace();
        let mu0 = pump.fluid.viscosity_pa_s;
        let (mut lhs, mut rhs, mut worst) = (0.0, 0.0, 0.0f64);
        for i in 0..tr.angle.len() {
            let phi = tr.angle[i];
            let power = tr.mesh_friction_torque[i] * inputs.omega;
            let identity = mesh.dissipation(phi, tr.contact_force[i], inputs.omega, mu0);
            worst = worst.max((power - identity).abs());
            lhs += power;
            rhs += identity;
            assert!(tr.mesh_friction_torque[i] >= 0.0);
        }
        let scale = rhs / tr.angle.len() as f64;
        eprintln!(
            "helix {}: mean M_EHL omega {} W, mean sum mu F v_s {} W, worst sample {worst} W",
            pump.gears.helix_angle_deg,
            lhs / tr.angle.len() as f64,
            scale
        );
        assert!(scale > 1.0, "{scale}");
        assert!((lhs - rhs).abs() < 1e-4 * rhs.abs());
        assert!(worst < 1e-3 * scale, "{worst} vs {scale}");
    }
}

/// `gears.flank_roughness_um` acts through Benedict & Kelley's roughness factor
/// C_R = 50 / (50 - S), S the rms roughness in micro-inch (25.4 nm): every contact's
/// friction coefficient off the clamp is C_R times the smooth flanks' one, so the power the
/// contact friction dissipates over a mesh cycle is C_R times as large, less only where the
/// coefficient is at its clamp (`MAX_FRICTION_COEFFICIENT`, near the pitch point where the
/// sliding and with it the dissipation vanish). The default (0) is the smooth flanks' model
/// exactly.
#[test]
fn flank_roughness_scales_the_contact_friction_by_benedict_kelleys_factor() {
    let smooth = PumpDefinition::reference();
    assert_eq!(smooth.gears.flank_roughness_um, 0.0);
    let mut rough = smooth.clone();
    rough.gears.flank_roughness_um = 0.4;
    // The estimate, by hand: 0.4 um = 15.75 micro-inch.
    let c_r: f64 = 50.0 / (50.0 - 0.4e-6 / 25.4e-9);
    assert!((c_r - 1.4598).abs() < 1e-4, "{c_r}");
    let text = gearpump::config::REFERENCE_PUMP_TOML
        .replace("[gears]", "[gears]\nflank_roughness_um = 0.4");
    assert_eq!(PumpDefinition::from_toml_str(&text).unwrap(), rough);
    let (mesh_smooth, mesh_rough) = (
        MeshFriction::new(&smooth).unwrap(),
        MeshFriction::new(&rough).unwrap(),
    );
    let pitch = TAU / smooth.gears.teeth as f64;
    // The reference point: 1500 rev/min, a transverse contact force of 2 kN, Table 4's oil.
    let (omega, f_t, viscosity) = (157.08, 2000.0, 0.03763);
    let (mut p_smooth, mut p_rough) = (0.0, 0.0);
    for i in 0..400 {
        let phi = i as f64 * pitch / 400.0;
        p_smooth += mesh_smooth.dissipation(phi, f_t, omega, viscosity);
        p_rough += mesh_rough.dissipation(phi, f_t, omega, viscosity);
    }
    let ratio = p_rough / p_smooth;
    eprintln!(
        "mean contact dissipation {:.3} W smooth, {:.3} W at 0.4 um: ratio {ratio:.4}, C_R {c_r:.4}",
        p_smooth / 400.0,
        p_rough / 400.0
    );
    assert!(
        ratio <= c_r * (1.0 + 1e-12) && ratio >= c_r * 0.995,
        "{ratio} against C_R = {c_r}"
    );
}
