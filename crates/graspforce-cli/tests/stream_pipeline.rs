//! `solve` reads and walks on one thread and checks and writes on another, handing rows on
//! in blocks: the rows and the error messages come out in the stream's order across block
//! boundaries, each answer is the library's own (the same warm-started walk over the rows
//! that were read), and a live stream gets a burst of rows, and then a single row, answered
//! before its input ends.

mod common;

use common::{bin, example, finish, scratch_in, solve_live, text};
use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, MethodKind, Solution, trajectory};
use std::io::{BufRead, BufReader, Write};
use std::process::Stdio;
use std::sync::mpsc;
use std::time::Duration;

/// How long a run or an answer may take: generous for a loaded machine, finite for a hang.
const PATIENCE: Duration = Duration::from_secs(60);

/// The lines of the bad rows of [`stream`], 1-based as messages count them (the header is
/// line 1): on both sides of block boundaries, two in a row, and the last line.
const BAD_LINES: [usize; 9] = [3, 256, 257, 258, 259, 600, 601, 1025, 2001];

/// A stream of 2000 rows (more than a few blocks) whose rows at [`BAD_LINES`] are wrong (a
/// word for a number, a field missing, a value past double precision); with the rows that
/// are good.
fn stream() -> (String, Vec<(f64, [f64; 6])>) {
    let mut text = String::from("t,fx,fy,fz,tx,ty,tz\n");
    let mut good = Vec::new();
    for line in 2..=2001 {
        let t = (line - 2) as f64 * 0.005;
        let w = trajectory::teapot_wrench(t);
        let fields: Vec<String> = w.iter().map(|x| x.to_string()).collect();
        let row = match BAD_LINES.iter().position(|&l| l == line) {
            Some(k) if k % 3 == 0 => format!("{t},{},oops,{}", fields[0], fields[2..].join(",")),
            Some(k) if k % 3 == 1 => format!("{t},{}", fields[..5].join(",")),
            Some(_) => format!("{t},{},1e999", fields[..5].join(",")),
            None => {
                good.push((t, w));
                format!("{t},{}", fields.join(","))
            }
        };
        text.push_str(&row);
        text.push('\n');
    }
    (text, good)
}

/// The rows the library's walk gives for `good`, in order, as `solve` writes them.
fn expected(good: &[(f64, [f64; 6])]) -> Vec<Vec<f64>> {
    let grasp = Grasp::load(&example("teapot_a.toml")).unwrap();
    let table = ForceTable::build(&grasp).unwrap();
    let mut walk = MethodKind::Walk.solver(&table);
    let mut sol = Solution::new(&table);
    good.iter()
        .map(|(t, w)| {
            walk.solve(w, &mut sol).unwrap();
            let mut row = vec![*t, sol.sigma, f64::from(sol.vertex)];
            for f in &sol.forces {
                row.extend(f.local.iter().chain(&f.object));
            }
            row
        })
        .collect()
}

fn numbers(line: &str) -> Vec<f64> {
    line.split(',')
        .map(|x| x.parse().unwrap_or_else(|_| panic!("`{x}` in `{line}`")))
        .collect()
}

/// The rows of a run, and its error messages' lines in the order they came.
fn check_run(out: &[u8], err: &str, want: &[Vec<f64>], origin: &str) {
    let out = text(out);
    let mut lines = out.lines();
    assert!(lines.next().unwrap().starts_with("t,sigma,vertex,f1_n"));
    let rows: Vec<Vec<f64>> = lines.map(numbers).collect();
    assert_eq!(rows.len(), want.len(), "{err}");
    for (got, want) in rows.iter().zip(want) {
        assert_eq!(got, want, "the row of t = {}", want[0]);
    }
    let named: Vec<usize> = err
        .lines()
        .filter_map(|l| l.strip_prefix(&format!("error: {origin}, line ")))
        .map(|rest| rest.split([' ', ':']).next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(named, BAD_LINES, "{err}");
    assert!(
        err.contains(&format!("{} instants were not solved", BAD_LINES.len())),
        "{err}"
    );
}

#[test]
fn rows_and_errors_keep_the_streams_order_across_blocks() {
    let (input, good) = stream();
    let want = expected(&good);
    let path = scratch_in("stream_pipeline", "w.csv");
    std::fs::write(&path, &input).unwrap();
    let grasp = example("teapot_a.toml");

    // File to file.
    let out = scratch_in("stream_pipeline", "out.csv");
    let run = bin()
        .args(["solve", grasp.to_str().unwrap(), "--wrenches"])
        .arg(&path)
        .arg("-o")
        .arg(&out)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let run = finish(run, PATIENCE, "solve -o");
    assert_eq!(run.status.code(), Some(1));
    check_run(
        &std::fs::read(&out).unwrap(),
        &text(&run.stderr),
        &want,
        &path.display().to_string(),
    );

    // Standard input (live: a pipe) to a pipe, the whole stream written at once.
    let mut child = solve_live(&grasp);
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let run = finish(child, PATIENCE, "solve --wrenches -");
    writer.join().unwrap().unwrap();
    assert_eq!(run.status.code(), Some(1));
    check_run(&run.stdout, &text(&run.stderr), &want, "standard input");
}

#[test]
fn a_live_burst_and_then_a_single_row_are_answered_before_the_input_ends() {
    let mut child = solve_live(&example("teapot_a.toml"));
    let mut stdin = child.stdin.take().unwrap();
    let (tx, rows) = mpsc::channel();
    let stdout = child.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let next = |what: &str| {
        rows.recv_timeout(PATIENCE)
            .unwrap_or_else(|e| panic!("{what} within {PATIENCE:?}: {e}"))
    };
    let row = |i: usize| {
        let t = i as f64 * 0.01;
        let w = trajectory::teapot_wrench(t);
        let fields: Vec<String> = w.iter().map(|x| x.to_string()).collect();
        format!("{t},{}\n", fields.join(","))
    };
    // A burst of 1000 rows (several blocks, the last one partial), with the input left open.
    let mut burst = String::from("t,fx,fy,fz,tx,ty,tz\n");
    for i in 0..1000 {
        burst.push_str(&row(i));
    }
    stdin.write_all(burst.as_bytes()).unwrap();
    stdin.flush().unwrap();
    assert!(next("the header").starts_with("t,sigma"));
    for i in 0..1000 {
        let answer = next(&format!("the answer to row {i} of the burst"));
        assert_eq!(numbers(&answer)[0], i as f64 * 0.01, "{answer}");
    }
    // Then one row alone: its answer comes while the input is still open.
    stdin.write_all(row(1000).as_bytes()).unwrap();
    stdin.flush().unwrap();
    let answer = next("the answer to the single row");
    assert_eq!(numbers(&answer)[0], 10.0, "{answer}");
    assert!(rows.try_recv().is_err(), "more than one answer");
    drop(stdin);
    let status = child.wait().unwrap();
    assert!(status.success());
}
