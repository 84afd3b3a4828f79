//! The table loader: any bytes are refused, or load into a table that solves without a
//! panic. Inputs that keep the header valid reach the decoder: the fuzzer also gets a
//! version of each input with a correct header and checksum in front, once as the current
//! format version and once as version 1 (point contacts only, still read).
#![no_main]

use graspforce::prelude::*;
use graspforce::table_file::{MAGIC, VERSION};
use graspforce::{ForceTable, MethodKind, Solution};
use libfuzzer_sys::fuzz_target;

fn exercise(bytes: &[u8]) {
    if let Ok(table) = ForceTable::from_bytes(bytes, "fuzz") {
        for kind in [MethodKind::Walk, MethodKind::Paper, MethodKind::AllVertices] {
            let mut solver = kind.solver(&table);
            let mut out = Solution::new(&table);
            for w in [[0.0, 0.0, -3.0, 0.1, 0.0, 0.2], [1.0, -2.0, 0.5, 3.0, -1.0, 0.0]] {
                let _ = solver.solve(&w, &mut out);
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    exercise(data);
    for version in [VERSION, 1] {
        let mut framed = MAGIC.to_vec();
        framed.extend_from_slice(&version.to_le_bytes());
        framed.extend_from_slice(&(data.len() as u64).to_le_bytes());
        framed.extend_from_slice(&crc32fast::hash(data).to_le_bytes());
        framed.extend_from_slice(data);
        exercise(&framed);
    }
});
