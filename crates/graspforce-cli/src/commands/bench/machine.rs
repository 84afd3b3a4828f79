//! What `bench`'s numbers were measured on, for its reports.

use serde_json::{Value, json};

/// What the numbers were measured on.
pub fn machine() -> Value {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_owned())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_owned());
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    json!({
        "cpu": cpu,
        "logical_cpus": cpus,
        "os": std::env::consts::OS,
        "description": format!("{cpu}, {cpus} logical CPUs, {}", std::env::consts::OS),
    })
}
