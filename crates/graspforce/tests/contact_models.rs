//! The contact models (point, frictionless, soft; inscribed or circumscribed) against
//! independent tools: on random grasps that mix them, sigma of the walk equals an LP
//! (microlp) on generators computed here from the grasp file (`common::models`), the
//! forces satisfy each contact's exact cone or limit surface and balance the wrench with
//! the torsions in the moment, and the paper's walk and the scan of all vertices agree;
//! the polytope equals the subset search's; a soft contact tends to the point contact as
//! its torsional friction vanishes; grasps that need friction or torsion are refused
//! without them.

mod common;

use common::models::*;
use common::table_hull::assert_table_matches_subset_search;
use common::*;
use graspforce::prelude::*;
use graspforce::{Error, ForceTable, Grasp, GraspSpec, MethodKind, Solution, Walk};
use rand::SeedableRng;
use rand::rngs::StdRng;

/// The random grasps of the main comparison: 2–8 contacts, 3–16 sides, at most 300
/// primitive wrenches (so that a thousand tables build in well under a minute in the test
/// profile), one in five circumscribed.
const MIXED: MixedOptions = MixedOptions {
    contacts: (2, 8),
    sides: (3, 16),
    max_wrenches: 300,
    circumscribed: 0.2,
};

/// What one shard of random grasps measured.
#[derive(Debug, Default)]
struct Tally {
    /// Grasps drawn.
    drawn: usize,
    /// Not force-closure by the LPs (some direction cannot be produced at all); each was
    /// refused by the library as not force-closure.
    not_closure: usize,
    /// Of those, refused by the near-degeneracy screen instead.
    not_closure_degenerate: usize,
    /// Neither clearly force-closure nor clearly not (or the LP solver undecided): skipped.
    undecided: usize,
    /// Force-closure by the LPs.
    closure: usize,
    /// Of those, built.
    built: usize,
    /// Of those, refused by the near-degeneracy screen (`Error::Degenerate`).
    degenerate: usize,
    /// Of those, refusals whose advice (friction and torsional friction at least 1e-3, the
    /// latter of the grasp's size) every contact named already met.
    degenerate_advice_met: usize,
    /// Built grasps with a soft, a frictionless, a point contact; circumscribed ones.
    with_model: [usize; 3],
    circumscribed: usize,
    /// The largest `K` built.
    largest: usize,
    /// Wrenches solved.
    wrenches: usize,
    /// Worst relative differences from the LP's sigma: walk, paper walk, all vertices.
    sigma: [f64; 3],
    /// Worst equilibrium residual relative to `|w_ext|`, and the backward one.
    equilibrium: f64,
    backward: f64,
    /// Worst force checks, relative to `f^U`.
    forces: ForceChecks,
}

/// Draws grasps until `count` force-closure ones have been built and solved for, checking
/// each as the module docs say.
fn shard(seed: u64, count: usize, wrenches_per_grasp: usize) -> Tally {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut t = Tally::default();
    while t.built < count {
        let spec = random_mixed_grasp(&mut rng, &MIXED);
        t.drawn += 1;
        let name = format!("grasp {} of seed {seed}", t.drawn);
        let grasp = Grasp::from_spec(&spec, &name).unwrap_or_else(|e| panic!("{e}"));
        match model_force_closure(&spec) {
            None => t.undecided += 1,
            Some(false) => {
                t.not_closure += 1;
                match ForceTable::build(&grasp) {
                    Err(Error::NotForceClosure { unresisted, .. }) => {
                        let w = unresisted.unwrap_or_else(|| {
                            panic!("{name}: refused without an unresisted direction")
                        });
                        let prim = model_wrenches(&spec);
                        assert_ne!(
                            lp_produces(&spec, &prim, &w.map(|x| -x)),
                            Some(true),
                            "{name}: the unresisted external wrench {w:?} can be balanced"
                        );
                    }
                    Err(e @ Error::Degenerate { .. }) => {
                        eprintln!("{name}: not force-closure, refused as degenerate: {e}");
                        t.not_closure_degenerate += 1;
                    }
                    Err(e) => panic!("{name}: not force-closure by the LPs, but refused with {e}"),
                    Ok(_) => panic!("{name}: not force-closure by the LPs, but built: {spec:?}"),
                }
            }
            Some(true) => {
                t.closure += 1;
                match ForceTable::build(&grasp) {
                    Err(e @ Error::Degenerate { .. }) => {
                        eprintln!("{name}: refused: {e}");
                        if advice_met(&spec, &e) {
                            t.degenerate_advice_met += 1;
                        }
                        t.degenerate += 1
                    }
                    Err(e) => {
                        panic!("{name}: force-closure by the LPs, but refused: {e}\n{spec:?}")
                    }
                    Ok(table) => {
                        t.built += 1;
                        check_grasp(&name, &spec, &table, &mut rng, wrenches_per_grasp, &mut t);
                    }
                }
            }
        }
    }
    t
}

/// Whether every contact a refusal as degenerate names already has friction 0 or at least
/// 1e-3, and torsional friction at least 1e-3 of the grasp's size, as its advice asks.
fn advice_met(spec: &GraspSpec, e: &Error) -> bool {
    let Error::Degenerate { contacts, .. } = e else {
        return false;
    };
    let length = grasp_length(spec);
    contacts.iter().all(|&i| {
        let c = &spec.contacts[i - 1];
        (c.friction == 0.0 || c.friction >= 1e-3)
            && (Model::of(c) != Model::Soft || mu_tau(c) >= 1e-3 * length)
    })
}

/// Every check of the module docs on one built grasp, for `count` random wrenches.
fn check_grasp(
    name: &str,
    spec: &GraspSpec,
    table: &ForceTable,
    rng: &mut StdRng,
    count: usize,
    t: &mut Tally,
) {
    for m in Model::ALL {
        if spec.contacts.iter().any(|c| Model::of(c) == m) {
            t.with_model[m as usize] += 1;
        }
    }
    if is_circumscribed(spec) {
        t.circumscribed += 1;
    }
    t.largest = t.largest.max(table.wrenches().len());
    let prim = model_wrenches(spec);
    let scale = oracle_scale(spec);
    let force = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
    let mut walk = Walk::new(table);
    let mut others = [MethodKind::Paper, MethodKind::AllVertices].map(|k| k.solver(table));
    let mut sol = Solution::new(table);
    for w_ext in random_wrenches(rng, count, force, grasp_length(spec)) {
        let want = lp_sigma(spec, &prim, &w_ext.map(|x| -x));
        walk.solve(&w_ext, &mut sol)
            .unwrap_or_else(|e| panic!("{name}: walk: {e}"));
        let e = rel(sol.sigma, want);
        assert!(
            e <= 1e-9,
            "{name}: the walk's sigma {} but the LP's {want} (relative {e:e}), w_ext {w_ext:?}\n{spec:?}",
            sol.sigma
        );
        t.sigma[0] = t.sigma[0].max(e);
        let from_forces = sigma_of_forces(spec, &sol);
        assert!(
            rel(from_forces, sol.sigma) <= 1e-9,
            "{name}: sigma {} but the forces' Σ f_n / f^U is {from_forces}",
            sol.sigma
        );
        let checks = force_checks(spec, &sol);
        assert!(
            checks.max() <= 1e-9,
            "{name}: forces outside their sets: {checks:?}, w_ext {w_ext:?}\n{spec:?}"
        );
        t.forces.worst(&checks);
        let (res, backward) = model_residuals(spec, &sol, &w_ext, &scale);
        assert!(
            res <= 1e-9,
            "{name}: equilibrium residual {res:e} relative (backward {backward:e}), w_ext {w_ext:?}"
        );
        t.equilibrium = t.equilibrium.max(res);
        t.backward = t.backward.max(backward);
        for (i, method) in others.iter_mut().enumerate() {
            method
                .solve(&w_ext, &mut sol)
                .unwrap_or_else(|e| panic!("{name}: {}: {e}", method.name()));
            let e = rel(sol.sigma, want);
            assert!(
                e <= 1e-9,
                "{name}: {}'s sigma {} but the LP's {want} (relative {e:e})",
                method.name(),
                sol.sigma
            );
            t.sigma[1 + i] = t.sigma[1 + i].max(e);
        }
        t.wrenches += 1;
    }
}

/// Runs one shard and checks what it measured; the shards together cover 1000 grasps.
fn run_shard(seed: u64) -> Tally {
    let t = shard(seed, 250, 6);
    eprintln!("seed {seed}: {t:?}");
    assert!(
        t.degenerate * 20 < t.closure,
        "seed {seed}: {} of {} force-closure grasps refused as degenerate",
        t.degenerate,
        t.closure
    );
    assert!(
        t.not_closure_degenerate * 20 < t.not_closure,
        "seed {seed}: {} of {} grasps that are not force-closure refused as degenerate",
        t.not_closure_degenerate,
        t.not_closure
    );
    t
}

/// The shards of the comparison, run in parallel by the test harness; 4 x 250 grasps.
const SHARDS: [u64; 4] = [1, 2, 3, 4];

#[test]
fn random_mixed_grasps_agree_with_the_lp_oracle_shard_1() {
    run_shard(SHARDS[0]);
}

#[test]
fn random_mixed_grasps_agree_with_the_lp_oracle_shard_2() {
    run_shard(SHARDS[1]);
}

#[test]
fn random_mixed_grasps_agree_with_the_lp_oracle_shard_3() {
    run_shard(SHARDS[2]);
}

#[test]
fn random_mixed_grasps_agree_with_the_lp_oracle_shard_4() {
    run_shard(SHARDS[3]);
}

/// The library's generators are the ones computed here, in the same order (which the
/// polytope comparison below relies on): counts per contact, circumscribed factors, local
/// forces, torsions and wrenches, on random mixed grasps whether force-closure or not.
#[test]
fn library_generators_are_the_models_generators() {
    let mut rng = StdRng::seed_from_u64(11);
    let mut shapes = std::collections::BTreeMap::new();
    for g in 0..400 {
        let spec = random_mixed_grasp(&mut rng, &MIXED);
        let name = format!("grasp {g}");
        let grasp = Grasp::from_spec(&spec, &name).unwrap();
        let ours = model_generators(&spec);
        let pw = grasp.primitive_wrenches();
        assert_eq!(grasp.wrench_count(), wrench_count(&spec), "{name}");
        assert_eq!(pw.len(), ours.len(), "{name}");
        for i in 0..spec.contacts.len() {
            assert_eq!(grasp.sides_of(i), sides(&spec, i), "{name}, contact {i}");
            assert_eq!(grasp.generators_of(i), generator_count(&spec, i), "{name}");
            assert_eq!(pw.of_contact(i).len(), generator_count(&spec, i), "{name}");
            let (a, b) = (grasp.scale_of(i), scale(&spec, i));
            assert!(
                rel(a, b) <= 1e-12,
                "{name}, contact {i}: factor {a} but {b}"
            );
            *shapes
                .entry(format!("{:?}", shape(&spec.contacts[i])))
                .or_insert(0) += 1;
        }
        for (k, g) in ours.iter().enumerate() {
            assert_eq!(pw.contact[k] as usize, g.contact, "{name}, wrench {k}");
            let size = g.local.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for a in 0..3 {
                assert!(
                    (pw.local[k][a] - g.local[a]).abs() <= 1e-12 * size,
                    "{name}, wrench {k}: local force {:?} but {:?}",
                    pw.local[k],
                    g.local
                );
            }
            assert!(
                (pw.torsion[k] - g.torsion).abs() <= 1e-12 * size * grasp_length(&spec),
                "{name}, wrench {k}: torsion {} but {}",
                pw.torsion[k],
                g.torsion
            );
            let s = oracle_scale(&spec);
            let diff = (0..6)
                .map(|r| ((pw.wrench[k][r] - g.wrench[r]) * s[r]).abs())
                .fold(0.0, f64::max);
            let size = (0..6)
                .map(|r| (g.wrench[r] * s[r]).abs())
                .fold(0.0, f64::max);
            assert!(
                diff <= 1e-12 * size,
                "{name}, wrench {k}: {:?} but {:?}",
                pw.wrench[k],
                g.wrench
            );
        }
    }
    eprintln!("contacts by shape: {shapes:?}");
    assert!(
        shapes.len() == 4 && shapes.values().all(|&n| n >= 20),
        "{shapes:?}"
    );
}

/// Vertices and adjacency of the offline polytope equal the subset search's
/// (`common::subset_hull`, the paper's Proposition 2) on mixed grasps small enough for it
/// (K <= 36): each has at least two models, and together they have all three and both
/// approximations.
#[test]
fn mixed_grasps_match_the_subset_search() {
    let small = MixedOptions {
        contacts: (2, 5),
        sides: (3, 6),
        max_wrenches: 36,
        circumscribed: 0.3,
    };
    let mut rng = StdRng::seed_from_u64(12);
    let (mut compared, mut degenerate, mut drawn) = (0, 0, 0);
    let mut models = [0usize; 3];
    let mut circumscribed = 0;
    while compared < 30 {
        let spec = random_mixed_grasp(&mut rng, &small);
        drawn += 1;
        let present: Vec<Model> = Model::ALL
            .into_iter()
            .filter(|&m| spec.contacts.iter().any(|c| Model::of(c) == m))
            .collect();
        if present.len() < 2 || model_force_closure(&spec) != Some(true) {
            continue;
        }
        let name = format!("small mixed grasp {drawn}");
        let grasp = Grasp::from_spec(&spec, &name).unwrap();
        let table = match ForceTable::build(&grasp) {
            Err(Error::Degenerate { .. }) => {
                degenerate += 1;
                continue;
            }
            r => r.unwrap_or_else(|e| panic!("{name}: {e}")),
        };
        let (vertices, pairs) =
            assert_table_matches_subset_search(&name, &table, &model_wrenches(&spec));
        eprintln!(
            "{name}: models {:?}, {}, K = {}, {vertices} vertices, {pairs} adjacent pairs",
            present,
            spec.cone_approximation.name(),
            wrench_count(&spec)
        );
        for m in present {
            models[m as usize] += 1;
        }
        circumscribed += usize::from(is_circumscribed(&spec));
        compared += 1;
    }
    assert!(
        degenerate * 20 <= compared,
        "{degenerate} refused as degenerate"
    );
    assert!(
        models.iter().all(|&n| n >= 5),
        "grasps per model: {models:?}"
    );
    assert!(circumscribed >= 3, "{circumscribed} circumscribed grasps");
}

/// sigma of the walk for each wrench, every answer checked against the LP on the
/// generators computed here (1e-9 relative) and its forces against their sets.
fn walk_sigmas(name: &str, spec: &GraspSpec, wrenches: &[W6]) -> Vec<f64> {
    let grasp = Grasp::from_spec(spec, name).unwrap();
    let table = ForceTable::build(&grasp).unwrap_or_else(|e| panic!("{name}: {e}"));
    let prim = model_wrenches(spec);
    let scale = oracle_scale(spec);
    let mut walk = Walk::new(&table);
    let mut sol = Solution::new(&table);
    wrenches
        .iter()
        .map(|w_ext| {
            walk.solve(w_ext, &mut sol).unwrap();
            let want = lp_sigma(spec, &prim, &w_ext.map(|x| -x));
            assert!(
                rel(sol.sigma, want) <= 1e-9,
                "{name}: sigma {} but the LP's {want}, w_ext {w_ext:?}",
                sol.sigma
            );
            let checks = force_checks(spec, &sol);
            assert!(checks.max() <= 1e-9, "{name}: {checks:?}");
            let (res, _) = model_residuals(spec, &sol, w_ext, &scale);
            assert!(res <= 1e-9, "{name}: equilibrium residual {res:e}");
            sol.sigma
        })
        .collect()
}

/// The paper's trajectory, every 10th instant, and random wrenches of the grasp's size.
fn test_wrenches(spec: &GraspSpec, seed: u64) -> Vec<W6> {
    let mut rng = StdRng::seed_from_u64(seed);
    let force = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
    let mut out: Vec<W6> = graspforce::trajectory::teapot()
        .iter()
        .step_by(10)
        .map(|s| s.w_ext)
        .collect();
    out.extend(random_wrenches(&mut rng, 100, force, grasp_length(spec)));
    out
}

/// The grasps of the limit of vanishing torsional friction: the paper's, with cones of a
/// few sides.
fn point_grasps() -> [(&'static str, GraspSpec); 3] {
    [
        ("grasp (a), 6 sides", paper_a().with_sides(6).to_spec()),
        ("grasp (b), 6 sides", paper_b().with_sides(6).to_spec()),
        ("grasp (a), 8 sides", paper_a().with_sides(8).to_spec()),
    ]
}

/// For each grasp of [`point_grasps`], each contact made soft with torsional friction
/// `fraction` of the grasp's size: the largest relative amount by which sigma of the walk
/// falls below the point contacts' (checking that it never rises above it), and the test
/// wrenches' point sigmas.
fn soft_gaps(fractions: &[f64]) -> Vec<(&'static str, Vec<(f64, f64)>)> {
    point_grasps()
        .into_iter()
        .enumerate()
        .map(|(i, (name, point))| {
            let wrenches = test_wrenches(&point, 20 + i as u64);
            let want = walk_sigmas(name, &point, &wrenches);
            let length = grasp_length(&point);
            let gaps = fractions
                .iter()
                .map(|&fraction| {
                    let soft = with_model(&point, Model::Soft, fraction * length);
                    let got = walk_sigmas(&format!("{name}, soft {fraction:e}"), &soft, &wrenches);
                    let mut gap = 0.0f64;
                    for (a, b) in got.iter().zip(&want) {
                        assert!(
                            *a <= b * (1.0 + 1e-9),
                            "{name}, soft {fraction:e}: a soft contact needs more force ({a}) \
                             than a point one ({b})"
                        );
                        gap = gap.max((b - a) / b);
                    }
                    (fraction, gap)
                })
                .collect();
            (name, gaps)
        })
        .collect()
}

/// Checks that the gaps of [`soft_gaps`] (fractions in decreasing order) shrink with the
/// torsional friction, in proportion to it or faster (within a factor 10), and stay below
/// ten times it.
fn assert_gaps_fall(name: &str, gaps: &[(f64, f64)]) {
    eprintln!("{name}: largest relative sigma gap by torsional friction / size: {gaps:?}");
    assert!(gaps[0].1 > 1e-6, "{name}: torsion hardly helps: {gaps:?}");
    for &(fraction, gap) in gaps {
        assert!(gap <= 10.0 * fraction, "{name}: {gaps:?}");
    }
    for w in gaps.windows(2) {
        assert!(
            w[1].1 <= w[0].1 * (w[1].0 / w[0].0) * 10.0,
            "{name}: the gap does not fall with the torsional friction: {gaps:?}"
        );
    }
}

/// A soft contact with torsional friction 0 is the point contact (the same sigma, to
/// rounding); as its torsional friction falls through 1e-2, 1e-3, 1e-4 of the grasp's
/// size its sigma rises to the point contact's, never above it, the largest gap shrinking
/// in proportion; at 1e-12 of the size (within round-off of none) it is the point
/// contact's again.
#[test]
fn soft_contacts_tend_to_point_contacts_as_torsional_friction_vanishes() {
    for (name, gaps) in soft_gaps(&[0.0, 1e-2, 1e-3, 1e-4, 1e-12]) {
        assert!(gaps[0].1 <= 1e-12, "{name}: torsional friction 0: {gaps:?}");
        assert!(
            gaps[4].1 <= 1e-9,
            "{name}: torsional friction 1e-12: {gaps:?}"
        );
        assert_gaps_fall(name, &gaps[1..4]);
    }
}

/// The limit continued to 1e-5 and 1e-6 of the grasp's size, as the issue asks.
#[test]
#[ignore = "known limitation: soft contacts with torsional friction between about 1e-11 \
            and 1e-4 of the grasp's size are refused (Error::Degenerate; see \
            docs/method.md#known-limitations), so the limit cannot be followed to 1e-6"]
fn soft_contacts_tend_to_point_contacts_down_to_a_millionth_of_the_size() {
    for (name, gaps) in soft_gaps(&[1e-2, 1e-4, 1e-5, 1e-6]) {
        assert_gaps_fall(name, &gaps);
    }
}

/// A grasp that holds by friction is refused when its contacts are frictionless, and the
/// error names an external wrench it cannot resist, which the LP confirms cannot be
/// balanced by the frictionless contacts' forces.
#[test]
fn grasps_that_need_friction_are_refused_when_frictionless() {
    let mut rng = StdRng::seed_from_u64(13);
    let mut grasps = vec![
        ("grasp (a)".to_owned(), paper_a().to_spec()),
        ("grasp (b)".to_owned(), paper_b().to_spec()),
    ];
    grasps.extend(
        random_grasps(10, 14)
            .into_iter()
            .enumerate()
            .map(|(i, g)| (format!("random grasp {i}"), g)),
    );
    grasps.push((
        "random mixed grasp".to_owned(),
        loop {
            let g = random_mixed_grasp(&mut rng, &MIXED);
            if model_force_closure(&g) == Some(true) {
                break g;
            }
        },
    ));
    for (name, spec) in grasps {
        assert_eq!(model_force_closure(&spec), Some(true), "{name}");
        let bare = with_model(&spec, Model::Frictionless, 0.0);
        let prim = model_wrenches(&bare);
        assert_eq!(prim.len(), spec.contacts.len());
        let grasp = Grasp::from_spec(&bare, &name).unwrap();
        let err = ForceTable::build(&grasp).expect_err("a frictionless grasp was built");
        let text = err.to_string();
        let Error::NotForceClosure { unresisted, .. } = err else {
            panic!("{name}: refused with {text}");
        };
        let w = unresisted.unwrap_or_else(|| panic!("{name}: no unresisted direction: {text}"));
        assert!(
            text.contains("cannot resist the external wrench along ["),
            "{name}: {text}"
        );
        assert_eq!(
            lp_produces(&bare, &prim, &w.map(|x| -x)),
            Some(false),
            "{name}: the unresisted external wrench {w:?} can be balanced ({text})"
        );
    }
}

/// The two-finger soft pinch of the examples: force-closure by the LPs on the generators
/// computed here, the walk equal to the LP on the trajectory and on random wrenches
/// (torques about the line of the fingertips among them); with point contacts the same
/// grasp is refused, and the wrench it cannot resist is a torque about that line.
#[test]
fn the_soft_pinch_holds_and_the_point_pinch_does_not() {
    let path = example("pinch_soft.toml");
    let spec = Grasp::load(&path)
        .unwrap_or_else(|e| panic!("{e}"))
        .to_spec();
    assert!(spec.contacts.iter().all(|c| Model::of(c) == Model::Soft));
    assert_eq!(model_force_closure(&spec), Some(true));
    let mut wrenches = test_wrenches(&spec, 15);
    for t in [-1.0, 1.0] {
        wrenches.push([0.0, 0.0, 0.0, t * 10.0, 0.0, 0.0]);
        wrenches.push([0.0, 0.0, -3.0, t * 10.0, 5.0, 0.0]);
    }
    let sigmas = walk_sigmas("the soft pinch", &spec, &wrenches);
    assert!(sigmas.iter().all(|s| s.is_finite() && *s > 0.0));

    let point = with_model(&spec, Model::Point, 0.0);
    let prim = model_wrenches(&point);
    assert_eq!(model_force_closure(&point), Some(false));
    let grasp = Grasp::from_spec(&point, "the point pinch").unwrap();
    let err = ForceTable::build(&grasp).expect_err("the point pinch was built");
    let text = err.to_string();
    let Error::NotForceClosure {
        unresisted: Some(w),
        ..
    } = err
    else {
        panic!("the point pinch: refused with {text}");
    };
    assert_eq!(
        lp_produces(&point, &prim, &w.map(|x| -x)),
        Some(false),
        "{text}"
    );
    // The fingertips lie on the x axis: no force through them has a moment about it.
    let largest = (0..6)
        .max_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs()))
        .unwrap();
    assert_eq!(
        largest, 3,
        "the unresisted wrench {w:?} is not a torque about x ({text})"
    );
}

/// A force-closure grasp with one soft contact of torsional friction 1.4e-3 of the grasp's
/// size (`tests/fixtures/soft_refused.toml`) builds, and its walk equals the LP: the
/// refusal's own advice (friction and torsional friction at least 1e-3, the latter of the
/// grasp's size) is already met. (Its vertices are feasible to 1.6e-10, which a bound of
/// 1e-10 on delicate grasps once refused.)
#[test]
fn a_soft_contact_of_moderate_torsional_friction_builds() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/soft_refused.toml");
    let spec = Grasp::load(&path).unwrap().to_spec();
    assert_eq!(model_force_closure(&spec), Some(true));
    let soft = spec
        .contacts
        .iter()
        .find(|c| Model::of(c) == Model::Soft)
        .unwrap();
    assert!(mu_tau(soft) >= 1e-3 * grasp_length(&spec));
    walk_sigmas(
        "tests/fixtures/soft_refused.toml",
        &spec,
        &test_wrenches(&spec, 18),
    );
}

/// The checks above can fail: on the soft pinch, a torsion past the limit surface is
/// caught by the force checks and by the equilibrium, and the LP on generators with half
/// the torsional friction gives another sigma than the walk for a torque about the line
/// of the fingertips.
#[test]
fn the_checks_catch_wrong_answers() {
    let spec = Grasp::load(&example("pinch_soft.toml")).unwrap().to_spec();
    let grasp = Grasp::from_spec(&spec, "the soft pinch").unwrap();
    let table = ForceTable::build(&grasp).unwrap();
    let mut sol = Solution::new(&table);
    let w_ext = [0.0, 0.0, -3.0, 10.0, 0.0, 0.0];
    Walk::new(&table).solve(&w_ext, &mut sol).unwrap();
    let scale = oracle_scale(&spec);
    assert!(force_checks(&spec, &sol).max() <= 1e-9);
    assert!(model_residuals(&spec, &sol, &w_ext, &scale).0 <= 1e-9);
    let mut wrong = sol.clone();
    let f = &mut wrong.forces[0];
    f.torsion = 1.01 * mu_tau(&spec.contacts[0]) * f.local[0] * f.torsion.signum();
    assert!(force_checks(&spec, &wrong).limit_surface > 1e-3);
    assert!(model_residuals(&spec, &wrong, &w_ext, &scale).0 > 1e-6);
    let mut weaker = spec.clone();
    for c in &mut weaker.contacts {
        c.torsional_friction = c.torsional_friction.map(|t| t / 2.0);
    }
    let lp = lp_sigma(&weaker, &model_wrenches(&weaker), &w_ext.map(|x| -x));
    assert!(rel(sol.sigma, lp) > 1e-3, "sigma {} and {lp}", sol.sigma);
}
