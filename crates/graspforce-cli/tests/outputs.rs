//! Output paths of every command that writes a file (`solve -o`, `solve --certificate`,
//! `build -o`, `plot -o`), through the real binary: symbolic links that lead to no file yet
//! or to themselves, names up to the longest Linux takes, folders that are files or cannot
//! be written. Each case ends with the file written where it belongs, or with exit 1 and a
//! message naming the path, before any work (the grasp given does not exist, so a run that
//! got past the check would say so instead); never a temporary left in the folder, never a
//! link replaced by a file.
//!
//! Also: an output that would replace an input or another output is refused with 2 before
//! anything is read, and the file is left byte-identical; a path ending in `/` and a
//! read-only file are refused before any work; a write that fails half-way (over the file
//! size limit) leaves the old file as it was.

mod common;

use common::{
    HANG, PUSHING_UP, assert_clean, example, expect, expect_run_strict, expect_strict, file,
    finish_command, finish_text, folder, grasp_a, open_folder, run, run_text, s, scratch,
    short_stream, text, unprivileged, wrench_text, wrenches,
};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    n.sort();
    n
}

/// Every command that writes a file, writing it to `out`, reading `grasp`.
fn writers<'a>(grasp: &'a str, out: &'a str) -> Vec<Vec<&'a str>> {
    vec![
        vec![
            "solve",
            grasp,
            "--trajectory",
            "teapot",
            "--quiet",
            "-o",
            out,
        ],
        vec![
            "solve",
            grasp,
            "--trajectory",
            "teapot",
            "--quiet",
            "-o",
            "/dev/null",
            "--certificate",
            out,
        ],
        vec!["build", grasp, "--quiet", "-o", out],
        vec!["plot", grasp, "--view", "-o", out],
    ]
}

/// The first bytes every command's output starts with (its extension is `.svg`).
fn looks_written(args: &[&str], bytes: &[u8]) -> bool {
    let start = String::from_utf8_lossy(&bytes[..bytes.len().min(64)]).into_owned();
    match (args[0], args.contains(&"--certificate")) {
        ("solve", false) => start.starts_with("t,sigma,vertex,"),
        ("solve", true) => start.starts_with('{'),
        ("build", _) => bytes.starts_with(b"GRSPFTAB"),
        _ => start.contains("<svg") || start.starts_with("<?xml"),
    }
}

fn link_to(to: &str, link: &Path) {
    std::os::unix::fs::symlink(to, link).unwrap();
}

fn is_link_to(link: &Path, to: &str) -> bool {
    link.symlink_metadata()
        .is_ok_and(|m| m.file_type().is_symlink())
        && std::fs::read_link(link).is_ok_and(|t| t == Path::new(to))
}

#[test]
fn a_link_to_a_file_not_made_yet_is_followed_and_stays_a_link() {
    let g = example("teapot_a.toml");
    for (i, args) in writers(s(&g), "OUT").into_iter().enumerate() {
        let dir = folder(&format!("dangling_{i}"));
        std::fs::create_dir(dir.join("sub")).unwrap();
        // Relative, into a subfolder, absolute, and a link to a link.
        let absolute = dir.join("abs.svg");
        let cases = [
            ("new.svg", "link.svg", dir.join("new.svg")),
            ("sub/x.svg", "sub_link.svg", dir.join("sub/x.svg")),
            (s(&absolute), "abs_link.svg", absolute.clone()),
            ("link_2", "link_1.svg", dir.join("end.svg")),
        ];
        link_to("end.svg", &dir.join("link_2"));
        for (to, link, lands) in &cases {
            let link = dir.join(link);
            link_to(to, &link);
            let args: Vec<&str> = args
                .iter()
                .map(|&a| if a == "OUT" { s(&link) } else { a })
                .collect();
            let out = run(&args);
            expect(&out, 0, &[], &format!("{args:?}"));
            assert!(is_link_to(&link, to), "{args:?}: the link was replaced");
            let written = std::fs::read(lands).unwrap();
            assert!(looks_written(&args, &written), "{args:?}");
        }
        assert!(is_link_to(&dir.join("link_2"), "end.svg"));
        // No temporary anywhere: the links, the files they lead to and the subfolder.
        let mut want = vec![
            "abs.svg",
            "abs_link.svg",
            "end.svg",
            "link.svg",
            "link_1.svg",
            "link_2",
            "new.svg",
            "sub",
            "sub_link.svg",
        ];
        want.sort();
        assert_eq!(names(&dir), want, "{args:?}");
        assert_eq!(names(&dir.join("sub")), ["x.svg"], "{args:?}");

        // A link to a file that exists: the file is replaced, the link kept.
        std::fs::write(dir.join("new.svg"), "old").unwrap();
        let link = dir.join("link.svg");
        let args: Vec<&str> = args
            .iter()
            .map(|&a| if a == "OUT" { s(&link) } else { a })
            .collect();
        expect(&run(&args), 0, &[], "a link to a file");
        assert!(is_link_to(&link, "new.svg"));
        let written = std::fs::read(dir.join("new.svg")).unwrap();
        assert!(looks_written(&args, &written), "{args:?}");
        assert_eq!(names(&dir), want, "{args:?}");
    }
}

#[test]
fn a_link_into_a_missing_folder_or_a_loop_is_refused_before_the_work() {
    // The grasp does not exist: a run that checked its output after reading it would say so.
    let dir = folder("refused_links");
    let g = dir.join("no_such_grasp.toml");
    link_to("no_dir/x.svg", &dir.join("link.svg"));
    link_to("loop.svg", &dir.join("loop.svg"));
    link_to("b.svg", &dir.join("a.svg"));
    link_to("a.svg", &dir.join("b.svg"));
    link_to("folder.svg/", &dir.join("to_folder.svg"));
    let cases: [(&str, &[&str]); 5] = [
        (
            "link.svg",
            &[
                "link.svg: cannot write",
                "symbolic link to",
                "no_dir/x.svg",
                "the folder",
                "no_dir does not exist",
            ],
        ),
        (
            "loop.svg",
            &["loop.svg: cannot write", "symbolic link", "a loop"],
        ),
        ("a.svg", &["a.svg: cannot write", "symbolic link", "a loop"]),
        (
            "to_folder.svg",
            &["to_folder.svg: cannot write", "names a folder"],
        ),
        ("b.svg", &["b.svg: cannot write", "symbolic link", "a loop"]),
    ];
    for (name, words) in cases {
        let out_path = dir.join(name);
        for args in writers(s(&g), s(&out_path)) {
            let out = run(&args);
            let err = expect(&out, 1, words, &format!("{args:?}"));
            assert!(!err.contains("no_such_grasp"), "{args:?}: {err}");
            assert!(out.stdout.is_empty(), "{args:?}");
        }
    }
    assert!(is_link_to(&dir.join("link.svg"), "no_dir/x.svg"));
    assert!(is_link_to(&dir.join("loop.svg"), "loop.svg"));
    assert!(is_link_to(&dir.join("a.svg"), "b.svg"));
    assert_eq!(
        names(&dir),
        ["a.svg", "b.svg", "link.svg", "loop.svg", "to_folder.svg"]
    );
}

#[test]
fn names_up_to_255_bytes_are_written_and_longer_ones_refused_before_the_work() {
    let g = example("teapot_a.toml");
    let dir = folder("long_names");
    for len in [243, 244, 250, 255] {
        let name = format!("{}.svg", "n".repeat(len - 4));
        let path = dir.join(&name);
        for args in writers(s(&g), s(&path)) {
            std::fs::write(&path, "old").unwrap();
            let out = run(&args);
            expect(&out, 0, &[], &format!("{len} bytes: {:?}", &args[..2]));
            assert!(
                looks_written(&args, &std::fs::read(&path).unwrap()),
                "{len}"
            );
            assert_eq!(names(&dir), [name.as_str()], "{len}: a temporary left");
            std::fs::remove_file(&path).unwrap();
            // A new file too.
            expect(&run(&args), 0, &[], &format!("{len} bytes, new"));
            assert_eq!(names(&dir), [name.as_str()], "{len}: a temporary left");
            std::fs::remove_file(&path).unwrap();
        }
    }
    let missing = dir.join("no_such_grasp.toml");
    let long = dir.join(format!("{}.svg", "n".repeat(252)));
    for args in writers(s(&missing), s(&long)) {
        let out = run(&args);
        let err = expect(&out, 1, &["256 bytes long", "255"], &format!("{args:?}"));
        assert!(!err.contains("no_such_grasp"), "{err}");
    }
    assert!(names(&dir).is_empty(), "{:?}", names(&dir));
}

#[test]
fn a_folder_that_is_a_file_is_refused_before_the_work() {
    let dir = folder("file_as_folder");
    let file = dir.join("somefile");
    std::fs::write(&file, "keep me").unwrap();
    let missing = dir.join("no_such_grasp.toml");
    let out_path = file.join("out.svg");
    for args in writers(s(&missing), s(&out_path)) {
        let out = run(&args);
        let err = expect(
            &out,
            1,
            &[
                "somefile/out.svg: cannot write",
                "somefile is a file, not a folder",
            ],
            &format!("{args:?}"),
        );
        assert!(!err.contains("no_such_grasp"), "{err}");
    }
    // Through a link too.
    link_to("somefile/out.svg", &dir.join("link.svg"));
    let link = dir.join("link.svg");
    let out = run(&["build", s(&missing), "-o", s(&link)]);
    expect(
        &out,
        1,
        &[
            "link.svg: cannot write",
            "somefile/out.svg",
            "is a file, not a folder",
        ],
        "a link into a file",
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    assert_eq!(names(&dir), ["link.svg", "somefile"]);
}

#[test]
fn a_folder_that_cannot_be_written_is_refused_before_the_work() {
    use std::os::unix::fs::PermissionsExt;
    let dir = folder("read_only_folder");
    let ro = dir.join("ro_dir");
    std::fs::create_dir(&ro).unwrap();
    // The old file may be written, the folder may not: the rename would fail at the end.
    let old = ro.join("t.svg");
    std::fs::write(&old, "old").unwrap();
    std::fs::set_permissions(&old, std::fs::Permissions::from_mode(0o666)).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
    let g = example("teapot_a.toml");
    // A grasp anyone may read, beside one that does not exist.
    let grasp = dir.join("g.toml");
    std::fs::copy(&g, &grasp).unwrap();
    std::fs::set_permissions(&grasp, std::fs::Permissions::from_mode(0o644)).unwrap();
    let missing = dir.join("no_such_grasp.toml");
    for (target, words) in [
        (
            old.clone(),
            &[
                "t.svg: cannot write",
                "the folder",
                "ro_dir is not writable",
            ][..],
        ),
        (
            ro.join("new.svg"),
            &[
                "new.svg: cannot write",
                "the folder",
                "ro_dir is not writable",
            ],
        ),
    ] {
        for grasp in [&missing, &grasp] {
            for args in writers(s(grasp), s(&target)) {
                let Some(mut cmd) = unprivileged(&args) else {
                    return; // Root without setpriv: every folder may be written.
                };
                cmd.stdin(Stdio::null());
                let out = finish_command(cmd, HANG, &format!("{args:?}"));
                let err = expect(&out, 1, words, &format!("{args:?}"));
                assert!(err.contains("choose a folder you may write"), "{err}");
                assert!(!err.contains("no_such_grasp"), "{err}");
                assert!(!err.contains("offline phase"), "{err}");
                assert_eq!(std::fs::read_to_string(&old).unwrap(), "old");
                assert_eq!(names(&ro), ["t.svg"], "{args:?}");
            }
        }
    }
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn a_link_to_a_file_not_made_yet_and_that_file_are_one_output() {
    let dir = folder("one_place");
    let new = dir.join("new.csv");
    let link = dir.join("link.csv");
    link_to("new.csv", &link);
    let g = example("teapot_a.toml");
    for (a, b) in [(&link, &new), (&new, &link)] {
        let args = [
            "solve",
            s(&g),
            "--trajectory",
            "teapot",
            "-o",
            s(a),
            "--certificate",
            s(b),
        ];
        let out = run(&args);
        expect(
            &out,
            2,
            &["is the same file as --out"],
            &format!("{args:?}"),
        );
    }
    assert_eq!(names(&dir), ["link.csv"]);
}

#[test]
fn an_output_that_is_an_input_is_refused_with_2_and_left_byte_identical() {
    let original = std::fs::read(example("teapot_a.toml")).unwrap();
    let g = scratch("same.toml");
    std::fs::write(&g, &original).unwrap();
    let linked = scratch("same_hardlink.toml");
    let _ = std::fs::remove_file(&linked);
    std::fs::hard_link(&g, &linked).unwrap();
    let dir = g.parent().unwrap();
    let dotted = dir
        .join("..")
        .join(dir.file_name().unwrap())
        .join("same.toml");
    for out in [&g, &dotted, &linked] {
        let d = run_text(&["build", s(&g), "-o", s(out)]);
        assert_clean(&d, 2, s(out));
        assert!(d.stderr.contains("same file as GRASP"), "{}", d.stderr);
        assert_eq!(std::fs::read(&g).unwrap(), original, "{} changed", s(out));
    }
    // plot: a grasp file named like a figure, and a wrench file named like one.
    let g_svg = scratch("grasp_named.svg");
    std::fs::write(&g_svg, &original).unwrap();
    let d = run_text(&["plot", s(&g_svg), "--view", "-o", s(&g_svg)]);
    assert_clean(&d, 2, "plot -o GRASP");
    assert_eq!(std::fs::read(&g_svg).unwrap(), original);
    let w = short_stream("short2.csv");
    let w_png = scratch("wrenches_named.png");
    std::fs::copy(&w, &w_png).unwrap();
    let before = std::fs::read(&w_png).unwrap();
    let d = run_text(&["plot", s(&g), "--wrenches", s(&w_png), "-o", s(&w_png)]);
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
    let g = example("teapot_a.toml");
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
        let d = finish_text(child, Duration::from_secs(120), "EFBIG");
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
        let d = finish_text(child, Duration::from_secs(120), "SIGXFSZ");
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
    let d = finish_text(child, Duration::from_secs(120), "solve > out.csv");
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
    let d = run_text(&["plot", s(&g), "--wrenches", s(&w), "-o", s(&png)]);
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
fn an_output_path_ending_in_a_slash_is_refused_before_any_work() {
    let g = grasp_a();
    let existing = file("slash_existing.csv", "old\n");
    let missing = scratch("slash_missing");
    let _ = std::fs::remove_dir_all(&missing);
    for target in [format!("{}/", s(&missing)), format!("{}/", s(&existing))] {
        let figure = format!("{}.svg/", target.trim_end_matches('/'));
        let runs: [Vec<&str>; 4] = [
            vec!["solve", &g, "--trajectory", "teapot", "-o", &target],
            vec![
                "solve",
                &g,
                "--trajectory",
                "teapot",
                "-o",
                "/dev/null",
                "--certificate",
                &target,
            ],
            vec!["build", &g, "-o", &target],
            vec!["plot", &g, "--view", "-o", &figure],
        ];
        for args in runs {
            let err = expect_run_strict(&args, 2, &["ends in `/`", "give a file name"]);
            // Refused before the stream was solved, not after it.
            assert!(!err.contains("instants by walk"), "{args:?}: {err}");
            assert!(!missing.exists(), "{args:?}");
        }
    }
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old\n");
}

#[test]
fn a_read_only_output_file_is_not_replaced() {
    use std::os::unix::fs::PermissionsExt;
    let dir = open_folder("read_only");
    let g = grasp_a();
    let w = wrenches("read_only_w.csv", &["0,0,0,-2.94,0,0,0"]);
    for (name, args) in [
        (
            "ro.csv",
            vec!["solve", &g, "--wrenches", s(&w), "--quiet", "-o"],
        ),
        ("ro.table", vec!["build", &g, "-o"]),
        ("ro.svg", vec!["plot", &g, "--view", "-o"]),
    ] {
        let target = dir.join(name);
        std::fs::write(&target, "old").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o444)).unwrap();
        let args = [&args[..], &[s(&target)]].concat();
        let Some(cmd) = unprivileged(&args) else {
            return; // Root without setpriv: every file is writable.
        };
        let out = finish_command(cmd, HANG, &format!("{args:?}"));
        expect_strict(
            &out,
            1,
            &[name, "read-only", "chmod u+w"],
            &format!("{args:?}"),
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old", "{args:?}");
        let mode = std::fs::metadata(&target).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o444);
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 3, "a temporary was left behind");
}

#[test]
fn solve_checks_its_outputs_before_it_builds() {
    // Four contacts pushing up: not force-closure, refused by the build. An --out in a
    // folder that does not exist is refused first, as build and plot refuse it.
    let up = file("pushing_up.toml", PUSHING_UP);
    let out = scratch("no_such_folder/x.csv");
    let err = expect_run_strict(
        &["solve", s(&up), "--trajectory", "teapot", "-o", s(&out)],
        1,
        &["does not exist"],
    );
    assert!(!err.contains("force-closure"), "{err}");
}

#[test]
fn outputs_that_cannot_be_written_say_why() {
    let g = grasp_a();
    let missing = scratch("no_folder_here/t.table");
    expect_run_strict(&["build", &g, "-o", s(&missing)], 1, &["does not exist"]);
    expect_run_strict(
        &["build", &g, "-o", "/dev/full"],
        1,
        &["/dev/full", "No space left", "free some space"],
    );
    let folder = scratch("out_folder");
    std::fs::create_dir_all(&folder).unwrap();
    expect_run_strict(
        &["solve", &g, "--trajectory", "teapot", "-o", s(&folder)],
        1,
        &["it is a directory"],
    );
}

#[test]
fn an_output_that_is_an_input_is_refused_before_anything_is_read() {
    let grasp = scratch("g.toml");
    std::fs::copy(example("teapot_a.toml"), &grasp).unwrap();
    let w = wrench_text("in.csv", "0,0,0,-3,0,0,0\n");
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
