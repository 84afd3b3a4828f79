//! `graspforce info` through the real binary: the contract's JSON keys and the paper's
//! counts, the readable summary, the table's size, the grasp's quality, and numbers that
//! read back exactly.

mod common;

use common::{example, run, run_text, s, text};

#[test]
fn info_json_has_the_contract_keys_and_the_paper_counts() {
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["contacts"], 4);
    assert_eq!(v["friction_sides"], 10);
    assert_eq!(v["primitive_wrenches"], 40);
    assert_eq!(v["vertices"], 861);
    assert_eq!(v["max_adjacency"], 13);
    assert_eq!(v["adjacency_histogram"]["6"], 751);
    assert_eq!(v["adjacency_histogram"]["13"], 110);
    assert_eq!(v["force_closure"], true);
    assert!(v["offline_ms"].as_f64().unwrap() > 0.0);
}

#[test]
fn info_prints_a_readable_summary() {
    let out = run(&["info", example("teapot_b.toml").to_str().unwrap()]);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(s.contains("vertices") && s.contains("1626"), "{s}");
    assert!(s.contains("force closure") && s.contains("yes"), "{s}");
}

#[test]
fn info_reports_the_table_size() {
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let bytes = v["table_bytes"].as_u64().unwrap();
    // 1631 bases of 384 bytes are part of it.
    assert!(bytes > 1631 * 384, "{bytes}");
    assert_eq!(v["bases"], 1631);
}

#[test]
fn info_reports_grasp_quality() {
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let eps = v["epsilon"].as_f64().unwrap();
    assert!(eps > 0.0 && eps.is_finite());
    assert!(v["epsilon_torque_scale"].as_f64().unwrap() > 60.0);
    assert_eq!(v["hardest_external_wrench"].as_array().unwrap().len(), 6);
    let out = run(&["info", example("teapot_a.toml").to_str().unwrap()]);
    assert!(text(&out.stdout).contains("Ferrari-Canny"));
}

#[test]
fn info_prints_numbers_that_read_back_exactly() {
    let g = example("teapot_a.toml");
    // Numbers read from the JSON's text with Rust's exact parser (serde_json's default one
    // may be an ulp off).
    let json = run_text(&["info", s(&g), "--json"]).stdout;
    let after = |key: &str| {
        let at = json.find(&format!("\"{key}\":")).expect(key) + key.len() + 3;
        json[at..].to_owned()
    };
    let numbers = |t: &str| -> Vec<f64> {
        t.split(['[', ']', ',', '\n', ' '])
            .filter_map(|x| x.trim().parse().ok())
            .collect()
    };
    let eps: f64 = after("epsilon")
        .split(',')
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let wrench = after("hardest_external_wrench");
    let wrench = numbers(&wrench[..wrench.find(']').unwrap()]);
    assert_eq!(wrench.len(), 6);

    let readable = run_text(&["info", s(&g)]).stdout;
    let line = |key: &str| {
        readable
            .lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("no `{key}` in {readable}"))
            .to_owned()
    };
    let eps_line = line("quality (epsilon)");
    let printed: f64 = eps_line.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert_eq!(printed.to_bits(), eps.to_bits(), "{eps_line}");
    let hardest = line("hardest to resist");
    assert_eq!(numbers(&hardest), wrench, "{hardest}");
}
