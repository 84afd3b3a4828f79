//! Output paths of every command that writes a file (`solve -o`, `solve --certificate`,
//! `build -o`, `plot -o`), through the real binary: symbolic links that lead to no file yet
//! or to themselves, names up to the longest Linux takes, folders that are files or cannot
//! be written. Each case ends with the file written where it belongs, or with exit 1 and a
//! message naming the path, before any work (the grasp given does not exist, so a run that
//! got past the check would say so instead); never a temporary left in the folder, never a
//! link replaced by a file.

mod common;

use common::{HANG, example, expect, finish_command, folder, run, s, unprivileged};
use std::path::Path;
use std::process::Stdio;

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
