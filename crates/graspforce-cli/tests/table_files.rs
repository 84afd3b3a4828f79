//! Table files (`solve --table`) through the real binary: damaged anywhere, or forged with a
//! recomputed checksum, each refused with a message naming the file.

mod common;

use common::{example, example_arg, expect_run, expect_run_strict, file, run, s, scratch, text};
use graspforce::prelude::*;

#[test]
fn damaged_table_files_are_refused() {
    let path = scratch("good.gft");
    let p = path.display().to_string();
    let out = run(&["build", &example_arg("teapot_a.toml"), "-o", &p]);
    assert!(out.status.success());
    let good = std::fs::read(&path).unwrap();
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("flipped.gft", flipped, "corrupted"),
        (
            "truncated.gft",
            good[..good.len() - 100].to_vec(),
            "truncated",
        ),
        (
            "random.gft",
            (0..5000u32)
                .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
                .collect(),
            "not a graspforce table",
        ),
        ("empty.gft", Vec::new(), "not a graspforce table"),
    ];
    for (name, bytes, word) in cases {
        let bad = scratch(name);
        std::fs::write(&bad, bytes).unwrap();
        expect_run(
            &[
                "solve",
                "--table",
                bad.to_str().unwrap(),
                "--trajectory",
                "teapot",
            ],
            1,
            &[name, word],
        );
    }
}

#[test]
fn a_table_damaged_anywhere_is_refused() {
    let table = scratch("damaged_src.table");
    let small = file(
        "small.toml",
        std::fs::read_to_string(example("teapot_a.toml"))
            .unwrap()
            .replace("friction_sides = 10", "friction_sides = 3"),
    );
    expect_run_strict(&["build", s(&small), "-o", s(&table)], 0, &[]);
    let good = std::fs::read(&table).unwrap();
    let bad = scratch("damaged.table");
    // Every bit of the header, and bits spread over the payload.
    let step = (good.len() * 8 / 97).max(1);
    let bits = (0..24 * 8).chain((24 * 8..good.len() * 8).step_by(step));
    for bit in bits {
        let mut b = good.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        std::fs::write(&bad, &b).unwrap();
        expect_run_strict(
            &["solve", "--table", s(&bad), "--trajectory", "teapot"],
            1,
            &["damaged.table", "table file"],
        );
    }
    for len in [0, 8, 23, 24, good.len() - 1] {
        std::fs::write(&bad, &good[..len]).unwrap();
        expect_run_strict(
            &["solve", "--table", s(&bad), "--trajectory", "teapot"],
            1,
            &["damaged.table", "table file"],
        );
    }
}

/// CRC-32 (IEEE), as the table file's header stores it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn a_forged_table_with_a_recomputed_checksum_is_refused() {
    let table = scratch("a.gft");
    let out = run(&["build", s(&example("teapot_a.toml")), "-o", s(&table)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let mut bytes = std::fs::read(&table).unwrap();
    // A force map entry D_(1,l) of eq. 11 (the paper's and the all-vertices methods' forces),
    // found by its eight bytes, made 2% larger; then the checksum of the payload again.
    let t = graspforce::ForceTable::load(&table, 1 << 30).unwrap();
    let mut forged_at = None;
    'find: for l in 0..t.vertices().len() {
        for x in t.force_maps(l).iter().flatten().flatten() {
            let pattern = x.to_le_bytes();
            let hits: Vec<usize> = (24..bytes.len() - 8)
                .filter(|&i| bytes[i..i + 8] == pattern)
                .collect();
            if *x != 0.0 && hits.len() == 1 {
                forged_at = Some((hits[0], *x));
                break 'find;
            }
        }
    }
    let (at, x) = forged_at.expect("a force map entry stored once");
    bytes[at..at + 8].copy_from_slice(&(x * 1.02).to_le_bytes());
    let crc = crc32(&bytes[24..]);
    bytes[20..24].copy_from_slice(&crc.to_le_bytes());
    let forged = scratch("forged.gft");
    std::fs::write(&forged, &bytes).unwrap();
    for method in ["all-vertices", "paper", "walk"] {
        let out = run(&[
            "solve",
            "--table",
            s(&forged),
            "--trajectory",
            "teapot",
            "--method",
            method,
        ]);
        assert_eq!(out.status.code(), Some(1), "{method}");
        let e = text(&out.stderr);
        assert!(
            e.contains("forged.gft") && e.contains("force map") && e.contains("rebuild"),
            "{e}"
        );
        assert!(out.stdout.is_empty());
    }
}
