//! Issue 15: the packaged GearPump.so as masters other than the `fmi` crate see it. Its 34
//! FMI 2.0 functions resolve by name with `libloading` (what fmpy and the FMI Library do
//! first), and a small C master (tests/c_master/master.c, built with `cc`) steps both FMUs,
//! gets, sets, serializes and frees states under `valgrind --error-exitcode=1`: no invalid
//! access and no definitely lost bytes, including the state it leaves to fmi2FreeInstance.

mod common;

use common::c_master;
use gearpump::fmu::{default_library, package_pump_fmu};
use gearpump::variables::{line_model_info, line_vr, pump_model_info, vr};
use gearpump::PumpDefinition;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The 34 functions of FMI 2.0 common and Co-Simulation (fmi2Functions.h).
const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The reference pump's FMU, packaged and unzipped: (the directory, removed when dropped;
/// the unzipped directory; GearPump.so).
fn unpacked(tag: &str) -> (tempfile::TempDir, PathBuf, PathBuf) {
    let lib = default_library().expect("target/release/libgearpump.so (cargo test --release)");
    let tmp = tempfile::Builder::new()
        .prefix(&format!("gearpump-binary-{tag}-"))
        .tempdir()
        .unwrap();
    let dir = tmp.path();
    let fmu = package_pump_fmu(&PumpDefinition::reference(), &lib, dir).unwrap();
    let out = dir.join("unzipped");
    zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap())
        .unwrap()
        .extract(&out)
        .unwrap();
    let so = out.join("binaries/linux64/GearPump.so");
    assert!(so.is_file(), "{} missing", so.display());
    (tmp, out, so)
}

#[test]
fn the_packaged_library_exports_all_34_fmi2_functions() {
    let (_tmp, _, so) = unpacked("symbols");
    let lib = unsafe { libloading::Library::new(&so) }.unwrap();
    let missing: Vec<&str> = FMI2_FUNCTIONS
        .iter()
        .filter(|name| unsafe { lib.get::<*const ()>(name.as_bytes()) }.is_err())
        .copied()
        .collect();
    assert!(missing.is_empty(), "not exported: {missing:?}");
    // And they are the functions: the version string through the resolved pointer.
    let version: libloading::Symbol<extern "C" fn() -> *const std::ffi::c_char> =
        unsafe { lib.get(b"fmi2GetVersion") }.unwrap();
    let v = unsafe { std::ffi::CStr::from_ptr(version()) };
    assert_eq!(v.to_str().unwrap(), "2.0");
}

fn table_step_vr() -> u32 {
    gearpump::variables::PUMP_PARAMETERS
        .iter()
        .find(|p| p.name == "solver.table_step")
        .expect("the table step is an FMU parameter")
        .vr
}

#[test]
fn a_c_master_runs_both_fmus_clean_under_valgrind() {
    let (_tmp, dir, so) = unpacked("valgrind");
    let master = c_master::build(&dir, "master.c", "master");
    let resources = format!("file://{}", dir.join("resources").display());
    let (stdout, _) = c_master::run_under_valgrind(
        &master,
        [
            so.into_os_string(),
            pump_model_info(&PumpDefinition::reference()).guid.into(),
            resources.into(),
            vr::OUTLET_Q.to_string().into(),
            line_model_info().guid.into(),
            line_vr::PUMP_P.to_string().into(),
            table_step_vr().to_string().into(),
        ],
    );
    assert!(stdout.contains("pump: output") && stdout.contains("line: output"));
    assert!(
        stdout.contains("pump: 10 rollbacks, every replay bit for bit")
            && stdout.contains("line: 10 rollbacks, every replay bit for bit"),
        "{stdout}"
    );
}

/// The soak as a C master (tests/c_master/soak.c; docs/fmu-states.md): 1400 communication
/// steps of the random walk over the envelope (seed 27: more than 2 s of simulated time), a state taken before every step, a rollback
/// after 20 % of them (in memory, through bytes, into a fresh instance) replayed bit for
/// bit, and the heap in use (malloc'd, not freed) from the warm-up to the end, the ring of
/// states full at both readings, grows by less than 1 MB. Without an interpreter in the
/// process, this is the FMU's memory alone (measured over 40 000 steps: docs/fmu-states.md).
#[test]
fn a_c_master_soak_replays_bit_for_bit_and_keeps_the_heap_flat() {
    let (_tmp, dir, so) = unpacked("soak");
    let exe = dir.join("soak");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c_master/soak.c");
    let defines = [
        ("VR_INLET_P", vr::INLET_P),
        ("VR_OUTLET_P", vr::OUTLET_P),
        ("VR_SHAFT_W", vr::SHAFT_W),
        ("VR_OUTLET_Q", vr::OUTLET_Q),
        ("VR_SHAFT_TAU", vr::SHAFT_TAU),
        ("VR_Q_MEAN", vr::Q_MEAN),
    ]
    .map(|(name, v)| format!("-D{name}={v}"));
    let status = Command::new(c_master::tool("cc"))
        .args(["-O2", "-Wall", "-Werror"])
        .args(&defines)
        .arg("-o")
        .arg(&exe)
        .arg(&source)
        .args(["-ldl", "-lm"])
        .status()
        .unwrap();
    assert!(status.success(), "cc failed on {}", source.display());
    let resources = format!("file://{}", dir.join("resources").display());
    let output = Command::new(&exe)
        .arg(&so)
        .arg(pump_model_info(&PumpDefinition::reference()).guid)
        .arg(&resources)
        .args(["1400", "27"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    eprintln!("{stdout}{stderr}");
    assert!(output.status.success(), "the soak failed: {stderr}");
    let simulated: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("soak: 1400 steps to t = "))
        .and_then(|l| l.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no simulated time in {stdout}"));
    assert!(simulated >= 2.0, "the soak simulated {simulated} s");
    let memory = stdout.lines().find(|l| l.starts_with("memory:")).unwrap();
    let growth: i64 = memory
        .split("growth ")
        .nth(1)
        .and_then(|g| g.split(' ').next())
        .and_then(|g| g.trim_start_matches('+').parse().ok())
        .unwrap_or_else(|| panic!("no heap growth in `{memory}`"));
    assert!(
        growth < 1024,
        "the heap in use grew by {growth} kB: {memory}"
    );
    assert!(stdout.contains("replayed bit for bit"), "{stdout}");
}
