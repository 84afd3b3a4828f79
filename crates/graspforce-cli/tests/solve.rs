//! `graspforce solve` through the real binary: the CSV and the certificates of the
//! contract, every method's answers to a wrench file, forces outside the cones for the
//! paper's method, sigma over 1, the cone check relative to the forces, numbers in their
//! shortest exact form, answers that overflow, the simplex baseline, and solve's own usage
//! errors.

mod common;

use common::{
    SQUARE_PRISM, WRENCH_HEADER, example, file, rows, run, s, scratch, text, wrench_text, wrenches,
};
use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, MethodKind, Solution};
use std::path::Path;

#[test]
fn solve_writes_the_contract_csv() {
    let path = scratch("a.csv");
    let out = run(&[
        "solve",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1001);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..9],
        [
            "t", "sigma", "vertex", "f1_n", "f1_o", "f1_t", "f1_x", "f1_y", "f1_z"
        ]
    );
    assert_eq!(header.len(), 3 + 4 * 6);
    assert_eq!(header[26], "f4_z");
    let first: Vec<f64> = lines[1].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(first.len(), header.len());
    assert_eq!(first[0], 0.0);
    assert!(first[1] > 0.0);
    let last_t: f64 = lines[1000].split(',').next().unwrap().parse().unwrap();
    assert!((last_t - 4.995).abs() < 1e-12);
    let summary = text(&out.stderr);
    assert!(summary.contains("1000 instants"), "{summary}");
}

#[test]
fn solve_reads_a_wrench_csv_and_every_method_agrees() {
    let wrenches = wrench_text("w.csv", "0,0,0,-3,0,0,0\n0.01,0.5,0.2,-4,1,-2,0.5\n");
    let mut sigmas = Vec::new();
    for method in ["paper", "all-vertices", "simplex"] {
        let out = run(&[
            "solve",
            example("teapot_b.toml").to_str().unwrap(),
            "--wrenches",
            wrenches.to_str().unwrap(),
            "--method",
            method,
        ]);
        assert!(out.status.success(), "{method}: {}", text(&out.stderr));
        let s = text(&out.stdout);
        let col: Vec<f64> = s
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect();
        assert_eq!(col.len(), 2);
        sigmas.push(col);
    }
    for s in &sigmas[1..] {
        for (a, b) in s.iter().zip(&sigmas[0]) {
            assert!((a - b).abs() <= 1e-9 * b.abs());
        }
    }
}

#[test]
fn solve_defaults_to_the_exact_walk_and_certifies_it() {
    let out = run(&[
        "solve",
        example("teapot_b.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--certificate",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("by walk"));
    let lines: Vec<serde_json::Value> = text(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 1000);
    for v in &lines {
        let support = v["support"].as_array().unwrap();
        assert_eq!(support.len(), 6);
        let sigma: f64 = support.iter().map(|s| s["lambda"].as_f64().unwrap()).sum();
        assert!((sigma - v["sigma"].as_f64().unwrap()).abs() <= 1e-12);
        for key in ["primal_residual", "dual_residual", "duality_gap"] {
            assert!(v[key].as_f64().unwrap() <= 1e-9, "{key}: {v}");
        }
        assert_eq!(v["dual"].as_array().unwrap().len(), 6);
    }
}

#[test]
fn a_certificate_needs_the_walk() {
    let out = run(&[
        "solve",
        example("teapot_a.toml").to_str().unwrap(),
        "--trajectory",
        "teapot",
        "--method",
        "paper",
        "--certificate",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--method walk"));
}

#[test]
fn solve_reports_forces_outside_the_cones_for_the_paper_method() {
    let grasp = file(
        "square.toml",
        SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 4"),
    );
    let wrenches = scratch("square_w.csv");
    let mut w = String::from(WRENCH_HEADER);
    for i in 0..200 {
        let a = i as f64 * 0.37;
        w.push_str(&format!(
            "{i},{},{},{},{},{},{}\n",
            a.sin() * 8.0,
            (1.3 * a).cos() * 8.0,
            (0.7 * a).sin() * 8.0,
            (2.1 * a).cos() * 5.0,
            (0.3 * a).sin() * 5.0,
            (1.7 * a).cos() * 5.0
        ));
    }
    std::fs::write(&wrenches, w).unwrap();
    let count = |method: &str| -> usize {
        let out = run(&[
            "solve",
            grasp.to_str().unwrap(),
            "--wrenches",
            wrenches.to_str().unwrap(),
            "--method",
            method,
            "--out",
            scratch("sq.csv").to_str().unwrap(),
        ]);
        assert!(out.status.success());
        let err = text(&out.stderr);
        let at = err.find(" instants put a force outside").unwrap();
        err[..at]
            .rsplit(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(count("paper") > 0);
    assert_eq!(count("walk"), 0);
}

#[test]
fn usage_errors_exit_with_2() {
    let grasp = example("teapot_a.toml");
    let out = run(&["solve", s(&grasp), "--trajectory", "kettle"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("'kettle'") && err.contains("[possible values: teapot]"),
        "{err}"
    );
    let out = run(&[
        "solve",
        s(&grasp),
        "--trajectory",
        "teapot",
        "--method",
        "simplex",
        "--certificate",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--certificate needs --method walk"));
}

/// The walk's answers to `w_ext`, in the CSV's order of numbers after `t`.
fn walk(grasp: &Path, w_ext: &[[f64; 6]]) -> Vec<Vec<f64>> {
    let table = ForceTable::build(&Grasp::load(grasp).unwrap()).unwrap();
    let mut solver = MethodKind::Walk.solver(&table);
    let mut sol = Solution::new(&table);
    w_ext
        .iter()
        .map(|w| {
            solver.solve(w, &mut sol).unwrap();
            let mut v = vec![sol.sigma, f64::from(sol.vertex)];
            for f in &sol.forces {
                v.extend(f.local.iter().chain(&f.object));
            }
            v
        })
        .collect()
}

#[test]
fn numbers_print_in_the_shortest_form_that_reads_back_exactly() {
    let grasp = example("teapot_b.toml");
    let cases: [(f64, [f64; 6]); 3] = [
        (
            1.0622117761303837e-33,
            [1e-33, -2.5e-34, -3e-33, 1.0622117761303837e-33, 0.0, 2e-33],
        ),
        (1e16, [3e290, 1e290, -7e290, 1e291, -2e290, 5e290]),
        (0.005, [0.5, 0.2, -4.0, 1.0, -2.0, 0.5]),
    ];
    let text_rows: String = cases
        .iter()
        .map(|(t, w)| {
            let f: Vec<String> = std::iter::once(t)
                .chain(w)
                .map(|x| format!("{x:e}"))
                .collect();
            f.join(",") + "\n"
        })
        .collect();
    let w = wrench_text("tiny_and_huge.csv", &text_rows);
    let out = run(&["solve", s(&grasp), "--wrenches", s(&w)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let got = rows(&text(&out.stdout));
    let want = walk(&grasp, &cases.map(|c| c.1));
    assert_eq!(got.len(), 3);
    assert_eq!(got[0][0], "1.0622117761303837e-33");
    assert_eq!(got[1][0], "1e16");
    assert_eq!(got[2][0], "0.005");
    for (r, (w, (t, _))) in got.iter().zip(want.iter().zip(&cases)) {
        assert_eq!(r[0].parse::<f64>().unwrap().to_bits(), t.to_bits());
        for (field, x) in r[1..].iter().zip(w) {
            assert!(field.len() <= 24, "`{field}` is not short");
            assert_eq!(
                field.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{field} vs {x:e}"
            );
        }
    }
    // Tiny forces are written as such, not as zeros, and huge ones with an exponent.
    assert!(got[0][3].contains("e-3"), "{:?}", got[0]);
    assert!(got[1][1].contains("e289"), "{:?}", got[1]);
}

#[test]
fn sigma_over_one_is_counted_and_flagged() {
    let grasp = example("teapot_a.toml");
    let w = wrench_text(
        "over.csv",
        "0,0,0,-3,0,0,0\n0.1,0,0,-3000,0,0,0\n0.2,0,0,-30,0,0,0\n0.3,0.5,0.2,-4,1,-2,0.5\n",
    );
    let certs = scratch("over.jsonl");
    let out = run(&[
        "solve",
        s(&grasp),
        "--wrenches",
        s(&w),
        "--certificate",
        s(&certs),
        "-o",
        s(&scratch("over_out.csv")),
    ]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("2 instants need sigma > 1"), "{err}");
    let flags: Vec<(f64, bool)> = std::fs::read_to_string(&certs)
        .unwrap()
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (
                v["sigma"].as_f64().unwrap(),
                v["over_bound"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(flags.len(), 4);
    for (sigma, over) in flags {
        assert_eq!(over, sigma > 1.0, "sigma {sigma}");
    }
    let out = run(&["solve", s(&grasp), "--trajectory", "teapot"]);
    assert!(!text(&out.stderr).contains("sigma > 1"));
}

#[test]
fn the_cone_check_is_relative_to_the_forces() {
    // At |w| = 1e12 round-off in the forces is about 1e-4 N: far below the forces, far above
    // 1e-9 of max_force.
    let grasp = example("teapot_a.toml");
    let mut big = String::new();
    for i in 0..50 {
        let t = i as f64 * 0.1;
        let w = graspforce::trajectory::teapot_wrench(t).map(|x| x * 1e12);
        let f: Vec<String> = std::iter::once(t).chain(w).map(|x| x.to_string()).collect();
        big.push_str(&(f.join(",") + "\n"));
    }
    let w = wrench_text("huge.csv", &big);
    let out = run(&[
        "solve",
        s(&grasp),
        "--wrenches",
        s(&w),
        "-o",
        s(&scratch("huge_out.csv")),
    ]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("; 0 instants put a force outside its linearized friction cone"),
        "{err}"
    );
    assert!(err.contains("50 instants need sigma > 1"), "{err}");
}

fn no_inf_or_nan(s: &str) {
    let lower = s.to_ascii_lowercase();
    assert!(!lower.contains("inf") && !lower.contains("nan"), "{s}");
}

#[test]
fn a_wrench_whose_answer_overflows_is_an_error_for_its_instant_and_never_inf() {
    // Grasp (b) needs forces of 2.7 times the wrench: at 1e308 they pass f64::MAX.
    let w = wrenches(
        "huge_b.csv",
        &[
            "0,0,0,-3,0,0,0",
            "0.5,1e308,1e308,1e308,1e308,1e308,1e308",
            "1,0,0,-3,0,0,0",
        ],
    );
    let out_csv = scratch("huge_b_out.csv");
    let grasp = example("teapot_b.toml");
    for extra in [&[][..], &["--out", s(&out_csv)][..]] {
        let mut args = vec!["solve", s(&grasp), "--wrenches", s(&w)];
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
    let w = wrenches("huge_a.csv", &["0,1e308,1e308,1e308,1e308,1e308,1e308"]);
    for method in ["walk", "paper", "all-vertices", "simplex"] {
        let out = run(&[
            "solve",
            s(&example("teapot_a.toml")),
            "--wrenches",
            s(&w),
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
    let w = wrenches(
        "wide.csv",
        &[
            "0,647.0423454268839,343.7932611695429,-500.5483409116762,0.6291312881798634,-2.003055495631587,-0.9078988893573746",
            "1,10,-20,30,0.01,0.02,-0.03",
        ],
    );
    let sigmas = |method: &str| -> Vec<f64> {
        let out = run(&["solve", s(&g), "--wrenches", s(&w), "--method", method]);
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
                s(&example(grasp)),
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
