//! Usage through the real binary: unknown commands, names and flags that do not fit
//! together exit 2; numeric flags out of range or not whole numbers say what is valid;
//! `-` is refused where a file is read; a count of one is singular in every message.

mod common;

use common::{
    HANG, assert_clean, bin, example, example_arg, expect_run, expect_run_strict, expect_strict,
    finish_command, grasp_a, run, run_text, s, scratch, text, wrenches,
};

#[test]
fn usage_errors_exit_with_2() {
    let out = run(&["solve", example("teapot_a.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn unknown_names_and_usage_errors() {
    let a = example_arg("teapot_a.toml");
    expect_run(
        &["solve", &a, "--trajectory", "kettle"],
        2,
        &["invalid value 'kettle'", "possible values: teapot"],
    );
    expect_run(
        &["solve", &a, "--trajectory", "teapot", "--method", "fastest"],
        2,
        &["unknown method `fastest`"],
    );
    expect_run(&["solve", &a], 2, &["--trajectory"]);
    expect_run(
        &["solve", &a, "--trajectory", "teapot", "--wrenches", "x.csv"],
        2,
        &["cannot be used with"],
    );
    expect_run(&["info"], 2, &["GRASP"]);
    expect_run(
        &["bench", &a, "--trajectory", "teapot", "--sides", "four"],
        2,
        &["--sides"],
    );
    expect_run(&["info", &a, "--max-memory", "lots"], 2, &["not a size"]);
    expect_run(&["warp"], 2, &["unrecognized subcommand"]);
}

#[test]
fn numeric_flags_out_of_range_are_usage_errors_that_say_what_is_valid() {
    let g = example("teapot_a.toml");
    let g = s(&g);
    let bench = ["bench", g, "--trajectory", "teapot"];
    for (extra, words) in [
        (&["--sides", "2"][..], "from 3 to 1000"),
        (&["--sides", "0"], "from 3 to 1000"),
        (&["--sides", "4,2"], "from 3 to 1000"),
        (&["--sides", "1001"], "from 3 to 1000"),
        (&["--sides=-3"], "--sides"),
        (&["--cold", "0"], "from 1 to 1000000"),
    ] {
        let args = [&bench[..], extra].concat();
        let d = run_text(&args);
        assert_clean(&d, 2, &format!("{args:?}"));
        assert!(d.stderr.contains(words), "{args:?}: {}", d.stderr);
        assert!(!d.stderr.contains("force-closure"), "{}", d.stderr);
    }
    for (args, words) in [
        (
            vec!["plot", g, "--trajectory", "kettle", "-o", "x.svg"],
            "teapot",
        ),
        (
            vec!["plot", g, "--view", "--at", "nan", "-o", "x.svg"],
            "finite",
        ),
        (
            vec!["plot", g, "--view", "--at", "inf", "-o", "x.svg"],
            "finite",
        ),
        (vec!["plot", g, "--at", "1", "-o", "x.svg"], "--view"),
        (vec!["info", g, "--max-memory", "12"], "at least 1000 bytes"),
        (
            vec!["info", g, "--max-memory", "0.5k"],
            "at least 1000 bytes",
        ),
        (vec!["info", g, "--max-memory", "0"], "at least 1000 bytes"),
        (
            vec!["build", g, "-o", "t.table", "--max-memory=-1G"],
            "positive size",
        ),
    ] {
        let d = run_text(&args);
        assert_clean(&d, 2, &format!("{args:?}"));
        assert!(d.stderr.contains(words), "{args:?}: {}", d.stderr);
    }
}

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
        expect_strict(&out, 2, words, &format!("{args:?}"));
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    for jobs in ["-1", "1.5", "0", "2000"] {
        expect_run_strict(
            &["quality", &g, "--jobs", jobs],
            2,
            &["--jobs", "from 1 to 1024"],
        );
    }
    expect_run_strict(
        &["quality", &g, "--wrench="],
        2,
        &["--wrench", "empty", "six"],
    );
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
        expect_strict(
            &out,
            2,
            &["GRASP is `-`", "/dev/stdin"],
            &format!("{args:?}"),
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    expect_run_strict(
        &["solve", "--table", "-", "--trajectory", "teapot"],
        2,
        &["--table is `-`", "/dev/stdin"],
    );
    // What the message suggests works.
    let mut c = bin();
    c.args(["info", "/dev/stdin", "--json"])
        .stdin(std::fs::File::open(example("teapot_a.toml")).unwrap());
    let out = finish_command(c, HANG, "info /dev/stdin");
    expect_strict(&out, 0, &[], "info /dev/stdin");
    assert!(text(&out.stdout).contains("\"force_closure\": true"));
}

#[test]
fn counts_of_one_are_singular() {
    let w = wrenches("one_row.csv", &["0,0,0,-2.94,0,0,0"]);
    let g = grasp_a();
    let svg = scratch("one_row.svg");
    expect_run_strict(
        &["plot", &g, "--wrenches", s(&w), "-o", s(&svg)],
        0,
        &["1 instant\n"],
    );
    let out = run(&["bench", &g, "--wrenches", s(&w), "--gap", "--sides", "4"]);
    assert!(text(&out.stdout).contains(", 1 instant\n"));
    expect_run_strict(&["quality", &g, "--wrench", "1"], 2, &["has 1 component;"]);
    let table = scratch("to_stdout.table");
    let mut c = bin();
    c.args(["build", &g, "-o", "-"])
        .stdout(std::fs::File::create(&table).unwrap());
    let out = c.output().unwrap();
    expect_strict(
        &out,
        0,
        &["wrote the table to standard output"],
        "build -o -",
    );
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
        expect_strict(&out, 2, words, &format!("{args:?}"));
        assert!(out.stdout.is_empty());
    }
}
