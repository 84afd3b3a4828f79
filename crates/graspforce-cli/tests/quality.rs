//! `graspforce quality` through the real binary: one row per grasp file in input order,
//! each good row what `info --json` and `solve` say of that file, each bad file reported in
//! its own row, exit 1 at the end with every good row written, and the same output on one
//! worker as on every core. The hardest wrench of a row is of unit length in epsilon's
//! norm, and `solve` needs sigma = 1 for epsilon times it and at most 1 for epsilon times
//! any other direction of that norm.

mod common;

use common::{SQUARE_PRISM, example, file, run, scratch, text, wrench_text};
use serde_json::Value;
use std::path::PathBuf;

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
    // Written whole (tests running at once read them).
    let prism = file("prism.toml", SQUARE_PRISM);
    let below = file("below.toml", FROM_BELOW);
    let broken = file(
        "broken, \"quoted\".toml",
        "friction_sides = 6\n[[contacts]\nposition = [",
    );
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
    let csv = wrench_text("one_wrench.csv", &format!("0,{w}\n"));
    let out = run(&["solve", path, "--wrenches", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    let header = fields(lines.next().unwrap());
    let row = fields(lines.next().unwrap());
    let k = header.iter().position(|h| h == "sigma").unwrap();
    row[k].parse().unwrap()
}

/// sigma by `solve` for each of `wrenches`, in order (`name` names the scratch file).
fn solve_sigmas(path: &str, name: &str, wrenches: &[[f64; 6]]) -> Vec<f64> {
    let mut body = String::new();
    for (t, w) in wrenches.iter().enumerate() {
        let w: Vec<String> = w.iter().map(|x| format!("{x:?}")).collect();
        body.push_str(&format!("{t},{}\n", w.join(",")));
    }
    let csv = wrench_text(name, &body);
    let out = run(&["solve", path, "--wrenches", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    let header = fields(lines.next().unwrap());
    let k = header.iter().position(|h| h == "sigma").unwrap();
    let sigmas: Vec<f64> = lines.map(|l| fields(l)[k].parse().unwrap()).collect();
    assert_eq!(sigmas.len(), wrenches.len());
    sigmas
}

/// The length of `w` in epsilon's norm, `sqrt(|f|² + |τ / ρ|²)`.
fn scaled_norm(w: &[f64; 6], rho: f64) -> f64 {
    let s: f64 = (0..6)
        .map(|i| if i < 3 { w[i] } else { w[i] / rho })
        .map(|x| x * x)
        .sum();
    s.sqrt()
}

/// The six numbers of a JSON array.
fn six(v: &Value) -> [f64; 6] {
    let a = v.as_array().unwrap_or_else(|| panic!("an array: {v}"));
    assert_eq!(a.len(), 6, "{v}");
    std::array::from_fn(|i| a[i].as_f64().unwrap())
}

/// The six `hardest_*` fields of a CSV row.
fn hardest_fields(f: &[String]) -> [f64; 6] {
    std::array::from_fn(|i| {
        (f[6 + i].parse()).unwrap_or_else(|e| panic!("hardest field {i} `{}`: {e}", f[6 + i]))
    })
}

/// `|a - b|` relative to `|b|`, both of six components.
fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let d: f64 = (0..6).map(|i| (a[i] - b[i]).powi(2)).sum();
    let n: f64 = b.iter().map(|x| x * x).sum();
    (d / n).sqrt()
}

const HEADER: &str = "grasp,force_closure,epsilon,vertices,sigma,error,\
                      hardest_fx,hardest_fy,hardest_fz,hardest_tx,hardest_ty,hardest_tz";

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
    // The interface's columns, then the hardest wrench's.
    assert_eq!(lines[0], HEADER);
    assert!(lines[0].starts_with("grasp,force_closure,epsilon,vertices,sigma,"));
    // One line per row: multi-line messages are joined.
    assert_eq!(lines.len(), files.len() + 1, "{stdout}");
    for ((path, kind), line) in files.iter().zip(&lines[1..]) {
        let f = fields(line);
        assert_eq!(f.len(), 12, "{line}");
        assert_eq!(&f[0], path, "rows in input order");
        match *kind {
            "good" => {
                let i = info(path);
                assert_eq!(f[1], "true", "{line}");
                let epsilon: f64 = f[2].parse().unwrap();
                let want = i["epsilon"].as_f64().unwrap();
                assert!((epsilon - want).abs() <= 1e-12 * want, "{epsilon} {want}");
                assert_eq!(f[3], i["vertices"].to_string(), "{line}");
                let sigma: f64 = f[4].parse().unwrap();
                let want = solve_sigma(path, WRENCH);
                assert!((sigma - want).abs() <= 1e-12 * want.abs(), "{sigma} {want}");
                assert_eq!(f[5], "", "{line}");
                let hardest = hardest_fields(&f);
                let want = six(&i["hardest_external_wrench"]);
                assert!(distance(&hardest, &want) <= 1e-12, "{hardest:?} {want:?}");
            }
            "open" => {
                assert_eq!(&f[1..6], ["false", "0", "", "", ""], "{line}");
                // The wrench `info --json` says the grasp cannot resist, of unit length.
                let out = run(&["info", path, "--json"]);
                assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
                let i: Value = serde_json::from_slice(&out.stdout).unwrap();
                let want = six(&i["unresisted_wrench"]);
                let hardest = hardest_fields(&f);
                assert!(distance(&hardest, &want) <= 1e-12, "{hardest:?} {want:?}");
                let len = hardest.iter().map(|x| x * x).sum::<f64>().sqrt();
                assert!((len - 1.0).abs() <= 1e-12, "{line}");
            }
            "missing" => {
                assert_eq!(&f[1..5], ["", "", "", ""], "{line}");
                assert!(f[5].contains("cannot read the grasp file"), "{line}");
                assert_eq!(&f[6..], ["", "", "", "", "", ""], "{line}");
            }
            "malformed" => {
                assert_eq!(&f[1..5], ["", "", "", ""], "{line}");
                assert_eq!(&f[6..], ["", "", "", "", "", ""], "{line}");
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
        "hardest",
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
        assert_eq!(f.len(), 12, "{line}");
        // `hardest` is the six `hardest_*` columns.
        match &v["hardest"] {
            Value::Null => assert_eq!(&f[6..], ["", "", "", "", "", ""], "{row} / {line}"),
            h => assert_eq!(six(h), hardest_fields(&f), "{row} / {line}"),
        }
        for (k, field) in keys[..6].iter().zip(&f).skip(1) {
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
            "good" => assert!(
                v["force_closure"] == true && v["error"].is_null() && v["hardest"].is_array()
            ),
            "open" => assert!(
                v["force_closure"] == false && v["vertices"].is_null() && v["hardest"].is_array()
            ),
            _ => assert!(
                v["force_closure"].is_null() && v["error"].is_string() && v["hardest"].is_null()
            ),
        }
    }
}

/// Directions spread over the six dimensions (a fixed sequence of a xorshift generator).
fn directions(count: usize) -> Vec<[f64; 6]> {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..count)
        .map(|_| std::array::from_fn(|_| next()))
        .collect()
}

/// The hardest wrench of each force-closure row: unit in epsilon's norm (with `ρ` from
/// `info --json`, and 1 for the prism, whose contacts are 1 from its origin); `solve`
/// needs sigma = 1 for epsilon times it (the facet nearest the origin is epsilon away along
/// it) and at most 1 for epsilon times each of 300 other directions of that norm (no facet
/// is nearer), and more than 1 beyond epsilon along it.
#[test]
fn the_hardest_wrench_is_unit_and_the_nearest_facet_lies_epsilon_along_it() {
    let prism = file("prism_hardest.toml", SQUARE_PRISM);
    let files = [
        prism.display().to_string(),
        example("teapot_a.toml").display().to_string(),
        example("pinch_soft.toml").display().to_string(),
    ];
    let mut args = vec!["quality"];
    args.extend(files.iter().map(String::as_str));
    let out = run(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let rows: Vec<Vec<String>> = stdout.lines().skip(1).map(fields).collect();
    assert_eq!(rows.len(), files.len());
    for (n, (path, f)) in files.iter().zip(&rows).enumerate() {
        assert_eq!(f[1], "true", "{path}");
        let epsilon: f64 = f[2].parse().unwrap();
        let hardest = hardest_fields(f);
        let rho = info(path)["epsilon_torque_scale"].as_f64().unwrap();
        if n == 0 {
            assert_eq!(rho, 1.0, "the prism's contacts are 1 from its origin");
        }
        let len = scaled_norm(&hardest, rho);
        assert!((len - 1.0).abs() <= 1e-12, "{path}: |hardest| = {len}");
        let mut wrenches = vec![
            hardest.map(|x| x * epsilon),
            hardest.map(|x| x * epsilon * 1.01),
        ];
        for d in directions(300) {
            let d = [d[0], d[1], d[2], d[3] * rho, d[4] * rho, d[5] * rho];
            let s = epsilon / scaled_norm(&d, rho);
            wrenches.push(d.map(|x| x * s));
        }
        let sigma = solve_sigmas(path, &format!("directions_{n}.csv"), &wrenches);
        assert!(
            (sigma[0] - 1.0).abs() <= 1e-9,
            "{path}: sigma {} for epsilon times the hardest wrench",
            sigma[0]
        );
        assert!(
            (sigma[1] - 1.01).abs() <= 1e-9,
            "{path}: sigma {} for 1.01 epsilon along it",
            sigma[1]
        );
        let worst = sigma[2..].iter().copied().fold(0.0, f64::max);
        assert!(
            worst <= 1.0 + 1e-9,
            "{path}: a direction of norm epsilon needs sigma {worst}"
        );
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
    let prism = file("prism_only.toml", SQUARE_PRISM);
    let below = file("below_only.toml", FROM_BELOW);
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

/// `quality` with `stdin` written to its standard input.
fn quality_fed(args: &[&str], stdin: &[u8]) -> std::process::Output {
    use std::io::Write;
    let mut child = common::bin()
        .arg("quality")
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    input.write_all(stdin).unwrap();
    drop(input);
    common::finish(child, std::time::Duration::from_secs(60), "quality")
}

#[test]
fn a_list_of_files_gives_the_rows_the_command_line_gives() {
    let files = mixed_list();
    let on_line = quality(&["--wrench", WRENCH], &files);
    assert_eq!(on_line.status.code(), Some(1));
    // One path a line, blank lines and a CRLF ending among them.
    let mut text_list = String::new();
    for (i, (p, _)) in files.iter().enumerate() {
        text_list.push_str(p);
        text_list.push_str(if i == 2 { "\r\n\n" } else { "\n" });
    }
    let list = scratch("list.txt");
    std::fs::write(&list, &text_list).unwrap();
    let l = list.to_str().unwrap();
    let from_file = run(&["quality", "--wrench", WRENCH, "--files-from", l]);
    assert_eq!(
        from_file.status.code(),
        Some(1),
        "{}",
        text(&from_file.stderr)
    );
    assert_eq!(text(&from_file.stdout), text(&on_line.stdout));
    assert!(text(&from_file.stderr).contains("2 of 6 grasps could not be evaluated"));
    let from_stdin = quality_fed(
        &["--wrench", WRENCH, "--files-from", "-"],
        text_list.as_bytes(),
    );
    assert_eq!(from_stdin.status.code(), Some(1));
    assert_eq!(text(&from_stdin.stdout), text(&on_line.stdout));
    // Files on the command line come first, then the list's.
    let (first, rest) = files.split_at(2);
    let rest_list = scratch("rest.txt");
    let rest_text: String = rest.iter().map(|(p, _)| format!("{p}\n")).collect();
    std::fs::write(&rest_list, rest_text).unwrap();
    let mut args = vec![
        "--wrench",
        WRENCH,
        "--files-from",
        rest_list.to_str().unwrap(),
    ];
    args.extend(first.iter().map(|(p, _)| p.as_str()));
    let mixed = quality_fed(&args, b"");
    assert_eq!(text(&mixed.stdout), text(&on_line.stdout));
}

#[test]
fn a_bad_list_is_refused_before_any_row() {
    let dir = scratch("lists");
    std::fs::create_dir_all(&dir).unwrap();
    let blank = dir.join("blank.txt");
    std::fs::write(&blank, "\n\n").unwrap();
    let long = dir.join("long.txt");
    std::fs::write(&long, format!("a.toml\n{}\n", "x".repeat(5000))).unwrap();
    let p = |p: &PathBuf| p.to_str().unwrap().to_owned();
    for (list, words) in [
        (
            p(&blank),
            "blank.txt: names no grasp file; give one path a line".to_owned(),
        ),
        (
            p(&long),
            "long.txt, line 2: longer than 4096 bytes".to_owned(),
        ),
        (p(&dir), "is a folder, not a list of grasp files".to_owned()),
        (
            p(&dir.join("none.txt")),
            "none.txt: cannot read the list of grasp files".to_owned(),
        ),
    ] {
        let out = run(&["quality", "--files-from", &list]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{list}: {err}");
        assert!(err.contains(&words), "{list}: {err}");
        assert!(out.stdout.is_empty(), "{list}");
    }
    let out = quality_fed(&["--files-from", "-"], b"");
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("standard input: names no grasp file"));
}
