//! `graspforce quality` through the real binary: one row per grasp file in input order,
//! each good row what `info --json` and `solve` say of that file, each bad file reported in
//! its own row, exit 1 at the end with every good row written, and the same output on one
//! worker as on every core.

mod common;

use common::{example, run, scratch_in, text};
use serde_json::Value;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    scratch_in("quality", name)
}

/// Four fingers around a square prism: force-closure.
const PRISM: &str = "friction_sides = 6
[[contacts]]
position = [1.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [-1.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [0.0, 1.0, 0.0]
normal = [0.0, -1.0, 0.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [0.0, -1.0, 0.0]
normal = [0.0, 1.0, 0.0]
friction = 0.5
max_force = 10.0
";

/// Three fingers pushing from below: they cannot pull the object down.
const FROM_BELOW: &str = "friction_sides = 4
[[contacts]]
position = [1.0, 0.0, -1.0]
normal = [0.0, 0.0, 1.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [-1.0, 0.5, -1.0]
normal = [0.0, 0.0, 1.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [0.0, -1.0, -1.0]
normal = [0.0, 0.0, 1.0]
friction = 0.5
max_force = 10.0
";

/// The files of the mixed list, in order, with what each is: good, missing, malformed,
/// not force-closure.
fn mixed_list() -> Vec<(String, &'static str)> {
    let prism = scratch("prism.toml");
    std::fs::write(&prism, PRISM).unwrap();
    let below = scratch("below.toml");
    std::fs::write(&below, FROM_BELOW).unwrap();
    let broken = scratch("broken, \"quoted\".toml");
    std::fs::write(&broken, "friction_sides = 6\n[[contacts]\nposition = [").unwrap();
    let missing = scratch("no_such_grasp.toml");
    let _ = std::fs::remove_file(&missing);
    let s = |p: PathBuf| p.display().to_string();
    vec![
        (s(example("teapot_a.toml")), "good"),
        (s(missing), "missing"),
        (s(prism), "good"),
        (s(broken), "malformed"),
        (s(below), "open"),
        (s(example("pinch_soft.toml")), "good"),
    ]
}

/// Splits a CSV line into fields (RFC 4180 quoting).
fn fields(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                out.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(String::new()),
            (c, _) => out.last_mut().unwrap().push(c),
        }
    }
    out
}

/// `info --json` of a grasp file.
fn info(path: &str) -> Value {
    let out = run(&["info", path, "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// sigma by `solve` for one external wrench.
fn solve_sigma(path: &str, w: &str) -> f64 {
    let csv = scratch("one_wrench.csv");
    std::fs::write(&csv, format!("t,fx,fy,fz,tx,ty,tz\n0,{w}\n")).unwrap();
    let out = run(&["solve", path, "--wrenches", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    let header = fields(lines.next().unwrap());
    let row = fields(lines.next().unwrap());
    let k = header.iter().position(|h| h == "sigma").unwrap();
    row[k].parse().unwrap()
}

const WRENCH: &str = "0,0,-2.94,0.5,-0.25,0";

fn quality(extra: &[&str], files: &[(String, &str)]) -> std::process::Output {
    let mut args = vec!["quality"];
    args.extend_from_slice(extra);
    args.extend(files.iter().map(|(p, _)| p.as_str()));
    run(&args)
}

#[test]
fn every_bad_file_has_its_row_and_every_good_row_is_written_in_order() {
    let files = mixed_list();
    let out = quality(&["--wrench", WRENCH], &files);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("2 of 6 grasps could not be evaluated"),
        "{err}"
    );
    assert!(
        err.contains("no_such_grasp.toml") && err.contains("broken"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[0], "grasp,force_closure,epsilon,vertices,sigma,error");
    // One line per row: multi-line messages are joined.
    assert_eq!(lines.len(), files.len() + 1, "{stdout}");
    for ((path, kind), line) in files.iter().zip(&lines[1..]) {
        let f = fields(line);
        assert_eq!(f.len(), 6, "{line}");
        assert_eq!(&f[0], path, "rows in input order");
        match *kind {
            "good" => {
                let i = info(path);
                assert_eq!(f[1], "true", "{line}");
                assert_eq!(f[2].parse::<f64>().unwrap(), i["epsilon"].as_f64().unwrap());
                assert_eq!(f[3], i["vertices"].to_string(), "{line}");
                let sigma: f64 = f[4].parse().unwrap();
                let want = solve_sigma(path, WRENCH);
                assert!((sigma - want).abs() <= 1e-12 * want.abs(), "{sigma} {want}");
                assert_eq!(f[5], "", "{line}");
            }
            "open" => assert_eq!(&f[1..], ["false", "0", "", "", ""], "{line}"),
            "missing" => {
                assert_eq!(&f[1..5], ["", "", "", ""], "{line}");
                assert!(f[5].contains("cannot read the grasp file"), "{line}");
            }
            "malformed" => {
                assert_eq!(&f[1..5], ["", "", "", ""], "{line}");
                assert!(f[5].contains("broken, \"quoted\".toml"), "{line}");
                assert!(f[5].contains("line 2"), "the parser's position: {line}");
                assert!(
                    f[5].contains("unclosed array table"),
                    "the parser's reason: {line}"
                );
            }
            _ => unreachable!(),
        }
    }
}

#[test]
fn json_lines_have_the_csv_keys_in_its_order_with_null_where_it_is_empty() {
    let files = mixed_list();
    let csv = quality(&[], &files);
    let json = quality(&["--json"], &files);
    assert_eq!(json.status.code(), Some(1), "{}", text(&json.stderr));
    let csv = text(&csv.stdout);
    let json = text(&json.stdout);
    let keys = [
        "grasp",
        "force_closure",
        "epsilon",
        "vertices",
        "sigma",
        "error",
    ];
    let rows: Vec<&str> = json.lines().collect();
    assert_eq!(rows.len(), files.len(), "{json}");
    for ((line, row), (path, kind)) in csv.lines().skip(1).zip(&rows).zip(&files) {
        // The keys in the CSV's order, as written.
        let mut at = 0;
        for k in keys {
            let p = row[at..]
                .find(&format!("\"{k}\":"))
                .unwrap_or_else(|| panic!("{k} in order: {row}"));
            at += p;
        }
        let v: Value = serde_json::from_str(row).unwrap();
        assert_eq!(v.as_object().unwrap().len(), keys.len(), "{row}");
        let f = fields(line);
        assert_eq!(v["grasp"], path.as_str());
        assert!(v["sigma"].is_null(), "no --wrench: {row}");
        for (k, field) in keys.iter().zip(&f).skip(1) {
            match &v[*k] {
                Value::Null => assert_eq!(field, "", "{k}: {row} / {line}"),
                Value::Bool(b) => assert_eq!(field, &b.to_string(), "{row}"),
                Value::Number(n) => {
                    assert_eq!(n.as_f64().unwrap(), field.parse::<f64>().unwrap(), "{row}")
                }
                Value::String(s) => assert_eq!(field, s, "{row}"),
                other => panic!("{k}: {other}"),
            }
        }
        match *kind {
            "good" => assert!(v["force_closure"] == true && v["error"].is_null()),
            "open" => assert!(v["force_closure"] == false && v["vertices"].is_null()),
            _ => assert!(v["force_closure"].is_null() && v["error"].is_string()),
        }
    }
}

#[test]
fn one_worker_and_every_core_give_the_same_output() {
    let mixed = mixed_list();
    // Many rows, so that workers finish out of order.
    let files: Vec<(String, &str)> = (0..8).flat_map(|_| mixed.iter().cloned()).collect();
    for extra in [&[][..], &["--json"][..], &["--wrench", WRENCH][..]] {
        let one = quality(&[extra, &["--jobs", "1"][..]].concat(), &files);
        let all = quality(extra, &files);
        let two = quality(&[extra, &["--jobs", "2"][..]].concat(), &files);
        assert_eq!(one.status.code(), Some(1));
        assert_eq!(all.status.code(), Some(1));
        assert_eq!(text(&one.stdout), text(&all.stdout), "{extra:?}");
        assert_eq!(text(&one.stdout), text(&two.stdout), "{extra:?}");
        assert!(text(&all.stderr).contains("16 of 48 grasps"));
    }
}

#[test]
fn good_files_only_exit_0() {
    let prism = scratch("prism_only.toml");
    std::fs::write(&prism, PRISM).unwrap();
    let below = scratch("below_only.toml");
    std::fs::write(&below, FROM_BELOW).unwrap();
    // A grasp that is not force-closure is an answer, not a failure.
    let out = run(&["quality", prism.to_str().unwrap(), below.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout).lines().count(), 3);
}

#[test]
fn bad_usage_exits_2() {
    let g = example("teapot_a.toml").display().to_string();
    for (args, words) in [
        (vec!["quality"], "GRASP"),
        (vec!["quality", &g, "--jobs", "0"], "--jobs"),
        (vec!["quality", &g, "--wrench", "1,2,3"], "3 components"),
        (
            vec!["quality", &g, "--wrench", "0,0,-1,0,0,inf"],
            "tz `inf`",
        ),
        (vec!["quality", &g, "--bogus"], "--bogus"),
    ] {
        let out = run(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(words), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    // A negative first component reads as a number, not a flag.
    let out = run(&["quality", &g, "--wrench", "-1,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}
