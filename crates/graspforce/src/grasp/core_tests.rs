use super::*;
use crate::linalg::cross3;

const TWO: &str = r#"
friction_sides = 4
[[contacts]]
position = [0.0, 0.0, -1.0]
normal = [0.0, 0.0, 2.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [1.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
friction = 0.5
max_force = 5.0
tangent = [0.0, 0.0, 3.0]
"#;

#[test]
fn frames_follow_the_convention() {
    let g = Grasp::from_toml_str(TWO, "t").unwrap();
    let c = &g.contacts()[0];
    assert_eq!(c.normal(), [0.0, 0.0, 1.0]);
    assert_eq!(c.tangent(), [1.0, 0.0, 0.0]);
    assert_eq!(c.bitangent(), [0.0, 1.0, 0.0]);
    let c = &g.contacts()[1];
    assert_eq!(c.tangent(), [0.0, 0.0, 1.0]);
    // n = o × t for both.
    for c in g.contacts() {
        let n = cross3(&c.tangent(), &c.bitangent());
        for (x, y) in n.iter().zip(&c.normal()) {
            assert!((x - y).abs() < 1e-15);
        }
    }
}

#[test]
fn primitive_wrench_is_force_and_moment_of_the_edge() {
    let g = Grasp::from_toml_str(TWO, "t").unwrap();
    let pw = g.primitive_wrenches();
    assert_eq!(pw.len(), 8);
    // Contact 1, edge j = 4 (angle 2 pi): s = 10 [1, 0.5, 0], object = 10 (z + 0.5 x).
    let k = 3;
    assert_eq!(pw.contact[k], 0);
    let w = pw.wrench[k];
    let want = [5.0, 0.0, 10.0, 0.0, -5.0, 0.0];
    for a in 0..6 {
        assert!((w[a] - want[a]).abs() < 1e-12, "{w:?}");
    }
}

#[test]
fn json_and_toml_agree() {
    let g = Grasp::from_toml_str(TWO, "t").unwrap();
    // TWO's numbers as written (the normal not normalized, the tangent as given).
    let json = serde_json::to_string(&GraspSpec {
        friction_sides: 4,
        cone_approximation: ConeApproximation::Inscribed,
        contacts: vec![
            ContactSpec {
                position: [0.0, 0.0, -1.0],
                normal: [0.0, 0.0, 2.0],
                friction: 0.5,
                max_force: 10.0,
                ..ContactSpec::default()
            },
            ContactSpec {
                position: [1.0, 0.0, 0.0],
                normal: [-1.0, 0.0, 0.0],
                friction: 0.5,
                max_force: 5.0,
                tangent: Some([0.0, 0.0, 3.0]),
                ..ContactSpec::default()
            },
        ],
    })
    .unwrap();
    assert_eq!(Grasp::from_json_str(&json, "j").unwrap(), g);
}

#[test]
fn bad_fields_name_contact_and_field() {
    let refused = |from: &str, to: &str| {
        let bad = TWO.replacen(from, to, 1);
        Grasp::from_toml_str(&bad, "g.toml")
            .unwrap_err()
            .to_string()
    };
    let e = refused("normal = [0.0, 0.0, 2.0]", "normal = [0.0, 0.0, 0.0]");
    assert!(
        e.contains("g.toml: contact 1: `normal`") && e.contains("nonzero"),
        "{e}"
    );
    let e = refused("friction = 0.5", "friction = -0.1");
    assert!(e.contains("`friction`") && e.contains(">= 0"), "{e}");
    let e = refused("tangent = [0.0, 0.0, 3.0]", "tangent = [-2.0, 0.0, 0.0]");
    assert!(
        e.contains("contact 2: `tangent`") && e.contains("parallel"),
        "{e}"
    );
    let e = refused("max_force = 5.0", "maxforce = 5.0");
    assert!(e.contains("unknown field `maxforce`"), "{e}");
    let e = refused("friction_sides = 4", "friction_sides = 2");
    assert!(
        e.contains("`friction_sides`") && e.contains("at least 3"),
        "{e}"
    );
    let e = refused("max_force = 10.0", "max_force = nan");
    assert!(e.contains("`max_force`") && e.contains("finite"), "{e}");
    // More sides than a build takes, at the grasp and at a contact, and a soft contact's
    // generator count past usize (it saturates, never wraps to a small number).
    let e = refused("friction_sides = 4", "friction_sides = 4097");
    assert!(
        e.contains("g.toml: `friction_sides` is 4097") && e.contains("from 3 to 4096"),
        "{e}"
    );
    let e = refused(
        "friction = 0.5",
        "friction = 0.5\nfriction_sides = 9223372036854775806",
    );
    assert!(
        e.contains("contact 1: `friction_sides`") && e.contains("from 3 to 4096"),
        "{e}"
    );
    let n = usize::MAX / 2 - 1;
    assert_eq!(
        model::generator_count(ContactModel::Soft, 0.5, 0.1, n),
        usize::MAX
    );
    let e = refused(
        "friction = 0.5\nmax_force = 10.0",
        "model = \"frictionless\"\nfriction_sides = 4\nmax_force = 10.0",
    );
    assert!(e.contains("contact 1: `friction_sides`"), "{e}");
    assert!(!e.contains("  "), "{e}");
}
