//! Standard output and standard error through the real binary: a reader that goes away, at
//! once or after reading a little, ends each command quietly with 0; a full standard
//! output is an error, not a panic; a closed, full or broken standard error is no crash.

mod common;

use common::{
    PUSHING_UP, WRENCH_HEADER, assert_clean, bin, example, expect_strict, file, finish_text,
    grasp_a, no_panic, rows, s, scratch, short_stream, solve_live, text, wrench_text,
};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// The write end of a pipe whose reader has already gone: every write fails with EPIPE.
fn reader_gone() -> Stdio {
    let (r, w) = std::io::pipe().unwrap();
    drop(r);
    Stdio::from(w)
}

#[test]
fn a_reader_that_goes_away_ends_each_command_quietly_with_0() {
    let g = example("teapot_a.toml");
    let w = short_stream("short1.csv");
    let bench = [
        "bench",
        s(&g),
        "--wrenches",
        s(&w),
        "--time",
        "1",
        "--cold",
        "2",
        "-q",
    ];
    let cases: Vec<Vec<&str>> = vec![
        vec!["info", s(&g)],
        vec!["info", s(&g), "--json"],
        [&bench[..], &["--json"]].concat(),
        bench.to_vec(),
        vec!["build", s(&g), "-o", "-"],
        vec!["--help"],
    ];
    for args in cases {
        let child = bin()
            .args(&args)
            .stdin(Stdio::null())
            .stdout(reader_gone())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let d = finish_text(child, Duration::from_secs(60), &format!("{args:?}"));
        assert_clean(&d, 0, &format!("{args:?}"));
        assert_eq!(
            d.stderr, "",
            "{args:?}: nothing to say when the reader left"
        );
    }
    // A grasp that is not force-closure still exits 1, read or not.
    let child = bin()
        .args(["info", s(&file("up_reader.toml", PUSHING_UP)), "--json"])
        .stdout(reader_gone())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let d = finish_text(
        child,
        Duration::from_secs(60),
        "info --json, not force-closure",
    );
    assert_clean(&d, 1, "info --json, not force-closure");
    assert!(d.stderr.contains("not force-closure"), "{}", d.stderr);
}

#[test]
fn a_reader_that_reads_a_little_and_leaves_ends_build_quietly_with_0() {
    // A table is about a megabyte, far more than a pipe holds: the reader leaves while
    // `build -o -` is still writing.
    let mut child = bin()
        .args(["build", s(&example("teapot_a.toml")), "-o", "-"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 256];
    let mut stdout = child.stdout.take().unwrap();
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let d = finish_text(child, Duration::from_secs(60), "build -o - | head -c 256");
    assert_clean(&d, 0, "build -o - | head -c 256");
    assert_eq!(d.stderr, "");
}

#[test]
fn standard_output_that_is_full_is_an_error_not_a_panic() {
    let g = example("teapot_a.toml");
    for args in [vec!["info", s(&g)], vec!["info", s(&g), "--json"]] {
        let child = bin()
            .args(&args)
            .stdout(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open("/dev/full")
                    .unwrap(),
            )
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let d = finish_text(child, Duration::from_secs(60), &format!("{args:?}"));
        assert_clean(&d, 1, &format!("{args:?}"));
        assert!(d.stderr.contains("standard output"), "{}", d.stderr);
    }
}

/// The binary run by `sh` with `redirect` (for example `2>&-`) applied to it.
fn through_sh(redirect: &str, args: &[&str]) -> Command {
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg(format!("exec \"$0\" \"$@\" {redirect}"))
        .arg(env!("CARGO_BIN_EXE_graspforce"))
        .args(args);
    c
}

#[test]
fn closed_or_full_or_broken_standard_error_is_not_a_crash() {
    let g = example("teapot_a.toml");
    let table = scratch("stderr.table");
    let view = scratch("stderr_view.svg");
    let up = file("up_stderr.toml", PUSHING_UP);
    let cases: [(Vec<&str>, i32); 5] = [
        (vec!["build", s(&g), "-o", s(&table)], 0),
        (vec!["plot", s(&g), "--view", "-o", s(&view)], 0),
        (vec!["info", s(&g)], 0),
        (vec!["info", s(&up)], 1),
        (
            vec!["bench", s(&g), "--trajectory", "teapot", "--sides", "2"],
            2,
        ),
    ];
    for (args, code) in &cases {
        let _ = std::fs::remove_file(&table);
        for redirect in ["2>&-", "2>/dev/full"] {
            let child = through_sh(redirect, args)
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .spawn()
                .unwrap();
            let d = finish_text(child, Duration::from_secs(60), redirect);
            assert_eq!(d.status.code(), Some(*code), "{args:?} {redirect}");
        }
        let child = bin()
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(reader_gone())
            .spawn()
            .unwrap();
        let d = finish_text(child, Duration::from_secs(60), "stderr into a closed pipe");
        assert_eq!(
            d.status.code(),
            Some(*code),
            "{args:?} with a broken stderr"
        );
        if args[0] == "build" {
            // The table was written although the build could not say so.
            assert!(std::fs::metadata(&table).unwrap().len() > 1000);
        }
    }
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
    expect_strict(&out, 0, &[], "quality | (closed)");
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

/// Waits for `child`, which must end with 0 and with no word on standard error of a panic,
/// a broken pipe or an error.
fn ends_quietly(mut child: Child) {
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(status.code(), Some(0), "{err}");
    no_panic(&err);
    assert!(
        !err.contains("Broken pipe") && !err.contains("error"),
        "{err}"
    );
}

#[test]
fn a_reader_that_goes_away_ends_the_run_quietly() {
    let grasp = example("teapot_a.toml");
    // A file of instants whose answers are far more than a pipe holds.
    let mut many = String::new();
    for i in 0..5000 {
        many.push_str(&format!("{},0.1,0.2,-3,0.3,0.2,0.1\n", i as f64 * 0.001));
    }
    let w = wrench_text("many.csv", &many);
    let mut child = bin()
        .args(["solve", s(&grasp), "--wrenches", s(&w)])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    stdout.read_line(&mut first).unwrap();
    assert!(first.starts_with("t,sigma"));
    drop(stdout); // `| head -1`
    ends_quietly(child);

    // The same for a live stream: the answer to the second row finds no reader.
    let mut child = solve_live(&grasp);
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    writeln!(stdin, "{WRENCH_HEADER}0,0,0,-3,0,0,0").unwrap();
    stdin.flush().unwrap();
    let mut line = String::new();
    for _ in 0..2 {
        line.clear();
        stdout.read_line(&mut line).unwrap();
    }
    assert!(line.starts_with("0,"), "{line}");
    drop(stdout);
    // It may already have gone: a write error here is the point.
    let _ = writeln!(stdin, "1,0,0,-3,0,0,0").and_then(|()| stdin.flush());
    drop(stdin);
    ends_quietly(child);
}

#[test]
fn a_closed_standard_error_is_no_panic() {
    let grasp = example("teapot_a.toml");
    let w = wrench_text("closed_err.csv", "0,0,0,-3,0,0,0\n0.1,x,0,0,0,0,0\n");
    let out = std::process::Command::new("sh")
        .args([
            "-c",
            "exec \"$0\" \"$@\" 2>&-",
            env!("CARGO_BIN_EXE_graspforce"),
        ])
        .args(["solve", s(&grasp), "--wrenches", s(&w)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(rows(&text(&out.stdout)).len(), 1);
}
