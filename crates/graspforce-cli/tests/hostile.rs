//! Hostile input against every subcommand, through the real binary: files that are not
//! what they claim (devices, FIFOs, directories, tables for grasps, `-`), numbers and
//! flags at and past their limits, output paths that cannot be written, and text a figure
//! cannot hold.
//!
//! Each case ends in a correct answer, or an error on standard error that says what is
//! wrong, where and what would be valid, with exit 1 (bad input) or 2 (bad usage); never a
//! panic, a hang, a wrong or partial result presented as complete, or a lost good row.
//! The numbers expected come from hand formulas: on the paper's grasp (a), an external
//! wrench `(0, 0, -S, 0, 0, 0)` is resisted by contact 1 alone, which pushes up along its
//! normal `+z` from `(0, 0, -20)` (no moment) and is the only contact whose cone has an
//! upward component (the other normals have `n_z = -1/2` and friction 0.2, so their edges'
//! `z` is at most `-1/2 + 0.2 sqrt(3)/2 < 0`); so `sigma = S / max_force_1 = S / 20`, for
//! the linearized and the exact cones alike.

mod common;

use common::{
    HANG, PUSHING_UP, bin, example, file, finish_command, folder, run, s, scratch, text,
    unprivileged, wrenches,
};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The paper's grasp (a).
fn grasp_a() -> String {
    example("teapot_a.toml").display().to_string()
}

/// Expects what [`common::expect`] does, and none of what a raw library or clap message
/// would print.
fn expect(out: &Output, code: i32, words: &[&str], what: &str) -> String {
    let err = common::expect(out, code, words, what);
    for bad in ["RUST_BACKTRACE", "invalid digit", "tip: to pass"] {
        assert!(!err.contains(bad), "{what}: `{bad}` in: {err}");
    }
    err
}

fn expect_run(args: &[&str], code: i32, words: &[&str]) -> String {
    expect(&run(args), code, words, &format!("{args:?}"))
}

/// The CSV rows of `solve`'s output after its header, as numbers.
fn rows(out: &Output) -> Vec<Vec<f64>> {
    text(&out.stdout)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// A folder anyone may write, for runs as another user.
fn open_folder(name: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = folder(name);
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).unwrap();
    dir
}

// Cases that went wrong.

#[test]
fn numeric_flags_that_are_not_whole_numbers_say_what_is_valid() {
    let g = grasp_a();
    let bench = ["bench", &g, "--trajectory", "teapot"];
    for (extra, words) in [
        (&["--time", "-1"][..], &["--time", "milliseconds"][..]),
        (&["--time=-1"], &["--time", "milliseconds"]),
        (&["--time", "1.5"], &["--time", "milliseconds"]),
        (&["--cold", "-5"], &["--cold", "from 1 to 1000000"]),
        (&["--cold", "1e3"], &["--cold", "from 1 to 1000000"]),
        (&["--sides", "3.5"], &["--sides", "from 3 to 1000"]),
        (&["--sides", "-4"], &["--sides", "from 3 to 1000"]),
    ] {
        let args = [&bench[..], extra].concat();
        let out = run(&args);
        expect(&out, 2, words, &format!("{args:?}"));
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    for jobs in ["-1", "1.5", "0", "2000"] {
        expect_run(
            &["quality", &g, "--jobs", jobs],
            2,
            &["--jobs", "from 1 to 1024"],
        );
    }
    expect_run(
        &["quality", &g, "--wrench="],
        2,
        &["--wrench", "empty", "six"],
    );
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
    expect(&out, 0, &["wrote"], "plot --at -1");
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(
        figure.contains("forces at t = -1 s"),
        "not the instant at -1"
    );
}

#[test]
fn an_output_path_ending_in_a_slash_is_refused_before_any_work() {
    let g = grasp_a();
    let existing = file("slash_existing.csv", "old\n");
    let missing = scratch("slash_missing");
    let _ = std::fs::remove_dir_all(&missing);
    for target in [format!("{}/", s(&missing)), format!("{}/", s(&existing))] {
        let figure = format!("{}.svg/", target.trim_end_matches('/'));
        let runs: [Vec<&str>; 4] = [
            vec!["solve", &g, "--trajectory", "teapot", "-o", &target],
            vec![
                "solve",
                &g,
                "--trajectory",
                "teapot",
                "-o",
                "/dev/null",
                "--certificate",
                &target,
            ],
            vec!["build", &g, "-o", &target],
            vec!["plot", &g, "--view", "-o", &figure],
        ];
        for args in runs {
            let err = expect_run(&args, 2, &["ends in `/`", "give a file name"]);
            // Refused before the stream was solved, not after it.
            assert!(!err.contains("instants by walk"), "{args:?}: {err}");
            assert!(!missing.exists(), "{args:?}");
        }
    }
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old\n");
}

#[test]
fn a_read_only_output_file_is_not_replaced() {
    use std::os::unix::fs::PermissionsExt;
    let dir = open_folder("read_only");
    let g = grasp_a();
    let w = wrenches("read_only_w.csv", &["0,0,0,-2.94,0,0,0"]);
    for (name, args) in [
        (
            "ro.csv",
            vec!["solve", &g, "--wrenches", s(&w), "--quiet", "-o"],
        ),
        ("ro.table", vec!["build", &g, "-o"]),
        ("ro.svg", vec!["plot", &g, "--view", "-o"]),
    ] {
        let target = dir.join(name);
        std::fs::write(&target, "old").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o444)).unwrap();
        let args = [&args[..], &[s(&target)]].concat();
        let Some(cmd) = unprivileged(&args) else {
            return; // Root without setpriv: every file is writable.
        };
        let out = finish_command(cmd, HANG, &format!("{args:?}"));
        expect(
            &out,
            1,
            &[name, "read-only", "chmod u+w"],
            &format!("{args:?}"),
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old", "{args:?}");
        let mode = std::fs::metadata(&target).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o444);
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 3, "a temporary was left behind");
}

#[test]
fn solve_checks_its_outputs_before_it_builds() {
    // Four contacts pushing up: not force-closure, refused by the build. An --out in a
    // folder that does not exist is refused first, as build and plot refuse it.
    let up = file("pushing_up.toml", PUSHING_UP);
    let out = scratch("no_such_folder/x.csv");
    let err = expect_run(
        &["solve", s(&up), "--trajectory", "teapot", "-o", s(&out)],
        1,
        &["does not exist"],
    );
    assert!(!err.contains("force-closure"), "{err}");
}

#[test]
fn bench_gap_prints_sigmas_of_any_magnitude_readably() {
    let g = grasp_a();
    for (name, load) in [("gap_huge.csv", 1e300), ("gap_tiny.csv", 1e-9)] {
        let w = wrenches(name, &[&format!("0,0,0,{},0,0,0", -load)]);
        let out = run(&["bench", &g, "--gap", "--sides", "4", "--wrenches", s(&w)]);
        expect(&out, 0, &[], name);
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

#[test]
fn bench_takes_the_memory_budget_its_refusals_name() {
    let g = grasp_a();
    let err = expect_run(
        &[
            "bench",
            &g,
            "--trajectory",
            "teapot",
            "--sides",
            "300",
            "--max-memory",
            "1M",
        ],
        1,
        &["memory budget of 1 MiB", "--max-memory"],
    );
    assert!(!err.contains("unexpected argument"), "{err}");
    expect_run(
        &["bench", &g, "--trajectory", "teapot", "--max-memory", "10"],
        2,
        &["at least 1000 bytes"],
    );
}

#[test]
fn bench_refuses_a_stream_too_long_to_time_at_once() {
    let mut t = String::from("t,fx,fy,fz,tx,ty,tz\n");
    for k in 0..100_001 {
        t.push_str(&format!("{k},0,0,-2.94,0,0,0\n"));
    }
    let w = file("too_long.csv", t);
    let started = Instant::now();
    let out = run(&["bench", &grasp_a(), "--wrenches", s(&w), "--time", "10"]);
    expect(
        &out,
        1,
        &["too_long.csv", "100001 instants", "at most 100000"],
        "bench",
    );
    assert!(out.stdout.is_empty());
    assert!(started.elapsed() < Duration::from_secs(30));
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
        expect_run(&args, 0, &["wrote"]);
        let figure = std::fs::read(&svg).unwrap();
        // XML 1.0 allows no control characters but tab, line feed and carriage return.
        let bad = (figure.iter()).position(|&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'));
        assert_eq!(bad, None, "{args:?}: a control character in the SVG");
        assert!(text(&figure).contains('\u{fffd}'), "{args:?}");
    }
}

#[test]
fn dash_is_refused_where_a_file_is_read() {
    let g = grasp_a();
    for args in [
        vec!["info", "-"],
        vec!["build", "-", "-o", "x.table"],
        vec!["solve", "-", "--trajectory", "teapot"],
        vec!["plot", "-", "--view", "-o", "x.svg"],
        vec!["bench", "-", "--gap"],
        vec!["quality", &g, "-"],
    ] {
        let out = run(&args);
        expect(
            &out,
            2,
            &["GRASP is `-`", "/dev/stdin"],
            &format!("{args:?}"),
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    expect_run(
        &["solve", "--table", "-", "--trajectory", "teapot"],
        2,
        &["--table is `-`", "/dev/stdin"],
    );
    // What the message suggests works.
    let mut c = bin();
    c.args(["info", "/dev/stdin", "--json"])
        .stdin(std::fs::File::open(example("teapot_a.toml")).unwrap());
    let out = finish_command(c, HANG, "info /dev/stdin");
    expect(&out, 0, &[], "info /dev/stdin");
    assert!(text(&out.stdout).contains("\"force_closure\": true"));
}

#[test]
fn a_table_file_given_for_a_grasp_is_named_as_one() {
    let table = scratch("given_for_grasp.table");
    expect_run(&["build", &grasp_a(), "-o", s(&table)], 0, &[]);
    for args in [
        vec!["info", s(&table)],
        vec!["solve", s(&table), "--trajectory", "teapot"],
    ] {
        let err = expect_run(&args, 1, &["table file", "solve --table"]);
        assert!(!err.contains("UTF-8"), "{args:?}: {err}");
    }
    // quality says it in the table's row, and keeps the good row after it.
    let out = run(&["quality", s(&table), &grasp_a()]);
    expect(&out, 1, &["1 of 2 grasps"], "quality");
    let csv = text(&out.stdout);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[1].contains("table file") && lines[1].contains("solve --table"));
    assert!(
        !lines[1].contains("UTF-8") && lines[2].contains(",true,"),
        "{csv}"
    );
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
        expect_run(&args, 1, &["header_only.csv", "no instants", "t,fx,fy,fz"]);
    }
    assert!(!svg.exists());
    // solve answers an empty stream with an empty CSV.
    let out = run(&["solve", &g, "--wrenches", s(&w)]);
    expect(&out, 0, &["0 instants"], "solve");
    assert_eq!(text(&out.stdout).lines().count(), 1);
}

#[test]
fn counts_of_one_are_singular() {
    let w = wrenches("one_row.csv", &["0,0,0,-2.94,0,0,0"]);
    let g = grasp_a();
    let svg = scratch("one_row.svg");
    expect_run(
        &["plot", &g, "--wrenches", s(&w), "-o", s(&svg)],
        0,
        &["1 instant\n"],
    );
    let out = run(&["bench", &g, "--wrenches", s(&w), "--gap", "--sides", "4"]);
    assert!(text(&out.stdout).contains(", 1 instant\n"));
    expect_run(&["quality", &g, "--wrench", "1"], 2, &["has 1 component;"]);
    let table = scratch("to_stdout.table");
    let mut c = bin();
    c.args(["build", &g, "-o", "-"])
        .stdout(std::fs::File::create(&table).unwrap());
    let out = c.output().unwrap();
    expect(
        &out,
        0,
        &["wrote the table to standard output"],
        "build -o -",
    );
}

// Cases that already behave, kept that way.

#[test]
fn files_that_are_not_grasp_files_are_refused_at_once() {
    let dir = scratch("a_folder");
    std::fs::create_dir_all(&dir).unwrap();
    // 100 MB of zeros without writing them: a sparse file.
    let huge = scratch("huge.toml");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(100 << 20)
        .unwrap();
    let cases: [(PathBuf, &[&str]); 7] = [
        (scratch("missing.toml"), &["missing.toml", "No such file"]),
        (dir, &["a_folder", "directory"]),
        (file("empty.toml", ""), &["empty.toml", "empty"]),
        (
            file("binary.toml", [0u8, 159, 146, 150, 255, 1, 2, 3]),
            &["binary.toml", "not a text file"],
        ),
        (
            file("truncated.toml", "friction_sides = 4\n[[contacts]]\nposit"),
            &["truncated.toml", "line 3"],
        ),
        (huge, &["huge.toml", "larger than 64 MiB"]),
        (PathBuf::from("/dev/zero"), &["/dev/zero", "larger than"]),
    ];
    for (path, words) in cases {
        expect_run(&["info", s(&path)], 1, words);
        // quality gives it a row and keeps the good one after it.
        let out = run(&["quality", s(&path), &grasp_a()]);
        expect(&out, 1, &["1 of 2 grasps"], s(&path));
        let csv = text(&out.stdout);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3, "{csv}");
        assert!(lines[2].contains(",true,"), "{csv}");
    }
}

#[test]
fn an_unreadable_grasp_file_is_refused_by_name() {
    use std::os::unix::fs::PermissionsExt;
    let dir = open_folder("unreadable");
    let g = dir.join("locked.toml");
    std::fs::copy(example("teapot_a.toml"), &g).unwrap();
    std::fs::set_permissions(&g, std::fs::Permissions::from_mode(0o000)).unwrap();
    let Some(cmd) = unprivileged(&["info", s(&g)]) else {
        return;
    };
    let out = finish_command(cmd, HANG, "info locked.toml");
    expect(&out, 1, &["locked.toml", "Permission denied"], "info");
}

#[test]
fn a_grasp_through_a_fifo_is_read() {
    let fifo = scratch("grasp.fifo");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            std::fs::write(&fifo, std::fs::read(example("teapot_a.toml")).unwrap()).unwrap()
        })
    };
    let out = run(&["info", s(&fifo), "--json"]);
    writer.join().unwrap();
    expect(&out, 0, &[], "info FIFO");
    assert!(text(&out.stdout).contains("\"vertices\": 861"));
}

#[test]
fn grasp_files_with_bad_values_name_the_field_and_what_is_valid() {
    let a = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let first = |from: &str, to: &str| {
        let changed = a.replacen(from, to, 1);
        assert_ne!(changed, a, "{from}");
        changed
    };
    let cases: [(&str, String, &[&str]); 12] = [
        (
            "nan.toml",
            first("friction = 0.2", "friction = nan"),
            &["contact 1", "`friction`", ">= 0"],
        ),
        (
            "inf.toml",
            first("max_force = 20.0", "max_force = inf"),
            &["contact 1", "`max_force`", "> 0"],
        ),
        (
            "e309.toml",
            first("max_force = 20.0", "max_force = 1e309"),
            &["line 9", "overflowed"],
        ),
        (
            "negative_friction.toml",
            first("friction = 0.2", "friction = -0.2"),
            &["contact 1", "`friction`", ">= 0"],
        ),
        (
            "zero_force.toml",
            first("max_force = 20.0", "max_force = 0.0"),
            &["contact 1", "`max_force`", "> 0"],
        ),
        (
            "sides0.toml",
            first("friction_sides = 10", "friction_sides = 0"),
            &["`friction_sides` is 0", "at least 3"],
        ),
        (
            "sides2.toml",
            first("friction_sides = 10", "friction_sides = 2"),
            &["`friction_sides` is 2", "at least 3"],
        ),
        (
            "sides_huge.toml",
            first(
                "friction_sides = 10",
                "friction_sides = 18446744073709551615",
            ),
            &["`friction_sides` is 18446744073709551615", "from 3 to 4096"],
        ),
        (
            "duplicate.toml",
            first(
                "friction_sides = 10",
                "friction_sides = 10\nfriction_sides = 8",
            ),
            &["line 4", "duplicate key"],
        ),
        (
            "unknown.toml",
            first("friction_sides = 10", "friction_sides = 10\nfrction = 3"),
            &["unknown field `frction`", "expected one of"],
        ),
        (
            "wrong_type.toml",
            first("friction = 0.2", "friction = \"high\""),
            &["line 8", "invalid type"],
        ),
        (
            "short_vector.toml",
            first("position = [0.0, 0.0, -20.0]", "position = [0.0, -20.0]"),
            &["contact 1", "`position`", "exactly three numbers"],
        ),
    ];
    for (name, toml, words) in cases {
        let p = file(name, toml);
        expect_run(&["info", s(&p)], 1, &[&[name][..], words].concat());
    }
}

#[test]
fn crlf_and_a_byte_order_mark_read_as_plain_text() {
    let a = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let g = file(
        "bom_crlf.toml",
        format!("\u{feff}{}", a.replace('\n', "\r\n")),
    );
    let w = file(
        "bom_crlf.csv",
        "\u{feff}t,fx,fy,fz,tx,ty,tz\r\n0,0,0,-2.94,0,0,0\r\n0.005,0,0,-5,0,0,0\r\n",
    );
    let out = run(&["solve", s(&g), "--wrenches", s(&w)]);
    expect(&out, 0, &["2 instants"], "BOM and CRLF");
    let r = rows(&out);
    assert_eq!(r.len(), 2);
    for (row, load) in r.iter().zip([2.94, 5.0]) {
        assert!(close(row[1], load / 20.0, 1e-12), "{row:?}");
        // f1_n carries the whole load.
        assert!(close(row[3], load, 1e-12), "{row:?}");
    }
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
    expect(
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
    let r = rows(&out);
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
            expect(&out, 1, words, &format!("{cmd} {path}"));
        }
    }
}

#[test]
fn flags_out_of_range_are_usage_errors() {
    let g = grasp_a();
    for (args, words) in [
        (
            vec!["quality", &g, "--wrench", "1,2,3,4,5"],
            &["5 components", "six"][..],
        ),
        (
            vec!["quality", &g, "--wrench", "nan,0,0,0,0,0"],
            &["fx `nan`", "finite"],
        ),
        (
            vec!["bench", &g, "--trajectory", "teapot", "--sides", "0"],
            &["--sides"],
        ),
        (
            vec!["plot", &g, "--view", "--at", "nan", "-o", "x.svg"],
            &["finite"],
        ),
        (
            vec!["info", &g, "--max-memory", "0"],
            &["at least 1000 bytes"],
        ),
    ] {
        let out = run(&args);
        expect(&out, 2, words, &format!("{args:?}"));
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn outputs_that_cannot_be_written_say_why() {
    let g = grasp_a();
    let missing = scratch("no_folder_here/t.table");
    expect_run(&["build", &g, "-o", s(&missing)], 1, &["does not exist"]);
    expect_run(
        &["build", &g, "-o", "/dev/full"],
        1,
        &["/dev/full", "No space left", "free some space"],
    );
    let folder = scratch("out_folder");
    std::fs::create_dir_all(&folder).unwrap();
    expect_run(
        &["solve", &g, "--trajectory", "teapot", "-o", s(&folder)],
        1,
        &["it is a directory"],
    );
}

#[test]
fn a_reader_that_leaves_early_ends_quality_quietly() {
    let (r, w) = std::io::pipe().unwrap();
    drop(r);
    let many: Vec<String> = (0..200).map(|_| grasp_a()).collect();
    let mut c = bin();
    c.arg("quality")
        .args(&many)
        .arg("missing.toml")
        .stdin(Stdio::null())
        .stdout(Stdio::from(w))
        .stderr(Stdio::piped());
    let out = common::finish(
        c.spawn().unwrap(),
        Duration::from_secs(60),
        "quality | (closed)",
    );
    expect(&out, 0, &[], "quality | (closed)");
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

#[test]
fn a_table_damaged_anywhere_is_refused() {
    let table = scratch("damaged_src.table");
    let small = file(
        "small.toml",
        std::fs::read_to_string(example("teapot_a.toml"))
            .unwrap()
            .replace("friction_sides = 10", "friction_sides = 3"),
    );
    expect_run(&["build", s(&small), "-o", s(&table)], 0, &[]);
    let good = std::fs::read(&table).unwrap();
    let bad = scratch("damaged.table");
    // Every bit of the header, and bits spread over the payload.
    let step = (good.len() * 8 / 97).max(1);
    let bits = (0..24 * 8).chain((24 * 8..good.len() * 8).step_by(step));
    for bit in bits {
        let mut b = good.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        std::fs::write(&bad, &b).unwrap();
        expect_run(
            &["solve", "--table", s(&bad), "--trajectory", "teapot"],
            1,
            &["damaged.table", "table file"],
        );
    }
    for len in [0, 8, 23, 24, good.len() - 1] {
        std::fs::write(&bad, &good[..len]).unwrap();
        expect_run(
            &["solve", "--table", s(&bad), "--trajectory", "teapot"],
            1,
            &["damaged.table", "table file"],
        );
    }
}
