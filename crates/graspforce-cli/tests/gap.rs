//! `graspforce bench --gap`: the linearization gap table, its JSON keys, the bracket on
//! every instant, and the LP that answers for a table too large to build.
//! Its sigmas print readably at any magnitude.

mod common;

use common::*;
use serde_json::Value;

fn gap_json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = &x[*p];
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{} is not a number in {v}", path.join(".")))
}

#[test]
fn the_soft_pinch_is_bracketed_with_four_and_eight_sides() {
    let pinch = example("pinch_soft.toml");
    let v = gap_json(&[
        "bench",
        pinch.to_str().unwrap(),
        "--gap",
        "--sides",
        "4,8",
        "--json",
    ]);
    for key in [
        "grasp",
        "instants",
        "machine",
        "tolerance",
        "sigma_exact",
        "sizes",
    ] {
        assert!(v.get(key).is_some(), "no `{key}` in {v}");
    }
    assert_eq!(v["instants"], 1000, "the teapot trajectory by default");
    assert_eq!(v["bracket_holds"], true);
    let exact = num(&v, &["sigma_exact", "median"]);
    assert!(exact > 0.0 && num(&v, &["sigma_exact", "max"]) >= exact);
    let sizes = v["sizes"].as_array().unwrap();
    assert_eq!(sizes.len(), 2);
    let mut last_gaps = [f64::INFINITY; 2];
    for (size, n) in sizes.iter().zip([4, 8]) {
        assert_eq!(size["friction_sides"], n);
        assert_eq!(size["bracket_holds"], true, "{size}");
        assert_eq!(size["violations"].as_array().map(Vec::len), Some(0));
        // Soft contacts with n sides have (2 max(1, n/4) + 1) n + 2 generators each.
        let per_contact = (2 * (n / 4).max(1) + 1) * n + 2;
        assert_eq!(size["primitive_wrenches"], 2 * per_contact);
        for (i, side) in ["inscribed", "circumscribed"].into_iter().enumerate() {
            let s = &size[side];
            for key in [
                "method",
                "vertices",
                "build_ms",
                "table_not_built",
                "sigma",
                "gap",
            ] {
                assert!(s.get(key).is_some(), "no `{side}.{key}` in {size}");
            }
            assert_eq!(s["method"], "walk", "{size}");
            assert!(s["vertices"].as_u64().unwrap() > 0);
            assert!(s["table_not_built"].is_null());
            for stat in ["median", "max"] {
                let gap = num(s, &["gap", stat]);
                assert!(gap >= -1e-7, "{side} gap {stat} {gap}");
            }
            // A median keeps the order of the instants' values.
            let sigma = num(s, &["sigma", "median"]);
            if side == "inscribed" {
                assert!(sigma >= exact * (1.0 - 1e-7), "{sigma} < {exact}");
            } else {
                assert!(sigma <= exact * (1.0 + 1e-7), "{sigma} > {exact}");
            }
            // The soft pinch's linearization costs something, less with more sides.
            let median_gap = num(s, &["gap", "median"]);
            assert!(median_gap > 1e-4 && median_gap < last_gaps[i], "{size}");
            last_gaps[i] = median_gap;
        }
    }
}

#[test]
fn the_gap_table_names_its_method_and_bracket() {
    let out = run(&[
        "bench",
        example("teapot_a.toml").to_str().unwrap(),
        "--gap",
        "--sides",
        "4,8",
        "--trajectory",
        "teapot",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let t = text(&out.stdout);
    let rows: Vec<&str> = t
        .lines()
        .filter(|l| l.trim_start().starts_with(['4', '8']))
        .collect();
    assert_eq!(rows.len(), 2, "{t}");
    for r in rows {
        assert!(r.contains("walk") && r.ends_with("holds"), "{r}");
    }
    assert!(
        t.contains("sigma exact") && t.contains("gap inscribed"),
        "{t}"
    );
}

#[test]
fn a_table_too_large_to_build_is_answered_by_an_lp() {
    // 120 sides make 14644 generators for the two soft fingertips, more than the offline
    // phase takes.
    let csv = wrench_text("two.csv", "0,0.1,0.2,-3,5,1,2\n0.005,0.3,-0.2,-2,-40,3,1\n");
    let v = gap_json(&[
        "bench",
        example("pinch_soft.toml").to_str().unwrap(),
        "--gap",
        "--sides",
        "120",
        "--wrenches",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["instants"], 2);
    assert_eq!(v["bracket_holds"], true);
    let size = &v["sizes"][0];
    assert_eq!(size["primitive_wrenches"], 14644);
    for side in ["inscribed", "circumscribed"] {
        assert_eq!(size[side]["method"], "lp", "{size}");
        assert!(size[side]["vertices"].is_null());
        let why = size[side]["table_not_built"].as_str().unwrap();
        assert!(why.contains("primitive wrenches"), "{why}");
        // With so many sides both bounds are within a tenth of a percent.
        assert!(num(&size[side], &["gap", "max"]) < 1e-3, "{size}");
    }
}

#[test]
fn bench_without_a_stream_needs_gap_and_gap_does_not_time() {
    let g = example("teapot_a.toml");
    let out = run(&["bench", g.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(
        e.contains("--trajectory teapot") && e.contains("--gap"),
        "{e}"
    );
    let out = run(&["bench", g.to_str().unwrap(), "--gap", "--time", "5"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("--time"));
}

#[test]
fn bench_gap_prints_sigmas_of_any_magnitude_readably() {
    let g = grasp_a();
    for (name, load) in [("gap_huge.csv", 1e300), ("gap_tiny.csv", 1e-9)] {
        let w = wrenches(name, &[&format!("0,0,0,{},0,0,0", -load)]);
        let out = run(&["bench", &g, "--gap", "--sides", "4", "--wrenches", s(&w)]);
        expect_strict(&out, 0, &[], name);
        let table = text(&out.stdout);
        let row = (table.lines())
            .find(|l| l.trim_start().starts_with("4 "))
            .unwrap_or_else(|| panic!("{name}: no row for 4 sides in:\n{table}"));
        assert!(row.len() < 200, "{name}: {row}");
        // sigma median and max for inscribed, exact and circumscribed: all S / 20.
        let numbers: Vec<f64> = (row.split_whitespace())
            .filter_map(|x| x.parse().ok())
            .collect();
        assert!(numbers.len() >= 8, "{name}: {row}");
        for &x in &numbers[2..8] {
            assert!(close(x, load / 20.0, 1e-3), "{name}: {x} in {row}");
        }
    }
}
