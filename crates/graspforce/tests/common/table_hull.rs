//! The polytope a table holds, read through its public accessors only, in the form of the
//! subset search of [`super::subset_hull`], and the comparison of the two.

use super::subset_hull::Hull;
use graspforce::ForceTable;
use std::collections::BTreeSet;
use std::fmt::Debug;

/// Each vertex `l` of the table as its incidence set `W_{l,1}`, and each pair of adjacent
/// vertices as the pair of their incidence sets (the smaller first); panics when a vertex
/// lists a wrench twice, two vertices share an incidence set, or adjacency is not symmetric.
pub fn table_hull(name: &str, table: &ForceTable) -> Hull {
    let n = table.vertices().len();
    let incidence = |l: usize| {
        let mut s = table.incident(l).to_vec();
        s.sort_unstable();
        s.dedup();
        assert_eq!(
            s.len(),
            table.incident(l).len(),
            "{name}: vertex {l} lists a wrench twice"
        );
        s
    };
    let facets: BTreeSet<Vec<u32>> = (0..n).map(incidence).collect();
    assert_eq!(
        facets.len(),
        n,
        "{name}: two vertices share an incidence set"
    );
    let mut adjacency = BTreeSet::new();
    for l in 0..n {
        for &g in table.neighbours(l) {
            let g = g as usize;
            assert!(g != l && g < n, "{name}: vertex {l} lists neighbour {g}");
            assert!(
                table.neighbours(g).contains(&(l as u32)),
                "{name}: {g} is a neighbour of {l}, but not {l} of {g}"
            );
            let (a, b) = (incidence(l), incidence(g));
            adjacency.insert(if a < b { (a, b) } else { (b, a) });
        }
    }
    Hull { facets, adjacency }
}

/// Panics, naming a few of the differences, unless `ours == theirs`.
pub fn assert_same_sets<T: Ord + Debug>(
    name: &str,
    what: &str,
    ours: &BTreeSet<T>,
    theirs: &BTreeSet<T>,
) {
    let extra: Vec<&T> = ours.difference(theirs).collect();
    let missing: Vec<&T> = theirs.difference(ours).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{name}: {what} differ from the subset search's: {} of ours are not among its {} \
         (first: {:?}), {} of its are not among our {} (first: {:?})",
        extra.len(),
        theirs.len(),
        extra.iter().take(3).collect::<Vec<_>>(),
        missing.len(),
        ours.len(),
        missing.iter().take(3).collect::<Vec<_>>(),
    );
}

/// The table's vertices and adjacency against the subset search on `wrenches` (computed by
/// the caller, independently of the library, in the library's order); returns the number
/// of vertices and of adjacent pairs.
pub fn assert_table_matches_subset_search(
    name: &str,
    table: &ForceTable,
    wrenches: &[super::W6],
) -> (usize, usize) {
    let oracle = super::subset_hull::subset_hull(wrenches);
    let ours = table_hull(name, table);
    assert_eq!(
        ours.facets.len(),
        oracle.facets.len(),
        "{name}: {} vertices, the subset search {}",
        ours.facets.len(),
        oracle.facets.len()
    );
    assert_same_sets(name, "incidence sets", &ours.facets, &oracle.facets);
    assert_same_sets(name, "adjacent pairs", &ours.adjacency, &oracle.adjacency);
    (ours.facets.len(), ours.adjacency.len())
}
