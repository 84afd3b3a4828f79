//! The table's wrench bounds, under which the walk and the paper walk skip their overflow
//! tests: at the bound the untested path's answer is finite and is the scaled answer of a
//! unit wrench (the LP is homogeneous); just past it, the tested path's is the same. A
//! bound too large for `f64` would show here as infinite forces.

use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, MethodKind, Solution, trajectory};

/// Solves `unit` scaled to 0.999 and 1.001 times `limit` (in `Σ_c |w_c|`) with a fresh
/// solver of `kind`, and compares with the unit answer scaled.
fn scaled_answers_hold(
    name: &str,
    table: &ForceTable,
    limit: f64,
    unit: [f64; 6],
    kind: MethodKind,
) {
    assert!(limit > 0.0 && limit.is_finite(), "{name}: {limit:e}");
    let mut want = Solution::new(table);
    kind.solver(table).solve(&unit, &mut want).unwrap();
    let norm: f64 = unit.iter().map(|x| x.abs()).sum();
    for side in [0.999, 1.001] {
        let scale = limit * side / norm;
        let w = unit.map(|x| x * scale);
        let mut got = Solution::new(table);
        kind.solver(table).solve(&w, &mut got).unwrap();
        assert_eq!(got.vertex, want.vertex, "{name} at {side}");
        let close = |a: f64, b: f64| (a - b * scale).abs() <= 1e-12 * scale * (1.0 + b.abs());
        assert!(close(got.sigma, want.sigma), "{name} at {side}: sigma");
        for (f, g) in got.forces.iter().zip(&want.forces) {
            for (a, b) in f.numbers().zip(g.numbers()) {
                assert!(a.is_finite() && close(*a, *b), "{name} at {side}: {a:e}");
            }
        }
    }
}

fn table(text: &str, name: &str) -> ForceTable {
    ForceTable::build(&Grasp::from_toml_str(text, name).unwrap()).unwrap()
}

const TEAPOT_A: &str = include_str!("../../../examples/teapot_a.toml");
const TEAPOT_B: &str = include_str!("../../../examples/teapot_b.toml");
const SOFT: &str = include_str!("../../../examples/teapot_a_soft.toml");

#[test]
fn the_walk_is_finite_and_homogeneous_at_its_bound() {
    for (text, name) in [(TEAPOT_A, "teapot_a"), (SOFT, "soft")] {
        let table = table(text, name);
        let unit = trajectory::teapot_wrench(0.3);
        let limit = table.walk_wrench_limit();
        scaled_answers_hold(name, &table, limit, unit, MethodKind::Walk);
    }
}

#[test]
fn the_paper_walk_is_finite_and_homogeneous_at_its_bound() {
    for (text, name) in [(TEAPOT_B, "teapot_b"), (SOFT, "soft")] {
        let table = table(text, name);
        let unit = trajectory::teapot_wrench(0.7);
        let limit = table.map_wrench_limit();
        scaled_answers_hold(name, &table, limit, unit, MethodKind::Paper);
    }
}

#[test]
fn all_vertices_is_finite_and_homogeneous_at_its_bound() {
    for (text, name) in [(TEAPOT_A, "teapot_a"), (SOFT, "soft")] {
        let table = table(text, name);
        let unit = trajectory::teapot_wrench(1.1);
        let limit = table.map_wrench_limit();
        scaled_answers_hold(name, &table, limit, unit, MethodKind::AllVertices);
    }
}
