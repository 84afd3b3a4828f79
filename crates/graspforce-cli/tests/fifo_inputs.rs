//! Grasp and table files that are FIFOs, `<(cat g.toml)` or devices, through the real
//! binary: read when something writes them, an error naming the path after a few seconds
//! (5) when nothing does, so that no input hangs a run; `quality` then gives that file an
//! error row and writes the others. A wrench stream through a FIFO is live: it waits for
//! its writer and each of its rows as long as they take.
//! A device is read no further than a bound, and a grasp through a FIFO is read.

mod common;

use common::{
    HANG, WRENCH_HEADER, bin, example, expect_strict, finish_command, folder, run, run_within, s,
    scratch, text,
};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A new FIFO `name` in a clean scratch folder `dir`.
fn fifo(dir: &str, name: &str) -> PathBuf {
    let p = folder(dir).join(name);
    let made = Command::new("mkfifo").arg(&p).status().unwrap();
    assert!(made.success());
    p
}

/// A thread that writes `bytes` into the FIFO `path` once a reader opens it.
fn writer(path: &Path, bytes: Vec<u8>) -> std::thread::JoinHandle<()> {
    let path = path.to_owned();
    std::thread::spawn(move || std::fs::write(path, bytes).unwrap())
}

#[test]
fn quality_gives_a_fifo_nothing_writes_an_error_row_and_writes_the_others() {
    let f = fifo("quality_no_writer", "f");
    let a = example("teapot_a.toml");
    let start = Instant::now();
    let out = run(&["quality", s(&a), s(&f), s(&a)]);
    let took = start.elapsed();
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("1 of 3 grasps could not be evaluated"),
        "{err}"
    );
    let csv = text(&out.stdout);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    for row in [lines[1], lines[3]] {
        assert!(row.contains("teapot_a.toml,true,"), "{csv}");
    }
    assert!(lines[2].starts_with(&format!("{},,,,,", s(&f))), "{csv}");
    assert!(
        lines[2].contains("cannot read the grasp file: nothing wrote to it within 5 seconds"),
        "{csv}"
    );
    assert!(took >= Duration::from_secs(5), "{took:?}");
    // With one worker too: the row after the FIFO is not held up for ever.
    let out = run(&["quality", "--jobs", "1", s(&a), s(&f), s(&a), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let rows = text(&out.stdout);
    assert_eq!(rows.lines().count(), 3, "{rows}");
    assert!(
        rows.lines()
            .nth(2)
            .unwrap()
            .contains("\"force_closure\":true")
    );
}

#[test]
fn a_fifo_with_a_writer_and_process_substitution_are_read() {
    let a = example("teapot_a.toml");
    let f = fifo("quality_writer", "f");
    let w = writer(&f, std::fs::read(&a).unwrap());
    let out = run(&["quality", s(&f), s(&a)]);
    w.join().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let csv = text(&out.stdout);
    assert_eq!(
        csv.lines().filter(|l| l.contains(",true,")).count(),
        2,
        "{csv}"
    );
    // `<(cat g.toml)`, a pipe whose writer may finish before it is opened.
    let script = "exec \"$0\" quality <(cat \"$1\") \"$1\" <(sleep 1; cat \"$1\")";
    let mut c = Command::new("bash");
    c.args(["-c", script, env!("CARGO_BIN_EXE_graspforce"), s(&a)])
        .stdin(Stdio::null());
    let out = finish_command(c, HANG, "<(cat g.toml)");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let csv = text(&out.stdout);
    assert_eq!(
        csv.lines().filter(|l| l.contains(",true,")).count(),
        3,
        "{csv}"
    );
}

#[test]
fn every_command_ends_with_a_message_on_a_grasp_or_table_fifo_nothing_writes() {
    let f = fifo("commands_no_writer", "g.toml");
    let dir = f.parent().unwrap().to_owned();
    let table = dir.join("t.table");
    let figure = dir.join("v.svg");
    for args in [
        vec!["info", s(&f)],
        vec!["build", s(&f), "-o", s(&table)],
        vec!["solve", s(&f), "--trajectory", "teapot"],
        vec!["solve", "--table", s(&f), "--trajectory", "teapot"],
        vec!["plot", s(&f), "--view", "-o", s(&figure)],
    ] {
        let out = run(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(&format!("{}: cannot read the", s(&f)))
                && err.contains("nothing wrote to it within 5 seconds"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 1, "only the FIFO: {left:?}");
}

#[test]
fn a_table_through_a_fifo_is_read_as_from_its_file() {
    let f = fifo("table_writer", "t.fifo");
    let table = f.parent().unwrap().join("t.table");
    let a = example("teapot_a.toml");
    let built = run(&["build", s(&a), "-o", s(&table)]);
    assert_eq!(built.status.code(), Some(0), "{}", text(&built.stderr));
    let from_file = run(&["solve", "--table", s(&table), "--trajectory", "teapot"]);
    assert_eq!(from_file.status.code(), Some(0));
    let w = writer(&f, std::fs::read(&table).unwrap());
    let from_fifo = run(&["solve", "--table", s(&f), "--trajectory", "teapot"]);
    w.join().unwrap();
    assert_eq!(
        from_fifo.status.code(),
        Some(0),
        "{}",
        text(&from_fifo.stderr)
    );
    assert_eq!(from_fifo.stdout, from_file.stdout);
    // A table too large for the budget is refused from its header.
    let w = writer(&f, std::fs::read(&table).unwrap());
    let out = run(&[
        "solve",
        "--table",
        s(&f),
        "--trajectory",
        "teapot",
        "--max-memory",
        "10k",
    ]);
    let _ = w.join();
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--max-memory"), "{err}");
}

#[test]
fn a_wrench_fifo_is_live_and_waits_for_its_writer_longer_than_a_file_would() {
    let f = fifo("wrenches_late_writer", "w.fifo");
    let a = example("teapot_a.toml");
    let mut child = bin()
        .args(["solve", s(&a), "--wrenches", s(&f)])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The writer comes after the patience of a grasp file, and pauses as long between rows.
    std::thread::sleep(Duration::from_secs(6));
    assert!(child.try_wait().unwrap().is_none(), "it did not wait");
    let mut w = std::fs::OpenOptions::new().write(true).open(&f).unwrap();
    writeln!(w, "{WRENCH_HEADER}0,0,0,-2.94,0,0,0").unwrap();
    w.flush().unwrap();
    std::thread::sleep(Duration::from_secs(6));
    writeln!(w, "1,0,0,-5.88,0,0,0").unwrap();
    drop(w);
    let out = common::finish(child, Duration::from_secs(60), "solve --wrenches FIFO");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let csv = text(&out.stdout);
    assert_eq!(csv.lines().count(), 3, "{csv}");
    // sigma = S / 20 on grasp (a) for a downward load S (contact 1 alone holds it).
    let sigmas: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!((sigmas[0] - 2.94 / 20.0).abs() < 1e-12, "{csv}");
    assert!((sigmas[1] - 5.88 / 20.0).abs() < 1e-12, "{csv}");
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
    expect_strict(&out, 0, &[], "info FIFO");
    assert!(text(&out.stdout).contains("\"vertices\": 861"));
}

#[cfg(unix)]
#[test]
fn devices_are_read_only_up_to_a_bound() {
    let limit = Duration::from_secs(60);
    let out = run_within(&["info", "/dev/zero"], limit);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("/dev/zero") && e.contains("larger than"), "{e}");
    // As a table, whatever the budget: refused after its header, not read to the budget.
    for budget in [&["--max-memory", "1M"][..], &[]] {
        let args = [
            &["solve", "--table", "/dev/zero", "--trajectory", "teapot"][..],
            budget,
        ];
        let out = run_within(&args.concat(), Duration::from_secs(5));
        assert_eq!(out.status.code(), Some(1));
        let e = text(&out.stderr);
        assert!(
            e.contains("/dev/zero") && e.contains("not a graspforce table file"),
            "{e}"
        );
        assert!(out.stdout.is_empty());
    }
}
