//! `solve` at the edges of its input and output, through the real binary: bad instants in the
//! middle of a stream, outputs that would replace an input, a reader that goes away, runs
//! that fail or are killed, numbers at the ends of the `f64` range, and forces over their
//! bounds.

mod common;

use common::{bin, example, run, solve_live, text};
use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, MethodKind, Solution};
use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    common::scratch_in("solve_io", name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const HEADER: &str = "t,fx,fy,fz,tx,ty,tz\n";

/// Writes a wrench file `name` with `rows` after the header.
fn wrenches(name: &str, rows: &str) -> PathBuf {
    let path = scratch(name);
    std::fs::write(&path, format!("{HEADER}{rows}")).unwrap();
    path
}

/// The data rows of a CSV (after the header), split into fields.
fn rows(csv: &str) -> Vec<Vec<String>> {
    let mut lines = csv.lines();
    assert!(
        lines.next().unwrap().starts_with("t,sigma,vertex,"),
        "{csv}"
    );
    lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

fn no_panic(err: &str) {
    assert!(!err.contains("panicked"), "{err}");
    assert!(!err.contains("RUST_BACKTRACE"), "{err}");
}

#[test]
fn a_bad_instant_is_left_out_and_the_others_are_written() {
    let w = wrenches(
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
fn an_output_that_is_an_input_is_refused_before_anything_is_read() {
    let grasp = scratch("g.toml");
    std::fs::copy(example("teapot_a.toml"), &grasp).unwrap();
    let w = wrenches("in.csv", "0,0,0,-3,0,0,0\n");
    let table = scratch("t.gft");
    let out = run(&["build", s(&grasp), "-o", s(&table)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::create_dir_all(scratch("sub")).unwrap();
    let around = scratch("sub").join("../g.toml");
    let x = scratch("x.csv");
    let (g, wb, tb) = (
        std::fs::read(&grasp).unwrap(),
        std::fs::read(&w).unwrap(),
        std::fs::read(&table).unwrap(),
    );
    let cases: [(Vec<&str>, &str); 6] = [
        (
            vec!["solve", s(&grasp), "--wrenches", s(&w), "-o", s(&grasp)],
            "--out",
        ),
        (
            vec!["solve", s(&grasp), "--wrenches", s(&w), "-o", s(&around)],
            "same file as GRASP",
        ),
        (
            vec!["solve", s(&grasp), "--wrenches", s(&w), "--out", s(&w)],
            "same file as --wrenches",
        ),
        (
            vec![
                "solve",
                "--table",
                s(&table),
                "--wrenches",
                s(&w),
                "-o",
                s(&table),
            ],
            "same file as --table",
        ),
        (
            vec![
                "solve",
                s(&grasp),
                "--trajectory",
                "teapot",
                "--certificate",
                s(&grasp),
                "-o",
                s(&x),
            ],
            "--certificate",
        ),
        (
            vec![
                "solve",
                s(&grasp),
                "--wrenches",
                s(&w),
                "--certificate",
                s(&w),
            ],
            "same file as --wrenches",
        ),
    ];
    for (args, word) in cases {
        let out = run(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(word) && err.contains("give another file name"),
            "{err}"
        );
        assert!(out.stdout.is_empty());
        assert_eq!(std::fs::read(&grasp).unwrap(), g, "{args:?}");
        assert_eq!(std::fs::read(&w).unwrap(), wb, "{args:?}");
        assert_eq!(std::fs::read(&table).unwrap(), tb, "{args:?}");
    }
}

#[test]
fn two_outputs_to_one_place_are_refused() {
    let grasp = example("teapot_a.toml");
    let r = scratch("r.txt");
    std::fs::write(&r, "keep").unwrap();
    let out = run(&[
        "solve",
        s(&grasp),
        "--trajectory",
        "teapot",
        "-o",
        s(&r),
        "--certificate",
        s(&r),
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--certificate") && err.contains("same file as --out"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&r).unwrap(), "keep");
    let out = run(&[
        "solve",
        s(&grasp),
        "--trajectory",
        "teapot",
        "--out",
        "-",
        "--certificate",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("both write to standard output"));
    assert!(out.stdout.is_empty());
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

#[test]
fn a_reader_that_goes_away_ends_the_run_quietly() {
    let grasp = example("teapot_a.toml");
    // A file of instants whose answers are far more than a pipe holds.
    let mut many = String::new();
    for i in 0..5000 {
        many.push_str(&format!("{},0.1,0.2,-3,0.3,0.2,0.1\n", i as f64 * 0.001));
    }
    let w = wrenches("many.csv", &many);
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
    writeln!(stdin, "{HEADER}0,0,0,-3,0,0,0").unwrap();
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

/// The files in `dir` other than `keep`.
fn others(dir: &Path, keep: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != keep)
        .collect()
}

#[test]
fn a_run_that_fails_leaves_the_old_output_as_it_was() {
    let grasp = example("teapot_a.toml");
    let dir = scratch("failing");
    // A clean folder: an earlier run killed before its end leaves its temporary here.
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let old = dir.join("old.csv");
    std::fs::write(&old, "the old answers\n").unwrap();
    // Every instant bad: nothing to write.
    let w = wrenches("all_bad.csv", "0,x,0,0,0,0,0\n1,0,0,0\n");
    let out = run(&["solve", s(&grasp), "--wrenches", s(&w), "-o", s(&old)]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("2 instants were not solved") && err.contains("was not written"),
        "{err}"
    );
    // A bad header stops at once.
    let bad = scratch("bad_header.csv");
    std::fs::write(&bad, "time,fx,fy,fz\n0,1,2,3\n").unwrap();
    let out = run(&["solve", s(&grasp), "--wrenches", s(&bad), "-o", s(&old)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("bad_header.csv: line 1: the header is"));
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "the old answers\n");
    assert!(
        others(&dir, "old.csv").is_empty(),
        "{:?}",
        others(&dir, "old.csv")
    );

    // Killed half-way, after it has written rows: the rows went to a temporary file, never
    // to the old one. SIGKILL cannot be caught, so the temporary stays.
    let (mut child, stdin) = writing(&grasp, &dir, &old, &[]);
    child.kill().unwrap();
    common::finish(child, Duration::from_secs(60), "killed");
    drop(stdin);
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "the old answers\n");
    for name in others(&dir, "old.csv") {
        std::fs::remove_file(dir.join(name)).unwrap();
    }

    // Ctrl-C, Ctrl-\, kill and a closed terminal: the temporary is removed, the old file
    // is as it was, and the program ends by the signal, as a shell expects.
    for (signal, name) in [(2, "INT"), (3, "QUIT"), (15, "TERM"), (1, "HUP")] {
        let (child, stdin) = writing(&grasp, &dir, &old, &[]);
        signal_to(&child, name);
        let status = common::finish(child, Duration::from_secs(60), name).status;
        drop(stdin);
        assert_eq!(status.signal(), Some(signal), "SIG{name}: {status:?}");
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "the old answers\n");
        assert!(
            others(&dir, "old.csv").is_empty(),
            "SIG{name} left {:?}",
            others(&dir, "old.csv")
        );
    }

    // Started with SIGHUP and SIGINT ignored (`nohup`, a script's background job): they
    // stay ignored, and the run ends as its input ends, its rows all written.
    keeps_running_through(
        &grasp,
        &dir,
        &old,
        &[libc::SIGHUP, libc::SIGINT],
        &["HUP", "INT"],
    );
}

/// A `solve -o` run started with `ignored` ignored, sent `names`: it goes on, and ends
/// as its input ends, its rows all written and no temporary left.
fn keeps_running_through(
    grasp: &Path,
    dir: &Path,
    old: &Path,
    ignored: &'static [i32],
    names: &[&str],
) {
    let (mut child, mut stdin) = writing(grasp, dir, old, ignored);
    for name in names {
        signal_to(&child, name);
    }
    std::thread::sleep(Duration::from_millis(200));
    assert!(
        child.try_wait().unwrap().is_none(),
        "an ignored signal ended it"
    );
    writeln!(stdin, "3,0.1,0.2,-3,0.3,0.2,0.1").unwrap();
    drop(stdin);
    let status = common::finish(child, Duration::from_secs(60), "signals ignored").status;
    assert_eq!(status.code(), Some(0), "{status:?}");
    let rows = std::fs::read_to_string(old).unwrap();
    assert_eq!(rows.lines().count(), 3002, "the header and 3001 rows");
    assert!(others(dir, "old.csv").is_empty());
}

/// The signals whose default action ends the program and that a program can catch, but
/// SIGXFSZ (ignored from the start, so that a write past `ulimit -f` fails instead).
const ENDING: [(i32, &str); 10] = [
    (libc::SIGINT, "INT"),
    (libc::SIGQUIT, "QUIT"),
    (libc::SIGTERM, "TERM"),
    (libc::SIGHUP, "HUP"),
    (libc::SIGUSR1, "USR1"),
    (libc::SIGUSR2, "USR2"),
    (libc::SIGALRM, "ALRM"),
    (libc::SIGVTALRM, "VTALRM"),
    (libc::SIGPROF, "PROF"),
    (libc::SIGXCPU, "XCPU"),
];

#[test]
fn every_signal_that_would_end_the_program_removes_the_temporary_first() {
    // As batch schedulers send them (SIGUSR1, SIGUSR2, SIGALRM before a time limit, SIGXCPU
    // from `ulimit -t`) and profilers and timers (SIGVTALRM, SIGPROF).
    let grasp = example("teapot_a.toml");
    let dir = scratch("signals");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let old = dir.join("old.csv");
    std::fs::write(&old, "the old answers\n").unwrap();
    for (signal, name) in &ENDING[4..] {
        let (child, stdin) = writing(&grasp, &dir, &old, &[]);
        signal_to(&child, name);
        let status = common::finish(child, Duration::from_secs(60), name).status;
        drop(stdin);
        assert_eq!(status.signal(), Some(*signal), "SIG{name}: {status:?}");
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "the old answers\n");
        assert!(
            others(&dir, "old.csv").is_empty(),
            "SIG{name} left {:?}",
            others(&dir, "old.csv")
        );
    }
    // Started ignored, each stays ignored and the run ends as its input ends.
    let ignored: &'static [i32] = &[
        libc::SIGUSR1,
        libc::SIGUSR2,
        libc::SIGALRM,
        libc::SIGVTALRM,
        libc::SIGPROF,
        libc::SIGXCPU,
    ];
    let names: Vec<&str> = ENDING[4..].iter().map(|&(_, name)| name).collect();
    keeps_running_through(&grasp, &dir, &old, ignored, &names);
}

#[test]
fn the_cpu_time_limit_ends_a_run_without_leaving_its_temporary() {
    // `ulimit -S -t 1`: SIGXCPU after a second of CPU time, from the kernel, part-way
    // through 100,000 instants each solved with the conic reference too (far more than a
    // second on any machine).
    let grasp = example("teapot_a.toml");
    let dir = scratch("cpu_limit");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let old = dir.join("old.csv");
    std::fs::write(&old, "the old answers\n").unwrap();
    let w = scratch("cpu_limit_wrenches.csv");
    let mut rows = String::from(HEADER);
    for i in 0..100_000 {
        rows.push_str(&format!(
            "{i},0.1,0.2,-3,0.3,0.2,{}\n",
            (i % 7) as f64 * 0.01
        ));
    }
    std::fs::write(&w, rows).unwrap();
    let mut cmd = std::process::Command::new("bash");
    cmd.args(["-c", "ulimit -c 0; ulimit -S -t 1; exec \"$0\" \"$@\""])
        .arg(env!("CARGO_BIN_EXE_graspforce"))
        .args([
            "solve",
            s(&grasp),
            "--wrenches",
            s(&w),
            "--exact",
            "-o",
            s(&old),
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    let child = cmd.spawn().unwrap();
    let status = common::finish(child, Duration::from_secs(120), "ulimit -t").status;
    assert_eq!(status.signal(), Some(libc::SIGXCPU), "{status:?}");
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "the old answers\n");
    assert!(
        others(&dir, "old.csv").is_empty(),
        "SIGXCPU left {:?}",
        others(&dir, "old.csv")
    );
}

/// Sends signal `name` (`INT`, `TERM`, `HUP`) to `child`.
fn signal_to(child: &Child, name: &str) {
    let sent = std::process::Command::new("kill")
        .args(["-s", name, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success(), "kill -s {name}");
}

/// `solve` writing a live stream to `old` in `dir` (which holds only `old`), once it has
/// written over 100 kB to its temporary: the child and its standard input (open: the
/// stream goes on).
///
/// The signals that end the program by default start with their default action (whatever
/// the test runner was started with), but those in `ignored`, which start ignored.
fn writing(
    grasp: &Path,
    dir: &Path,
    old: &Path,
    ignored: &'static [i32],
) -> (Child, std::process::ChildStdin) {
    use std::os::unix::process::CommandExt;
    let mut cmd = bin();
    cmd.args(["solve", s(grasp), "--wrenches", "-", "-o", s(old)])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    // SAFETY: between fork and exec the closure only calls signal(2), async-signal-safe,
    // and setrlimit(2), a plain system call in glibc and musl, and allocates nothing.
    unsafe {
        cmd.pre_exec(move || {
            // No core file from SIGQUIT.
            let none = libc::rlimit {
                rlim_cur: 0,
                rlim_max: 0,
            };
            libc::setrlimit(libc::RLIMIT_CORE, &none);
            for signal in ENDING.map(|(signal, _)| signal) {
                let action = if ignored.contains(&signal) {
                    libc::SIG_IGN
                } else {
                    libc::SIG_DFL
                };
                libc::signal(signal, action);
            }
            Ok(())
        });
    }
    let mut child = cmd.spawn().unwrap();
    let mut stdin = child.stdin.take().unwrap();
    write!(stdin, "{HEADER}").unwrap();
    for i in 0..3000 {
        writeln!(stdin, "{},0.1,0.2,-3,0.3,0.2,0.1", i as f64 * 0.001).unwrap();
    }
    stdin.flush().unwrap();
    let start = Instant::now();
    loop {
        let tmp: Vec<u64> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| e.file_name() != "old.csv")
            .map(|e| e.metadata().unwrap().len())
            .collect();
        // Past the first 64 KiB buffer: several flushes of rows.
        if tmp.iter().any(|&n| n > 100_000) {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no rows written");
        std::thread::sleep(Duration::from_millis(20));
    }
    (child, stdin)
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
    let long = wrenches(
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
    let w = wrenches("tiny_and_huge.csv", &text_rows);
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
    let w = wrenches(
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
    let w = wrenches("huge.csv", &big);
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

#[test]
fn a_closed_standard_error_is_no_panic() {
    let grasp = example("teapot_a.toml");
    let w = wrenches("closed_err.csv", "0,0,0,-3,0,0,0\n0.1,x,0,0,0,0,0\n");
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
    write!(stdin, "{HEADER}").unwrap();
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
