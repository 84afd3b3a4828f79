//! Memory through the real binary: under an address-space limit (`ulimit -v`) a grasp too
//! large to build is refused in words naming `--max-memory`, and `quality` writes every
//! other row, instead of an allocation failure that aborts the program and loses every
//! row; a grasp file with more contacts than the offline phase takes is refused before it
//! is parsed, quickly and in little memory.
//!
//! The memory budget (`--max-memory`): a build estimated over it is refused before it
//! starts, one that outgrows it stops, and `bench` takes it and names it in its refusals.

mod common;

use common::{
    SQUARE_PRISM, example, expect_run_strict, finish, grasp_a, info_and_solve, run, scratch, text,
};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

/// The paper's grasp (a) at 100 cone sides: a four-contact grasp whose table needs well
/// over a gigabyte.
fn c4_100() -> PathBuf {
    let text = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let text = text.replace("friction_sides = 10", "friction_sides = 100");
    assert!(text.contains("friction_sides = 100"));
    let path = scratch("c4_100.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The binary under an address-space limit of `kib` KiB (`ulimit -v`), standard input
/// empty, both outputs captured, given `limit` to finish.
fn limited(kib: u64, args: &[&str], limit: Duration) -> Output {
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_graspforce"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    finish(c.spawn().unwrap(), limit, &args.join(" "))
}

/// No abort (SIGABRT), no other signal: the program ended by its own exit code.
fn exited(out: &Output, code: i32) {
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(
        (out.status.code(), out.status.signal()),
        (Some(code), None),
        "stderr: {}",
        text(&out.stderr)
    );
    assert!(
        !text(&out.stderr).contains("memory allocation of"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn quality_under_an_address_space_limit_writes_every_row_it_can() {
    let big = c4_100();
    let teapot = example("teapot_a.toml");
    let (big, teapot) = (big.to_str().unwrap(), teapot.to_str().unwrap());
    let out = limited(
        400_000,
        &["quality", "--jobs", "1", big, teapot],
        Duration::from_secs(120),
    );
    exited(&out, 1);
    let rows = text(&out.stdout);
    let lines: Vec<&str> = rows.lines().collect();
    assert_eq!(lines.len(), 3, "{rows}");
    // The large grasp's row is an error naming the budget; teapot (a)'s is its answer.
    assert!(lines[1].starts_with(big), "{rows}");
    assert!(
        lines[1].contains("memory budget") && lines[1].contains("--max-memory"),
        "{rows}"
    );
    let teapot_row: Vec<&str> = lines[2].split(',').collect();
    assert_eq!(teapot_row[0], teapot);
    assert_eq!(teapot_row[1], "true", "{rows}");
    assert_eq!(teapot_row[5], "", "{rows}");
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("1 of 2 grasps could not be evaluated"),
        "{stderr}"
    );
}

#[test]
fn quality_on_many_workers_shares_the_address_space_among_them() {
    let big = c4_100();
    let teapot = example("teapot_a.toml");
    let mut args = vec!["quality", "--jobs", "8"];
    let big = big.to_str().unwrap().to_owned();
    for _ in 0..8 {
        args.push(&big);
    }
    args.push(teapot.to_str().unwrap());
    let out = limited(3 << 20, &args, Duration::from_secs(300));
    exited(&out, 1);
    let rows = text(&out.stdout);
    let lines: Vec<&str> = rows.lines().collect();
    assert_eq!(lines.len(), 10, "{rows}");
    for line in &lines[1..9] {
        assert!(line.contains("--max-memory"), "{rows}");
    }
    assert!(lines[9].contains(",true,"), "{rows}");
}

#[test]
fn info_and_build_under_an_address_space_limit_exit_1_naming_the_budget() {
    let big = c4_100();
    let big = big.to_str().unwrap();
    let table = scratch("c4_100.gft");
    let _ = std::fs::remove_file(&table);
    for args in [
        vec!["info", big],
        vec!["build", big, "-o", table.to_str().unwrap()],
    ] {
        let out = limited(400_000, &args, Duration::from_secs(120));
        exited(&out, 1);
        let stderr = text(&out.stderr);
        assert!(
            stderr.starts_with(&format!("error: {big}: ")) && stderr.contains("--max-memory"),
            "{}: {stderr}",
            args[0]
        );
        assert!(out.stdout.is_empty());
    }
    assert!(!table.exists());
    // An explicit budget larger than the limit allows: the allocation that fails is an
    // error too, never an abort.
    let out = limited(
        400_000,
        &["info", big, "--max-memory", "64G"],
        Duration::from_secs(300),
    );
    exited(&out, 1);
    let stderr = text(&out.stderr);
    assert!(stderr.contains("--max-memory"), "{stderr}");
}

/// A grasp file of 606,060 contacts, about 60 MB (under the 64 MiB read limit).
fn huge_grasp() -> (PathBuf, u64) {
    let path = scratch("contacts_606060.toml");
    if !path.exists() {
        let one = "[[contacts]]\nposition = [0.0, 0.0, -20.0]\nnormal = [0.0, 0.0, 1.0]\n\
                   friction = 0.2\nmax_force = 20.0\n";
        let mut s = String::with_capacity(606_060 * one.len() + 32);
        s.push_str("friction_sides = 4\n");
        for _ in 0..606_060 {
            s.push_str(one);
        }
        let tmp = scratch("contacts_606060.toml.part");
        std::fs::write(&tmp, s).unwrap();
        std::fs::rename(&tmp, &path).unwrap();
    }
    let len = std::fs::metadata(&path).unwrap().len();
    assert!((50 << 20..64 << 20).contains(&len), "{len} bytes");
    (path, len)
}

#[test]
fn a_grasp_file_of_606060_contacts_is_refused_before_it_is_parsed() {
    let (path, len) = huge_grasp();
    let p = path.to_str().unwrap();
    // Twenty times the file's size of address space holds the program and the file.
    let kib = 20 * len / 1024;
    for args in [vec!["info", p], vec!["quality", "--jobs", "1", p]] {
        let out = limited(kib, &args, Duration::from_secs(30));
        exited(&out, 1);
        let all = text(&out.stdout) + &text(&out.stderr);
        assert!(
            all.contains("the grasp file has 606060 contacts")
                && all.contains("more than the 4096 a grasp may have")
                && all.contains("nothing was parsed"),
            "{}: {all}",
            args[0]
        );
    }
}

#[test]
fn a_long_string_in_a_field_is_cut_in_the_message() {
    let text_of = |value: &str| {
        format!(
            "friction_sides = 8\n[[contacts]]\nposition = [0.0, 0.0, 0.0]\n\
             normal = [0.0, 0.0, 1.0]\nfriction = \"{value}\"\nmax_force = 1.0\n"
        )
    };
    let path = scratch("long_string.toml");
    std::fs::write(&path, text_of(&"x".repeat(20 << 20))).unwrap();
    let out = limited(
        2 << 20,
        &["info", path.to_str().unwrap()],
        Duration::from_secs(60),
    );
    exited(&out, 1);
    let stderr = text(&out.stderr);
    assert!(stderr.len() < 2000, "{} bytes on stderr", stderr.len());
    assert!(
        stderr.contains("xxxx… (20971520 bytes)") && stderr.contains("friction"),
        "{stderr}"
    );
}

/// A grasp of `m` contacts spread over a sphere of radius 40, pushing inward.
fn sphere_grasp(m: usize, sides: usize) -> String {
    let mut s = format!("friction_sides = {sides}\n");
    for i in 0..m {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / m as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = i as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let p = [40.0 * r * phi.cos(), 40.0 * r * phi.sin(), 40.0 * z];
        s.push_str(&format!(
            "[[contacts]]\nposition = [{}, {}, {}]\nnormal = [{}, {}, {}]\nfriction = 0.5\nmax_force = 10.0\n",
            p[0], p[1], p[2], -p[0], -p[1], -p[2]
        ));
    }
    s
}

#[test]
fn a_build_too_large_for_the_budget_is_refused_before_it_starts() {
    let path = scratch("big.toml");
    std::fs::write(&path, sphere_grasp(10, 64)).unwrap();
    let out = run(&["info", path.to_str().unwrap(), "--max-memory", "64M"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("nothing was built"), "{err}");
    assert!(err.contains("vertices") && err.contains("GiB"), "{err}");
    assert!(
        err.contains("friction cone sides") && err.contains("--max-memory"),
        "{err}"
    );
}

#[test]
fn a_build_that_outgrows_the_budget_stops() {
    // Too small a budget for even a modest table: the vertex limit stops the build.
    let path = scratch("mid.toml");
    std::fs::write(&path, sphere_grasp(6, 6)).unwrap();
    let out = run(&["info", path.to_str().unwrap(), "--max-memory", "1M"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("stopped at") && err.contains("memory budget"),
        "{err}"
    );
}

#[test]
fn sizes_too_big_to_build_are_refused_before_work_starts() {
    info_and_solve(
        "huge.toml",
        &SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 2000"),
        1,
        &["8000 primitive wrenches", "nothing was built"],
    );
    // A contact with more sides than a build takes is refused by its field.
    info_and_solve(
        "huger.toml",
        &SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 100000"),
        1,
        &["`friction_sides` is 100000", "from 3 to 4096"],
    );
}

#[test]
fn bench_takes_the_memory_budget_its_refusals_name() {
    let g = grasp_a();
    let err = expect_run_strict(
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
    expect_run_strict(
        &["bench", &g, "--trajectory", "teapot", "--max-memory", "10"],
        2,
        &["at least 1000 bytes"],
    );
}
