//! The wrench stream reader: any bytes end in samples or an error naming a line.
#![no_main]

use graspforce::trajectory::parse_csv;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(samples) = parse_csv(data, "fuzz") {
        assert!(samples.iter().all(|s| s.t.is_finite() && s.w_ext.iter().all(|x| x.is_finite())));
    }
});
