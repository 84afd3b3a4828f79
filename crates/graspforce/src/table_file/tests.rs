//! Forged tables: decoded, one number changed, encoded again with a matching checksum.
//! Each must be refused with a message, or answer as the unforged table does: sigma
//! equal to an LP solver's optimum (microlp on the dual, eq. 14) to 1e-9 relative, the
//! forces balancing the wrench and inside their cones to 1e-9.

use super::HEADER;
use crate::csr::Csr;
use crate::grasp::Grasp;
use crate::linalg::{Vec6, dot3};
use crate::methods::MethodKind;
use crate::polytope::{NO_NEIGHBOUR, Polytope};
use crate::prelude::*;
use crate::table::ForceTable;
use graspforce_core::solution::Solution;
use graspforce_core::table_file::forge::{TableData, WireContact, encode};
use microlp::{ComparisonOp, OptimizationDirection, Problem, SolveOptions};
use std::borrow::Cow;
use std::time::Duration;

fn grasp(name: &str) -> Grasp {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    Grasp::load(&path).unwrap()
}

/// `max w·u` subject to `w_k·u <= 1` by microlp, with each coordinate scaled by the
/// largest magnitude of the wrenches in it (`w·u` does not change).
fn lp_sigma(wrenches: &[Vec6], w: &Vec6) -> f64 {
    let s: Vec6 =
        std::array::from_fn(|i| 1.0 / wrenches.iter().map(|x| x[i].abs()).fold(0.0, f64::max));
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let u: Vec<_> = (0..6)
        .map(|i| lp.add_var(w[i] * s[i], (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    for wk in wrenches {
        lp.add_constraint((0..6).map(|i| (u[i], wk[i] * s[i])), ComparisonOp::Le, 1.0);
    }
    let mut o = SolveOptions::default();
    o.tolerances.feasibility = 1e-10;
    lp.solve_with(o)
        .unwrap()
        .into_solution()
        .unwrap()
        .objective()
}

/// The external wrenches the answers are checked on, with the LP's sigma for each:
/// some of the teapot trajectory, and for every facet of conv{w_k} the wrench at the
/// centre of its incident wrenches, whose optimal vertex is that facet's (so that a
/// forged number of any vertex is used by some instant).
struct Oracle {
    wrenches: Vec<(Vec6, f64)>,
    /// How many of them (from the start) the simplex method is run on.
    for_simplex: usize,
    grasp: Grasp,
}

impl Oracle {
    fn new(grasp: &Grasp, table: &ForceTable) -> Oracle {
        let primitive = grasp.primitive_wrenches().wrench;
        let mut w_ext: Vec<Vec6> = crate::trajectory::teapot()
            .iter()
            .step_by(97)
            .map(|s| s.w_ext)
            .collect();
        let for_simplex = w_ext.len();
        for l in 0..table.vertices().len() {
            let inc = table.incident(l);
            let mut c = [0.0; 6];
            for &k in inc {
                for (ci, x) in c.iter_mut().zip(&primitive[k as usize]) {
                    *ci -= x / inc.len() as f64;
                }
            }
            w_ext.push(c);
        }
        let wrenches = w_ext
            .into_iter()
            .map(|w| (w, lp_sigma(&primitive, &w.map(|x| -x))))
            .collect();
        Oracle {
            wrenches,
            for_simplex,
            grasp: grasp.clone(),
        }
    }

    /// Every method on every wrench: sigma against the LP, equilibrium and cones
    /// recomputed here from the contacts.
    fn answers_exactly(&self, t: &ForceTable, what: &str) {
        assert_eq!(t.grasp().len(), self.grasp.len(), "{what}");
        for kind in MethodKind::ALL {
            let mut solver = kind.solver(t);
            let mut sol = Solution::new(t);
            let count = if kind == MethodKind::Simplex {
                self.for_simplex
            } else {
                self.wrenches.len()
            };
            for (w_ext, sigma) in &self.wrenches[..count] {
                solver.solve(w_ext, &mut sol).unwrap();
                let rel = (sol.sigma - sigma).abs() / sigma.abs();
                assert!(
                    rel <= 1e-9,
                    "{what}, {kind}: sigma {} vs the LP's {sigma}",
                    sol.sigma
                );
                let mut total = *w_ext;
                let mut size = w_ext.iter().map(|x| x.abs()).sum::<f64>();
                for (f, c) in sol.forces.iter().zip(self.grasp.contacts()) {
                    let wi = c.wrench_with_torsion(&f.object, f.torsion);
                    for (a, b) in total.iter_mut().zip(wi) {
                        *a += b;
                        size += b.abs();
                    }
                    let local = [
                        dot3(&f.object, &c.normal()),
                        dot3(&f.object, &c.tangent()),
                        dot3(&f.object, &c.bitangent()),
                    ];
                    for (a, b) in local.iter().zip(&f.local) {
                        assert!((a - b).abs() <= 1e-9 * c.max_force(), "{what}, {kind}");
                    }
                }
                // Forces then moments, each against its own size.
                let off = total.iter().map(|x| x.abs()).sum::<f64>() / size;
                assert!(
                    off <= 1e-9,
                    "{what}, {kind}: {off:e} of the wrench unbalanced"
                );
                if kind != MethodKind::Paper && kind != MethodKind::AllVertices {
                    let (v, i) = sol.cone_violation(t);
                    assert!(
                        v <= 1e-9,
                        "{what}, {kind}: contact {i} outside its cone by {v:e}"
                    );
                }
            }
        }
    }
}

fn nudge(x: &mut f64, rel: f64) {
    *x = if *x == 0.0 { rel } else { *x * (1.0 + rel) };
}

type Forge = fn(&mut TableData<'_>, usize, f64);

/// Each family of fields, forged at position `at` (taken modulo its length) by `rel`
/// (a relative change for numbers; for indices, a change of one).
fn forgeries() -> Vec<(&'static str, Forge)> {
    fn pick<T>(v: &[T], at: usize) -> usize {
        at % v.len()
    }
    /// The element at `at` (modulo the length) of an array, owned so that it can be forged.
    fn item<'a, T: Clone>(v: &'a mut Cow<'_, [T]>, at: usize) -> &'a mut T {
        let v = v.to_mut();
        let i = pick(v, at);
        &mut v[i]
    }
    fn step(x: &mut u32, rel: f64) {
        *x = if rel > 0.5e-6 {
            x.wrapping_add(1)
        } else {
            x.wrapping_sub(1)
        };
    }
    vec![
        ("friction_sides", |d, _, rel| {
            step(&mut d.friction_sides, rel)
        }),
        ("contact position", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).position[at % 3], rel)
        }),
        ("contact normal", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).normal[at % 3], rel)
        }),
        ("contact tangent", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).tangent[at % 3], rel)
        }),
        ("contact bitangent", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).bitangent[at % 3], rel)
        }),
        ("contact friction", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).friction, rel)
        }),
        ("contact max_force", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).max_force, rel)
        }),
        ("contact torsional friction", |d, at, rel| {
            nudge(&mut item(&mut d.contacts, at).torsional_friction, rel)
        }),
        ("contact model", |d, at, rel| {
            let c = item(&mut d.contacts, at);
            let all = crate::grasp::ContactModel::ALL;
            let shift = if rel > 0.5e-6 { 1 } else { 2 };
            c.model = all[(c.model as usize + shift) % all.len()];
        }),
        ("contact cone sides", |d, at, rel| {
            let c = item(&mut d.contacts, at);
            let n = c.friction_sides.unwrap_or(d.friction_sides as usize);
            c.friction_sides = Some(if rel > 0.5e-6 { n + 1 } else { n - 1 });
        }),
        ("cone approximation", |d, _, _| {
            use crate::grasp::ConeApproximation::*;
            d.cone_approximation = match d.cone_approximation {
                Inscribed => Circumscribed,
                Circumscribed => Inscribed,
            };
        }),
        ("generator torsion", |d, at, rel| {
            nudge(item(&mut d.torsion, at), rel)
        }),
        ("primitive wrench", |d, at, rel| {
            nudge(&mut item(&mut d.wrench, at)[at % 6], rel)
        }),
        ("local edge", |d, at, rel| {
            nudge(&mut item(&mut d.local, at)[at % 3], rel)
        }),
        ("object edge", |d, at, rel| {
            nudge(&mut item(&mut d.object, at)[at % 3], rel)
        }),
        ("whitening", |d, at, rel| {
            nudge(&mut d.whitening[at % 6][at / 6 % 6], rel)
        }),
        ("whitened wrench", |d, at, rel| {
            nudge(&mut item(&mut d.internal, at)[at % 6], rel)
        }),
        ("vertex coordinate", |d, at, rel| {
            nudge(&mut item(&mut d.vertices, at)[at % 6], rel)
        }),
        ("incidence", |d, at, rel| {
            step(item(&mut d.incidence.1, at), rel)
        }),
        ("incidence offsets", |d, at, rel| {
            step(item(&mut d.incidence.0, at), rel)
        }),
        ("adjacency", |d, at, rel| {
            step(item(&mut d.adjacency.1, at), rel)
        }),
        ("adjacency dropped", |d, at, _| {
            // One neighbour fewer for one vertex, the rows after it moved up.
            let (offsets, items) = (d.adjacency.0.to_mut(), d.adjacency.1.to_mut());
            let i = pick(items, at);
            items.remove(i);
            for o in offsets.iter_mut().filter(|o| **o as usize > i) {
                *o -= 1;
            }
        }),
        ("facet bases", |d, at, rel| {
            step(&mut item(&mut d.facet_bases, at)[at % 2], rel)
        }),
        ("unmatched", |d, _, rel| {
            if rel > 0.5e-6 {
                d.unmatched.0 += 1
            } else {
                d.unmatched.1 += 1
            }
        }),
        ("basis inverse", |d, at, rel| {
            nudge(&mut item(&mut d.bases, at).columns[at % 6][at / 6 % 6], rel)
        }),
        ("basis neighbour", |d, at, rel| {
            step(&mut item(&mut d.bases, at).neighbour[at % 6], rel)
        }),
        ("basis member", |d, at, rel| {
            step(&mut item(&mut d.bases, at).members[at % 6], rel)
        }),
        ("basis facet", |d, at, rel| {
            step(&mut item(&mut d.bases, at).facet, rel)
        }),
        ("basis dropped", |d, at, _| {
            // A facet with several bases loses its last one; indices past it move down.
            let fb = d.facet_bases.to_mut();
            let Some(l) = (0..fb.len())
                .map(|j| (j + at) % fb.len())
                .find(|&j| fb[j][1] > 1)
            else {
                return;
            };
            let gone = fb[l][0] + fb[l][1] - 1;
            fb[l][1] -= 1;
            for f in fb.iter_mut().filter(|f| f[0] > gone) {
                f[0] -= 1;
            }
            let bases = d.bases.to_mut();
            bases.remove(gone as usize);
            for b in bases.iter_mut() {
                for x in b.neighbour.iter_mut() {
                    if *x == gone {
                        *x = NO_NEIGHBOUR;
                    } else if *x != NO_NEIGHBOUR && *x > gone {
                        *x -= 1;
                    }
                }
            }
            let dropped_links = bases
                .iter()
                .flat_map(|b| b.neighbour)
                .filter(|&x| x == NO_NEIGHBOUR)
                .count();
            d.unmatched.0 = dropped_links as u64;
            for s in d.seeds.to_mut().iter_mut() {
                if s.basis >= gone && s.basis > 0 {
                    s.basis -= 1;
                }
            }
        }),
        ("force map", |d, at, rel| {
            nudge(&mut item(&mut d.force_maps, at)[at % 4][at / 4 % 6], rel)
        }),
        ("seed vertex", |d, at, rel| {
            nudge(&mut item(&mut d.seeds, at).vertex[at % 6], rel)
        }),
        ("seed basis", |d, at, rel| {
            step(&mut item(&mut d.seeds, at).basis, rel)
        }),
        ("offline time", |d, _, _| {
            d.offline_ns = d.offline_ns.wrapping_mul(3)
        }),
    ]
}

/// A table assembled without the loader's checks, as a defeated build could leave it; its
/// contacts and cone sides, which the forgery left alone, are `grasp`'s.
fn unchecked(d: TableData<'_>, grasp: &Grasp) -> ForceTable {
    let grasp = grasp.clone();
    let wrenches = grasp.primitive_wrenches();
    let polytope = Polytope {
        whitening: d.whitening,
        internal: d.internal.into_owned(),
        vertices: d.vertices.into_owned(),
        incidence: Csr::from_parts(d.incidence.0.into_owned(), d.incidence.1.into_owned()).unwrap(),
        adjacency: Csr::from_parts(d.adjacency.0.into_owned(), d.adjacency.1.into_owned()).unwrap(),
        bases: d.bases.into_owned(),
        facet_bases: d.facet_bases.into_owned(),
        unmatched_faces: 0,
        unmatched_ridges: 0,
    };
    ForceTable::assemble(
        grasp,
        wrenches,
        polytope,
        d.force_maps.into_owned(),
        d.seeds.into_owned(),
        Duration::ZERO,
    )
}

#[test]
fn the_walk_refuses_an_answer_from_a_facet_its_bases_do_not_cover() {
    let grasp = grasp("teapot_a.toml");
    let built = ForceTable::build(&grasp).unwrap();
    let good = built.to_bytes();
    let oracle = Oracle::new(&grasp, &built);
    let drop_basis = forgeries()
        .into_iter()
        .find(|(name, _)| *name == "basis dropped")
        .unwrap()
        .1;
    let primitive = grasp.primitive_wrenches().wrench;
    let (mut refused, mut exact) = (0, 0);
    for at in [0, 100, 500] {
        let mut d: TableData<'_> = postcard::from_bytes(&good[HEADER..]).unwrap();
        // The basis the forgery drops, and a wrench at the centre of its members: inside
        // its simplex, which no other basis covers.
        let fb = &d.facet_bases;
        let l = (0..fb.len())
            .map(|j| (j + at) % fb.len())
            .find(|&j| fb[j][1] > 1)
            .unwrap();
        let gone = (fb[l][0] + fb[l][1] - 1) as usize;
        let mut centre = [0.0; 6];
        for &k in &d.bases[gone].members {
            for (c, x) in centre.iter_mut().zip(&primitive[k as usize]) {
                *c -= x / 6.0;
            }
        }
        let mut wrenches = oracle.wrenches.clone();
        wrenches.push((centre, lp_sigma(&primitive, &centre.map(|x| -x))));
        drop_basis(&mut d, at, 0.0);
        // The loader refuses it.
        assert!(ForceTable::from_bytes(&encode(&d), "x").is_err());
        let t = unchecked(d, &grasp);
        let mut solver = crate::Walk::new(&t);
        let mut sol = Solution::new(&t);
        for (w_ext, sigma) in &wrenches {
            // Every instant by the exact fallback, as after an unmatched face.
            solver.set_max_steps(0);
            solver.reset_warm_start();
            match solver.solve(w_ext, &mut sol) {
                Ok(()) => {
                    // An answer of the walk is optimal with a certificate that holds.
                    let (v, _) = sol.cone_violation(&t);
                    let rel = (sol.sigma - sigma).abs() / sigma.abs();
                    let certified =
                        crate::Certificate::of(&t, w_ext, &sol).is_some_and(|c| c.holds(1e-9));
                    assert!(
                        rel <= 1e-9 && v <= 1e-9 && certified,
                        "a wrong answer: sigma off by {rel:e}, cones by {v:e}, \
                         certificate {certified}"
                    );
                    exact += 1;
                }
                Err(crate::CoreError::Inaccurate { method: "walk", .. }) => refused += 1,
                Err(e) => panic!("{e}"),
            }
        }
    }
    assert!(refused > 0 && exact > 0, "{refused} refused, {exact} exact");
}

#[test]
fn every_forged_field_is_refused_or_changes_no_answer() {
    forge_and_check(
        "teapot_a.toml",
        &[0, 7, 400, 1001, 12345],
        &[1e-2, 1e-6, 1e-10, 1e-14],
    );
}

#[test]
fn every_forged_field_of_the_soft_grasp_is_refused_or_changes_no_answer() {
    forge_and_check("teapot_a_soft.toml", &[1, 77, 2024], &[1e-3, 1e-9]);
}

#[test]
fn every_forged_field_of_grasp_b_is_refused_or_changes_no_answer() {
    forge_and_check("teapot_b.toml", &[3, 999], &[1e-3, 1e-9]);
}

fn forge_and_check(name: &str, positions: &[usize], changes: &[f64]) {
    let grasp = grasp(name);
    let built = ForceTable::build(&grasp).unwrap();
    let good = built.to_bytes();
    let oracle = Oracle::new(&grasp, &built);
    oracle.answers_exactly(&ForceTable::from_bytes(&good, "t").unwrap(), "unforged");
    let (mut refused, mut loaded) = (0, 0);
    for (family, forge) in forgeries() {
        for &at in positions {
            for &rel in changes {
                let mut d: TableData<'_> = postcard::from_bytes(&good[HEADER..]).unwrap();
                forge(&mut d, at, rel);
                let what = format!("{name}: {family} forged at {at} by {rel:e}");
                match ForceTable::from_bytes(&encode(&d), "forged.gft") {
                    Err(e) => {
                        let e = e.to_string();
                        assert!(e.starts_with("forged.gft: the table file "), "{what}: {e}");
                        refused += 1;
                    }
                    Ok(t) => {
                        oracle.answers_exactly(&t, &what);
                        loaded += 1;
                    }
                }
            }
        }
    }
    assert!(
        refused > 0 && loaded > 0,
        "{refused} refused, {loaded} loaded"
    );
}

/// A change to one decoded contact.
type ForgeContact = fn(&mut WireContact);

/// A decoded contact that is no valid contact is refused before it becomes one, the
/// message naming the contact (from 1) and the field and saying what is valid; each forged
/// table is otherwise the built one, so nothing else is what refuses it.
#[test]
fn a_forged_contact_is_refused_naming_the_contact_and_the_field() {
    let good = ForceTable::build(&grasp("teapot_a.toml"))
        .unwrap()
        .to_bytes();
    let decoded = || -> TableData<'static> { postcard::from_bytes(&good[HEADER..]).unwrap() };
    let refused = |at: usize, forge: ForgeContact| {
        let mut d = decoded();
        forge(&mut d.contacts.to_mut()[at]);
        ForceTable::from_bytes(&encode(&d), "forged.gft")
            .unwrap_err()
            .to_string()
    };
    let cases: [(usize, ForgeContact, &str); 9] = [
        (
            1,
            |c| c.normal = [0.0; 3],
            "contact 2: `normal` is [0.0, 0.0, 0.0], of length 0; a contact frame's vectors \
             are unit vectors (to 1e-9)",
        ),
        (
            0,
            |c| c.tangent = c.tangent.map(|x| 2.0 * x),
            "contact 1: `tangent` is",
        ),
        (0, |c| c.tangent = c.normal, "contact 1: `tangent` is"),
        (
            2,
            |c| c.bitangent = c.bitangent.map(|x| -x),
            "contact 3: `bitangent` is",
        ),
        (
            0,
            |c| c.position[1] = f64::NAN,
            "contact 1: `position` is [",
        ),
        (
            0,
            |c| c.friction = -0.5,
            "contact 1: `friction` is -0.5; it must be a finite number >= 0",
        ),
        (
            0,
            |c| c.max_force = 0.0,
            "contact 1: `max_force` is 0; it must be a finite number > 0",
        ),
        (
            3,
            |c| c.torsional_friction = 0.01,
            "contact 4: `torsional_friction` is 0.01, but this is a point contact",
        ),
        (
            0,
            |c| c.friction_sides = Some(2),
            "contact 1: `friction_sides` is 2; a contact's own cone sides are from 3 to 4096",
        ),
    ];
    for (at, forge, want) in cases {
        let e = refused(at, forge);
        assert!(
            e.starts_with("forged.gft: the table file has inconsistent table data: contact ")
                && e.contains(want)
                && e.ends_with("; rebuild it from its grasp"),
            "{want}: {e}"
        );
    }
    // Unforged, it loads, its contacts bit for bit as built.
    let t = ForceTable::from_bytes(&encode(&decoded()), "t").unwrap();
    assert_eq!(t.grasp(), &grasp("teapot_a.toml"));
}
