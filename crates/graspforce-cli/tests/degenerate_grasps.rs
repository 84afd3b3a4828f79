//! `graspforce info` on the near-degenerate variants of the paper's grasp (a) that once
//! ended with internal messages: each ends with exit 0, or with exit 1 and a message that
//! names the contacts involved, in the user's terms.

mod common;

use common::{example, run, scratch, text};

/// Grasp (a) as its four `[[contacts]]` tables, and the file's header.
fn grasp_a() -> (String, Vec<String>) {
    let text = std::fs::read_to_string(example("teapot_a.toml")).unwrap();
    let mut parts = text.split("[[contacts]]");
    let header = parts.next().unwrap().to_owned();
    (header, parts.map(|p| format!("[[contacts]]{p}")).collect())
}

/// `key = value` set in one contact table.
fn with(contact: &str, key: &str, value: &str) -> String {
    contact
        .lines()
        .map(|l| {
            if l.trim_start().starts_with(&format!("{key} =")) {
                format!("{key} = {value}")
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// Words of messages a user should never see: the offline phase's internals.
const INTERNAL: [&str; 7] = [
    "offline phase",
    "singular",
    "ratio test",
    "violates a constraint",
    "incidence set",
    "does not span",
    "fingerprint",
];

/// Runs `info` on `toml`; returns whether it built. A refusal must exit 1, name contacts
/// and use none of the internal words.
fn info(name: &str, toml: &str) -> bool {
    let path = scratch(&format!("{name}.toml"));
    std::fs::write(&path, toml).unwrap();
    let out = run(&["info", path.to_str().unwrap()]);
    let err = text(&out.stderr);
    if out.status.success() {
        assert!(
            text(&out.stdout).contains("vertices"),
            "{name}: {}",
            text(&out.stdout)
        );
        return true;
    }
    assert_eq!(out.status.code(), Some(1), "{name}: {err}");
    assert!(
        err.contains(": contact ") || err.contains(": contacts "),
        "{name}: the refusal names no contact: {err}"
    );
    for w in INTERNAL {
        assert!(!err.contains(w), "{name}: internal wording `{w}`: {err}");
    }
    false
}

#[test]
fn one_contact_with_tiny_friction_builds_or_is_refused_by_name() {
    let (head, contacts) = grasp_a();
    for mu in [
        "0.0", "1e-4", "1e-5", "1e-6", "1e-7", "1e-8", "1e-9", "1e-10", "1e-12",
    ] {
        for c in [0, 2] {
            let mut cs = contacts.clone();
            cs[c] = with(&cs[c], "friction", mu);
            let built = info(
                &format!("friction_{c}_{mu}"),
                &(head.clone() + &cs.concat()),
            );
            if mu == "0.0" || mu == "1e-4" {
                assert!(built, "grasp (a) with contact {} at friction {mu}", c + 1);
            }
        }
    }
}

#[test]
fn every_contact_at_friction_1e_5_builds_or_is_refused_by_name() {
    let (head, contacts) = grasp_a();
    let cs: Vec<String> = contacts
        .iter()
        .map(|c| with(c, "friction", "1e-5"))
        .collect();
    info("all_friction_1e-5", &(head + &cs.concat()));
}

#[test]
fn a_fifth_contact_beside_another_builds_or_is_refused_by_name() {
    let (head, contacts) = grasp_a();
    for off in ["0.0", "1e-6", "1e-9", "1e-12"] {
        let fifth = with(&contacts[0], "position", &format!("[{off}, 0.0, -20.0]"));
        let toml = head.clone() + &contacts.concat() + &fifth;
        let built = info(&format!("fifth_{off}"), &toml);
        if off == "0.0" {
            assert!(built, "an exact copy of contact 1");
        }
    }
}

#[test]
fn a_force_bound_far_from_the_others_does_not_decide_force_closure() {
    let (head, contacts) = grasp_a();
    // Contact 2's bound is 10 N; the others' are 10 and 20 N.
    for bound in ["1e7", "2e7", "1e10"] {
        let mut cs = contacts.clone();
        cs[1] = with(&cs[1], "max_force", bound);
        let path = scratch(&format!("bound_{bound}.toml"));
        std::fs::write(&path, head.clone() + &cs.concat()).unwrap();
        let out = run(&["info", path.to_str().unwrap()]);
        let err = text(&out.stderr);
        assert!(
            !err.contains("not force-closure"),
            "max_force {bound}: force closure does not depend on force bounds: {err}"
        );
        info(&format!("bound_{bound}"), &(head.clone() + &cs.concat()));
    }
}
