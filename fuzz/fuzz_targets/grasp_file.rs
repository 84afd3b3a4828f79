//! The grasp parser (TOML and JSON) and, for grasps it accepts, the offline build: any
//! input ends in a value or an error, never a panic.
#![no_main]

use graspforce::prelude::*;
use graspforce::{BuildOptions, ForceTable, Grasp};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for grasp in [Grasp::from_toml_str(text, "fuzz"), Grasp::from_json_str(text, "fuzz")]
        .into_iter()
        .flatten()
    {
        // Keep builds small so the fuzzer stays fast.
        if grasp.len() * grasp.friction_sides() <= 48 {
            let options = BuildOptions {
                max_bytes: 64 << 20,
                ..BuildOptions::default()
            };
            let _ = ForceTable::build_with(&grasp, &options);
        }
    }
});
