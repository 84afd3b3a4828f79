//! Every kind of bad input, through the real binary: exit code 1 (bad input) or 2 (bad
//! usage), a message that names the problem, and never a panic (101) or a hang.

mod common;

use common::{SQUARE_PRISM, expect_run as expect, run, scratch};

fn example(name: &str) -> String {
    common::example(name).display().to_string()
}

/// Writes `text` as a grasp file and runs `info` on it.
fn grasp(name: &str, text: &str, code: i32, words: &[&str]) {
    let path = scratch(name);
    std::fs::write(&path, text).unwrap();
    let p = path.display().to_string();
    expect(&["info", &p], code, &[&[name][..], words].concat());
    expect(&["solve", &p, "--trajectory", "teapot"], code, words);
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
    grasp("empty.toml", "", 1, &["empty"]);
    grasp("spaces.toml", "  \n\n", 1, &["empty"]);
    grasp(
        "garbage.toml",
        "this is [not toml",
        1,
        &["not a valid grasp file"],
    );
    grasp(
        "garbage.json",
        "{\"friction_sides\": 6,",
        1,
        &["not a valid grasp file (JSON)"],
    );
}

#[test]
fn missing_unknown_and_mistyped_keys() {
    grasp(
        "missing.toml",
        &SQUARE_PRISM.replacen("friction = 0.5\n", "", 1),
        1,
        &[
            "contact 1: `friction` is missing",
            "model = \"frictionless\"",
        ],
    );
    grasp(
        "nosides.toml",
        &SQUARE_PRISM.replace("friction_sides = 6\n", ""),
        1,
        &["missing field `friction_sides`"],
    );
    grasp(
        "typo.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "fricton = 0.5", 1),
        1,
        &["unknown field `fricton`"],
    );
    grasp(
        "toplevel.toml",
        &format!("sides = 3\n{SQUARE_PRISM}"),
        1,
        &["unknown field `sides`"],
    );
    grasp(
        "type.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "friction = \"high\"", 1),
        1,
        &["invalid type"],
    );
    grasp(
        "short.toml",
        &SQUARE_PRISM.replacen("[1.0, 0.0, 0.0]", "[1.0, 0.0]", 1),
        1,
        &["position"],
    );
    grasp(
        "json_typo.json",
        "{\"friction_sides\": 6, \"contacts\": [], \"extra\": 1}",
        1,
        &["unknown field `extra`"],
    );
    grasp(
        "nocontacts.toml",
        "friction_sides = 6\ncontacts = []\n",
        1,
        &["`contacts`", "at least one"],
    );
}

#[test]
fn numbers_that_are_not_finite() {
    grasp(
        "nan.toml",
        &SQUARE_PRISM.replacen("max_force = 10.0", "max_force = nan", 1),
        1,
        &["contact 1", "`max_force`", "finite"],
    );
    grasp(
        "inf.toml",
        &SQUARE_PRISM.replacen("[0.0, 1.0, 0.0]", "[0.0, inf, 0.0]", 1),
        1,
        &["contact 3", "`position`", "finite"],
    );
    grasp(
        "ninf.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "friction = -inf", 1),
        1,
        &["`friction`"],
    );
    grasp(
        "nan_normal.toml",
        &SQUARE_PRISM.replacen("[-1.0, 0.0, 0.0]", "[nan, 0.0, 0.0]", 1),
        1,
        &["`normal`", "finite"],
    );
}

#[test]
fn invalid_contact_fields() {
    grasp(
        "zero_normal.toml",
        &SQUARE_PRISM.replacen("[-1.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]", 1),
        1,
        &["contact 1", "`normal`", "nonzero"],
    );
    grasp(
        "parallel.toml",
        &SQUARE_PRISM.replacen(
            "max_force = 10.0\n",
            "max_force = 10.0\ntangent = [2.0, 0.0, 0.0]\n",
            1,
        ),
        1,
        &["contact 1", "`tangent`", "parallel"],
    );
    grasp(
        "negative_mu.toml",
        &SQUARE_PRISM.replacen("friction = 0.5", "friction = -0.2", 1),
        1,
        &["`friction`", ">= 0"],
    );
    grasp(
        "zero_force.toml",
        &SQUARE_PRISM.replacen("max_force = 10.0", "max_force = 0.0", 1),
        1,
        &["`max_force`", "> 0"],
    );
    grasp(
        "negative_force.toml",
        &SQUARE_PRISM.replacen("max_force = 10.0", "max_force = -3.0", 1),
        1,
        &["`max_force`", "> 0"],
    );
    grasp(
        "two_sides.toml",
        &SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 2"),
        1,
        &["`friction_sides`", "at least 3"],
    );
}

#[test]
fn sizes_too_big_to_build_are_refused_before_work_starts() {
    grasp(
        "huge.toml",
        &SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 2000"),
        1,
        &["8000 primitive wrenches", "nothing was built"],
    );
    // A contact with more sides than a build takes is refused by its field.
    grasp(
        "huger.toml",
        &SQUARE_PRISM.replace("friction_sides = 6", "friction_sides = 100000"),
        1,
        &["`friction_sides` is 100000", "from 3 to 4096"],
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
    grasp("frictionless.toml", &cube, 1, &["not force-closure"]);
    // Two fingers pinching: no torque about the line between them.
    let pinch: String = SQUARE_PRISM
        .split("[[contacts]]")
        .take(3)
        .collect::<Vec<_>>()
        .join("[[contacts]]");
    grasp("pinch.toml", &pinch, 1, &["not force-closure"]);
    // One contact.
    let one: String = SQUARE_PRISM
        .split("[[contacts]]")
        .take(2)
        .collect::<Vec<_>>()
        .join("[[contacts]]");
    grasp("one.toml", &one, 1, &["not force-closure"]);
}

#[test]
fn bad_wrench_streams_name_the_line() {
    let cases = [
        ("w_empty.csv", "", "line 1"),
        (
            "w_header.csv",
            "t,fx,fy,fz,tx,ty\n0,1,2,3,4,5\n",
            "expected `t,fx,fy,fz,tx,ty,tz`",
        ),
        (
            "w_columns.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,3\n",
            "line 3",
        ),
        (
            "w_text.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,three,4,5,6\n",
            "line 3",
        ),
        (
            "w_nan.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,NaN\n",
            "finite",
        ),
        (
            "w_inf.csv",
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,inf,2,3,4,5,6\n",
            "line 3",
        ),
    ];
    for (name, text, word) in cases {
        let path = scratch(name);
        std::fs::write(&path, text).unwrap();
        let p = path.display().to_string();
        expect(
            &["solve", &example("teapot_a.toml"), "--wrenches", &p],
            1,
            &[name, word],
        );
    }
}

#[test]
fn unknown_names_and_usage_errors() {
    let a = example("teapot_a.toml");
    expect(
        &["solve", &a, "--trajectory", "kettle"],
        2,
        &["invalid value 'kettle'", "possible values: teapot"],
    );
    expect(
        &["solve", &a, "--trajectory", "teapot", "--method", "fastest"],
        2,
        &["unknown method `fastest`"],
    );
    expect(&["solve", &a], 2, &["--trajectory"]);
    expect(
        &["solve", &a, "--trajectory", "teapot", "--wrenches", "x.csv"],
        2,
        &["cannot be used with"],
    );
    expect(&["info"], 2, &["GRASP"]);
    expect(
        &["bench", &a, "--trajectory", "teapot", "--sides", "four"],
        2,
        &["--sides"],
    );
    expect(&["info", &a, "--max-memory", "lots"], 2, &["not a size"]);
    expect(&["warp"], 2, &["unrecognized subcommand"]);
}

#[test]
fn missing_files_and_directories_given_as_files() {
    let dir = scratch("a_directory");
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.display().to_string();
    let missing = scratch("no_such_grasp.toml").display().to_string();
    expect(
        &["info", &missing],
        1,
        &["no_such_grasp.toml", "cannot read the grasp file"],
    );
    expect(
        &["info", &d],
        1,
        &["a_directory", "cannot read the grasp file"],
    );
    let a = example("teapot_a.toml");
    expect(
        &["solve", &a, "--wrenches", &d],
        1,
        &["a_directory", "cannot read the wrench file"],
    );
    expect(
        &["solve", &a, "--wrenches", &missing],
        1,
        &["cannot read the wrench file"],
    );
    expect(
        &["solve", "--table", &missing, "--trajectory", "teapot"],
        1,
        &["cannot read the table file"],
    );
    expect(
        &["solve", "--table", &d, "--trajectory", "teapot"],
        1,
        &["a_directory"],
    );
    // A grasp file is not a table file.
    expect(
        &["solve", "--table", &a, "--trajectory", "teapot"],
        1,
        &["not a graspforce table file"],
    );
    let out = scratch("cannot/write/here.gft").display().to_string();
    expect(
        &["build", &a, "-o", &out],
        1,
        &["cannot write the table file"],
    );
}

#[test]
fn damaged_table_files_are_refused() {
    let path = scratch("good.gft");
    let p = path.display().to_string();
    let out = run(&["build", &example("teapot_a.toml"), "-o", &p]);
    assert!(out.status.success());
    let good = std::fs::read(&path).unwrap();
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("flipped.gft", flipped, "corrupted"),
        (
            "truncated.gft",
            good[..good.len() - 100].to_vec(),
            "truncated",
        ),
        (
            "random.gft",
            (0..5000u32)
                .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
                .collect(),
            "not a graspforce table",
        ),
        ("empty.gft", Vec::new(), "not a graspforce table"),
    ];
    for (name, bytes, word) in cases {
        let bad = scratch(name);
        std::fs::write(&bad, bytes).unwrap();
        expect(
            &[
                "solve",
                "--table",
                bad.to_str().unwrap(),
                "--trajectory",
                "teapot",
            ],
            1,
            &[name, word],
        );
    }
}
