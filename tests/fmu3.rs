//! The FMI 3.0 FMUs (GearPump-fmi3.fmu, DeliveryLine-fmi3.fmu) as importers see them:
//!
//! * the `fmi` crate's FMI 3.0 import (a second importer besides fmpy, fmpy_tests/
//!   test_fmu3.py) runs the pump and the line; their outputs equal those of the FMI 2.0 FMUs
//!   bit for bit on the same communication grid, the chamber pressures read as one array;
//! * a C master (tests/c_master/master3.c) through the raw fmi3 functions under valgrind:
//!   no invalid access, nothing definitely lost, the FMU-state continuations equal, and the
//!   misuse calls of the state machine refused with fmi3Error and a log line;
//! * the library exports every fmi3 function by name, and the committed FMI 3 descriptions
//!   and the variable tables of docs/fmi3.md are what the code generates.

mod common;

use common::c_master;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use gearpump::fmi3::catalogue::{vr_of, Catalogue3};
use gearpump::fmu::{
    default_library, line_model_description3, package_line_fmu_as, package_pump_fmu_as,
    pump_model_description3, FmiVersion, COMMITTED_DESCRIPTION3, COMMITTED_LINE_DESCRIPTION3,
};
use gearpump::variables::{line_model_info, line_vr, pump_model_info, vr, VarType};
use gearpump::PumpDefinition;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const H: f64 = 1e-4;
const P_IN: f64 = 1.12e5;
const P_OUT: f64 = 200e5;
const OMEGA: f64 = 1500.0 * std::f64::consts::TAU / 60.0;

struct Fmus {
    dir: PathBuf,
    pump2: PathBuf,
    pump3: PathBuf,
    line2: PathBuf,
    line3: PathBuf,
}

/// The four FMUs of the reference pump, packaged once per test process.
fn fmus() -> &'static Fmus {
    static FMUS: OnceLock<Fmus> = OnceLock::new();
    FMUS.get_or_init(|| {
        let lib = default_library().expect("target/release/libgearpump.so (cargo test --release)");
        let dir = std::env::temp_dir().join(format!("gearpump-fmi3-{}", std::process::id()));
        let pump = PumpDefinition::reference();
        Fmus {
            pump2: package_pump_fmu_as(FmiVersion::Fmi2, &pump, &lib, &dir).unwrap(),
            pump3: package_pump_fmu_as(FmiVersion::Fmi3, &pump, &lib, &dir).unwrap(),
            line2: package_line_fmu_as(FmiVersion::Fmi2, &lib, &dir).unwrap(),
            line3: package_line_fmu_as(FmiVersion::Fmi3, &lib, &dir).unwrap(),
            dir,
        }
    })
}

/// The FMI 2 pump through the `fmi` crate: per step outlet.Q, shaft.tau, Q_mean, pG[1..z],
/// revolutions.
fn run_fmi2_pump(steps: usize, z: usize) -> Vec<Vec<u64>> {
    use fmi::fmi2::instance::{CoSimulation as _, Common as _};
    let import: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(&fmus().pump2).unwrap();
    let mut inst = import.instantiate_cs("fmi2", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
        &[P_IN, P_OUT, OMEGA],
    )
    .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut rows = Vec::new();
    let mut t = 0.0;
    let mut scalars: Vec<u32> = vec![vr::OUTLET_Q, vr::SHAFT_TAU, vr::Q_MEAN];
    scalars.extend((0..z as u32).map(|k| vr::PG0 + k));
    for _ in 0..steps {
        inst.do_step(t, H, true).unwrap();
        t += H;
        let mut v = vec![0.0; scalars.len()];
        inst.get_real(&scalars, &mut v).unwrap();
        let mut n = [0];
        inst.get_integer(&[vr::REVOLUTIONS], &mut n).unwrap();
        let mut row: Vec<u64> = v.iter().map(|x| x.to_bits()).collect();
        row.push(n[0] as u64);
        rows.push(row);
    }
    rows
}

/// The same run of the FMI 3 pump: the chamber pressures as the array pG, the count as a
/// UInt64.
fn run_fmi3_pump(steps: usize, z: usize) -> Vec<Vec<u64>> {
    let import: Fmi3Import = fmi::import::from_path(&fmus().pump3).unwrap();
    assert_eq!(import.model_description().fmi_version, "3.0");
    let mut inst = import
        .instantiate_cs("fmi3", false, true, false, false, &[])
        .unwrap();
    inst.set_float64(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
        &[P_IN, P_OUT, OMEGA],
    )
    .unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut rows = Vec::new();
    let mut t = 0.0;
    let (mut event, mut stop, mut early, mut reached) = (true, true, true, -1.0);
    for _ in 0..steps {
        inst.do_step(t, H, true, &mut event, &mut stop, &mut early, &mut reached)
            .unwrap();
        assert!(!event && !stop && !early);
        t += H;
        assert!(
            (reached - t).abs() < 1e-12,
            "lastSuccessfulTime {reached} at {t}"
        );
        let mut v = vec![0.0; 3];
        inst.get_float64(&[vr::OUTLET_Q, vr::SHAFT_TAU, vr::Q_MEAN], &mut v)
            .unwrap();
        let mut p = vec![0.0; z];
        inst.get_float64(&[vr::PG0], &mut p).unwrap();
        let mut n = [0u64];
        inst.get_uint64(&[vr_of(VarType::Integer, vr::REVOLUTIONS)], &mut n)
            .unwrap();
        let mut row: Vec<u64> = v.iter().chain(&p).map(|x| x.to_bits()).collect();
        row.push(n[0]);
        rows.push(row);
    }
    // The array read with a wrong number of values is refused.
    let mut short = vec![0.0; z - 1];
    assert!(inst.get_float64(&[vr::PG0], &mut short).is_err());
    inst.terminate().unwrap();
    rows
}

/// 0.05 s at the reference point (1500 rev/min, 200 bar): 500 steps, more than one
/// revolution (the per-revolution Q_mean and the count become non-zero).
#[test]
fn the_fmi3_pump_equals_the_fmi2_pump_bit_for_bit_on_the_same_grid() {
    let z = PumpDefinition::reference().gears.teeth as usize;
    let steps = 500;
    let two = run_fmi2_pump(steps, z);
    let three = run_fmi3_pump(steps, z);
    assert_eq!(two.len(), three.len());
    for (k, (a, b)) in two.iter().zip(&three).enumerate() {
        assert_eq!(a, b, "step {k}: FMI 2 and FMI 3 outputs differ");
    }
    let last = two.last().unwrap();
    assert!(last[z + 3] >= 1, "no revolution completed");
    assert!(f64::from_bits(last[2]) > 0.0, "Q_mean");
}

#[test]
fn the_fmi3_line_equals_the_fmi2_line_bit_for_bit() {
    use fmi::fmi2::instance::{CoSimulation as _, Common as _};
    let outputs = [line_vr::PUMP_P, line_vr::TAP_P, line_vr::ORIFICE_Q];
    let inputs = [line_vr::PUMP_Q, line_vr::TANK_P];
    let values = [7.0e-4, 1.0e5];
    let steps = 200;
    let i2: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(&fmus().line2).unwrap();
    let mut a = i2.instantiate_cs("line2", false, true).unwrap();
    a.setup_experiment(None, 0.0, None).unwrap();
    a.set_real(&inputs, &values).unwrap();
    a.enter_initialization_mode().unwrap();
    a.exit_initialization_mode().unwrap();
    let i3: Fmi3Import = fmi::import::from_path(&fmus().line3).unwrap();
    let mut b = i3
        .instantiate_cs("line3", false, true, false, false, &[])
        .unwrap();
    b.set_float64(&inputs, &values).unwrap();
    b.enter_initialization_mode(None, 0.0, None).unwrap();
    b.exit_initialization_mode().unwrap();
    let (mut e, mut s, mut r, mut l) = (false, false, false, 0.0);
    let mut t = 0.0;
    for k in 0..steps {
        a.do_step(t, H, true).unwrap();
        b.do_step(t, H, true, &mut e, &mut s, &mut r, &mut l)
            .unwrap();
        t += H;
        let (mut x, mut y) = ([0.0; 3], [0.0; 3]);
        a.get_real(&outputs, &mut x).unwrap();
        b.get_float64(&outputs, &mut y).unwrap();
        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "step {k}");
        assert!(y.iter().all(|v| v.is_finite()));
    }
}

/// Every function of fmi3Functions.h, resolved by name in the packaged library.
#[test]
fn the_packaged_fmi3_library_exports_every_fmi3_function() {
    let header = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c_master/fmi3_functions.txt");
    let names = std::fs::read_to_string(&header).unwrap();
    let names: Vec<&str> = names.split_whitespace().collect();
    assert_eq!(
        names.len(),
        75,
        "{} lists the 75 functions",
        header.display()
    );
    let so = unzipped(&fmus().pump3, "symbols").join("binaries/x86_64-linux/GearPump.so");
    let lib = unsafe { libloading::Library::new(&so) }.unwrap();
    let missing: Vec<&str> = names
        .iter()
        .filter(|n| unsafe { lib.get::<*const ()>(n.as_bytes()) }.is_err())
        .copied()
        .collect();
    assert!(missing.is_empty(), "not exported: {missing:?}");
    let version: libloading::Symbol<extern "C" fn() -> *const std::ffi::c_char> =
        unsafe { lib.get(b"fmi3GetVersion") }.unwrap();
    assert_eq!(
        unsafe { std::ffi::CStr::from_ptr(version()) }
            .to_str()
            .unwrap(),
        "3.0"
    );
}

fn unzipped(fmu: &Path, tag: &str) -> PathBuf {
    let out = fmus().dir.join(format!("unzipped-{tag}"));
    zip::ZipArchive::new(std::fs::File::open(fmu).unwrap())
        .unwrap()
        .extract(&out)
        .unwrap();
    out
}

#[test]
fn a_c_master_runs_both_fmi3_fmus_clean_under_valgrind() {
    let dir = unzipped(&fmus().pump3, "valgrind");
    let so = dir.join("binaries/x86_64-linux/GearPump.so");
    let exe = c_master::build(&dir, "master3.c", "master3");
    let pump = pump_model_info(&PumpDefinition::reference());
    let z = PumpDefinition::reference().gears.teeth;
    let table_step = gearpump::variables::PUMP_PARAMETERS
        .iter()
        .find(|p| p.name == "solver.table_step")
        .expect("the table step is an FMU parameter")
        .vr;
    // FMI 3.0: resourcePath is the directory's path with a trailing separator.
    let resources = format!("{}/", dir.join("resources").display());
    let mut args: Vec<String> = vec![
        so.display().to_string(),
        pump.guid.clone(),
        resources,
        line_model_info().guid,
    ];
    args.extend(
        [
            vr::OUTLET_Q,
            vr::PG0,
            z,
            vr_of(VarType::Integer, vr::REVOLUTIONS),
            vr_of(VarType::Boolean, vr::FLOWS_WINDOWED),
            vr_of(VarType::String, vr::PUMP_FILE),
            table_step,
            line_vr::PUMP_P,
        ]
        .map(|x| x.to_string()),
    );
    let (stdout, stderr) = c_master::run_under_valgrind(&exe, args);
    assert!(stdout.contains("pump: output") && stdout.contains("continuations equal"));
    assert!(stdout.contains("line: output"));
    // The refusals named what was wrong.
    for fragment in [
        "fmi3GetFloat64: nValues = 2, but the 1 value reference(s) have 1 value(s)",
        "fmi3DoStep: lastSuccessfulTime is NULL",
        "fmi3EnterInitializationMode: not allowed in state",
        "fmi3EnterStepMode: this FMU has no event mode",
        "is `outlet.Q`, of type Float64, not UInt64",
    ] {
        assert!(stderr.contains(fragment), "no log line with `{fragment}`");
    }
}

fn committed(path: &str, generated: &str, bless: &str) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let text = std::fs::read_to_string(&file).unwrap_or_default();
    if text != generated && std::env::var_os("GEARPUMP_BLESS").is_some() {
        // Blessing rewrites the file and still fails this run: a drift is never green.
        std::fs::write(&file, generated).unwrap();
        panic!("{path} regenerated from the code: review the diff and run the test again");
    }
    assert!(
        text == generated,
        "{path} differs from what the code generates: regenerate it with `{bless}`"
    );
}

#[test]
fn committed_fmi3_descriptions_are_what_the_code_generates() {
    let bless = "GEARPUMP_BLESS=1 cargo test --release --test fmu3 committed";
    committed(
        COMMITTED_DESCRIPTION3,
        &pump_model_description3(&PumpDefinition::reference()),
        bless,
    );
    committed(
        COMMITTED_LINE_DESCRIPTION3,
        &line_model_description3(),
        bless,
    );
}

/// docs/fmi3.md's variable tables are the catalogue's FMI 3 view, printed.
#[test]
fn docs_fmi3_variable_tables_are_generated_from_the_catalogue() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/fmi3.md");
    let mut doc = std::fs::read_to_string(&path).unwrap();
    let original = doc.clone();
    for (model, info) in [
        ("GearPump", pump_model_info(&PumpDefinition::reference())),
        ("DeliveryLine", line_model_info()),
    ] {
        let begin = format!("<!-- {model} FMI 3 variables: generated from the catalogue -->\n");
        let end = format!("<!-- end of the {model} FMI 3 variables -->\n");
        let table = gearpump::fmi3::catalogue::markdown(&Catalogue3::of(&info));
        let (before, rest) = doc
            .split_once(&begin)
            .unwrap_or_else(|| panic!("docs/fmi3.md has the marker {begin}"));
        let (_, after) = rest
            .split_once(&end)
            .unwrap_or_else(|| panic!("docs/fmi3.md has the marker {end}"));
        doc = format!("{before}{begin}{table}{end}{after}");
    }
    if doc != original && std::env::var_os("GEARPUMP_BLESS").is_some() {
        std::fs::write(&path, &doc).unwrap();
        panic!("docs/fmi3.md's variable tables regenerated: review the diff and run again");
    }
    assert!(
        doc == original,
        "docs/fmi3.md's variable tables differ from the catalogue: regenerate them with \
         `GEARPUMP_BLESS=1 cargo test --release --test fmu3 docs`"
    );
}

// ---- FMU states through the raw fmi3 functions (docs/fmu-states.md) -------------------------

use fmi::fmi3::binding as b3;

/// Log lines of the raw FMI 3 instances below, by instance environment (its name).
static LOG3: std::sync::Mutex<Vec<(String, String)>> = std::sync::Mutex::new(Vec::new());

unsafe extern "C" fn log3(
    env: *mut std::ffi::c_void,
    _: b3::fmi3Status,
    _: b3::fmi3String,
    m: b3::fmi3String,
) {
    let name = unsafe { std::ffi::CStr::from_ptr(env as *const std::ffi::c_char) };
    let m = unsafe { std::ffi::CStr::from_ptr(m) };
    LOG3.lock().unwrap().push((
        name.to_string_lossy().into_owned(),
        m.to_string_lossy().into_owned(),
    ));
}

/// A GearPump instance through the raw fmi3 functions (the `fmi` crate's FMI 3 import has no
/// FMU-state calls).
struct Raw3<'a> {
    b: &'a b3::Fmi3Binding,
    c: b3::fmi3Instance,
    _name: std::ffi::CString,
    outputs: Vec<(u32, usize)>,
}

const OK3: b3::fmi3Status = b3::fmi3Status_fmi3OK;
const ERROR3: b3::fmi3Status = b3::fmi3Status_fmi3Error;

impl<'a> Raw3<'a> {
    /// Instantiated and initialised at shaft.w = `w`.
    fn started(b: &'a b3::Fmi3Binding, resources: &str, name: &str, w: f64) -> Self {
        let pump = PumpDefinition::reference();
        let info = pump_model_info(&pump);
        let outputs = Catalogue3::of(&info)
            .variables
            .iter()
            .filter(|v| v.causality() == gearpump::variables::Causality::Output)
            .filter(|v| v.ty == gearpump::fmi3::catalogue::Type3::Float64)
            .map(|v| (v.vr, v.size()))
            .collect();
        let n = std::ffi::CString::new(name).unwrap();
        let token = std::ffi::CString::new(info.guid).unwrap();
        let res = std::ffi::CString::new(resources).unwrap();
        let c = unsafe {
            b.fmi3InstantiateCoSimulation(
                n.as_ptr(),
                token.as_ptr(),
                res.as_ptr(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                n.as_ptr() as *mut _,
                Some(log3),
                None,
            )
        };
        assert!(!c.is_null(), "{name}: fmi3InstantiateCoSimulation");
        let raw = Raw3 {
            b,
            c,
            _name: n,
            outputs,
        };
        unsafe {
            assert_eq!(
                b.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK3
            );
            assert_eq!(b.fmi3SetFloat64(c, &vr::SHAFT_W, 1, &w, 1), OK3);
            assert_eq!(b.fmi3ExitInitializationMode(c), OK3);
        }
        raw
    }

    /// `n` steps of H from step `k0`, `each` before every step; the bits of every Float64
    /// output after each.
    fn run(&mut self, k0: usize, n: usize, mut each: impl FnMut(&mut Self)) -> Vec<Vec<u64>> {
        (k0..k0 + n)
            .map(|k| {
                each(self);
                let (mut e, mut s, mut r, mut t) = (false, false, false, 0.0);
                let st = unsafe {
                    self.b.fmi3DoStep(
                        self.c,
                        k as f64 * H,
                        H,
                        true,
                        &mut e,
                        &mut s,
                        &mut r,
                        &mut t,
                    )
                };
                assert_eq!(st, OK3, "fmi3DoStep at step {k}");
                let mut bits = Vec::new();
                for &(vr, size) in &self.outputs {
                    let mut v = vec![0.0; size];
                    let st = unsafe { self.b.fmi3GetFloat64(self.c, &vr, 1, v.as_mut_ptr(), size) };
                    assert_eq!(st, OK3);
                    bits.extend(v.iter().map(|x| x.to_bits()));
                }
                bits
            })
            .collect()
    }

    fn get(&mut self, state: &mut b3::fmi3FMUState) -> b3::fmi3Status {
        unsafe { self.b.fmi3GetFMUState(self.c, state) }
    }

    fn set(&mut self, state: b3::fmi3FMUState) -> b3::fmi3Status {
        unsafe { self.b.fmi3SetFMUState(self.c, state) }
    }

    fn bytes(&mut self, state: b3::fmi3FMUState) -> Vec<u8> {
        let mut n = 0;
        assert_eq!(
            unsafe { self.b.fmi3SerializedFMUStateSize(self.c, state, &mut n) },
            OK3
        );
        let mut bytes = vec![0u8; n];
        let st = unsafe {
            self.b
                .fmi3SerializeFMUState(self.c, state, bytes.as_mut_ptr(), n)
        };
        assert_eq!(st, OK3);
        bytes
    }

    fn restored_from(&mut self, bytes: &[u8]) -> Result<b3::fmi3FMUState, b3::fmi3Status> {
        let mut s = std::ptr::null_mut();
        match unsafe {
            self.b
                .fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        } {
            OK3 => Ok(s),
            st => Err(st),
        }
    }
}

impl Drop for Raw3<'_> {
    fn drop(&mut self) {
        // Frees the states left (fmi3FreeInstance frees what the importer did not).
        unsafe { self.b.fmi3FreeInstance(self.c) };
    }
}

/// The guarantees of FMI 2's states (tests/fmu_states.rs) through fmi3GetFMUState /
/// SetFMUState / Serialize / Deserialize, which share the snapshot code: a state taken right
/// after initialisation and at shaft.w = 0 restores (in memory and from bytes in a fresh
/// instance); taking and serializing a state before every step changes nothing; a rollback
/// of one step replays bit for bit; corrupted bytes and another instance's state are
/// refused, the reason named.
#[test]
fn fmi3_states_restore_at_any_instant_change_nothing_and_replay_bit_for_bit() {
    let dir = unzipped(&fmus().pump3, "states");
    let resources = format!("{}/", dir.join("resources").display());
    let import: Fmi3Import = fmi::import::from_path(&fmus().pump3).unwrap();
    let b = import.binding("GearPump").unwrap();
    // 1: a state of any instant restores.
    for (name, w) in [("fmi3-init", 157.0), ("fmi3-still", 0.0)] {
        let mut inst = Raw3::started(&b, &resources, name, w);
        let mut state = std::ptr::null_mut();
        assert_eq!(inst.get(&mut state), OK3, "{name}");
        let reference = inst.run(0, 5, |_| {});
        assert_eq!(inst.set(state), OK3, "{name}: fmi3SetFMUState");
        assert_eq!(
            inst.run(0, 5, |_| {}),
            reference,
            "{name}: after fmi3SetFMUState"
        );
        let bytes = inst.bytes(state);
        let mut fresh = Raw3::started(&b, &resources, "fmi3-fresh", 100.0);
        let copy = fresh
            .restored_from(&bytes)
            .expect("fmi3DeserializeFMUState");
        assert_eq!(fresh.set(copy), OK3);
        assert_eq!(
            fresh.run(0, 5, |_| {}),
            reference,
            "{name}: from bytes, fresh instance"
        );
    }
    // 2: taking (and serializing) a state before every step changes nothing.
    let mut plain = Raw3::started(&b, &resources, "fmi3-plain", 157.0);
    let reference = plain.run(0, 40, |_| {});
    let mut every = Raw3::started(&b, &resources, "fmi3-every", 157.0);
    let mut state = std::ptr::null_mut();
    let each = every.run(0, 40, |inst| {
        assert_eq!(inst.get(&mut state), OK3);
        let _ = inst.bytes(state);
    });
    assert!(
        each == reference,
        "a state taken before every step changed the run"
    );
    // 3: one step back replays, in memory and through bytes.
    let mut back = Raw3::started(&b, &resources, "fmi3-back", 157.0);
    back.run(0, 30, |_| {});
    let mut state = std::ptr::null_mut();
    assert_eq!(back.get(&mut state), OK3);
    let bytes = back.bytes(state);
    back.run(30, 1, |_| {});
    assert_eq!(back.set(state), OK3);
    assert!(
        back.run(30, 10, |_| {}) == reference[30..],
        "one step back, in memory"
    );
    let copy = back.restored_from(&bytes).unwrap();
    assert_eq!(back.set(copy), OK3);
    assert!(
        back.run(30, 10, |_| {}) == reference[30..],
        "one step back, through bytes"
    );
    // 4: refused with the reason named: corrupted bytes, another instance's state, NULL.
    let mut corrupt = bytes.clone();
    *corrupt.last_mut().unwrap() ^= 1;
    assert_eq!(back.restored_from(&corrupt), Err(ERROR3));
    assert_eq!(plain.set(state), ERROR3);
    assert_eq!(plain.set(std::ptr::null_mut()), ERROR3);
    let log = LOG3.lock().unwrap();
    let said = |who: &str, what: &str| log.iter().any(|(n, m)| n == who && m.contains(what));
    assert!(
        said("fmi3-back", "checksum") || said("fmi3-back", "CRC"),
        "{log:#?}"
    );
    assert!(said(
        "fmi3-plain",
        "not a state of this instance (it was taken by another instance"
    ));
    assert!(said("fmi3-plain", "fmi3SetFMUState: FMUstate is NULL"));
}
