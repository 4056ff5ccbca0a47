//! What every benchmark prints about the machine it ran on, and timing helpers (timing).

pub mod timing;

/// A child's peak memory, shared with the tests (only some benchmarks use it).
#[allow(dead_code)]
#[path = "../../tests/common/peak.rs"]
pub mod peak;

/// The CPU model and how many cores the process may use.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores")
}
