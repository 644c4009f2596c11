//! What the FMUs log with status warning, discard or error, collected per instance (the `fmi`
//! importer forwards the FMU's logger to the `log` crate with the instance name as the target and
//! the status as the level: warning `Warn`, discard `Trace`, error `Error`; OK messages are `Info`
//! and are not kept), so that a run reports them instead of losing them.

use std::sync::Mutex;

static RECORDS: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Collector;

impl log::Log for Collector {
    fn enabled(&self, m: &log::Metadata) -> bool {
        matches!(
            m.level(),
            log::Level::Error | log::Level::Warn | log::Level::Trace
        )
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            let mut records = RECORDS.lock().unwrap_or_else(|e| e.into_inner());
            let status = match r.level() {
                log::Level::Error => "error",
                log::Level::Warn => "warning",
                _ => "discard",
            };
            records.push((r.target().to_owned(), format!("{status}: {}", r.args())));
        }
    }
    fn flush(&self) {}
}

static COLLECTOR: Collector = Collector;

/// Collect from now on (once per process; a logger set before wins and nothing is collected).
pub fn collect() {
    if log::set_logger(&COLLECTOR).is_ok() {
        log::set_max_level(log::LevelFilter::Trace);
    }
}

/// The collected messages of the instances named `<anything>:<run>`, taken out of the store.
pub fn take(run: &str) -> Vec<String> {
    let suffix = format!(":{run}");
    let mut records = RECORDS.lock().unwrap_or_else(|e| e.into_inner());
    let (mine, rest): (Vec<_>, Vec<_>) = records.drain(..).partition(|(t, _)| t.ends_with(&suffix));
    *records = rest;
    mine.into_iter().map(|(t, m)| format!("{t}: {m}")).collect()
}
