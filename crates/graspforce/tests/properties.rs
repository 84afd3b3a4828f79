//! Property tests: random grasps (2–8 contacts, 3–16 cone sides, friction in (0, 1.5],
//! scales from 1e-3 to 1e3, some with coincident or mirrored contacts) and random
//! wrenches. The library refuses exactly the grasps an LP finds not force-closure (away
//! from the boundary), and otherwise answers with sigma equal to the LP's, every force in
//! its cone and the wrench balanced.
//!
//! 1000 cases from a fixed seed by default, so that a run is repeatable; set
//! `GRASPFORCE_PROPTEST_CASES` for more and `GRASPFORCE_PROPTEST_SEED` to an integer, or
//! to `random`, for other cases.

mod common;

use common::*;
use graspforce::prelude::*;
use graspforce::{ContactSpec, Error, ForceTable, Grasp, GraspSpec, Solution, Status, Walk};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn cases() -> u32 {
    std::env::var("GRASPFORCE_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

fn seed() -> RngSeed {
    match std::env::var("GRASPFORCE_PROPTEST_SEED").as_deref() {
        Err(_) => RngSeed::Fixed(20261213),
        Ok("random") => RngSeed::Random,
        Ok(n) => RngSeed::Fixed(
            n.parse()
                .expect("GRASPFORCE_PROPTEST_SEED is an integer or `random`"),
        ),
    }
}

/// Closure costs (see `lp_closure_cost`) up to this are comfortably force-closure: there
/// the equilibrium must hold to 1e-9 of the wrench itself.
const COMFORTABLE: f64 = 1e3;

/// A unit vector from two angles.
fn unit(theta: f64, phi: f64) -> [f64; 3] {
    [phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos()]
}

#[derive(Debug, Clone)]
struct Case {
    spec: GraspSpec,
    wrenches: Vec<W6>,
}

fn case() -> impl Strategy<Value = Case> {
    let contact = (
        0.0..std::f64::consts::TAU,
        0.0..std::f64::consts::PI,
        0.5f64..1.5,
        -0.6f64..0.6,
        -0.6f64..0.6,
        0.01f64..=1.5,
        0.5f64..20.0,
    );
    (
        2usize..=8,
        3usize..=16,
        -3.0f64..3.0,
        0u8..4,
        prop::collection::vec(contact, 8),
        prop::collection::vec(prop::array::uniform6(-1.0f64..1.0), 4),
    )
        .prop_map(|(m, sides, log_scale, shape, raw, dirs)| {
            let scale = 10f64.powf(log_scale);
            let mut contacts: Vec<ContactSpec> = raw
                .iter()
                .take(m)
                .map(|&(theta, phi, radius, tx, ty, mu, fmax)| {
                    let d = unit(theta, phi);
                    let normal = [-d[0] + tx * 0.5, -d[1] + ty * 0.5, -d[2]];
                    ContactSpec {
                        position: d.map(|x| x * radius * scale),
                        normal,
                        friction: mu,
                        max_force: fmax,
                        tangent: None,
                        ..Default::default()
                    }
                })
                .collect();
            match shape {
                // Two contacts at the same place.
                1 => {
                    let c = contacts[0].clone();
                    contacts[m - 1] = c;
                }
                // Mirrored pairs: a contact and its antipode.
                2 => {
                    for i in (1..m).step_by(2) {
                        let c = &contacts[i - 1];
                        contacts[i] = ContactSpec {
                            position: c.position.map(|x| -x),
                            normal: c.normal.map(|x| -x),
                            ..c.clone()
                        };
                    }
                }
                _ => {}
            }
            let spec = GraspSpec {
                friction_sides: sides,
                contacts,
                ..Default::default()
            };
            let f: f64 = spec.contacts.iter().map(|c| c.max_force).sum();
            let l = grasp_length(&spec);
            let wrenches = dirs
                .iter()
                .map(|d| std::array::from_fn(|i| d[i] * if i < 3 { f } else { f * l }))
                .collect();
            Case { spec, wrenches }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), rng_seed: seed(), max_shrink_iters: 200, ..ProptestConfig::default() })]

    #[test]
    fn answers_match_the_lp_or_the_grasp_is_refused(c in case()) {
        let grasp = Grasp::from_spec(&c.spec, "case").unwrap();
        let prim = independent_wrenches(&c.spec);
        let cost = lp_closure_cost(&c.spec, &prim);
        match ForceTable::build(&grasp) {
            Err(Error::NotForceClosure { .. }) => {
                // Only a grasp the LP also finds at or near the boundary may be refused.
                prop_assert!(cost.is_none_or(|s| s > COMFORTABLE), "refused, but the LP margin is {cost:?}");
            }
            Err(e) => prop_assert!(false, "{e}"),
            Ok(table) => {
                prop_assert!(cost.is_none_or(|s| s.is_finite()), "built, but the LP says not force-closure");
                prop_assert_eq!(table.polytope().unmatched_faces(), 0);
                let valid = table.polytope().validate(&table.wrenches().wrench);
                prop_assert!(valid.is_ok(), "{valid:?}");
                let scale = oracle_scale(&c.spec);
                let mut solver = Walk::new(&table);
                let mut sol = Solution::new(&table);
                for w_ext in &c.wrenches {
                    solver.solve(w_ext, &mut sol).unwrap();
                    prop_assert_ne!(sol.status, Status::Fallback);
                    let v = cone_violation(&c.spec, &sol);
                    prop_assert!(v <= 1e-9, "a force leaves its cone by {v:e} of f_max");
                    let r = backward_residual(&c.spec, &sol, w_ext, &scale);
                    prop_assert!(r <= 1e-9, "equilibrium backward error {r:e}");
                    if cost.is_some_and(|s| s <= COMFORTABLE) {
                        let r = residual(&c.spec, &sol, w_ext, &scale);
                        prop_assert!(r <= 1e-9, "equilibrium residual {r:e}");
                    }
                    let want = lp_sigma(&c.spec, &prim, &w_ext.map(|x| -x));
                    prop_assert!(rel(sol.sigma, want) <= 1e-9, "sigma {} vs LP {want}", sol.sigma);
                }
            }
        }
    }
}
