//! `graspforce plot` through the real binary: SVG and PNG figures of the forces and of
//! the grasp's views, its usage errors, wrenches and times at the limits of `f64`, an
//! unsorted time column, any valid grasp in the views, a negative `--at`, and text a
//! figure cannot hold.

mod common;

use common::{
    PUSHING_UP, WRENCH_HEADER, assert_clean, bin, example, expect_run_strict, expect_strict, file,
    finish_text, grasp_a, run, run_text, s, scratch, text, wrenches,
};
use std::process::Stdio;
use std::time::Duration;

#[test]
fn plot_writes_svg_and_png_figures() {
    let a = example("teapot_a.toml");
    let svg = scratch("forces.svg");
    let png = scratch("forces.png");
    let view = scratch("view.png");
    let view_svg = scratch("view.svg");
    for (args, path) in [
        (
            vec!["plot", a.to_str().unwrap(), "--trajectory", "teapot", "-o"],
            &svg,
        ),
        (
            vec!["plot", a.to_str().unwrap(), "--trajectory", "teapot", "-o"],
            &png,
        ),
        (
            vec![
                "plot",
                a.to_str().unwrap(),
                "--view",
                "--trajectory",
                "teapot",
                "--at",
                "2.0",
                "-o",
            ],
            &view,
        ),
        (vec!["plot", a.to_str().unwrap(), "--view", "-o"], &view_svg),
    ] {
        let mut args = args.clone();
        args.push(path.to_str().unwrap());
        let out = run(&args);
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    }
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    for words in [
        "normal force",
        "friction limit",
        "sigma",
        "contact 1",
        "time [s]",
        "f_n [N]",
    ] {
        assert!(s.contains(words), "{words} missing from the SVG");
    }
    assert!(
        s.contains("vertex changes (34 times)"),
        "the walk changes vertex 34 times on (a)"
    );
    let v = std::fs::read_to_string(&view_svg).unwrap();
    for words in ["front view", "top view", "side view", "x [mm]"] {
        assert!(v.contains(words), "{words} missing from the view");
    }
    for p in [&png, &view] {
        let bytes = std::fs::read(p).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", p.display());
        assert!(bytes.len() > 20_000, "{} looks empty", p.display());
    }
}

#[test]
fn plot_usage_errors_exit_with_2() {
    let a = example("teapot_a.toml");
    let a = a.to_str().unwrap();
    let out = run(&["plot", a, "--trajectory", "teapot", "-o", "forces.jpg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains(".svg or .png"));
    let out = run(&["plot", a, "-o", "forces.svg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--trajectory"));
    let out = run(&["plot", a, "--at", "1.0", "-o", "v.svg"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&[
        "plot",
        a,
        "--trajectory",
        "teapot",
        "-o",
        "/no/such/folder/f.svg",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("does not exist"));
}

#[test]
fn plot_finishes_on_wrenches_and_times_at_the_limits_of_f64() {
    let g = example("teapot_a.toml");
    let cases: [(&str, &[&str], Option<&str>); 7] = [
        (
            "huge_force.csv",
            &["0,0,0,-5,0,0,0", "1,0,0,-1e308,0,0,0"],
            Some("×1e308"),
        ),
        (
            "largest_force.csv",
            &["0,0,0,-5,0,0,0", "1,0,0,-1.7e308,0,0,0"],
            None,
        ),
        (
            "huge_wrench.csv",
            &["0,0,0,-5,0,0,0", "1,1e308,1e308,1e308,1e308,1e308,1e308"],
            None,
        ),
        (
            "huge_times.csv",
            &["-1e308,0,0,-5,0,0,0", "1e308,0,0,-5,0,0,0"],
            Some("×1e308"),
        ),
        ("one_huge_time.csv", &["1e308,0,0,-5,0,0,0"], None),
        (
            "tiny_force.csv",
            &["0,0,0,-1e-300,0,0,0", "1,0,0,-2e-300,0,0,0"],
            Some("×1e-300"),
        ),
        (
            "equal_times.csv",
            &["3,0,0,-5,0,0,0", "3,0,0,-6,0,0,0"],
            None,
        ),
    ];
    for (name, rows, label) in cases {
        let w = wrenches(name, rows);
        let out = scratch(&name.replace(".csv", ".svg"));
        let _ = std::fs::remove_file(&out);
        let d = run_text(&["plot", s(&g), "--wrenches", s(&w), "-o", s(&out)]);
        match d.status.code() {
            Some(0) => {
                assert_clean(&d, 0, name);
                let svg = std::fs::read_to_string(&out).unwrap();
                assert!(svg.trim_end().ends_with("</svg>"), "{name}");
                if let Some(label) = label {
                    assert!(svg.contains(label), "{name}: no `{label}` on an axis");
                }
                assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
            }
            _ => {
                assert_clean(&d, 1, name);
                assert!(
                    d.stderr.starts_with("error: ") && d.stderr.contains("t = "),
                    "{name}: {}",
                    d.stderr
                );
                assert!(!out.exists(), "{name}: a figure was left behind");
            }
        }
    }
}

#[test]
fn an_unsorted_time_column_is_plotted_in_order_of_time_with_a_note() {
    let rows = [
        "0,0,0,-5,0,0,0",
        "0.1,0.3,0,-6,0,0,0.1",
        "0.2,0,0.4,-7,0.1,0,0",
        "0.3,0,0,-4,0,0.1,0",
    ];
    let shuffled = [rows[0], rows[2], rows[1], rows[3]];
    // The same file name in two folders, so that the titles agree.
    let sorted_dir = scratch("sorted/x").parent().unwrap().to_owned();
    let shuffled_dir = scratch("shuffled/x").parent().unwrap().to_owned();
    std::fs::create_dir_all(&sorted_dir).unwrap();
    std::fs::create_dir_all(&shuffled_dir).unwrap();
    let mut figures = Vec::new();
    for (dir, rows) in [(&sorted_dir, &rows), (&shuffled_dir, &shuffled)] {
        let mut t = String::from(WRENCH_HEADER);
        for r in rows.iter() {
            t.push_str(r);
            t.push('\n');
        }
        std::fs::write(dir.join("w.csv"), t).unwrap();
        let child = bin()
            .current_dir(dir)
            .args([
                "plot",
                s(&example("teapot_a.toml")),
                "--wrenches",
                "w.csv",
                "-o",
                "f.svg",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let d = finish_text(child, Duration::from_secs(60), "plot");
        assert_clean(&d, 0, "plot");
        figures.push((std::fs::read(dir.join("f.svg")).unwrap(), d.stderr));
    }
    assert!(!figures[0].1.contains("note"), "{}", figures[0].1);
    assert!(
        figures[1]
            .1
            .contains("instant 3 (t = 0.1) comes after t = 0.2"),
        "{}",
        figures[1].1
    );
    assert!(
        figures[0].0 == figures[1].0,
        "the shuffled stream's figure differs from the sorted one's"
    );
}

#[test]
fn plot_view_draws_any_valid_grasp_even_huge_or_not_force_closure() {
    // Positions of 1e95 mm (about as large as a grasp file may go: moments up to 1e100),
    // and a grasp that cannot resist a pull: drawing the grasp needs no table, and the axes
    // scale to the numbers.
    let text = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let huge: String = text
        .lines()
        .map(|l| match l.strip_prefix("position = [") {
            Some(rest) => {
                let inner = &rest[..rest.find(']').unwrap()];
                let scaled: Vec<String> = inner
                    .split(',')
                    .map(|x| format!("{:e}", x.trim().parse::<f64>().unwrap() * 1e95))
                    .collect();
                format!("position = [{}]\n", scaled.join(", "))
            }
            None => format!("{l}\n"),
        })
        .collect();
    let huge_path = scratch("huge_grasp.toml");
    std::fs::write(&huge_path, huge).unwrap();
    for (g, label) in [
        (huge_path, Some("×1e96")),
        (file("up_view.toml", PUSHING_UP), None),
    ] {
        let out = scratch(&format!("{}.svg", g.file_stem().unwrap().to_str().unwrap()));
        let d = run_text(&["plot", s(&g), "--view", "-o", s(&out)]);
        assert_clean(&d, 0, s(&g));
        let svg = std::fs::read_to_string(&out).unwrap();
        assert!(svg.contains("front view"), "{}", s(&g));
        if let Some(label) = label {
            assert!(svg.contains(label), "{}: no `{label}`", s(&g));
        }
    }
}

#[test]
fn a_negative_time_is_a_time_for_plot_at() {
    // Instants at t = -1 and t = 0.5: `--at -1` draws the first.
    let w = wrenches(
        "negative_t.csv",
        &["-1,0,0,-2.94,0,0,0", "0.5,0,0,-5,0,0,0"],
    );
    let svg = scratch("negative_t.svg");
    let g = grasp_a();
    let args = [
        "plot",
        &g,
        "--view",
        "--wrenches",
        s(&w),
        "--at",
        "-1",
        "-o",
    ];
    let out = run(&[&args[..], &[s(&svg)]].concat());
    expect_strict(&out, 0, &["wrote"], "plot --at -1");
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(
        figure.contains("forces at t = -1 s"),
        "not the instant at -1"
    );
}

#[test]
fn control_characters_do_not_break_an_svg() {
    let named = file(
        "ctl\u{1}\u{1b}name.toml",
        std::fs::read(example("teapot_a.toml")).unwrap(),
    );
    let svg = scratch("ctl.svg");
    for args in [
        vec![
            "plot",
            s(&named),
            "--trajectory",
            "teapot",
            "--force-unit",
            "N\u{1}\u{1b}[31m",
            "--time-unit",
            "s\u{7}",
            "-o",
            s(&svg),
        ],
        vec!["plot", s(&named), "--view", "-o", s(&svg)],
    ] {
        expect_run_strict(&args, 0, &["wrote"]);
        let figure = std::fs::read(&svg).unwrap();
        // XML 1.0 allows no control characters but tab, line feed and carriage return.
        let bad = (figure.iter()).position(|&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'));
        assert_eq!(bad, None, "{args:?}: a control character in the SVG");
        assert!(text(&figure).contains('\u{fffd}'), "{args:?}");
    }
}
