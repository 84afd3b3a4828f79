//! What the binary's tests share: running it, the paths they read and write, and the
//! grasp and wrench fixtures more than one test file uses.
#![allow(dead_code)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

/// How long a run may take before it counts as a hang: generous for a loaded machine.
pub const HANG: Duration = Duration::from_secs(120);

/// Four fingers around a square prism, pushing inward: force-closure.
pub const SQUARE_PRISM: &str = "friction_sides = 6
[[contacts]]
position = [1.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [-1.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [0.0, 1.0, 0.0]
normal = [0.0, -1.0, 0.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [0.0, -1.0, 0.0]
normal = [0.0, 1.0, 0.0]
friction = 0.5
max_force = 10.0
";

/// Four contacts in a square, all pushing up: nothing can pull the object down, so the
/// grasp is not force-closure.
pub const PUSHING_UP: &str = "friction_sides = 4
[[contacts]]
position = [1, 0, 0]
normal = [0, 0, 1]
friction = 0.5
max_force = 1
[[contacts]]
position = [-1, 0, 0]
normal = [0, 0, 1]
friction = 0.5
max_force = 1
[[contacts]]
position = [0, 1, 0]
normal = [0, 0, 1]
friction = 0.5
max_force = 1
[[contacts]]
position = [0, -1, 0]
normal = [0, 0, 1]
friction = 0.5
max_force = 1
";

/// The header of a wrench stream.
pub const WRENCH_HEADER: &str = "t,fx,fy,fz,tx,ty,tz\n";

/// The `graspforce` binary, ready for arguments.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_graspforce"))
}

/// Runs the binary to completion with no standard input, capturing both streams; a run
/// still going after [`HANG`] is killed and fails the test.
pub fn run(args: &[&str]) -> Output {
    run_within(args, HANG)
}

/// Runs the binary with no standard input, capturing both streams, killing it after
/// `limit` (a failure of the test).
pub fn run_within(args: &[&str], limit: Duration) -> Output {
    let mut c = bin();
    c.args(args).stdin(Stdio::null());
    finish_command(c, limit, &format!("graspforce {args:?}"))
}

/// Runs `cmd` (its standard input as set) with both outputs captured, killing it after
/// `limit` (a hang fails the test).
pub fn finish_command(mut cmd: Command, limit: Duration, what: &str) -> Output {
    let child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    finish(child, limit, what)
}

/// Expects exit `code`, every one of `words` on standard error, and no panic; the
/// standard error.
pub fn expect(out: &Output, code: i32, words: &[&str], what: &str) -> String {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{what}: {err}");
    for w in words {
        assert!(err.contains(w), "{what}: `{w}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{what}: {err}");
    err
}

/// `graspforce solve GRASP --wrenches -` started as in a pipeline between a sensor and a
/// controller: standard input, output and error all piped.
pub fn solve_live(grasp: &Path) -> Child {
    bin()
        .args(["solve", grasp.to_str().unwrap(), "--wrenches", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs")
}

/// A bundled example file.
pub fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

/// A path in this test binary's scratch folder `dir`.
pub fn scratch_in(dir: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Runs the binary with `args` and expects what [`expect`] does; the standard error.
pub fn expect_run(args: &[&str], code: i32, words: &[&str]) -> String {
    expect(&run(args), code, words, &format!("{args:?}"))
}

/// A path in the scratch folder of this test binary (named after its file).
pub fn scratch(name: &str) -> PathBuf {
    scratch_in(env!("CARGO_CRATE_NAME"), name)
}

/// A clean folder `name` (emptied if it was there) in this test binary's scratch folder.
pub fn folder(name: &str) -> PathBuf {
    let dir = scratch(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A path as an argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Writes `text` to the scratch file `name`, whole: tests running at once may write the
/// same file, so each writes a copy of its own and renames it into place, and a reader
/// never sees a file half written.
pub fn file(name: &str, text: impl AsRef<[u8]>) -> PathBuf {
    let path = scratch(name);
    let own = scratch(&format!("{name}.{:?}.part", std::thread::current().id()));
    std::fs::write(&own, text).unwrap();
    std::fs::rename(&own, &path).unwrap();
    path
}

/// Writes the wrench stream `name`: the header, then `rows` (`t,fx,fy,fz,tx,ty,tz`), one
/// a line.
pub fn wrenches(name: &str, rows: &[&str]) -> PathBuf {
    let mut t = String::new();
    for r in rows {
        t.push_str(r);
        t.push('\n');
    }
    wrench_text(name, &t)
}

/// Writes the wrench stream `name`: the header, then `rows` as they are.
pub fn wrench_text(name: &str, rows: &str) -> PathBuf {
    file(name, format!("{WRENCH_HEADER}{rows}"))
}

/// The process's effective user id, from `/proc/self/status`.
pub fn euid() -> Option<u32> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("Uid:"))?;
    line.split_whitespace().nth(2)?.parse().ok()
}

/// The binary run as a user without special rights over files: directly, or as `nobody`
/// through `setpriv` when the tests run as root (root reads and writes any file, whatever
/// its mode). `None` when neither is possible.
pub fn unprivileged(args: &[&str]) -> Option<Command> {
    if euid()? != 0 {
        let mut c = bin();
        c.args(args);
        return Some(c);
    }
    let mut c = Command::new("setpriv");
    c.args(["--reuid=65534", "--regid=65534", "--clear-groups"])
        .arg(env!("CARGO_BIN_EXE_graspforce"))
        .args(args);
    let works = Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups", "true"])
        .status()
        .is_ok_and(|s| s.success());
    works.then_some(c)
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Waits for `child` at most `limit`, draining its piped streams meanwhile (so that a large
/// output cannot stall it; a stream not piped comes back empty). A child still running then
/// is killed and the test fails: a hang is a failure, not a slow test.
pub fn finish(mut child: Child, limit: Duration, what: &str) -> Output {
    let drain = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut buf);
            }
            buf
        })
    };
    let out = drain(child.stdout.take().map(|r| Box::new(r) as _));
    let err = drain(child.stderr.take().map(|r| Box::new(r) as _));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what}: still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Output {
        status,
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    }
}

/// The paper's grasp (a).
pub fn grasp_a() -> String {
    example("teapot_a.toml").display().to_string()
}

/// Expects what [`expect`] does, and none of what a raw library or clap message
/// would print.
pub fn expect_strict(out: &Output, code: i32, words: &[&str], what: &str) -> String {
    let err = expect(out, code, words, what);
    for bad in ["RUST_BACKTRACE", "invalid digit", "tip: to pass"] {
        assert!(!err.contains(bad), "{what}: `{bad}` in: {err}");
    }
    err
}

/// Runs the binary with `args` and expects what [`expect_strict`] does.
pub fn expect_run_strict(args: &[&str], code: i32, words: &[&str]) -> String {
    expect_strict(&run(args), code, words, &format!("{args:?}"))
}

/// `a` within `rel` of `b`, relative to `|b|`.
pub fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// Writes `text` as the grasp file `name` and runs `info` (which must name the file) and
/// `solve` on it, expecting `code` and `words`.
pub fn info_and_solve(name: &str, text: &str, code: i32, words: &[&str]) {
    let path = scratch(name);
    std::fs::write(&path, text).unwrap();
    let p = path.display().to_string();
    expect_run(&["info", &p], code, &[&[name][..], words].concat());
    expect_run(&["solve", &p, "--trajectory", "teapot"], code, words);
}

/// Three instants, so that `bench` measures little.
pub fn short_stream(name: &str) -> PathBuf {
    wrenches(
        name,
        &[
            "0,0,0,-5,0,0,0",
            "0.1,0.5,0,-5,0,0,0.2",
            "0.2,0,0.5,-4,0.1,0,0",
        ],
    )
}

/// What a finished child left: its status and both streams (empty where not piped).
pub struct Done {
    pub status: ExitStatus,
    pub stdout: String,
    pub stderr: String,
}

/// Waits for `child` at most `limit` ([`finish`]), its streams as text.
pub fn finish_text(child: Child, limit: Duration, what: &str) -> Done {
    let o = finish(child, limit, what);
    Done {
        status: o.status,
        stdout: text(&o.stdout),
        stderr: text(&o.stderr),
    }
}

/// Runs the binary with `args`, both streams captured, within a minute.
pub fn run_text(args: &[&str]) -> Done {
    let child = bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    finish_text(child, Duration::from_secs(60), &format!("{args:?}"))
}

/// No panic, no Rust debug text, and the exit code.
pub fn assert_clean(d: &Done, code: i32, what: &str) {
    assert_eq!(d.status.code(), Some(code), "{what}: {}", d.stderr);
    for debug in ["panicked", "Err(", "{ ", "Os {", "kind:"] {
        assert!(
            !d.stderr.contains(debug),
            "{what}: `{debug}` in: {}",
            d.stderr
        );
    }
}

/// A clean folder anyone may write, for runs as another user.
pub fn open_folder(name: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = folder(name);
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).unwrap();
    dir
}

/// The data rows of a CSV (after the header), split into fields.
pub fn rows(csv: &str) -> Vec<Vec<String>> {
    let mut lines = csv.lines();
    assert!(
        lines.next().unwrap().starts_with("t,sigma,vertex,"),
        "{csv}"
    );
    lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

/// A bundled example file, as an argument.
pub fn example_arg(name: &str) -> String {
    example(name).display().to_string()
}

/// The CSV rows of `solve`'s output after its header, as numbers.
pub fn numeric_rows(out: &Output) -> Vec<Vec<f64>> {
    text(&out.stdout)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// No panic, no backtrace hint, on standard error `err`.
pub fn no_panic(err: &str) {
    assert!(!err.contains("panicked"), "{err}");
    assert!(!err.contains("RUST_BACKTRACE"), "{err}");
}
