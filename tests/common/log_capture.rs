//! The log messages an FMU sends through the importer's logger callback (fmi-sys's C
//! logger forwards them to the `log` crate, with the instance name as the target),
//! captured per instance.

use std::sync::{Mutex, OnceLock};

static LOG: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        LOG.lock()
            .unwrap()
            .push((record.target().to_string(), record.args().to_string()));
    }
    fn flush(&self) {}
}

/// Capture every message from now on (once per process).
pub fn capture_logs() {
    static INIT: OnceLock<()> = OnceLock::new();
    INIT.get_or_init(|| {
        log::set_logger(&Capture).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// Messages logged for the instance `name`.
pub fn messages(name: &str) -> Vec<String> {
    LOG.lock()
        .unwrap()
        .iter()
        .filter(|(t, _)| t == name)
        .map(|(_, m)| m.clone())
        .collect()
}

/// Assert that the instance `name` logged a message containing every fragment.
pub fn assert_logged(name: &str, fragments: &[&str]) {
    let all = messages(name);
    assert!(
        all.iter().any(|m| fragments.iter().all(|f| m.contains(f))),
        "no message of `{name}` contains {fragments:?}; messages: {all:#?}"
    );
}
