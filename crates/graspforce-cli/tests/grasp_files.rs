//! Grasp files through the real binary: the reference grasp, and files that are empty,
//! unparsable, not text, unreadable, a table, or missing; keys missing, unknown or
//! mistyped; numbers that are not finite or out of range; arrays of the wrong length;
//! normals of any size; grasps that are not force-closure; CRLF and a byte order mark.
//! Each ends with an answer, or with exit 1 and a message naming the file, the contact
//! and the field and what would be valid; never a panic or a hang.

mod common;

use common::{
    HANG, PUSHING_UP, SQUARE_PRISM, close, example, example_arg, expect_run, expect_run_strict,
    expect_strict, file, finish_command, grasp_a, info_and_solve, numeric_rows, open_folder, run,
    s, scratch, text, unprivileged,
};
use std::path::{Path, PathBuf};

#[test]
fn a_grasp_that_is_not_force_closure_is_refused() {
    // Four contacts pushing up: nothing can pull the object down.
    let path = file("up.toml", PUSHING_UP);
    for args in [
        vec!["info", path.to_str().unwrap()],
        vec!["solve", path.to_str().unwrap(), "--trajectory", "teapot"],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.contains("not force-closure"), "{err}");
        assert!(err.contains("up.toml"), "{err}");
        assert!(out.stdout.is_empty() || args[0] == "info");
    }
    let out = run(&["info", path.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["force_closure"], false);
    // The wrench it cannot resist pulls the object down (or twists it).
    assert!(v["unresisted_wrench"].is_array());
}

#[test]
fn the_reference_grasp_is_fine() {
    let path = scratch("good.toml");
    std::fs::write(&path, SQUARE_PRISM).unwrap();
    let out = run(&["info", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn empty_and_unparsable_grasp_files() {
    info_and_solve("empty.toml", "", 1, &["empty"]);
    info_and_solve("spaces.toml", "  \n\n", 1, &["empty"]);
    info_and_solve(
        "garbage.toml",
        "this is [not toml",
        1,
        &["not a valid grasp file"],
    );
    info_and_solve(
        "garbage.json",
        "{\"friction_sides\": 6,",
        1,
        &["not a valid grasp file (JSON)"],
    );
}

#[test]
fn missing_unknown_and_mistyped_keys() {
    info_and_solve(
        "missing.toml",
        &SQUARE_PRISM.replacen("friction = 0.5\n", "", 1),
        1,
        &[
            "contact 1: `friction` is missing",
            "model = \"frictionless\"",
        ],
    );
    info_and_solve(
        "nosides.toml",
        &SQUARE_PRISM.replace("friction_sides = 6\n", ""),
        1,
        &["missing field `friction_sides`"],
    );
    info_and_solve(
        "typo.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "fricton = 0.5", 1),
        1,
        &["unknown field `fricton`"],
    );
    info_and_solve(
        "toplevel.toml",
        &format!("sides = 3\n{SQUARE_PRISM}"),
        1,
        &["unknown field `sides`"],
    );
    info_and_solve(
        "type.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "friction = \"high\"", 1),
        1,
        &["invalid type"],
    );
    info_and_solve(
        "short.toml",
        &SQUARE_PRISM.replacen("[1.0, 0.0, 0.0]", "[1.0, 0.0]", 1),
        1,
        &["position"],
    );
    info_and_solve(
        "json_typo.json",
        "{\"friction_sides\": 6, \"contacts\": [], \"extra\": 1}",
        1,
        &["unknown field `extra`"],
    );
    info_and_solve(
        "nocontacts.toml",
        "friction_sides = 6\ncontacts = []\n",
        1,
        &["`contacts`", "at least one"],
    );
}

#[test]
fn numbers_that_are_not_finite() {
    info_and_solve(
        "nan.toml",
        &SQUARE_PRISM.replacen("max_force = 10.0", "max_force = nan", 1),
        1,
        &["contact 1", "`max_force`", "finite"],
    );
    info_and_solve(
        "inf.toml",
        &SQUARE_PRISM.replacen("[0.0, 1.0, 0.0]", "[0.0, inf, 0.0]", 1),
        1,
        &["contact 3", "`position`", "finite"],
    );
    info_and_solve(
        "ninf.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "friction = -inf", 1),
        1,
        &["`friction`"],
    );
    info_and_solve(
        "nan_normal.toml",
        &SQUARE_PRISM.replacen("[-1.0, 0.0, 0.0]", "[nan, 0.0, 0.0]", 1),
        1,
        &["`normal`", "finite"],
    );
}

#[test]
fn invalid_contact_fields() {
    info_and_solve(
        "zero_normal.toml",
        &SQUARE_PRISM.replacen("[-1.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]", 1),
        1,
        &["contact 1", "`normal`", "nonzero"],
    );
    info_and_solve(
        "parallel.toml",
        &SQUARE_PRISM.replacen(
            "max_force = 10.0\n",
            "max_force = 10.0\ntangent = [2.0, 0.0, 0.0]\n",
            1,
        ),
        1,
        &["contact 1", "`tangent`", "parallel"],
    );
    info_and_solve(
        "negative_mu.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "friction = -0.2", 1),
        1,
        &["`friction`", ">= 0"],
    );
    info_and_solve(
        "zero_force.toml",
        &SQUARE_PRISM.replacen("max_force = 10.0", "max_force = 0.0", 1),
        1,
        &["`max_force`", "> 0"],
    );
    info_and_solve(
        "negative_force.toml",
        &SQUARE_PRISM.replacen("max_force = 10.0", "max_force = -3.0", 1),
        1,
        &["`max_force`", "> 0"],
    );
    info_and_solve(
        "two_sides.toml",
        &SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 2"),
        1,
        &["`friction_sides`", "at least 3"],
    );
}

#[test]
fn grasps_that_are_not_force_closure() {
    // Frictionless contacts at a cube's face centres: no torque at all.
    let mut cube = String::from("friction_sides = 4\n");
    for (p, n) in [
        ("1,0,0", "-1,0,0"),
        ("-1,0,0", "1,0,0"),
        ("0,1,0", "0,-1,0"),
        ("0,-1,0", "0,1,0"),
        ("0,0,1", "0,0,-1"),
        ("0,0,-1", "0,0,1"),
    ] {
        cube.push_str(&format!(
            "[[contacts]]\nposition = [{p}]\nnormal = [{n}]\nfriction = 0.0\nmax_force = 5.0\n"
        ));
    }
    info_and_solve("frictionless.toml", &cube, 1, &["not force-closure"]);
    // Two fingers pinching: no torque about the line between them.
    let pinch: String = SQUARE_PRISM
        .split("[[contacts]]")
        .take(3)
        .collect::<Vec<_>>()
        .join("[[contacts]]");
    info_and_solve("pinch.toml", &pinch, 1, &["not force-closure"]);
    // One contact.
    let one: String = SQUARE_PRISM
        .split("[[contacts]]")
        .take(2)
        .collect::<Vec<_>>()
        .join("[[contacts]]");
    info_and_solve("one.toml", &one, 1, &["not force-closure"]);
}

#[test]
fn missing_files_and_directories_given_as_files() {
    let dir = scratch("a_directory");
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.display().to_string();
    let missing = scratch("no_such_grasp.toml").display().to_string();
    expect_run(
        &["info", &missing],
        1,
        &["no_such_grasp.toml", "cannot read the grasp file"],
    );
    expect_run(
        &["info", &d],
        1,
        &["a_directory", "cannot read the grasp file"],
    );
    let a = example_arg("teapot_a.toml");
    expect_run(
        &["solve", &a, "--wrenches", &d],
        1,
        &["a_directory", "cannot read the wrench file"],
    );
    expect_run(
        &["solve", &a, "--wrenches", &missing],
        1,
        &["cannot read the wrench file"],
    );
    expect_run(
        &["solve", "--table", &missing, "--trajectory", "teapot"],
        1,
        &["cannot read the table file"],
    );
    expect_run(
        &["solve", "--table", &d, "--trajectory", "teapot"],
        1,
        &["a_directory"],
    );
    // A grasp file is not a table file.
    expect_run(
        &["solve", "--table", &a, "--trajectory", "teapot"],
        1,
        &["not a graspforce table file"],
    );
    let out = scratch("cannot/write/here.gft").display().to_string();
    expect_run(
        &["build", &a, "-o", &out],
        1,
        &["cannot write the table file"],
    );
}

#[test]
fn a_table_file_given_for_a_grasp_is_named_as_one() {
    let table = scratch("given_for_grasp.table");
    expect_run_strict(&["build", &grasp_a(), "-o", s(&table)], 0, &[]);
    for args in [
        vec!["info", s(&table)],
        vec!["solve", s(&table), "--trajectory", "teapot"],
    ] {
        let err = expect_run_strict(&args, 1, &["table file", "solve --table"]);
        assert!(!err.contains("UTF-8"), "{args:?}: {err}");
    }
    // quality says it in the table's row, and keeps the good row after it.
    let out = run(&["quality", s(&table), &grasp_a()]);
    expect_strict(&out, 1, &["1 of 2 grasps"], "quality");
    let csv = text(&out.stdout);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[1].contains("table file") && lines[1].contains("solve --table"));
    assert!(
        !lines[1].contains("UTF-8") && lines[2].contains(",true,"),
        "{csv}"
    );
}

#[test]
fn files_that_are_not_grasp_files_are_refused_at_once() {
    let dir = scratch("a_folder");
    std::fs::create_dir_all(&dir).unwrap();
    // 100 MB of zeros without writing them: a sparse file.
    let huge = scratch("huge.toml");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(100 << 20)
        .unwrap();
    let cases: [(PathBuf, &[&str]); 7] = [
        (scratch("no_such.toml"), &["no_such.toml", "No such file"]),
        (dir, &["a_folder", "directory"]),
        (file("empty_grasp.toml", ""), &["empty_grasp.toml", "empty"]),
        (
            file("binary.toml", [0u8, 159, 146, 150, 255, 1, 2, 3]),
            &["binary.toml", "not a text file"],
        ),
        (
            file("truncated.toml", "friction_sides = 4\n[[contacts]]\nposit"),
            &["truncated.toml", "line 3"],
        ),
        (huge, &["huge.toml", "larger than 64 MiB"]),
        (PathBuf::from("/dev/zero"), &["/dev/zero", "larger than"]),
    ];
    for (path, words) in cases {
        expect_run_strict(&["info", s(&path)], 1, words);
        // quality gives it a row and keeps the good one after it.
        let out = run(&["quality", s(&path), &grasp_a()]);
        expect_strict(&out, 1, &["1 of 2 grasps"], s(&path));
        let csv = text(&out.stdout);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3, "{csv}");
        assert!(lines[2].contains(",true,"), "{csv}");
    }
}

#[test]
fn an_unreadable_grasp_file_is_refused_by_name() {
    use std::os::unix::fs::PermissionsExt;
    let dir = open_folder("unreadable");
    let g = dir.join("locked.toml");
    std::fs::copy(example("teapot_a.toml"), &g).unwrap();
    std::fs::set_permissions(&g, std::fs::Permissions::from_mode(0o000)).unwrap();
    let Some(cmd) = unprivileged(&["info", s(&g)]) else {
        return;
    };
    let out = finish_command(cmd, HANG, "info locked.toml");
    expect_strict(&out, 1, &["locked.toml", "Permission denied"], "info");
}

#[test]
fn grasp_files_with_bad_values_name_the_field_and_what_is_valid() {
    let a = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let first = |from: &str, to: &str| {
        let changed = a.replacen(from, to, 1);
        assert_ne!(changed, a, "{from}");
        changed
    };
    let cases: [(&str, String, &[&str]); 12] = [
        (
            "nan_friction.toml",
            first("friction = 0.2", "friction = nan"),
            &["contact 1", "`friction`", ">= 0"],
        ),
        (
            "inf_max_force.toml",
            first("max_force = 20.0", "max_force = inf"),
            &["contact 1", "`max_force`", "> 0"],
        ),
        (
            "e309.toml",
            first("max_force = 20.0", "max_force = 1e309"),
            &["line 9", "overflowed"],
        ),
        (
            "negative_friction.toml",
            first("friction = 0.2", "friction = -0.2"),
            &["contact 1", "`friction`", ">= 0"],
        ),
        (
            "zero_max_force.toml",
            first("max_force = 20.0", "max_force = 0.0"),
            &["contact 1", "`max_force`", "> 0"],
        ),
        (
            "sides0.toml",
            first("friction_sides = 10", "friction_sides = 0"),
            &["`friction_sides` is 0", "at least 3"],
        ),
        (
            "sides2.toml",
            first("friction_sides = 10", "friction_sides = 2"),
            &["`friction_sides` is 2", "at least 3"],
        ),
        (
            "sides_huge.toml",
            first(
                "friction_sides = 10",
                "friction_sides = 18446744073709551615",
            ),
            &["`friction_sides` is 18446744073709551615", "from 3 to 4096"],
        ),
        (
            "duplicate.toml",
            first(
                "friction_sides = 10",
                "friction_sides = 10\nfriction_sides = 8",
            ),
            &["line 4", "duplicate key"],
        ),
        (
            "unknown.toml",
            first("friction_sides = 10", "friction_sides = 10\nfrction = 3"),
            &["unknown field `frction`", "expected one of"],
        ),
        (
            "wrong_type.toml",
            first("friction = 0.2", "friction = \"high\""),
            &["line 8", "invalid type"],
        ),
        (
            "short_vector.toml",
            first("position = [0.0, 0.0, -20.0]", "position = [0.0, -20.0]"),
            &["contact 1", "`position`", "exactly three numbers"],
        ),
    ];
    for (name, toml, words) in cases {
        let p = file(name, toml);
        expect_run_strict(&["info", s(&p)], 1, &[&[name][..], words].concat());
    }
}

#[test]
fn crlf_and_a_byte_order_mark_read_as_plain_text() {
    let a = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let g = file(
        "bom_crlf.toml",
        format!("\u{feff}{}", a.replace('\n', "\r\n")),
    );
    let w = file(
        "bom_crlf.csv",
        "\u{feff}t,fx,fy,fz,tx,ty,tz\r\n0,0,0,-2.94,0,0,0\r\n0.005,0,0,-5,0,0,0\r\n",
    );
    let out = run(&["solve", s(&g), "--wrenches", s(&w)]);
    expect_strict(&out, 0, &["2 instants"], "BOM and CRLF");
    let r = numeric_rows(&out);
    assert_eq!(r.len(), 2);
    for (row, load) in r.iter().zip([2.94, 5.0]) {
        assert!(close(row[1], load / 20.0, 1e-12), "{row:?}");
        // f1_n carries the whole load.
        assert!(close(row[3], load, 1e-12), "{row:?}");
    }
}

/// The paper's grasp (a) with its first contact's `normal` line replaced.
fn grasp_a_with(first: &str, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let changed = text.replacen("position = [0.0, 0.0, -20.0]", first, 1);
    assert_ne!(changed, text);
    let path = scratch(name);
    std::fs::write(&path, changed).unwrap();
    path
}

#[test]
fn an_array_with_extra_elements_is_refused_naming_contact_and_field() {
    let g = grasp_a_with("position = [0, 0, -20, 999, \"junk\", true]", "junk.toml");
    for cmd in [&["info"][..], &["solve", "--trajectory", "teapot"][..]] {
        let mut args = cmd.to_vec();
        args.insert(1, s(&g));
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{cmd:?}");
        let e = text(&out.stderr);
        assert!(
            e.contains("junk.toml")
                && e.contains("contact 1")
                && e.contains("`position`")
                && e.contains("6 elements")
                && e.contains("exactly three numbers"),
            "{e}"
        );
        assert!(out.stdout.is_empty());
    }
    // The same in JSON.
    let json = scratch("junk.json");
    std::fs::write(
        &json,
        r#"{"friction_sides": 10, "contacts": [{"position": [0, 0, -20, 999, "junk", true],
            "normal": [0, 0, 1], "friction": 0.2, "max_force": 20}]}"#,
    )
    .unwrap();
    let out = run(&["info", s(&json)]);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("contact 1") && e.contains("`position`"), "{e}");
}

#[test]
fn a_normal_of_1e308_builds_the_grasp_of_the_unit_normal() {
    let huge = grasp_a_with(
        "position = [0.0, 0.0, -20.0]\nnormal = [0.0, 0.0, 1e308]",
        "huge_normal.toml",
    );
    // The line after the replaced one is the file's own `normal = [0.0, 0.0, 1.0]`: drop it.
    let text_huge =
        std::fs::read_to_string(&huge)
            .unwrap()
            .replacen("normal = [0.0, 0.0, 1.0]\n", "", 1);
    std::fs::write(&huge, text_huge).unwrap();
    let out = run(&["info", s(&huge), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["force_closure"], true);
    assert_eq!(v["vertices"], 861);
    let solve = |g: &Path, csv: &str| {
        let path = scratch(csv);
        let out = run(&["solve", s(g), "--trajectory", "teapot", "--out", s(&path)]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        std::fs::read_to_string(path).unwrap()
    };
    let a = solve(&huge, "huge.csv");
    let b = solve(&example("teapot_a.toml"), "unit.csv");
    assert_eq!(a.lines().count(), 1001);
    assert_eq!(a, b, "the same grasp gives the same forces");
}
