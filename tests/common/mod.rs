//! Shared test fixtures.
//!
//! `ideal_pump_tables` is an analytic test model of a displacement machine (in the spirit of
//! diffsol's test models): every chamber's volume follows V = V_min + dV (1 - cos theta)/2
//! over its own phase theta, it opens smoothly to the inlet while it grows and to the outlet
//! while it shrinks, and it is sealed around its largest volume. Its displacement is exactly
//! 2 z dV and its pressure moments satisfy virtual work exactly (M = -dV/dphi), so the
//! hydraulic network and the solver can be checked against closed-form answers
//! independently of the gear geometry.
#![allow(dead_code)]

pub mod c_master;
pub mod log_capture;

use gearpump::geometry::*;
use std::f64::consts::{PI, TAU};

pub fn ideal_pump_tables(
    teeth: usize,
    samples: usize,
    dv: f64,
    v_min: f64,
    port_area: f64,
    tip_gap: f64,
) -> SurfaceTables {
    let dphi = TAU / samples as f64;
    let n = samples;
    let phase = |i: usize| i as f64 * dphi;
    let volume: Vec<f64> = (0..n)
        .map(|i| v_min + dv * (1.0 - phase(i).cos()) / 2.0)
        .collect();
    let dvol: Vec<f64> = (0..n).map(|i| dv * phase(i).sin() / 2.0).collect();
    // The opening area follows |sin theta| like the rate of volume change, so the port
    // velocity stays bounded: inlet while growing (0, pi), outlet while shrinking (pi, 2 pi).
    let inlet: Vec<f64> = (0..n)
        .map(|i| {
            if phase(i) < PI {
                port_area * phase(i).sin()
            } else {
                0.0
            }
        })
        .collect();
    let outlet: Vec<f64> = (0..n)
        .map(|i| {
            if phase(i) > PI {
                -port_area * phase(i).sin()
            } else {
                0.0
            }
        })
        .collect();
    let dh = |a: &Vec<f64>| {
        PeriodicTable::new(
            a.iter()
                .map(|&x| if x > 0.0 { 2e-3 } else { 0.0 })
                .collect(),
        )
    };
    // A tip gap all round: every tooth leaks to the chamber behind it.
    let sealed = vec![1e-3; n];
    let zeros = PeriodicTable::zeros(n);
    let load = |moment: Vec<f64>| LoadCoefficients {
        force_x: zeros.clone(),
        force_y: zeros.clone(),
        moment: PeriodicTable::new(moment),
        force_axial: zeros.clone(),
    };
    let minus_dv: Vec<f64> = dvol.iter().map(|d| -d).collect();
    let chamber = |on_drive: Vec<f64>, on_driven: Vec<f64>| ChamberTables {
        volume: PeriodicTable::new(volume.clone()),
        dvolume_dphi: PeriodicTable::new(dvol.clone()),
        inlet: OrificeTable {
            area: PeriodicTable::new(inlet.clone()),
            hydraulic_diameter: dh(&inlet),
        },
        outlet: OrificeTable {
            area: PeriodicTable::new(outlet.clone()),
            hydraulic_diameter: dh(&outlet),
        },
        grooves: vec![],
        tip_gap: PeriodicTable::new(vec![tip_gap; n]),
        tip_sealing_length: PeriodicTable::new(sealed.clone()),
        load_on_drive: load(on_drive),
        load_on_driven: load(on_driven),
    };
    SurfaceTables {
        dphi,
        summary: GearPairSummary {
            teeth,
            face_width_m: 0.02,
            center_distance_m: 0.04,
            tip_radius_m: 0.024,
            root_radius_m: 0.016,
            base_radius_m: 0.018,
            working_pitch_radius_m: 0.02,
            working_pressure_angle_rad: 0.4,
            transverse_contact_ratio: 1.2,
            overlap_ratio: 0.0,
            bore_radius_m: 0.02402,
            helix_shift_rad: 0.0,
            driven_rotation_offset_rad: 0.0,
            backlash_m: 0.0,
        },
        // T = sum p (M_G - M_N) = -sum p dV/dphi: drive chambers push G, driven chambers N.
        drive: chamber(minus_dv.clone(), vec![0.0; n]),
        driven: chamber(vec![0.0; n], dvol.clone()),
        mesh: vec![],
        inlet_load_on_drive: load(vec![0.0; n]),
        inlet_load_on_driven: load(vec![0.0; n]),
        outlet_load_on_drive: load(vec![0.0; n]),
        outlet_load_on_driven: load(vec![0.0; n]),
        leakage: LeakageGeometry {
            tip_land_width: 1e-3,
            side_slices_width_over_length: 1.5,
            radial_width_over_length: 1.5,
        },
        displacement_m3: 2.0 * teeth as f64 * dv,
    }
}

/// The reference pump's surface tables at the default table step, built once per test
/// process.
pub fn reference_tables() -> std::sync::Arc<SurfaceTables> {
    static TABLES: std::sync::OnceLock<std::sync::Arc<SurfaceTables>> = std::sync::OnceLock::new();
    TABLES
        .get_or_init(|| {
            std::sync::Arc::new(
                build_tables(
                    &gearpump::PumpDefinition::reference(),
                    gearpump::model::ModelParameters::default().table_step,
                )
                .unwrap(),
            )
        })
        .clone()
}

/// GearPump.fmu of the reference pump, packaged once per test process from the release
/// cdylib (`cargo test --release` builds it) into a directory of this test binary (see
/// `fmu_dir`).
pub fn pump_fmu() -> &'static std::path::PathBuf {
    static FMU: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    FMU.get_or_init(|| {
        gearpump::fmu::package_pump_fmu(
            &gearpump::PumpDefinition::reference(),
            &release_library(),
            &fmu_dir(),
        )
        .unwrap()
    })
}

/// DeliveryLine.fmu, packaged once per test process from the same cdylib.
pub fn line_fmu() -> &'static std::path::PathBuf {
    static FMU: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    FMU.get_or_init(|| gearpump::fmu::package_line_fmu(&release_library(), &fmu_dir()).unwrap())
}

fn release_library() -> std::path::PathBuf {
    gearpump::fmu::default_library()
        .expect("target/release/libgearpump.so (cargo test --release builds it)")
}

/// The FMUs' directory: in the target directory's scratch space for integration tests
/// (cargo's CARGO_TARGET_TMPDIR), one per test binary, rewritten by every run: a static
/// lives for the whole process and is never dropped, so a temporary directory of the
/// system would be left behind by every run.
fn fmu_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("test-fmus-{}", env!("CARGO_CRATE_NAME")))
}

/// A Co-Simulation instance of `import` (logging on), its experiment set up at t = 0, the
/// inputs inlet.p, outlet.p and shaft.w set to `inputs`, and initialised.
pub fn started(
    import: &fmi::fmi2::import::Fmi2Import,
    name: &str,
    inputs: gearpump::model::Inputs,
) -> fmi::fmi2::instance::InstanceCS {
    use fmi::fmi2::instance::Common;
    use gearpump::variables::vr;
    let mut inst = import.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
        &[inputs.p_inlet, inputs.p_outlet, inputs.omega],
    )
    .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// The callbacks a master passes through the raw binding: the `fmi` crate's logger, no
/// allocator (FMI 2.0 lets the FMU use its own), no environment.
pub fn raw_callbacks() -> fmi::fmi2::binding::fmi2CallbackFunctions {
    fmi::fmi2::binding::fmi2CallbackFunctions {
        logger: Some(fmi::fmi2::binding::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// A pump file's gear pair in the transverse section, from the pump file by the
/// textbook involute relations (ISO 21771), independent of `gearpump::geometry`.
pub struct Involute {
    /// Reference, base, root and tip radii \[m\].
    pub r: f64,
    pub r_b: f64,
    pub r_f: f64,
    pub r_a: f64,
    /// Transverse pressure angle at the reference circle and the arc tooth thickness there.
    pub alpha_t: f64,
    pub s_t: f64,
}

pub fn inv(a: f64) -> f64 {
    a.tan() - a
}

impl Involute {
    pub fn of(pump: &gearpump::PumpDefinition) -> Self {
        let g = &pump.gears;
        let (m_n, beta) = (g.normal_module_mm * 1e-3, g.helix_angle_deg.to_radians());
        let alpha_n = g.normal_pressure_angle_deg.to_radians();
        let z = g.teeth as f64;
        let m_t = m_n / beta.cos();
        let alpha_t = (alpha_n.tan() / beta.cos()).atan();
        let r = z * m_t / 2.0;
        let r_b = r * alpha_t.cos();
        let x = g.profile_shift;
        // Zero-backlash centre distance of two equal gears with shift x each.
        let inv_w = inv(alpha_t) + 2.0 * (2.0 * x) * alpha_n.tan() / (2.0 * z);
        let (mut alpha_w, mut step) = (alpha_t, 1.0f64);
        while step.abs() > 1e-15 {
            step = (inv(alpha_w) - inv_w) / alpha_w.tan().powi(2);
            alpha_w -= step;
        }
        let a = 2.0 * r_b / alpha_w.cos();
        let r_f = r - (g.dedendum_coefficient - x) * m_n;
        // ISO 21771 tip shortening k m_n = a - a_d - (x1 + x2) m_n (negative).
        let k = (a - 2.0 * r) / m_n - 2.0 * x;
        let r_a = r + (g.addendum_coefficient + x + k) * m_n;
        let s_t = m_t * (std::f64::consts::FRAC_PI_2 + 2.0 * x * alpha_n.tan());
        Self {
            r,
            r_b,
            r_f,
            r_a,
            alpha_t,
            s_t,
        }
    }

    /// Arc tooth thickness at radius `rr`: the involute's, and below the base circle a
    /// radial flank (the base circle's angular thickness) in place of the fillet.
    pub fn thickness(&self, rr: f64) -> f64 {
        let rr_inv = rr.max(self.r_b);
        let alpha = (self.r_b / rr_inv).acos();
        2.0 * rr * (self.s_t / (2.0 * self.r) + inv(self.alpha_t) - inv(alpha))
    }

    /// Tooth area of the transverse section, the integral of the arc thickness over the
    /// tooth height (midpoint rule, 2000 strips).
    pub fn tooth_area(&self) -> f64 {
        let n = 2000;
        let dr = (self.r_a - self.r_f) / n as f64;
        (0..n)
            .map(|i| self.thickness(self.r_f + (i as f64 + 0.5) * dr) * dr)
            .sum()
    }
}

/// Run `f` in a thread; fail if it has not returned after `seconds`.
pub fn within<T: Send + 'static>(
    seconds: u64,
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(std::time::Duration::from_secs(seconds)) {
        Ok(v) => v,
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
            panic!("{what} failed (its panic is printed above)")
        }
        Err(_) => panic!("{what} did not return within {seconds} s (hang)"),
    }
}

/// The leakage paths, Poiseuille b h^3 dp / (12 mu l) over plane gaps, from the pump file
/// and the involute (tests/common): the side gap across each tooth over both plates (the
/// pump file's slices of the tooth height), the radial gap from each chamber's root land
/// to the shaft drain; and the Couette flow b h u_t / 2 of a covered tip.
pub struct Gaps {
    /// Side conductance of one tooth and radial conductance of one chamber [m3/s/Pa].
    pub side: f64,
    pub radial: f64,
    /// Couette flow of one covered tip per unit tip speed \[m2\].
    pub couette_per_speed: f64,
    pub tip_radius: f64,
    pub drain_pressure: f64,
    pub teeth: usize,
}

impl Gaps {
    pub fn of(pump: &gearpump::PumpDefinition) -> Self {
        let inv = Involute::of(pump);
        let (h_l, h_t) = (
            pump.housing.lateral_gap_um * 1e-6,
            pump.housing.tip_gap_um * 1e-6,
        );
        let mu = pump.fluid.viscosity_pa_s;
        let g = &pump.gears;
        let n_slices = pump.leakage.side_slices as usize;
        let dr = (inv.r_a - inv.r_f) / n_slices as f64;
        let side_b_over_l: f64 = (0..n_slices)
            .map(|i| dr / inv.thickness(inv.r_f + (i as f64 + 0.5) * dr))
            .sum();
        // Root land: the space width on the root circle, the pitch arc less the tooth
        // (the profile's documented radial flank below the base circle; a rack-generated
        // fillet would leave only the cutter's tip flat, (p_t / 2 - 2 h_f* m_n tan
        // alpha_t) r_f / r, 0.57 of it on the reference pump).
        let root_land = inv.r_f * std::f64::consts::TAU / g.teeth as f64 - inv.thickness(inv.r_f);
        let shaft_r = pump.housing.shaft_diameter_mm * 1e-3 / 2.0;
        Self {
            side: 2.0 * side_b_over_l * h_l.powi(3) / (12.0 * mu),
            radial: 2.0 * root_land / (inv.r_f - shaft_r) * h_l.powi(3) / (12.0 * mu),
            couette_per_speed: g.face_width_mm * 1e-3 * h_t / 2.0,
            tip_radius: inv.r_a,
            drain_pressure: pump.leakage.drain_pressure_bar * 1e5,
            teeth: g.teeth as usize,
        }
    }

    /// Side (sum of |Q| over the teeth) and radial (net) leakage at chamber pressures `p`
    /// (G's chambers, then N's; tooth k between chambers k and k + 1).
    pub fn at(&self, p: &[f64]) -> (f64, f64) {
        let z = self.teeth;
        let (mut side, mut radial) = (0.0, 0.0);
        for gear in 0..2 {
            for k in 0..z {
                let (a, c) = (p[gear * z + k], p[gear * z + (k + 1) % z]);
                side += self.side * (a - c).abs();
                radial += self.radial * (a - self.drain_pressure);
            }
        }
        (side, radial)
    }
}

/// Volumetric efficiency from the balance of one chamber's cycle: it fills with V_max at
/// the inlet density, brings V_min back at the outlet density and delivers the rest at the
/// outlet density, so 1 - V_max / (V_max - V_min) (1 - rho_in / rho_out) of the swept volume
/// arrives (the mixture's density by hand: liquid with beta = beta_0 + K (p - p_ref), air
/// polytropic, n = 1.4); less the Couette flow b h u_t / 2 that each gear's covered tips
/// carry back to the inlet, and the drain flow. The pressure-driven tip and side flows
/// inside the sealed arc fill the chambers ahead of the outlet (what they bring, the outlet
/// no longer has to compress) rather than reach the inlet: at running speed a chamber
/// needs V / beta dp/dt, as much as the tip passes, so the sealed chambers' pressure rises
/// steeply near the outlet and the flow that reaches the inlet is small.
/// `drain`: the drain flow [m3/s] (from `Gaps::at`). Returns (eta_v, compression,
/// Couette / (D n), drain / (D n)), D the chamber displacement of `tables`.
pub fn balance(
    pump: &gearpump::PumpDefinition,
    tables: &SurfaceTables,
    gaps: &Gaps,
    omega: f64,
    p_inlet: f64,
    p_outlet: f64,
    drain: f64,
) -> (f64, f64, f64, f64) {
    let f = &pump.fluid;
    let p_ref = 101_325.0;
    let (beta0, kl, alpha0) = (
        f.bulk_modulus_bar * 1e5,
        f.bulk_modulus_pressure_coefficient,
        f.air_volume_fraction,
    );
    let v = |p: f64| {
        let liquid = (1.0 + kl * (p - p_ref) / beta0).powf(-1.0 / kl);
        (1.0 - alpha0) * liquid + alpha0 * (p_ref / p).powf(1.0 / 1.4)
    };
    let chamber = &tables.drive;
    let (v_max, v_min) = (chamber.volume.max(), chamber.volume.min());
    let compression = v_max / (v_max - v_min) * (1.0 - v(p_outlet) / v(p_inlet));
    let couette = 2.0 * gaps.couette_per_speed * omega * gaps.tip_radius;
    let q_th = tables.displacement_m3 * omega / TAU;
    let (c, d) = (couette / q_th, drain / q_th);
    (1.0 - compression - c - d, compression, c, d)
}

/// The first step at which two runs (each step's outputs as bit patterns) differ, and how
/// many of the outputs differ there.
pub fn first_difference(a: &[Vec<u64>], b: &[Vec<u64>]) -> Option<(usize, usize)> {
    a.iter().zip(b).enumerate().find_map(|(k, (x, y))| {
        let n = x.iter().zip(y).filter(|(p, q)| p != q).count();
        (n > 0).then_some((k, n))
    })
}

/// The value references of every Real output of the reference GearPump.
pub fn real_outputs() -> Vec<u32> {
    use gearpump::variables::{pump_model_info, Causality, VarType};
    pump_model_info(&gearpump::PumpDefinition::reference())
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}
