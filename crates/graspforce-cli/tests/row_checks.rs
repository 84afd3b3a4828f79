//! Rows whose numbers double precision cannot keep, through the real binary: the screen
//! refuses such grasps by the field and contact that cause it and advises a value that
//! builds; answers at any wrench scale are checked relative to their own load (no spurious
//! cone departure, a certificate's residual never 0 by overflow nor null). Equilibrium of
//! the rows written is computed here from the grasp's positions and normals and the CSV's
//! forces, not by the binary.

mod common;

use common::{example, file, run, s, scratch, text, wrench_text};

/// `examples/pinch_soft.toml` with contact 1's torsional friction `mu_tau`.
fn pinch(mu_tau: &str) -> String {
    let g = std::fs::read_to_string(example("pinch_soft.toml")).unwrap();
    let at = g.find("torsional_friction = 2.0").unwrap();
    let end = at + g[at..].find('\n').unwrap();
    format!("{}torsional_friction = {mu_tau}{}", &g[..at], &g[end..])
}

/// The teapot grasp (a) with contact 1's friction `mu`.
fn teapot_friction(mu: &str) -> String {
    let g = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    g.replacen("friction = 0.2", &format!("friction = {mu}"), 1)
}

/// The number right after `prefix` in `text`.
fn number_after(text: &str, prefix: &str) -> f64 {
    let at = text
        .find(prefix)
        .unwrap_or_else(|| panic!("no {prefix:?} in {text}"));
    let rest = &text[at + prefix.len()..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || "eE.-+".contains(c)))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("no number after {prefix:?} in {text}"))
}

/// The pinch's equilibrium residual of one CSV row, computed here: both fingertips on the
/// x axis at ±20 mm with normals ∓x, so contact i's wrench is `[f; r_i × f + tau_i n_i]`.
fn pinch_residual(header: &str, row: &str, w_ext: [f64; 6]) -> f64 {
    let names: Vec<&str> = header.split(',').collect();
    let values: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
    let get = |n: &str| values[names.iter().position(|h| *h == n).unwrap()];
    let mut total = w_ext;
    for (i, (r, n)) in [
        ([20.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ([-20.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ]
    .iter()
    .enumerate()
    {
        let f = ["x", "y", "z"].map(|c| get(&format!("f{}_{c}", i + 1)));
        let tau = get(&format!("f{}_tau", i + 1));
        let m = [
            r[1] * f[2] - r[2] * f[1],
            r[2] * f[0] - r[0] * f[2],
            r[0] * f[1] - r[1] * f[0],
        ];
        for a in 0..3 {
            total[a] += f[a];
            total[3 + a] += m[a] + tau * n[a];
        }
    }
    let norm = |w: &[f64; 6]| {
        (w[..3].iter().map(|x| x * x).sum::<f64>()
            + w[3..].iter().map(|x| x * x / 400.0).sum::<f64>())
        .sqrt()
    };
    norm(&total) / norm(&w_ext)
}

/// A torsional friction beyond what double precision keeps (1e50 gave f1_tau = 4e35 N·mm for
/// a 2 N load, with exit 0) is refused before anything is solved, naming contact 1 and
/// its field, on both sides of the range that was refused before (1e6 .. 1e10) and beyond;
/// the advised value builds and balances the load.
#[test]
fn a_huge_torsional_friction_is_refused_by_its_contact_and_its_advice_builds() {
    let w = wrench_text("pinch_row.csv", "1,0,0,-2,0,0,0\n");
    let mut advised = Vec::new();
    for mu_tau in ["1e6", "1e10", "1e12", "1e50", "1e98"] {
        let g = file(&format!("pinch_{mu_tau}.toml"), pinch(mu_tau));
        let out = run(&["solve", s(&g), "--wrenches", s(&w)]);
        let err = text(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(1),
            "torsional friction {mu_tau}: {err}"
        );
        assert!(
            out.stdout.is_empty(),
            "a row was written: {}",
            text(&out.stdout)
        );
        assert!(
            err.contains("contact 1:") && !err.contains("contact 2"),
            "torsional friction {mu_tau} is not refused by contact 1 alone: {err}"
        );
        assert!(err.contains("torsional friction"), "{err}");
        advised.push(number_after(&err, "torsional_friction at most "));
    }
    let most = advised[0];
    assert!(advised.iter().all(|&a| a == most), "{advised:?}");
    assert!((1e3..1e6).contains(&most), "advice {most:e}");
    // The advice, and a value below it, build; the row balances the load.
    for mu_tau in [most, most / 3.0] {
        let g = file("pinch_advised.toml", pinch(&format!("{mu_tau:e}")));
        let out = run(&["solve", s(&g), "--wrenches", s(&w)]);
        let err = text(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(0),
            "torsional friction {mu_tau:e}: {err}"
        );
        let csv = text(&out.stdout);
        let mut lines = csv.lines();
        let header = lines.next().unwrap();
        let row = lines.next().unwrap();
        let r = pinch_residual(header, row, [0.0, 0.0, -2.0, 0.0, 0.0, 0.0]);
        assert!(
            r <= 1e-9,
            "torsional friction {mu_tau:e}: residual {r:e}: {row}"
        );
    }
}

/// Teapot (a) with one contact at friction 1e-7 is told the least friction that builds,
/// and that friction (and more) builds: no second check refuses what the first advised.
#[test]
fn the_least_friction_advised_builds() {
    let g = file("teapot_thin.toml", teapot_friction("1e-7"));
    let out = run(&["info", s(&g)]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("contact 1:") && err.contains("friction 1e-7"),
        "{err}"
    );
    let least = number_after(&err, "or at least ");
    assert!(err.contains("with 10-sided cones"), "{err}");
    for mu in [least, least * 1.5, least * 3.0, least * 10.0] {
        let g = file("teapot_least.toml", teapot_friction(&format!("{mu:e}")));
        let out = run(&["info", s(&g)]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "friction {mu:e} (advised {least:e}): {}",
            text(&out.stderr)
        );
    }
}

/// A contact copied 1 µm from another on the 66 mm teapot is refused by the rule of
/// docs/method.md#known-limitations (1e-4 .. 1e-11 relative), naming both contacts and
/// their distance.
#[test]
fn a_near_copy_is_refused_by_the_stated_rule() {
    let mut g = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    g.push_str(
        "\n[[contacts]]\nposition = [0.001, 0.0, -20.0]\nnormal = [0.0, 0.0, 1.0]\n\
         friction = 0.2\nmax_force = 20.0\n",
    );
    let p = file("teapot_copy.toml", &g);
    let out = run(&["info", s(&p)]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("contacts 1 and 5:"), "{err}");
    let d = number_after(&err, "relative distance ");
    assert!((1e-11..1e-4).contains(&d), "{err}");
    assert!(err.contains("below 1e-4"), "{err}");
    assert!(
        err.contains("make contact 5 an exact copy of contact 1"),
        "{err}"
    );
}

/// After a row at 1e200 N, the summary counts no force outside its cone (the cone check is
/// relative to the instant's load), and every certificate has a finite, small
/// `primal_residual` at 1e155 and 1e200 (not 0.0 by overflow, not null).
#[test]
fn huge_wrenches_are_checked_relative_to_their_load() {
    let w = wrench_text(
        "huge.csv",
        "0,0,0,-1,0,0,0\n1,1e200,-2e200,-3e200,1e201,2e200,0\n\
         2,0.3,-0.2,-1,5,-4,0.5\n3,1e155,2e154,-3e155,1e156,0,2e156\n4,0,1,-2,3,0,0\n",
    );
    let csv = scratch("huge_out.csv");
    let cert = scratch("huge_cert.jsonl");
    let a = example("teapot_a.toml");
    let out = run(&[
        "solve",
        s(&a),
        "--wrenches",
        s(&w),
        "-o",
        s(&csv),
        "--certificate",
        s(&cert),
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("0 instants put a force outside"), "{err}");
    let lines = std::fs::read_to_string(&cert).unwrap();
    assert_eq!(lines.lines().count(), 5, "{lines}");
    for line in lines.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let r = v["primal_residual"]
            .as_f64()
            .unwrap_or_else(|| panic!("primal_residual is not a number: {line}"));
        assert!(r <= 1e-12, "{line}");
    }
    for method in ["paper", "all-vertices", "simplex"] {
        let out = run(&["solve", s(&a), "--wrenches", s(&w), "--method", method]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{method}: {err}");
        assert_eq!(text(&out.stdout).lines().count(), 6, "{method}");
    }
}
