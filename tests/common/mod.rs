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

/// GearPump.fmu of the reference pump, packaged once per test process from the release
/// cdylib (`cargo test --release` builds it) into a directory of this process.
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

fn fmu_dir() -> std::path::PathBuf {
    std::env::temp_dir().join(format!("gearpump-test-fmus-{}", std::process::id()))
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
