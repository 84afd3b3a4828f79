//! `solve --wrenches -` as a live stream: each row is answered before the next is written.
//!
//! The test plays the sensor and the controller of `sensor | graspforce solve grasp.toml
//! --wrenches - | controller`: it writes the header and one row, waits (with a timeout, so an
//! answer held in a buffer fails the test instead of hanging it) for that row's answer, checks
//! it against the library (the same exact walk, and an LP per instant), and only then writes
//! the next row.
//!
//! `solve -o FIFO` with a live input gets each row as it is solved.

mod common;

use common::{WRENCH_HEADER, bin, example, s, scratch, solve_live};
use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, MethodKind, Solution, trajectory};
use std::io::{BufRead, BufReader, Write};
use std::process::Stdio;
use std::sync::mpsc;
use std::time::Duration;

/// How long an answer may take: generous for a loaded machine, finite for a buffering bug.
const PATIENCE: Duration = Duration::from_secs(30);

fn numbers(line: &str) -> Vec<f64> {
    line.split(',')
        .map(|x| x.parse().unwrap_or_else(|_| panic!("`{x}` in `{line}`")))
        .collect()
}

#[test]
fn each_row_is_answered_before_the_next_is_written() {
    let grasp_path = example("teapot_a.toml");
    let mut child = solve_live(&grasp_path);
    let mut stdin = child.stdin.take().unwrap();
    let rx = lines_of(child.stdout.take().unwrap());

    // The library's own answers, to compare with: the same walk (warm-started over the same
    // instants in the same order) and the simplex method (a linear program per instant).
    let grasp = Grasp::load(&grasp_path).unwrap();
    let table = ForceTable::build(&grasp).unwrap();
    let mut walk = MethodKind::Walk.solver(&table);
    let mut lp = MethodKind::Simplex.solver(&table);
    let (mut want, mut by_lp) = (Solution::new(&table), Solution::new(&table));

    write!(stdin, "{WRENCH_HEADER}").unwrap();
    stdin.flush().unwrap();
    let header = rx
        .recv_timeout(PATIENCE)
        .expect("the CSV header, before any row");
    assert!(header.starts_with("t,sigma,vertex,f1_n,"), "{header}");
    let instants: Vec<f64> = (0..12).map(|i| i as f64 * 0.37).collect();
    for (i, &t) in instants.iter().enumerate() {
        let w = trajectory::teapot_wrench(t);
        let row: Vec<String> = std::iter::once(t).chain(w).map(|x| x.to_string()).collect();
        writeln!(stdin, "{}", row.join(",")).unwrap();
        stdin.flush().unwrap();
        let answer = rx
            .recv_timeout(PATIENCE)
            .unwrap_or_else(|e| panic!("no answer to row {} within {PATIENCE:?}: {e}", i + 1));
        // Nothing else may have arrived: one row in, one row out.
        assert!(
            rx.try_recv().is_err(),
            "more than one answer to row {}",
            i + 1
        );
        let got = numbers(&answer);
        assert_eq!(got.len(), 3 + 4 * 6, "{answer}");
        assert_eq!(got[0], t);

        walk.solve(&w, &mut want).unwrap();
        lp.solve(&w, &mut by_lp).unwrap();
        assert_eq!(got[1], want.sigma, "t = {t}: sigma differs from the walk");
        assert_eq!(got[2], f64::from(want.vertex), "t = {t}: solution vertex");
        let forces: Vec<f64> = want
            .forces
            .iter()
            .flat_map(|f| f.local.iter().chain(&f.object).copied())
            .collect();
        assert_eq!(
            &got[3..],
            &forces[..],
            "t = {t}: forces differ from the walk"
        );
        assert!(
            (got[1] - by_lp.sigma).abs() <= 1e-9 * by_lp.sigma.abs(),
            "t = {t}: sigma {} but the LP says {}",
            got[1],
            by_lp.sigma
        );
        // The forces balance the wrench: Σ G_i f_i = −w_ext.
        let mut sum = w;
        for (c, f) in grasp.contacts().iter().zip(got[3..].chunks(6)) {
            let wi = c.wrench_of(&[f[3], f[4], f[5]]);
            for (a, b) in sum.iter_mut().zip(wi) {
                *a += b;
            }
        }
        let scale = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        for a in sum {
            assert!(a.abs() <= 1e-9 * scale, "t = {t}: unbalanced by {a:e}");
        }
    }
    drop(stdin);
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert!(status.success(), "{err}");
    assert!(err.contains("12 instants by walk"), "{err}");
}

/// The lines a child writes on one of its outputs, as they come.
fn lines_of(stream: impl std::io::Read + Send + 'static) -> mpsc::Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stream).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

#[test]
fn a_bad_row_in_a_live_stream_is_reported_at_once_and_the_stream_goes_on() {
    let mut child = solve_live(&example("teapot_b.toml"));
    let mut stdin = child.stdin.take().unwrap();
    let rows = lines_of(child.stdout.take().unwrap());
    let errors = lines_of(child.stderr.take().unwrap());
    let next = |rx: &mpsc::Receiver<String>, what: &str| {
        rx.recv_timeout(PATIENCE)
            .unwrap_or_else(|e| panic!("{what} within {PATIENCE:?}: {e}"))
    };
    writeln!(stdin, "{WRENCH_HEADER}0,0,0,-3,0,0,0").unwrap();
    stdin.flush().unwrap();
    assert!(next(&rows, "the header").starts_with("t,sigma"));
    assert!(next(&rows, "the first row").starts_with("0,"));
    writeln!(stdin, "0.1,0,0,oops,0,0,0").unwrap();
    stdin.flush().unwrap();
    let message = next(&errors, "the message for line 3");
    assert!(
        message.starts_with("error: standard input, line 3 (t = 0.1): column `fz` is `oops`"),
        "{message}"
    );
    writeln!(stdin, "0.2,0,0,-4,0,0,0").unwrap();
    stdin.flush().unwrap();
    assert!(next(&rows, "the row of line 4").starts_with("0.2,"));
    drop(stdin);
    let status = child.wait().unwrap();
    let rest: Vec<String> = errors.iter().collect();
    assert_eq!(status.code(), Some(1), "{rest:?}");
    assert_eq!(
        rest.last().map(String::as_str),
        Some("error: 1 instant was not solved"),
        "{rest:?}"
    );
    assert!(rows.recv().is_err(), "a row for the bad line");
}

#[test]
fn a_named_pipe_given_with_out_gets_each_row_as_it_is_solved() {
    let fifo = scratch("controller.fifo");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo here
    }
    let grasp = example("teapot_a.toml");
    let mut child = bin()
        .args(["solve", s(&grasp), "--wrenches", "-", "-o", s(&fifo)])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(std::fs::File::open(fifo).unwrap()).lines() {
                if tx.send(line.unwrap()).is_err() {
                    break;
                }
            }
        })
    };
    write!(stdin, "{WRENCH_HEADER}").unwrap();
    stdin.flush().unwrap();
    let wait = Duration::from_secs(30);
    assert!(rx.recv_timeout(wait).unwrap().starts_with("t,sigma"));
    for t in ["0", "0.5", "1"] {
        writeln!(stdin, "{t},0.1,0.2,-3,0.3,0.2,0.1").unwrap();
        stdin.flush().unwrap();
        let row = rx
            .recv_timeout(wait)
            .expect("the row, through the named pipe");
        assert!(row.starts_with(&format!("{t},")), "{row}");
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
    reader.join().unwrap();
    let kind = std::fs::metadata(&fifo).unwrap().file_type();
    assert!(
        std::os::unix::fs::FileTypeExt::is_fifo(&kind),
        "the named pipe was replaced"
    );
    std::fs::remove_file(&fifo).unwrap();
}
