//! Runs that fail or are ended, through the real binary: a `solve -o` run that fails, or
//! that a signal ends, leaves the old output as it was; every signal that would end the
//! program removes the temporary first (one the run was started with ignored stays
//! ignored); the CPU time limit ends a run without leaving its temporary.

mod common;

use common::{WRENCH_HEADER, bin, example, run, s, scratch, text, wrench_text};
use std::io::Write;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

/// The files in `dir` other than `keep`.
fn others(dir: &Path, keep: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != keep)
        .collect()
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
    write!(stdin, "{WRENCH_HEADER}").unwrap();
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
fn a_run_that_fails_leaves_the_old_output_as_it_was() {
    let grasp = example("teapot_a.toml");
    let dir = scratch("failing");
    // A clean folder: an earlier run killed before its end leaves its temporary here.
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let old = dir.join("old.csv");
    std::fs::write(&old, "the old answers\n").unwrap();
    // Every instant bad: nothing to write.
    let w = wrench_text("all_bad.csv", "0,x,0,0,0,0,0\n1,0,0,0\n");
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
    let mut rows = String::from(WRENCH_HEADER);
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
