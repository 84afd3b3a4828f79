//! The real binary at the edges of its input: arrays of exactly three numbers, normals of
//! any size, wrenches whose answers overflow, the simplex baseline, devices where files
//! belong, and forged tables. Each case ends with the exit code and message the README
//! gives, and never with a wrong row.

mod common;

use common::{bin, example, run, text};
use graspforce::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::Duration;

fn scratch(name: &str) -> PathBuf {
    common::scratch_in("strict_input", name)
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs the binary, killing it after `limit` (a failure of the test).
fn run_within(args: &[&str], limit: Duration) -> Output {
    let child = bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    common::finish(child, limit, &format!("graspforce {args:?}"))
}

/// The paper's grasp (a) with its first contact's `normal` line replaced.
fn grasp_a_with(first: &str, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let changed = text.replacen("position = [0.0, 0.0, -20.0]", first, 1);
    assert_ne!(changed, text);
    let path = scratch(name);
    std::fs::write(&path, changed).unwrap();
    path
}

fn no_inf_or_nan(s: &str) {
    let lower = s.to_ascii_lowercase();
    assert!(!lower.contains("inf") && !lower.contains("nan"), "{s}");
}

#[test]
fn an_array_with_extra_elements_is_refused_naming_contact_and_field() {
    let g = grasp_a_with("position = [0, 0, -20, 999, \"junk\", true]", "junk.toml");
    for cmd in [&["info"][..], &["solve", "--trajectory", "teapot"][..]] {
        let mut args = cmd.to_vec();
        args.insert(1, path_str(&g));
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{cmd:?}");
        let e = text(&out.stderr);
        assert!(
            e.contains("junk.toml")
                && e.contains("contact 1")
                && e.contains("`position`")
                && e.contains("6 elements")
                && e.contains("exactly three numbers"),
            "{e}"
        );
        assert!(out.stdout.is_empty());
    }
    // The same in JSON.
    let json = scratch("junk.json");
    std::fs::write(
        &json,
        r#"{"friction_sides": 10, "contacts": [{"position": [0, 0, -20, 999, "junk", true],
            "normal": [0, 0, 1], "friction": 0.2, "max_force": 20}]}"#,
    )
    .unwrap();
    let out = run(&["info", path_str(&json)]);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("contact 1") && e.contains("`position`"), "{e}");
}

#[test]
fn a_normal_of_1e308_builds_the_grasp_of_the_unit_normal() {
    let huge = grasp_a_with(
        "position = [0.0, 0.0, -20.0]\nnormal = [0.0, 0.0, 1e308]",
        "huge_normal.toml",
    );
    // The line after the replaced one is the file's own `normal = [0.0, 0.0, 1.0]`: drop it.
    let text_huge =
        std::fs::read_to_string(&huge)
            .unwrap()
            .replacen("normal = [0.0, 0.0, 1.0]\n", "", 1);
    std::fs::write(&huge, text_huge).unwrap();
    let out = run(&["info", path_str(&huge), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["force_closure"], true);
    assert_eq!(v["vertices"], 861);
    let solve = |g: &Path, csv: &str| {
        let path = scratch(csv);
        let out = run(&[
            "solve",
            path_str(g),
            "--trajectory",
            "teapot",
            "--out",
            path_str(&path),
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        std::fs::read_to_string(path).unwrap()
    };
    let a = solve(&huge, "huge.csv");
    let b = solve(&example("teapot_a.toml"), "unit.csv");
    assert_eq!(a.lines().count(), 1001);
    assert_eq!(a, b, "the same grasp gives the same forces");
}

fn wrench_file(name: &str, rows: &[&str]) -> PathBuf {
    let path = scratch(name);
    let mut s = String::from("t,fx,fy,fz,tx,ty,tz\n");
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn a_wrench_whose_answer_overflows_is_an_error_for_its_instant_and_never_inf() {
    // Grasp (b) needs forces of 2.7 times the wrench: at 1e308 they pass f64::MAX.
    let w = wrench_file(
        "huge_b.csv",
        &[
            "0,0,0,-3,0,0,0",
            "0.5,1e308,1e308,1e308,1e308,1e308,1e308",
            "1,0,0,-3,0,0,0",
        ],
    );
    let out_csv = scratch("huge_b_out.csv");
    let grasp = example("teapot_b.toml");
    for extra in [&[][..], &["--out", path_str(&out_csv)][..]] {
        let mut args = vec!["solve", path_str(&grasp), "--wrenches", path_str(&w)];
        args.extend_from_slice(extra);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
        let e = text(&out.stderr);
        assert!(
            (e.contains("t = 0.5") || e.contains("line 3")) && e.contains("too large"),
            "{e}"
        );
        no_inf_or_nan(&text(&out.stdout));
        if let Ok(csv) = std::fs::read_to_string(&out_csv) {
            no_inf_or_nan(&csv);
        }
    }
    // Grasp (a) needs less: at 1e308 its answer is representable, and it is given.
    let w = wrench_file("huge_a.csv", &["0,1e308,1e308,1e308,1e308,1e308,1e308"]);
    for method in ["walk", "paper", "all-vertices", "simplex"] {
        let out = run(&[
            "solve",
            path_str(&example("teapot_a.toml")),
            "--wrenches",
            path_str(&w),
            "--method",
            method,
        ]);
        assert!(out.status.success(), "{method}: {}", text(&out.stderr));
        let csv = text(&out.stdout);
        no_inf_or_nan(&csv);
        let sigma: f64 = csv
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (sigma / 3.196336061565952e307 - 1.0).abs() < 1e-9,
            "{method}: {sigma}"
        );
    }
}

/// A random grasp (contacts 1e-3 m apart, force bounds over four decades) on which the
/// simplex method, before its polish was made exact, answered 1.8e-9 off with 9e-10 of
/// the wrench unbalanced.
const WIDE: &str = r#"{"friction_sides":11,"contacts":[{"position":[-0.0035254727440342227,0.001561034869385938,0.0018519331892263428],"normal":[0.5861990001735801,-0.4177509422830702,-0.694157678353486],"friction":0.25129692054008596,"max_force":55.289524715933794},{"position":[-0.0037504354983275137,0.0034050294459804973,-0.0030922038167688513],"normal":[0.44189016187556224,-0.5830325328292831,0.681766932683201],"friction":0.38598382678844945,"max_force":667.9951733054814},{"position":[-0.001585669859500114,-0.0023137355294532563,-0.0033614560678112706],"normal":[0.44028103823340037,0.07816144534501228,0.8944514496794657],"friction":0.04843189068801767,"max_force":0.1943913969811617},{"position":[0.0021469659599409417,-0.0025546000432368605,-0.003216636834630999],"normal":[-0.7645918468765779,0.5035531714800637,0.40228536038766477],"friction":0.39349742938407806,"max_force":0.10550546122698884}]}"#;

#[test]
fn the_simplex_method_gives_no_wrong_optimal_row() {
    let g = scratch("wide.json");
    std::fs::write(&g, WIDE).unwrap();
    let w = wrench_file(
        "wide.csv",
        &[
            "0,647.0423454268839,343.7932611695429,-500.5483409116762,0.6291312881798634,-2.003055495631587,-0.9078988893573746",
            "1,10,-20,30,0.01,0.02,-0.03",
        ],
    );
    let sigmas = |method: &str| -> Vec<f64> {
        let out = run(&[
            "solve",
            path_str(&g),
            "--wrenches",
            path_str(&w),
            "--method",
            method,
        ]);
        assert!(out.status.success(), "{method}: {}", text(&out.stderr));
        text(&out.stdout)
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    };
    // The walk's answers carry a certificate (checked against an LP in the library's
    // tests): the simplex method's rows must agree with them or be refused.
    let walk = sigmas("walk");
    let simplex = sigmas("simplex");
    for (a, b) in simplex.iter().zip(&walk) {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs(),
            "simplex {a} but the optimum is {b}"
        );
    }
    // On the paper's trajectory too.
    for grasp in ["teapot_a.toml", "teapot_b.toml"] {
        let run_m = |m: &str| {
            let out = run(&[
                "solve",
                path_str(&example(grasp)),
                "--trajectory",
                "teapot",
                "--method",
                m,
            ]);
            assert!(out.status.success(), "{m}: {}", text(&out.stderr));
            text(&out.stdout)
                .lines()
                .skip(1)
                .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        };
        let (s, w) = (run_m("simplex"), run_m("walk"));
        assert_eq!(s.len(), 1000);
        for (a, b) in s.iter().zip(&w) {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs(),
                "{grasp}: simplex {a} vs {b}"
            );
        }
    }
}

#[cfg(unix)]
#[test]
fn devices_are_read_only_up_to_a_bound() {
    let limit = Duration::from_secs(60);
    let out = run_within(&["info", "/dev/zero"], limit);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("/dev/zero") && e.contains("larger than"), "{e}");
    // As a table, whatever the budget: refused after its header, not read to the budget.
    for budget in [&["--max-memory", "1M"][..], &[]] {
        let args = [
            &["solve", "--table", "/dev/zero", "--trajectory", "teapot"][..],
            budget,
        ];
        let out = run_within(&args.concat(), Duration::from_secs(5));
        assert_eq!(out.status.code(), Some(1));
        let e = text(&out.stderr);
        assert!(
            e.contains("/dev/zero") && e.contains("not a graspforce table file"),
            "{e}"
        );
        assert!(out.stdout.is_empty());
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
    let out = run(&[
        "build",
        path_str(&example("teapot_a.toml")),
        "-o",
        path_str(&table),
    ]);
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
            path_str(&forged),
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
