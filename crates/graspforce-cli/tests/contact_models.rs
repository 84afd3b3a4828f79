//! Contact models through the real binary: the `fi_tau` column of soft contacts, forces that
//! balance the wrench and keep to each model's exact set (checked here from the grasp's
//! geometry), `solve --exact` and its bound, `info` on mixed grasps, and the grasps and
//! fields that are refused.

mod common;

use common::{WRENCH_HEADER, bin, example, file, run, s, scratch, text};
use graspforce::prelude::*;
use graspforce::{Grasp, trajectory};
use serde_json::Value;
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::Stdio;

/// A mixed grasp: a frictionless support (contact 1), a point contact with its own five
/// cone sides (2), a soft fingertip (3) and a point contact with the grasp's eight (4).
const MIXED: &str = r#"
friction_sides = 8
[[contacts]]
model = "frictionless"
position = [0.0, 0.0, -20.0]
normal = [0.0, 0.0, 1.0]
max_force = 20.0
[[contacts]]
position = [30.0, 0.0, 10.0]
normal = [-1.0, 0.0, 0.0]
friction = 0.5
max_force = 10.0
friction_sides = 5
[[contacts]]
model = "soft"
position = [-30.0, 0.0, 10.0]
normal = [1.0, 0.0, 0.0]
friction = 0.6
torsional_friction = 2.0
max_force = 10.0
[[contacts]]
position = [0.0, 25.0, 10.0]
normal = [0.0, -1.0, 0.0]
friction = 0.4
max_force = 12.0
"#;

fn mixed() -> PathBuf {
    file("mixed.toml", MIXED)
}

/// The soft pinch with point contacts: the same fingers without torsion.
fn point_pinch() -> PathBuf {
    let soft = std::fs::read_to_string(example("pinch_soft.toml")).unwrap();
    let point: String = soft
        .lines()
        .filter(|l| !l.trim_start().starts_with("torsional_friction"))
        .map(|l| l.replace("model = \"soft\"", "model = \"point\"") + "\n")
        .collect();
    assert!(!point.contains("soft\""), "{point}");
    file("pinch_point.toml", &point)
}

/// Forty instants of varied wrenches (forces of a few N, moments of tens of N mm, about
/// every axis), as a `--wrenches` file.
fn wrench_file() -> (PathBuf, Vec<[f64; 7]>) {
    let rows: Vec<[f64; 7]> = (0..40)
        .map(|k| {
            let a = k as f64 * 0.7;
            [
                k as f64 * 0.01,
                1.5 * a.sin(),
                1.2 * (1.3 * a).cos(),
                -3.0 + 0.8 * (0.5 * a).sin(),
                25.0 * (0.9 * a).cos(),
                -18.0 * (1.7 * a).sin(),
                20.0 * (0.4 * a + 1.0).sin(),
            ]
        })
        .collect();
    let mut csv = String::from(WRENCH_HEADER);
    for r in &rows {
        let fields: Vec<String> = r.iter().map(|x| x.to_string()).collect();
        csv.push_str(&fields.join(","));
        csv.push('\n');
    }
    (file("wrenches.csv", &csv), rows)
}

/// A solved CSV: its header's columns and its rows of numbers.
struct Csv {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn parse(csv: &str) -> Csv {
        let mut lines = csv.lines();
        let columns = lines
            .next()
            .expect("a header")
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|x| x.parse().unwrap_or_else(|_| panic!("`{x}` in `{l}`")))
                    .collect()
            })
            .collect();
        Csv { columns, rows }
    }

    fn index(&self) -> HashMap<&str, usize> {
        self.columns
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), i))
            .collect()
    }
}

/// `graspforce solve` that must succeed; its CSV.
fn solve(args: &[&str]) -> Csv {
    let out = run(&[&["solve"], args].concat());
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    Csv::parse(&text(&out.stdout))
}

/// The header of today's CSV for `m` contacts, none soft: written out, not derived.
fn point_header(m: usize) -> String {
    let mut h = "t,sigma,vertex".to_owned();
    for i in 1..=m {
        h += &format!(",f{i}_n,f{i}_o,f{i}_t,f{i}_x,f{i}_y,f{i}_z");
    }
    h
}

#[test]
fn soft_contacts_add_a_torsion_column_and_other_grasps_keep_the_header() {
    let (w, _) = wrench_file();
    let pinch = solve(&[s(&example("pinch_soft.toml")), "--wrenches", s(&w)]);
    assert_eq!(
        pinch.columns.join(","),
        "t,sigma,vertex,f1_n,f1_o,f1_t,f1_x,f1_y,f1_z,f1_tau,f2_n,f2_o,f2_t,f2_x,f2_y,f2_z,f2_tau"
    );
    let mixed = solve(&[s(&mixed()), "--wrenches", s(&w)]);
    assert_eq!(
        mixed.columns.join(","),
        "t,sigma,vertex,f1_n,f1_o,f1_t,f1_x,f1_y,f1_z,f2_n,f2_o,f2_t,f2_x,f2_y,f2_z,\
         f3_n,f3_o,f3_t,f3_x,f3_y,f3_z,f3_tau,f4_n,f4_o,f4_t,f4_x,f4_y,f4_z"
    );
    for csv in [&pinch, &mixed] {
        assert_eq!(csv.rows.len(), 40);
        assert!(csv.rows.iter().all(|r| r.len() == csv.columns.len()));
    }
    let teapot = solve(&[s(&example("teapot_a.toml")), "--trajectory", "teapot"]);
    assert_eq!(teapot.columns.join(","), point_header(4));
    let soft_teapot = solve(&[s(&example("teapot_a_soft.toml")), "--trajectory", "teapot"]);
    assert!(
        (1..=4).all(|i| soft_teapot.columns.contains(&format!("f{i}_tau"))),
        "{:?}",
        soft_teapot.columns
    );
}

/// Checks every row of a solved CSV against the grasp's geometry: the forces (with each
/// soft contact's torsion `tau n` in the moment) balance the external wrench, the local
/// and object-frame components agree, sigma is the sum of `f_n / f^U`, and each force lies
/// in its model's exact set (frictionless: along the normal; point: the circular cone;
/// soft: the elliptic limit surface). Returns the largest torsion seen.
fn check_rows(grasp_path: &Path, csv: &Csv, wrenches: &[[f64; 7]]) -> f64 {
    let grasp = Grasp::load(grasp_path).unwrap();
    let col = csv.index();
    assert_eq!(csv.rows.len(), wrenches.len());
    let mut largest_torsion = 0.0f64;
    for (row, w) in csv.rows.iter().zip(wrenches) {
        assert_eq!(row[col["t"]], w[0]);
        let mut force = [w[1], w[2], w[3]];
        let mut moment = [w[4], w[5], w[6]];
        let mut scale: f64 = w[1..].iter().map(|x| x.abs()).sum();
        let mut sigma = 0.0;
        for (i, c) in grasp.contacts().iter().enumerate() {
            let get = |name: &str| row[col[format!("f{}_{name}", i + 1).as_str()]];
            let local = [get("n"), get("o"), get("t")];
            let object = [get("x"), get("y"), get("z")];
            let tau = match col.get(format!("f{}_tau", i + 1).as_str()) {
                Some(&k) => row[k],
                None => 0.0,
            };
            largest_torsion = largest_torsion.max(tau.abs());
            let (r, n) = (c.position(), c.normal());
            let fmax = c.max_force();
            // The same force in both frames: object = n f_n + o f_o + t f_t.
            for a in 0..3 {
                let from_local =
                    n[a] * local[0] + c.tangent()[a] * local[1] + c.bitangent()[a] * local[2];
                assert!(
                    (from_local - object[a]).abs() <= 1e-9 * fmax,
                    "t = {}, contact {}: local {local:?} is not object {object:?}",
                    w[0],
                    i + 1
                );
            }
            let r_cross_f = [
                r[1] * object[2] - r[2] * object[1],
                r[2] * object[0] - r[0] * object[2],
                r[0] * object[1] - r[1] * object[0],
            ];
            for a in 0..3 {
                force[a] += object[a];
                moment[a] += r_cross_f[a] + tau * n[a];
            }
            let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
            scale += (1.0 + rn) * object.iter().map(|x| x.abs()).sum::<f64>() + tau.abs();
            sigma += local[0] / fmax;

            let tol = 1e-9 * fmax;
            let tangential = local[1].hypot(local[2]);
            assert!(local[0] >= -tol, "t = {}, contact {} pulls", w[0], i + 1);
            match c.model().name() {
                "frictionless" => {
                    assert!(tangential <= tol, "t = {}, contact {}", w[0], i + 1);
                    assert_eq!(tau, 0.0);
                }
                "point" => {
                    assert!(
                        tangential <= c.friction() * local[0] + tol,
                        "t = {}, contact {} leaves its cone: {local:?}",
                        w[0],
                        i + 1
                    );
                    assert_eq!(tau, 0.0);
                }
                "soft" => {
                    let (mu, mu_tau) = (c.friction(), c.torsional_friction());
                    let radius = ((tangential / mu).powi(2) + (tau / mu_tau).powi(2)).sqrt();
                    assert!(
                        radius <= local[0] + tol,
                        "t = {}, contact {} leaves its limit surface: {local:?}, tau {tau}",
                        w[0],
                        i + 1
                    );
                }
                other => panic!("model {other}"),
            }
        }
        let residual = force
            .iter()
            .chain(&moment)
            .map(|x| x.abs())
            .fold(0.0, f64::max);
        assert!(
            residual <= 1e-9 * scale,
            "t = {}: the forces leave {force:?}, {moment:?} unbalanced",
            w[0]
        );
        let written = row[col["sigma"]];
        assert!(
            (written - sigma).abs() <= 1e-9 * sigma.abs().max(1.0),
            "t = {}",
            w[0]
        );
    }
    largest_torsion
}

#[test]
fn every_row_balances_the_wrench_and_keeps_to_its_models() {
    let (w, wrenches) = wrench_file();
    let pinch = example("pinch_soft.toml");
    let csv = solve(&[s(&pinch), "--wrenches", s(&w)]);
    // Moments about the line through the fingertips are carried by torsion alone.
    assert!(check_rows(&pinch, &csv, &wrenches) > 1.0);
    let mixed = mixed();
    for method in ["walk", "simplex", "all-vertices"] {
        let csv = solve(&[s(&mixed), "--wrenches", s(&w), "--method", method]);
        check_rows(&mixed, &csv, &wrenches);
    }
    let teapot = example("teapot_a_soft.toml");
    let csv = solve(&[s(&teapot), "--wrenches", s(&w)]);
    check_rows(&teapot, &csv, &wrenches);
}

#[test]
fn a_table_of_a_mixed_grasp_answers_as_its_grasp_file() {
    let (w, _) = wrench_file();
    let table = scratch("mixed.table");
    let out = run(&["build", s(&mixed()), "-o", s(&table)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let from_table = run(&["solve", "--table", s(&table), "--wrenches", s(&w)]);
    let from_grasp = run(&["solve", s(&mixed()), "--wrenches", s(&w)]);
    assert!(from_table.status.success(), "{}", text(&from_table.stderr));
    assert_eq!(text(&from_table.stdout), text(&from_grasp.stdout));
}

#[test]
fn certificates_name_each_support_member_by_its_own_contact() {
    let (w, _) = wrench_file();
    let mixed = mixed();
    let certificates = scratch("mixed.jsonl");
    let out = run(&[
        "solve",
        s(&mixed),
        "--wrenches",
        s(&w),
        "--out",
        s(&scratch("mixed.csv")),
        "--certificate",
        s(&certificates),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // Contact 1 has 1 generator, contact 2 has 5, contact 3 has (2 L + 1) 8 + 2 = 42 with
    // L = 8 / 4 = 2, contact 4 has 8: where each contact's wrenches start.
    let first = [0, 1, 6, 48, 56];
    let lines = std::fs::read_to_string(&certificates).unwrap();
    assert_eq!(lines.lines().count(), 40);
    for line in lines.lines() {
        let v: Value = serde_json::from_str(line).unwrap();
        for m in v["support"].as_array().unwrap() {
            let k = m["wrench"].as_u64().unwrap() as usize;
            let i = (0..4).find(|&i| k < first[i + 1]).unwrap();
            assert_eq!(m["contact"], i + 1, "{m}");
            assert_eq!(m["edge"], k - first[i] + 1, "{m}");
        }
    }
}

/// The `sigma` and `sigma_exact` columns of `solve --exact`, checked to sit where the
/// contract puts them.
fn sigmas(args: &[&str]) -> Vec<(f64, f64)> {
    let csv = solve(&[args, &["--exact"]].concat());
    assert_eq!(&csv.columns[..4], ["t", "sigma", "sigma_exact", "vertex"]);
    assert!(!csv.rows.is_empty());
    csv.rows.iter().map(|r| (r[1], r[2])).collect()
}

/// Inscribed generators lie inside the exact sets, so sigma is at least sigma_exact.
fn assert_inscribed_bound(what: &str, pairs: &[(f64, f64)]) {
    for (k, &(sigma, exact)) in pairs.iter().enumerate() {
        assert!(exact > 0.0, "{what}, row {}: sigma_exact {exact}", k + 1);
        assert!(
            exact <= sigma * (1.0 + 1e-7),
            "{what}, row {}: sigma_exact {exact} above the inscribed sigma {sigma}",
            k + 1
        );
    }
}

#[test]
fn exact_column_is_bounded_by_the_inscribed_sigma_on_the_teapot() {
    let grasp = example("teapot_a.toml");
    let inscribed = sigmas(&[s(&grasp), "--trajectory", "teapot"]);
    assert_eq!(inscribed.len(), 1000);
    assert_inscribed_bound("teapot_a", &inscribed);
    // Circumscribed generators enclose the exact cones: sigma at most sigma_exact, which
    // does not depend on the linearization.
    let text = std::fs::read_to_string(&grasp).unwrap();
    let outer = file(
        "teapot_a_outer.toml",
        format!("cone_approximation = \"circumscribed\"\n{text}"),
    );
    let circumscribed = sigmas(&[s(&outer), "--trajectory", "teapot"]);
    for (k, (&(lower, exact), &(_, exact_too))) in circumscribed.iter().zip(&inscribed).enumerate()
    {
        assert!((exact - exact_too).abs() <= 1e-7 * exact, "row {}", k + 1);
        assert!(
            lower <= exact * (1.0 + 1e-7),
            "row {}: circumscribed sigma {lower} above sigma_exact {exact}",
            k + 1
        );
    }
}

#[test]
fn exact_column_is_bounded_by_the_inscribed_sigma_with_soft_contacts() {
    let (w, _) = wrench_file();
    let pinch = sigmas(&[s(&example("pinch_soft.toml")), "--wrenches", s(&w)]);
    assert_inscribed_bound("pinch_soft", &pinch);
    let mixed = sigmas(&[s(&mixed()), "--wrenches", s(&w)]);
    assert_inscribed_bound("mixed", &mixed);
}

#[test]
fn exact_column_streams_from_standard_input() {
    let grasp = example("teapot_a.toml");
    let mut child = bin()
        .args(["solve", s(&grasp), "--wrenches", "-", "--exact"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    write!(stdin, "{WRENCH_HEADER}").unwrap();
    stdin.flush().unwrap();
    let mut line = String::new();
    out.read_line(&mut line).unwrap();
    assert!(
        line.starts_with("t,sigma,sigma_exact,vertex,f1_n,"),
        "{line}"
    );
    // One row in, its answer out, before the next row is written (a reader that blocks
    // here would be a row held back in a buffer).
    for k in 0..5 {
        let t = k as f64 * 0.9;
        let w = trajectory::teapot_wrench(t);
        let row: Vec<String> = std::iter::once(t).chain(w).map(|x| x.to_string()).collect();
        writeln!(stdin, "{}", row.join(",")).unwrap();
        stdin.flush().unwrap();
        line.clear();
        out.read_line(&mut line).unwrap();
        let got: Vec<f64> = line.trim().split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(got[0], t);
        assert_inscribed_bound("teapot_a from standard input", &[(got[1], got[2])]);
    }
    drop(stdin);
    let status = child.wait().unwrap();
    assert!(status.success());
}

#[test]
fn info_reports_models_generators_and_the_approximation() {
    let out = run(&["info", s(&mixed()), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v["models"],
        serde_json::json!({"point": [2, 4], "frictionless": [1], "soft": [3]})
    );
    // Soft with n = 8 sides: L = max(1, 8 / 4) = 2 torsion levels, 2 L + 1 = 5 rings of 8
    // and the 2 poles.
    assert_eq!(v["generators"], serde_json::json!([1, 5, 42, 8]));
    assert_eq!(v["primitive_wrenches"], 56);
    assert_eq!(v["contacts"], 4);
    assert_eq!(v["friction_sides"], 8);
    assert_eq!(v["cone_approximation"], "inscribed");
    for key in [
        "vertices",
        "max_adjacency",
        "adjacency_histogram",
        "force_closure",
        "offline_ms",
        "degenerate_vertices",
        "bases",
        "unmatched_faces",
        "table_bytes",
        "epsilon",
        "epsilon_torque_scale",
        "hardest_external_wrench",
    ] {
        assert!(!v[key].is_null(), "`{key}` missing: {v}");
    }

    let out = run(&["info", s(&mixed())]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary = text(&out.stdout);
    for want in [
        "contact models       2 point, 1 frictionless, 1 soft",
        "5 at contact 2",
        "frictionless: 1 push along the normal (contact 1)",
        "point: 5 cone edges (contact 2)",
        "soft: 2 poles + 5 rings of 8 = 42 generators (contact 3)",
        "point: 8 cone edges (contact 4)",
        "primitive wrenches   56",
    ] {
        assert!(summary.contains(want), "`{want}` not in:\n{summary}");
    }
    assert!(!summary.contains("cone approximation"), "{summary}");

    let outer = file(
        "mixed_outer.toml",
        format!("cone_approximation = \"circumscribed\"\n{MIXED}"),
    );
    let out = run(&["info", s(&outer), "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["cone_approximation"], "circumscribed");
    let out = run(&["info", s(&outer)]);
    assert!(text(&out.stdout).contains("cone approximation   circumscribed"));

    let out = run(&["info", s(&example("teapot_a.toml")), "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v["models"],
        serde_json::json!({"point": [1, 2, 3, 4], "frictionless": [], "soft": []})
    );
    assert_eq!(v["generators"], serde_json::json!([10, 10, 10, 10]));
    assert_eq!(v["primitive_wrenches"], 40);
}

/// The unit external wrench a refused grasp names (from `info --json`), checked to be
/// unresisted: orthogonal to every primitive wrench `[s; r × s + tau n]` of the grasp,
/// computed here from its contacts (a frictionless contact's one push along `n`, a point
/// contact's cone edges `n + mu (cos o + sin t)` of eq. 5), so no contact force can
/// balance it.
fn unresisted(grasp_path: &Path) -> [f64; 6] {
    let out = run(&["info", s(grasp_path), "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("not force-closure") && err.contains("cannot resist the external wrench"),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["force_closure"], false);
    let d: Vec<f64> = (v["unresisted_wrench"].as_array().unwrap().iter())
        .map(|x| x.as_f64().unwrap())
        .collect();
    let d: [f64; 6] = d.try_into().unwrap();
    let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-9, "{d:?}");
    let grasp = Grasp::load(grasp_path).unwrap();
    let mut count = 0;
    for (i, c) in grasp.contacts().iter().enumerate() {
        let sides = match c.model().name() {
            "frictionless" => 1,
            _ => grasp.sides_of(i),
        };
        for j in 1..=sides {
            let a = std::f64::consts::TAU * j as f64 / sides as f64;
            let mu = if sides == 1 { 0.0 } else { c.friction() };
            let e: Vec<f64> = (0..3)
                .map(|k| {
                    c.normal()[k] + mu * (a.cos() * c.tangent()[k] + a.sin() * c.bitangent()[k])
                })
                .collect();
            let r = c.position();
            let w = [
                e[0],
                e[1],
                e[2],
                r[1] * e[2] - r[2] * e[1],
                r[2] * e[0] - r[0] * e[2],
                r[0] * e[1] - r[1] * e[0],
            ];
            let size = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            let dot: f64 = w.iter().zip(&d).map(|(a, b)| a * b).sum();
            assert!(
                dot.abs() <= 1e-9 * size,
                "generator {j} of contact {}",
                i + 1
            );
            count += 1;
        }
    }
    assert_eq!(v["primitive_wrenches"], count);
    d
}

#[test]
fn frictionless_contacts_alone_are_refused_with_an_unresisted_direction() {
    // Four pushes in the x-z plane: nothing resists a force along y.
    let grasp = file(
        "frictionless_only.toml",
        "friction_sides = 4\n\
         [[contacts]]\nmodel = \"frictionless\"\nposition = [0.0, 0.0, -1.0]\nnormal = [0.0, 0.0, 1.0]\nmax_force = 10.0\n\
         [[contacts]]\nmodel = \"frictionless\"\nposition = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, -1.0]\nmax_force = 10.0\n\
         [[contacts]]\nmodel = \"frictionless\"\nposition = [1.0, 0.0, 0.0]\nnormal = [-1.0, 0.0, 0.0]\nmax_force = 10.0\n\
         [[contacts]]\nmodel = \"frictionless\"\nposition = [-1.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\nmax_force = 10.0\n",
    );
    let d = unresisted(&grasp);
    assert!(d[1].abs() > 0.99, "{d:?}");
    let out = run(&["solve", s(&grasp), "--trajectory", "teapot"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("cannot resist the external wrench along")
            && err.contains("contacts 1, 2, 3 and 4 are frictionless"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn the_pinch_with_point_contacts_is_refused_and_with_soft_ones_solves() {
    let d = unresisted(&point_pinch());
    // The moment about the line through both fingertips (the x axis).
    assert!(d[3].abs() > 0.99, "{d:?}");
    let out = run(&["solve", s(&point_pinch()), "--trajectory", "teapot"]);
    assert_eq!(out.status.code(), Some(1));
    let out = run(&["info", s(&example("pinch_soft.toml")), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["force_closure"], true);
    assert_eq!(v["models"]["soft"], serde_json::json!([1, 2]));
}

/// `info` on the mixed grasp with `from` replaced by `to` (once, after `after`) must exit
/// with 1 and say each of `words`.
fn refused(name: &str, after: &str, from: &str, to: &str, words: &[&str]) {
    let at = MIXED.find(after).expect("the anchor") + after.len();
    let (head, tail) = MIXED.split_at(at);
    assert!(tail.contains(from), "{from}");
    let bad = file(name, format!("{head}{}", tail.replacen(from, to, 1)));
    let out = run(&["info", s(&bad)]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{name}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for w in words {
        assert!(err.contains(w), "{name}: `{w}` not in: {err}");
    }
}

#[test]
fn bad_model_fields_name_the_contact_and_the_field() {
    refused(
        "torsion_on_point.toml",
        "normal = [-1.0, 0.0, 0.0]",
        "max_force = 10.0",
        "max_force = 10.0\ntorsional_friction = 1.0",
        &["contact 2: `torsional_friction`", "soft"],
    );
    refused(
        "friction_on_frictionless.toml",
        "model = \"frictionless\"",
        "max_force = 20.0",
        "max_force = 20.0\nfriction = 0.3",
        &["contact 1: `friction`", "frictionless"],
    );
    refused(
        "soft_without_torsion.toml",
        "model = \"soft\"",
        "torsional_friction = 2.0\n",
        "",
        &["contact 3: `torsional_friction`", "missing"],
    );
    refused(
        "two_sides.toml",
        "[[contacts]]",
        "friction_sides = 5",
        "friction_sides = 2",
        &["contact 2: `friction_sides`", "at least 3"],
    );
}

#[test]
fn an_unknown_model_names_the_contact_and_the_field() {
    refused(
        "sofft.toml",
        "friction_sides = 5",
        "model = \"soft\"",
        "model = \"sofft\"",
        &[
            "contact 3",
            "`model`",
            "sofft",
            "point",
            "frictionless",
            "soft",
        ],
    );
}
