//! The command line at its edges, through the real binary: readers that go away, closed
//! and full standard error, outputs that would replace an input, failures half-way
//! through a write, numeric flags out of range, and wrench streams at the limits of f64.
//!
//! Each test fails on the behaviour it guards against: a panic (exit 101), a hang, a
//! replaced or truncated file, exit 1 where usage errors exit 2, or Rust debug text.

mod common;

use common::{PUSHING_UP, bin, example, file, s, scratch, text, wrenches};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::Duration;

/// The paper's grasp (a), built in a few milliseconds.
fn grasp() -> PathBuf {
    example("teapot_a.toml")
}

/// Three instants, so that `bench` measures little.
fn short_stream(name: &str) -> PathBuf {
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
struct Done {
    status: ExitStatus,
    stdout: String,
    stderr: String,
}

/// Waits for `child` at most `limit` ([`common::finish`]), its streams as text.
fn finish(child: Child, limit: Duration, what: &str) -> Done {
    let o = common::finish(child, limit, what);
    Done {
        status: o.status,
        stdout: text(&o.stdout),
        stderr: text(&o.stderr),
    }
}

/// Runs the binary with `args`, both streams captured, within a minute.
fn run(args: &[&str]) -> Done {
    let child = bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    finish(child, Duration::from_secs(60), &format!("{args:?}"))
}

/// The write end of a pipe whose reader has already gone: every write fails with EPIPE.
fn reader_gone() -> Stdio {
    let (r, w) = std::io::pipe().unwrap();
    drop(r);
    Stdio::from(w)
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

/// No panic, no Rust debug text, and the exit code.
fn assert_clean(d: &Done, code: i32, what: &str) {
    assert_eq!(d.status.code(), Some(code), "{what}: {}", d.stderr);
    for debug in ["panicked", "Err(", "{ ", "Os {", "kind:"] {
        assert!(
            !d.stderr.contains(debug),
            "{what}: `{debug}` in: {}",
            d.stderr
        );
    }
}

#[test]
fn a_reader_that_goes_away_ends_each_command_quietly_with_0() {
    let g = grasp();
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
        let d = finish(child, Duration::from_secs(60), &format!("{args:?}"));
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
    let d = finish(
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
        .args(["build", s(&grasp()), "-o", "-"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 256];
    let mut stdout = child.stdout.take().unwrap();
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let d = finish(child, Duration::from_secs(60), "build -o - | head -c 256");
    assert_clean(&d, 0, "build -o - | head -c 256");
    assert_eq!(d.stderr, "");
}

#[test]
fn standard_output_that_is_full_is_an_error_not_a_panic() {
    let g = grasp();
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
        let d = finish(child, Duration::from_secs(60), &format!("{args:?}"));
        assert_clean(&d, 1, &format!("{args:?}"));
        assert!(d.stderr.contains("standard output"), "{}", d.stderr);
    }
}

#[test]
fn closed_or_full_or_broken_standard_error_is_not_a_crash() {
    let g = grasp();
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
            let d = finish(child, Duration::from_secs(60), redirect);
            assert_eq!(d.status.code(), Some(*code), "{args:?} {redirect}");
        }
        let child = bin()
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(reader_gone())
            .spawn()
            .unwrap();
        let d = finish(child, Duration::from_secs(60), "stderr into a closed pipe");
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
fn an_output_that_is_an_input_is_refused_with_2_and_left_byte_identical() {
    let original = std::fs::read(grasp()).unwrap();
    let g = scratch("same.toml");
    std::fs::write(&g, &original).unwrap();
    let linked = scratch("same_hardlink.toml");
    let _ = std::fs::remove_file(&linked);
    std::fs::hard_link(&g, &linked).unwrap();
    let dotted = g.parent().unwrap().join("../edges/same.toml");
    for out in [&g, &dotted, &linked] {
        let d = run(&["build", s(&g), "-o", s(out)]);
        assert_clean(&d, 2, s(out));
        assert!(d.stderr.contains("same file as GRASP"), "{}", d.stderr);
        assert_eq!(std::fs::read(&g).unwrap(), original, "{} changed", s(out));
    }
    // plot: a grasp file named like a figure, and a wrench file named like one.
    let g_svg = scratch("grasp_named.svg");
    std::fs::write(&g_svg, &original).unwrap();
    let d = run(&["plot", s(&g_svg), "--view", "-o", s(&g_svg)]);
    assert_clean(&d, 2, "plot -o GRASP");
    assert_eq!(std::fs::read(&g_svg).unwrap(), original);
    let w = short_stream("short2.csv");
    let w_png = scratch("wrenches_named.png");
    std::fs::copy(&w, &w_png).unwrap();
    let before = std::fs::read(&w_png).unwrap();
    let d = run(&["plot", s(&g), "--wrenches", s(&w_png), "-o", s(&w_png)]);
    assert_clean(&d, 2, "plot -o WRENCHES");
    assert!(d.stderr.contains("same file as --wrenches"), "{}", d.stderr);
    assert_eq!(std::fs::read(&w_png).unwrap(), before);
}

/// The binary under a file size limit of 16 blocks, started with SIGXFSZ ignored when
/// `ignore`, otherwise with its default action (whatever the test runner has).
fn size_limited(ignore: bool, args: &[&str]) -> Command {
    use std::os::unix::process::CommandExt;
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg("ulimit -f 16; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_graspforce"))
        .args(args);
    let action = if ignore { libc::SIG_IGN } else { libc::SIG_DFL };
    // SAFETY: between fork and exec the closure only calls signal(2), which is
    // async-signal-safe, and allocates nothing.
    unsafe {
        c.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, action);
            Ok(())
        });
    }
    c
}

/// Files in `dir` whose name starts with `prefix` (temporaries are `.NAME.XXXXXX.tmp`).
fn temporaries(dir: &Path, prefix: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(prefix) && n.ends_with(".tmp"))
        .collect()
}

#[test]
fn a_failure_half_way_through_a_write_leaves_the_old_file() {
    // `ulimit -f` (blocks of 512 or 1024 bytes) stops the write of the figure or the
    // table part-way: the write fails (EFBIG) whether SIGXFSZ was ignored at the start or
    // had its default action, which would kill the process in the middle: the program
    // ignores it once it writes a file.
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let g = grasp();
    let png = dir.path().join("forces.png");
    let table = dir.path().join("grasp.table");
    let old = b"the old file, which must survive".to_vec();
    let cases: [(Vec<&str>, &Path, &str); 2] = [
        (
            vec!["plot", s(&g), "--trajectory", "teapot", "-o", s(&png)],
            &png,
            ".forces.png.",
        ),
        (
            vec!["build", s(&g), "-o", s(&table)],
            &table,
            ".grasp.table.",
        ),
    ];
    for (args, target, prefix) in &cases {
        std::fs::write(target, &old).unwrap();
        let child = size_limited(true, args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let d = finish(child, Duration::from_secs(120), "EFBIG");
        assert_clean(&d, 1, &format!("{args:?} over the size limit"));
        assert!(
            d.stderr.contains("cannot write") && d.stderr.contains("ulimit -f"),
            "{}",
            d.stderr
        );
        assert_eq!(std::fs::read(target).unwrap(), old, "{args:?}");
        assert_eq!(temporaries(dir.path(), prefix), Vec::<String>::new());

        let child = size_limited(false, args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let d = finish(child, Duration::from_secs(120), "SIGXFSZ");
        assert_clean(
            &d,
            1,
            &format!("{args:?} over the size limit, SIGXFSZ default"),
        );
        assert!(d.stderr.contains("ulimit -f"), "{}", d.stderr);
        assert_eq!(std::fs::read(target).unwrap(), old, "{args:?}");
        assert_eq!(temporaries(dir.path(), prefix), Vec::<String>::new());
    }
    // Standard output redirected to a file (`> out.csv`) past the limit: an error that
    // says so, not a kill.
    let redirected = std::fs::File::create(dir.path().join("out.csv")).unwrap();
    let child = size_limited(false, &["solve", s(&g), "--trajectory", "teapot"])
        .stdout(redirected)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let d = finish(child, Duration::from_secs(120), "solve > out.csv");
    assert_clean(&d, 1, "solve > out.csv over the size limit");
    assert!(
        d.stderr.contains("to standard output") && d.stderr.contains("ulimit -f"),
        "{}",
        d.stderr
    );
    // A failure before anything is written: an instant that overflows.
    std::fs::write(&png, &old).unwrap();
    let w = wrenches(
        "overflow.csv",
        &["0,0,0,-5,0,0,0", "1,1e308,1e308,1e308,1e308,1e308,1e308"],
    );
    let d = run(&["plot", s(&g), "--wrenches", s(&w), "-o", s(&png)]);
    if d.status.code() == Some(1) {
        assert_clean(&d, 1, "overflow");
        assert_eq!(std::fs::read(&png).unwrap(), old);
    } else {
        // Should the library solve it finitely one day, the figure is complete.
        assert_clean(&d, 0, "overflow");
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    }
}

#[test]
fn numeric_flags_out_of_range_are_usage_errors_that_say_what_is_valid() {
    let g = grasp();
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
        let d = run(&args);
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
        let d = run(&args);
        assert_clean(&d, 2, &format!("{args:?}"));
        assert!(d.stderr.contains(words), "{args:?}: {}", d.stderr);
    }
}

#[test]
fn plot_finishes_on_wrenches_and_times_at_the_limits_of_f64() {
    let g = grasp();
    let cases: [(&str, &[&str], Option<&str>); 7] = [
        (
            "huge_force.csv",
            &["0,0,0,-5,0,0,0", "1,0,0,-1e308,0,0,0"],
            Some("×1e308"),
        ),
        (
            "largest_force.csv",
            &["0,0,0,-5,0,0,0", "1,0,0,-1.7e308,0,0,0"],
            None,
        ),
        (
            "huge_wrench.csv",
            &["0,0,0,-5,0,0,0", "1,1e308,1e308,1e308,1e308,1e308,1e308"],
            None,
        ),
        (
            "huge_times.csv",
            &["-1e308,0,0,-5,0,0,0", "1e308,0,0,-5,0,0,0"],
            Some("×1e308"),
        ),
        ("one_huge_time.csv", &["1e308,0,0,-5,0,0,0"], None),
        (
            "tiny_force.csv",
            &["0,0,0,-1e-300,0,0,0", "1,0,0,-2e-300,0,0,0"],
            Some("×1e-300"),
        ),
        (
            "equal_times.csv",
            &["3,0,0,-5,0,0,0", "3,0,0,-6,0,0,0"],
            None,
        ),
    ];
    for (name, rows, label) in cases {
        let w = wrenches(name, rows);
        let out = scratch(&name.replace(".csv", ".svg"));
        let _ = std::fs::remove_file(&out);
        let d = run(&["plot", s(&g), "--wrenches", s(&w), "-o", s(&out)]);
        match d.status.code() {
            Some(0) => {
                assert_clean(&d, 0, name);
                let svg = std::fs::read_to_string(&out).unwrap();
                assert!(svg.trim_end().ends_with("</svg>"), "{name}");
                if let Some(label) = label {
                    assert!(svg.contains(label), "{name}: no `{label}` on an axis");
                }
                assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
            }
            _ => {
                assert_clean(&d, 1, name);
                assert!(
                    d.stderr.starts_with("error: ") && d.stderr.contains("t = "),
                    "{name}: {}",
                    d.stderr
                );
                assert!(!out.exists(), "{name}: a figure was left behind");
            }
        }
    }
}

#[test]
fn an_unsorted_time_column_is_plotted_in_order_of_time_with_a_note() {
    let rows = [
        "0,0,0,-5,0,0,0",
        "0.1,0.3,0,-6,0,0,0.1",
        "0.2,0,0.4,-7,0.1,0,0",
        "0.3,0,0,-4,0,0.1,0",
    ];
    let shuffled = [rows[0], rows[2], rows[1], rows[3]];
    // The same file name in two folders, so that the titles agree.
    let sorted_dir = scratch("sorted/x").parent().unwrap().to_owned();
    let shuffled_dir = scratch("shuffled/x").parent().unwrap().to_owned();
    std::fs::create_dir_all(&sorted_dir).unwrap();
    std::fs::create_dir_all(&shuffled_dir).unwrap();
    let mut figures = Vec::new();
    for (dir, rows) in [(&sorted_dir, &rows), (&shuffled_dir, &shuffled)] {
        let mut t = String::from("t,fx,fy,fz,tx,ty,tz\n");
        for r in rows.iter() {
            t.push_str(r);
            t.push('\n');
        }
        std::fs::write(dir.join("w.csv"), t).unwrap();
        let child = bin()
            .current_dir(dir)
            .args(["plot", s(&grasp()), "--wrenches", "w.csv", "-o", "f.svg"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let d = finish(child, Duration::from_secs(60), "plot");
        assert_clean(&d, 0, "plot");
        figures.push((std::fs::read(dir.join("f.svg")).unwrap(), d.stderr));
    }
    assert!(!figures[0].1.contains("note"), "{}", figures[0].1);
    assert!(
        figures[1]
            .1
            .contains("instant 3 (t = 0.1) comes after t = 0.2"),
        "{}",
        figures[1].1
    );
    assert!(
        figures[0].0 == figures[1].0,
        "the shuffled stream's figure differs from the sorted one's"
    );
}

#[test]
fn info_prints_numbers_that_read_back_exactly() {
    let g = grasp();
    // Numbers read from the JSON's text with Rust's exact parser (serde_json's default one
    // may be an ulp off).
    let json = run(&["info", s(&g), "--json"]).stdout;
    let after = |key: &str| {
        let at = json.find(&format!("\"{key}\":")).expect(key) + key.len() + 3;
        json[at..].to_owned()
    };
    let numbers = |t: &str| -> Vec<f64> {
        t.split(['[', ']', ',', '\n', ' '])
            .filter_map(|x| x.trim().parse().ok())
            .collect()
    };
    let eps: f64 = after("epsilon")
        .split(',')
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let wrench = after("hardest_external_wrench");
    let wrench = numbers(&wrench[..wrench.find(']').unwrap()]);
    assert_eq!(wrench.len(), 6);

    let readable = run(&["info", s(&g)]).stdout;
    let line = |key: &str| {
        readable
            .lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("no `{key}` in {readable}"))
            .to_owned()
    };
    let eps_line = line("quality (epsilon)");
    let printed: f64 = eps_line.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert_eq!(printed.to_bits(), eps.to_bits(), "{eps_line}");
    let hardest = line("hardest to resist");
    assert_eq!(numbers(&hardest), wrench, "{hardest}");
}

#[test]
fn plot_view_draws_any_valid_grasp_even_huge_or_not_force_closure() {
    // Positions of 1e95 mm (about as large as a grasp file may go: moments up to 1e100),
    // and a grasp that cannot resist a pull: drawing the grasp needs no table, and the axes
    // scale to the numbers.
    let text = std::fs::read_to_string(grasp()).unwrap();
    let huge: String = text
        .lines()
        .map(|l| match l.strip_prefix("position = [") {
            Some(rest) => {
                let inner = &rest[..rest.find(']').unwrap()];
                let scaled: Vec<String> = inner
                    .split(',')
                    .map(|x| format!("{:e}", x.trim().parse::<f64>().unwrap() * 1e95))
                    .collect();
                format!("position = [{}]\n", scaled.join(", "))
            }
            None => format!("{l}\n"),
        })
        .collect();
    let huge_path = scratch("huge_grasp.toml");
    std::fs::write(&huge_path, huge).unwrap();
    for (g, label) in [
        (huge_path, Some("×1e96")),
        (file("up_view.toml", PUSHING_UP), None),
    ] {
        let out = scratch(&format!("{}.svg", g.file_stem().unwrap().to_str().unwrap()));
        let d = run(&["plot", s(&g), "--view", "-o", s(&out)]);
        assert_clean(&d, 0, s(&g));
        let svg = std::fs::read_to_string(&out).unwrap();
        assert!(svg.contains("front view"), "{}", s(&g));
        if let Some(label) = label {
            assert!(svg.contains(label), "{}: no `{label}`", s(&g));
        }
    }
}
