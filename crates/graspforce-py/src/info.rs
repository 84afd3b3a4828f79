//! The object `graspforce info --json` prints for a built table, from the library's public
//! API: the polytope's figures (vertices, adjacency, bases), the Ferrari–Canny quality,
//! and the contacts' models and generators (docs/file-formats.md, "`info --json`").

use graspforce::{ContactModel, ForceTable, Quality};
use serde_json::{Value, json};
use std::collections::BTreeMap;

/// The neighbour count of each vertex, as a histogram (count -> vertices).
pub fn adjacency_histogram(t: &ForceTable) -> BTreeMap<usize, usize> {
    let mut histogram = BTreeMap::new();
    for l in 0..t.polytope().len() {
        *histogram.entry(t.neighbours(l).len()).or_insert(0) += 1;
    }
    histogram
}

/// The JSON object of `graspforce info --json` for this table.
pub fn json(t: &ForceTable) -> Value {
    let p = t.polytope();
    let histogram = adjacency_histogram(t);
    let quality = Quality::of(t);
    let hist: serde_json::Map<String, Value> = (histogram.iter())
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect();
    let mut v = json!({
        "contacts": t.contacts(),
        "friction_sides": t.grasp().friction_sides(),
        "primitive_wrenches": t.wrenches().len(),
        "vertices": p.len(),
        "max_adjacency": histogram.keys().copied().max().unwrap_or(0),
        "adjacency_histogram": hist,
        "force_closure": true,
        "offline_ms": t.offline_time().as_secs_f64() * 1e3,
        "degenerate_vertices": (0..p.len()).filter(|&l| t.incident(l).len() > 6).count(),
        "bases": t.bases().len(),
        "unmatched_faces": p.unmatched_faces() + p.unmatched_ridges(),
        "table_bytes": t.heap_bytes(),
        "epsilon": quality.epsilon,
        "epsilon_torque_scale": quality.torque_scale,
        "hardest_external_wrench": quality.hardest_external_wrench,
    });
    let g = t.grasp();
    // Each model by name, in the order point, frictionless, soft, with its contacts (from 1).
    let models: serde_json::Map<String, Value> = (ContactModel::ALL.iter())
        .map(|m| {
            let list: Vec<usize> = (g.contacts().iter().enumerate())
                .filter(|(_, c)| c.model() == *m)
                .map(|(i, _)| i + 1)
                .collect();
            (m.name().to_owned(), json!(list))
        })
        .collect();
    v["models"] = Value::Object(models);
    v["generators"] = json!((0..g.len()).map(|i| g.generators_of(i)).collect::<Vec<_>>());
    v["cone_approximation"] = json!(g.cone_approximation().name());
    v
}
