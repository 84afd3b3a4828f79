//! Wrench streams (`--wrenches`) through the real binary: bad rows named by their line and
//! left out while the good ones are written, a stream of its header alone, a line too
//! long, and devices and folders given as streams.

mod common;

use common::{
    close, example, example_arg, expect_run, expect_run_strict, expect_strict, grasp_a, no_panic,
    numeric_rows, rows, run, s, scratch, text, wrench_text, wrenches,
};

#[test]
fn bad_wrench_streams_name_the_line() {
    let cases = [
        ("w_empty.csv", "", "line 1"),
        (
            "w_header.csv",
            "t,fx,fy,fz,tx,ty\n0,1,2,3,4,5\n",
            "expected `t,fx,fy,fz,tx,ty,tz`",
        ),
        (
            "w_columns.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,3\n",
            "line 3",
        ),
        (
            "w_text.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,three,4,5,6\n",
            "line 3",
        ),
        (
            "w_nan.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,NaN\n",
            "finite",
        ),
        (
            "w_inf.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,inf,2,3,4,5,6\n",
            "line 3",
        ),
    ];
    for (name, text, word) in cases {
        let path = scratch(name);
        std::fs::write(&path, text).unwrap();
        let p = path.display().to_string();
        expect_run(
            &["solve", &example_arg("teapot_a.toml"), "--wrenches", &p],
            1,
            &[name, word],
        );
    }
}

#[test]
fn a_stream_with_only_its_header_is_named() {
    let w = wrenches("header_only.csv", &[]);
    let g = grasp_a();
    let svg = scratch("header_only.svg");
    for args in [
        vec!["plot", &g, "--wrenches", s(&w), "-o", s(&svg)],
        vec!["bench", &g, "--wrenches", s(&w)],
        vec!["bench", &g, "--wrenches", s(&w), "--gap"],
    ] {
        expect_run_strict(&args, 1, &["header_only.csv", "no instants", "t,fx,fy,fz"]);
    }
    assert!(!svg.exists());
    // solve answers an empty stream with an empty CSV.
    let out = run(&["solve", &g, "--wrenches", s(&w)]);
    expect_strict(&out, 0, &["0 instants"], "solve");
    assert_eq!(text(&out.stdout).lines().count(), 1);
}

#[test]
fn bad_rows_are_reported_in_place_and_good_rows_are_kept() {
    let line = "1".repeat(1 << 19);
    let w = wrenches(
        "mixed_rows.csv",
        &[
            "0,0,0,-2.94,0,0",
            "0.1,0,0,-2.94,0,0,0,0",
            "",
            "0.2,0,0,-2.94,0,0,0",
            "0.3,nan,0,-2.94,0,0,0",
            "0.4,abc,0,-2.94,0,0,0",
            "0.5,1e400,0,-2.94,0,0,0",
            &line,
            "0.6,0,0,-10,0,0,0",
        ],
    );
    let out = run(&["solve", &grasp_a(), "--wrenches", s(&w)]);
    expect_strict(
        &out,
        1,
        &[
            "mixed_rows.csv, line 2 (t = 0): has 6 fields; expected 7",
            "line 3 (t = 0.1): has 8 fields",
            "line 6 (t = 0.3): column `fx` is `nan`",
            "line 7 (t = 0.4): column `fx` is `abc`, not a number",
            "line 8 (t = 0.5): column `fx` is `1e400`; every value must be finite",
            "line 9: has 1 field",
            "6 instants were not solved",
        ],
        "mixed rows",
    );
    let r = numeric_rows(&out);
    assert_eq!(r.len(), 2);
    assert_eq!((r[0][0], r[1][0]), (0.2, 0.6));
    assert!(close(r[0][1], 2.94 / 20.0, 1e-12) && close(r[1][1], 0.5, 1e-12));
}

#[test]
fn devices_and_folders_as_wrench_streams_end_with_a_message() {
    let g = grasp_a();
    let dir = scratch("w_folder");
    std::fs::create_dir_all(&dir).unwrap();
    for (path, words) in [
        (
            "/dev/zero",
            &["/dev/zero", "line 1", "longer than 1048576 bytes"][..],
        ),
        ("/dev/null", &["/dev/null", "empty", "t,fx,fy,fz,tx,ty,tz"]),
        (s(&dir), &["w_folder", "directory"]),
    ] {
        for cmd in ["solve", "bench"] {
            let out = run(&[cmd, &g, "--wrenches", path]);
            expect_strict(&out, 1, words, &format!("{cmd} {path}"));
        }
    }
}

#[test]
fn a_bad_instant_is_left_out_and_the_others_are_written() {
    let w = wrench_text(
        "mid.csv",
        "0,0,0,-3,0,0,0\n\
         0.1,0,0,three,0,0,0\n\
         0.2,0,0,-3\n\
         0.3,0,0,-3,0,0,NaN\n\
         0.4,0.5,0.2,-4,1,-2,0.5\n\
         0.5,1e308,1e308,1e308,1e308,1e308,1e308\n\
         0.6,0,0,-3,0,0,1\n",
    );
    // Grasp (b) needs forces of about 2.7e308 for the instant at 0.5: past f64::MAX.
    let grasp = example("teapot_b.toml");
    let out = run(&["solve", s(&grasp), "--wrenches", s(&w)]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    no_panic(&err);
    for want in [
        "error: ",
        "mid.csv, line 3 (t = 0.1): column `fz` is `three`, not a number",
        "mid.csv, line 4 (t = 0.2): has 4 fields; expected 7",
        "mid.csv, line 5 (t = 0.3): column `tz` is `NaN`; every value must be finite",
        "mid.csv, line 7 (t = 0.5): ",
        "error: 4 instants were not solved",
        "3 instants by walk",
    ] {
        assert!(err.contains(want), "`{want}` not in: {err}");
    }
    let csv = text(&out.stdout);
    let got = rows(&csv);
    let times: Vec<&str> = got.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(times, ["0", "0.4", "0.6"]);
    for r in &got {
        assert_eq!(r.len(), 3 + 5 * 6);
        for x in r {
            assert!(x.parse::<f64>().unwrap().is_finite(), "{x} in {r:?}");
        }
    }
    // With --out, the file holds the instants that were solved: it says nothing wrong.
    let file = scratch("mid_out.csv");
    let out = run(&["solve", s(&grasp), "--wrenches", s(&w), "-o", s(&file)]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), csv);
}

#[test]
fn a_line_too_long_ends_the_stream_with_a_message() {
    let grasp = example("teapot_a.toml");
    let out = run(&["solve", s(&grasp), "--wrenches", "/dev/zero"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("/dev/zero: line 1: the line is longer than"),
        "{err}"
    );
    let long = wrench_text(
        "long.csv",
        &format!(
            "0,0,0,-3,0,0,0\n1,{}\n2,0,0,-3,0,0,0\n",
            "9".repeat(2 << 20)
        ),
    );
    let out = run(&["solve", s(&grasp), "--wrenches", s(&long)]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("long.csv, line 3: the line is longer than"),
        "{err}"
    );
    assert!(
        err.contains("long.csv could not be read past line 3"),
        "{err}"
    );
    assert_eq!(rows(&text(&out.stdout)).len(), 1);
}
