//! `graspforce bench` through the real binary: the JSON keys of the contract, one row per
//! cone size, qhull timed on the same wrenches (with `qhull-compare`), and a stream too
//! long to time at once.

mod common;

use common::{WRENCH_HEADER, example, expect_strict, file, grasp_a, run, s, text};
use std::time::{Duration, Instant};

#[test]
fn bench_json_has_the_contract_keys() {
    // Structure only: performance is measured by the bench itself, never asserted here.
    let out = run(&[
        "bench",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--json",
        "--time",
        "1",
        "--cold",
        "10",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for m in ["simplex", "all_vertices", "paper", "walk"] {
        for k in ["median_ns", "p99_ns", "max_ns"] {
            assert!(v["online"][m][k].as_f64().unwrap() > 0.0, "online.{m}.{k}");
        }
    }
    assert!(v["cold_start"]["median_ns"].as_f64().unwrap() > 0.0);
    assert!(
        v["cold_start"]["max_ns"].as_f64().unwrap()
            >= v["cold_start"]["median_ns"].as_f64().unwrap()
    );
    assert!(v["offline"]["median_ms"].as_f64().unwrap() > 0.0);
    assert!(v["offline"].get("qhull_median_ms").is_some());
    assert_eq!(v["vertices"], 861);
}

#[test]
fn bench_sides_gives_one_row_per_size() {
    let out = run(&[
        "bench",
        example("teapot_b.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--sides",
        "4,6",
        "--json",
        "--time",
        "1",
        "--cold",
        "10",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sizes = v["sizes"].as_array().unwrap();
    assert_eq!(sizes.len(), 2);
    assert_eq!(sizes[0]["friction_sides"], 4);
    assert_eq!(sizes[1]["friction_sides"], 6);
    assert!(sizes[1]["vertices"].as_u64().unwrap() > sizes[0]["vertices"].as_u64().unwrap());
    let table = run(&[
        "bench",
        example("teapot_b.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--sides",
        "4",
        "--time",
        "1",
        "--cold",
        "5",
    ]);
    assert!(table.status.success());
    assert!(text(&table.stdout).contains("sides"));
}

#[cfg(feature = "qhull-compare")]
#[test]
fn bench_times_qhull_on_the_same_wrenches() {
    let out = run(&[
        "bench",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--sides",
        "4",
        "--json",
        "--time",
        "1",
        "--cold",
        "5",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let offline = &v["sizes"][0]["offline"];
    assert!(offline["qhull_median_ms"].as_f64().unwrap() > 0.0);
    assert!(offline["qhull_over_ours"].as_f64().unwrap() > 0.0);
}

#[test]
fn bench_refuses_a_stream_too_long_to_time_at_once() {
    let mut t = String::from(WRENCH_HEADER);
    for k in 0..100_001 {
        t.push_str(&format!("{k},0,0,-2.94,0,0,0\n"));
    }
    let w = file("too_long.csv", t);
    let started = Instant::now();
    let out = run(&["bench", &grasp_a(), "--wrenches", s(&w), "--time", "10"]);
    expect_strict(
        &out,
        1,
        &["too_long.csv", "100001 instants", "at most 100000"],
        "bench",
    );
    assert!(out.stdout.is_empty());
    assert!(started.elapsed() < Duration::from_secs(30));
}
