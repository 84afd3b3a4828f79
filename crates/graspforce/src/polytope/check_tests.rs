use crate::prelude::*;
use crate::{ForceTable, Grasp};

/// A box held at two antipodal pairs of faces.
fn table() -> ForceTable {
    let contact = |p: [f64; 3], n: [f64; 3]| {
        format!(
            "[[contacts]]\nposition = {p:?}\nnormal = {n:?}\nfriction = 0.5\nmax_force = 10.0\n"
        )
    };
    let text = [
        "friction_sides = 4\n".to_owned(),
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        contact([0.0, 2.0, 0.5], [0.0, -1.0, 0.0]),
        contact([0.0, -2.0, -0.5], [0.0, 1.0, 0.0]),
    ]
    .concat();
    ForceTable::build(&Grasp::from_toml_str(&text, "box").unwrap()).unwrap()
}

#[test]
fn a_built_polytope_is_valid_and_each_kind_of_damage_is_found() {
    let t = table();
    let w = &t.wrenches().wrench;
    let p = t.polytope();
    assert_eq!(p.validate(w), Ok(()));
    let refused = |damage: &dyn Fn(&mut super::Polytope), words: &str| {
        let mut q = p.clone();
        damage(&mut q);
        let e = q.validate(w).expect_err(words).to_string();
        assert!(e.contains(words), "`{words}` not in: {e}");
    };
    // Row 0 of the first basis's inverse, moved in every coordinate.
    refused(
        &|q| q.bases[0].columns.iter_mut().for_each(|c| c[0] += 1e-3),
        "does not invert",
    );
    refused(&|q| q.vertices[1][0] += 1e-3, "is not vertex 1");
    // Feasibility: with one wrench twice as long, some vertex violates its constraint
    // and the vertices it was tight at no longer have it tight.
    let mut longer = w.clone();
    longer[3] = longer[3].map(|x| 2.0 * x);
    let e = p.check_vertices(&longer).unwrap_err().to_string();
    assert!(e.contains("wrench 3 has slack"), "{e}");
    refused(
        &|q| q.bases[0].neighbour[0] = q.bases.len() as u32,
        "neighbour",
    );
    refused(&|q| q.bases[0].facet += 1, "belongs to another vertex");
    refused(&|q| q.internal[0][0] += 1.0, "whitened");
    refused(&|q| q.facet_bases[0][1] = 0, "outside the basis array");
}
