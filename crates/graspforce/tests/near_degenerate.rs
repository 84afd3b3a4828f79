//! Near-degenerate grasps: tiny friction at one contact and at all, near-duplicate contacts,
//! force bounds of very different sizes, and grasps from micrometres to kilometres. Each
//! must either build a table that is exact — the walk's sigma equal to microlp's optimum of
//! the dual LP (eq. 14) to 1e-9, every force inside its linearized cone (eq. 5–6) and in
//! equilibrium (eq. 4) to 1e-9 of the forces, and the polytope valid — or be refused with
//! [`Error::Degenerate`], whose message names contacts. Any other error fails the test.
//!
//! With `--nocapture` it prints how many grasps of each family built and how many were
//! refused (`NEAR_DEGENERATE_VERBOSE=1` adds one line per grasp). `families(false)` is a
//! lighter sample of the same families, for quick experiments.

mod common;

use common::*;
use graspforce::prelude::*;
use graspforce::{Error, ForceTable, Grasp, GraspChange, GraspSpec, Solution, Walk};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;

/// How one grasp ended.
enum Outcome {
    Built,
    Refused,
    /// Not force-closure, by the LP too (or within round-off of its boundary).
    NotClosure,
}

/// Builds `spec` and checks the table against the LP on `wrenches` random external
/// wrenches, or checks that the refusal names contacts. Panics on anything else.
fn check(name: &str, spec: &GraspSpec, wrenches: usize, seed: u64) -> Outcome {
    let grasp = Grasp::from_spec(spec, name).unwrap();
    let prim = independent_wrenches(spec);
    let table = match ForceTable::build(&grasp) {
        Ok(t) => t,
        Err(e @ Error::Degenerate { .. }) => {
            let text = e.to_string();
            assert!(
                names_contacts(&text, spec.contacts.len()),
                "{name}: a refusal that names no contact: {text}"
            );
            return Outcome::Refused;
        }
        Err(e @ Error::NotForceClosure { .. }) => {
            // Only right when the grasp is not force-closure, or within round-off of the
            // boundary, by the LP too.
            let cost = lp_closure_cost(spec, &prim);
            assert!(
                cost.is_none_or(|c| c > 1e4),
                "{name}: called not force-closure, but the LP balances every ±e_i at \
                 cost at most {cost:?}: {e}"
            );
            return Outcome::NotClosure;
        }
        Err(e) => panic!("{name}: an error other than a diagnosed refusal: {e}"),
    };
    let p = table.polytope();
    if let Err(e) = p.validate(&table.wrenches().wrench) {
        panic!("{name}: the table built but is not valid: {e}");
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let f = spec
        .contacts
        .iter()
        .map(|c| c.max_force)
        .fold(0.0, f64::max);
    let scale = oracle_scale(spec);
    let mut solver = Walk::new(&table);
    let mut sol = Solution::new(&table);
    let mut undecided = 0;
    for w_ext in random_wrenches(&mut rng, wrenches, f, grasp_length(spec)) {
        solver.solve(&w_ext, &mut sol).unwrap();
        let Some(want) = lp_sigma_unit_rows(spec, &prim, &w_ext.map(|x| -x)) else {
            undecided += 1;
            continue;
        };
        assert!(
            rel(sol.sigma, want) <= 1e-9,
            "{name}: sigma {} vs LP {want} (relative error {:e})",
            sol.sigma,
            rel(sol.sigma, want)
        );
        let v = worst_cone_violation(spec, &sol);
        assert!(
            v <= 1e-9,
            "{name}: a force leaves its cone by {v:e} of the forces"
        );
        let r = backward_residual(spec, &sol, &w_ext, &scale);
        assert!(
            r <= 1e-9,
            "{name}: equilibrium residual {r:e} of the forces"
        );
    }
    assert!(
        undecided * 4 <= wrenches,
        "{name}: the LP solver could not decide {undecided} of {wrenches} wrenches"
    );
    Outcome::Built
}

/// Whether `text` starts by naming contacts, `contact 3` or `contacts 2 and 5`, all of them
/// numbers of the grasp's contacts.
fn names_contacts(text: &str, m: usize) -> bool {
    let rest = if let Some(r) = text.strip_prefix("contacts ") {
        r
    } else if let Some(r) = text.strip_prefix("contact ") {
        r
    } else {
        return false;
    };
    let list = rest.split(':').next().unwrap_or("");
    let numbers: Vec<&str> = list
        .split([',', ' '])
        .filter(|w| !w.is_empty() && *w != "and")
        .collect();
    !numbers.is_empty()
        && numbers
            .iter()
            .all(|w| w.parse::<usize>().is_ok_and(|c| (1..=m).contains(&c)))
}

/// How far forces lie outside their linearized cones, relative to the largest force of the
/// answer (rather than to `f_i^U`, which can be 1e9 times smaller than another contact's).
fn worst_cone_violation(spec: &GraspSpec, sol: &Solution) -> f64 {
    let n = spec.friction_sides as f64;
    let size = sol
        .forces
        .iter()
        .map(|f| f.local.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(f64::MIN_POSITIVE, f64::max);
    let mut worst = 0.0f64;
    for (f, c) in sol.forces.iter().zip(&spec.contacts) {
        let [fnorm, fo, ft] = f.local;
        worst = worst.max(-fnorm / size);
        for j in 0..spec.friction_sides {
            let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n;
            let over = fo * phi.cos() + ft * phi.sin()
                - c.friction * fnorm * (std::f64::consts::PI / n).cos();
            worst = worst.max(over / size);
        }
    }
    worst
}

/// Every family's grasps, by name; `full` takes every value, otherwise a sample.
fn families(full: bool) -> Vec<(&'static str, Vec<(String, GraspSpec)>)> {
    let every = |v: Vec<f64>| -> Vec<f64> {
        if full {
            v
        } else {
            v.into_iter().step_by(2).collect()
        }
    };
    let tiny: Vec<f64> = every((3..=12).map(|e| 10f64.powi(-e)).collect());
    let a = paper_a().to_spec();
    let b = paper_b().to_spec();
    let mut rng = StdRng::seed_from_u64(12);
    let randoms: Vec<GraspSpec> = (0..if full { 4 } else { 2 })
        .map(|_| {
            let m = rng.random_range(4..=6);
            random_grasp(&mut rng, m, 8)
        })
        .collect();
    let mut bases: Vec<(String, GraspSpec)> =
        vec![("a".into(), a.clone()), ("b".into(), b.clone())];
    for (i, r) in randoms.iter().enumerate() {
        bases.push((format!("random {i}"), r.clone()));
    }
    let mut out = Vec::new();

    // Tiny friction at one contact.
    let mut one = Vec::new();
    for (gname, g) in &bases[..if full { bases.len() } else { 3 }] {
        for c in 0..g.contacts.len() {
            if !full && c % 2 == 1 {
                continue;
            }
            for &mu in &tiny {
                let mut s = g.clone();
                s.contacts[c].friction = mu;
                one.push((format!("{gname}, contact {} friction {mu:e}", c + 1), s));
            }
        }
    }
    out.push(("tiny friction at one contact", one));

    // Tiny friction at every contact.
    let mut all = Vec::new();
    for (gname, g) in &bases {
        for &mu in &tiny {
            let mut s = g.clone();
            s.contacts.iter_mut().for_each(|c| c.friction = mu);
            all.push((format!("{gname}, all friction {mu:e}"), s));
        }
    }
    out.push(("tiny friction at every contact", all));

    // A contact beside another, moved by a relative offset in position, normal or both.
    let mut dup = Vec::new();
    for (gi, (gname, g)) in bases.iter().enumerate() {
        let c = gi % g.contacts.len();
        for &d in &tiny {
            for how in ["position", "normal", "both"] {
                let mut s = g.clone();
                let mut extra = s.contacts[c].clone();
                let len = grasp_length(g);
                if how != "normal" {
                    extra.position[0] += d * len;
                    extra.position[1] -= 0.5 * d * len;
                }
                if how != "position" {
                    extra.normal[1] += d;
                    extra.normal[2] -= 0.7 * d;
                }
                s.contacts.push(extra);
                dup.push((
                    format!("{gname}, contact {} copied, {how} moved by {d:e}", c + 1),
                    s,
                ));
            }
        }
    }
    out.push(("near-duplicate contacts", dup));

    // One contact's force bound far from the others'.
    let mut ratio = Vec::new();
    for (gi, (gname, g)) in bases.iter().enumerate() {
        for e in every(
            (3..=9)
                .collect::<Vec<i32>>()
                .iter()
                .map(|&e| e as f64)
                .collect(),
        ) {
            for up in [true, false] {
                let mut s = g.clone();
                let c = (gi + e as usize) % s.contacts.len();
                let k = 10f64.powf(if up { e } else { -e });
                s.contacts[c].max_force *= k;
                ratio.push((
                    format!("{gname}, contact {} max_force times {k:e}", c + 1),
                    s,
                ));
            }
        }
    }
    out.push(("force bounds apart", ratio));

    // The whole grasp scaled.
    let mut size = Vec::new();
    for (gname, g) in &bases {
        for e in -6..=3 {
            if !full && e % 2 != 0 {
                continue;
            }
            let k = 10f64.powi(e) / grasp_length(g);
            let mut s = g.clone();
            s.contacts
                .iter_mut()
                .for_each(|c| c.position = c.position.map(|x| x * k));
            size.push((format!("{gname}, size 1e{e} m"), s));
        }
    }
    out.push(("sizes 1e-6 m to 1e3 m", size));

    // Mixtures on random grasps: a tiny friction, a near copy and a force-bound ratio.
    let mut mix = Vec::new();
    let mut rng = StdRng::seed_from_u64(77);
    for i in 0..if full { 40 } else { 16 } {
        let m = rng.random_range(4..=6);
        let sides = rng.random_range(4..=10);
        let mut s = random_grasp(&mut rng, m, sides);
        let c = rng.random_range(0..m);
        s.contacts[c].friction = 10f64.powf(-rng.random_range(3.0..12.0));
        let d = rng.random_range(0..m);
        let mut extra = s.contacts[d].clone();
        let off = 10f64.powf(-rng.random_range(3.0..12.0));
        extra.position[2] += off * grasp_length(&s);
        s.contacts.push(extra);
        let e = rng.random_range(0..m);
        s.contacts[e].max_force *= 10f64.powf(rng.random_range(-9.0..9.0));
        mix.push((format!("mixture {i}"), s));
    }
    out.push(("mixtures on random grasps", mix));
    out
}

fn run(full: bool, minimum: usize) {
    let mut counts: BTreeMap<&str, (usize, usize, usize)> = BTreeMap::new();
    let mut total = 0;
    let mut failures: Vec<String> = Vec::new();
    let verbose = std::env::var_os("NEAR_DEGENERATE_VERBOSE").is_some();
    for (family, grasps) in families(full) {
        for (i, (name, spec)) in grasps.iter().enumerate() {
            total += 1;
            let wrenches = if full { 40 } else { 12 };
            let outcome = match std::panic::catch_unwind(|| check(name, spec, wrenches, i as u64)) {
                Ok(o) => o,
                Err(e) => {
                    let m = e
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    failures.push(m);
                    continue;
                }
            };
            let e = counts.entry(family).or_default();
            match outcome {
                Outcome::Built => e.0 += 1,
                Outcome::Refused => e.1 += 1,
                Outcome::NotClosure => e.2 += 1,
            }
            if verbose {
                let what = match outcome {
                    Outcome::Built => "built".to_owned(),
                    Outcome::Refused | Outcome::NotClosure => {
                        let g = Grasp::from_spec(spec, name).unwrap();
                        format!("refused: {}", ForceTable::build(&g).unwrap_err())
                    }
                };
                println!("{name}: {what}");
            }
        }
    }
    println!(
        "{:<34} {:>6} {:>8} {:>18}",
        "family", "built", "refused", "not force-closure"
    );
    for (family, (b, r, n)) in &counts {
        println!("{family:<34} {b:>6} {r:>8} {n:>18}");
    }
    let built: usize = counts.values().map(|c| c.0).sum();
    let refused: usize = counts.values().map(|c| c.1).sum();
    let open: usize = counts.values().map(|c| c.2).sum();
    println!(
        "{:<34} {built:>6} {refused:>8} {open:>18}  ({} failed)",
        "all",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {total} grasps failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(total >= minimum, "only {total} grasps");
}

#[test]
fn near_degenerate_grasps_build_exactly_or_are_refused_by_name() {
    // 714 grasps, about 5 s in the test profile.
    run(true, 200);
}

/// `spec` with a refusal's remedies applied (contacts 1-based).
fn apply(spec: &GraspSpec, remedies: &[GraspChange]) -> GraspSpec {
    let mut s = spec.clone();
    for r in remedies {
        match *r {
            GraspChange::Set {
                contact,
                field,
                value,
            } => {
                let c = &mut s.contacts[contact - 1];
                match field {
                    "friction" => c.friction = value,
                    "torsional_friction" => c.torsional_friction = Some(value),
                    "max_force" => c.max_force = value,
                    other => panic!("a remedy for an unknown field {other}"),
                }
            }
            GraspChange::Merge { contact, of } => {
                s.contacts[contact - 1] = s.contacts[of - 1].clone()
            }
            other => panic!("a change this test does not apply: {other:?}"),
        }
    }
    s
}

/// Near-degenerate grasps of every kind the screen looks for, one kind at a time or
/// mixed: tiny friction, near copies (moved in position, normal or both), near-parallel
/// normals of neighbouring contacts, soft contacts with torsional friction tiny or huge
/// beside the grasp's size, force bounds far apart.
fn hostile_grasps(seed: u64, count: usize) -> Vec<(String, GraspSpec)> {
    let mut rng = StdRng::seed_from_u64(seed);
    let soft = [
        Grasp::load(&example("teapot_a_soft.toml"))
            .unwrap()
            .to_spec(),
        Grasp::load(&example("pinch_soft.toml")).unwrap().to_spec(),
    ];
    let point = [paper_a().to_spec(), paper_b().to_spec()];
    let mut out = Vec::new();
    for i in 0..count {
        let kind = i % 6;
        let mut s = match kind {
            4 => soft[rng.random_range(0..2)].clone(),
            _ if rng.random_bool(0.5) => point[rng.random_range(0..2)].clone(),
            _ => {
                let m = rng.random_range(4..=6);
                let sides = rng.random_range(4..=10);
                random_grasp(&mut rng, m, sides)
            }
        };
        let m = s.contacts.len();
        let len = grasp_length(&s);
        let c = rng.random_range(0..m);
        let what = match kind {
            0 => {
                let mu = 10f64.powf(-rng.random_range(4.7..11.5));
                s.contacts[c].friction = mu;
                format!("contact {} friction {mu:e}", c + 1)
            }
            1 | 2 => {
                let d = 10f64.powf(-rng.random_range(3.5..11.5));
                let mut extra = s.contacts[c].clone();
                let how = rng.random_range(0..3);
                if how != 1 {
                    extra.position[rng.random_range(0..3)] += d * len;
                }
                if how != 0 || kind == 2 {
                    // A near-parallel normal.
                    extra.normal[rng.random_range(0..3)] += d;
                }
                s.contacts.push(extra);
                format!("contact {} copied, moved by {d:e} ({how})", c + 1)
            }
            3 => {
                let k = 10f64.powf(rng.random_range(3.0..10.0));
                let k = if rng.random_bool(0.5) { k } else { 1.0 / k };
                s.contacts[c].max_force *= k;
                format!("contact {} max_force times {k:e}", c + 1)
            }
            4 => {
                let e = if rng.random_bool(0.5) {
                    rng.random_range(3.5..60.0)
                } else {
                    -rng.random_range(5.0..11.5)
                };
                let mu_tau = 10f64.powf(e) * len;
                s.contacts[c].torsional_friction = Some(mu_tau);
                format!("contact {} torsional_friction {mu_tau:e}", c + 1)
            }
            _ => {
                // Several at once.
                s.contacts[c].friction = 10f64.powf(-rng.random_range(5.0..11.0));
                let d = rng.random_range(0..m);
                let mut extra = s.contacts[d].clone();
                extra.position[2] += 10f64.powf(-rng.random_range(5.0..11.0)) * len;
                s.contacts.push(extra);
                let e = rng.random_range(0..m);
                s.contacts[e].max_force *= 10f64.powf(rng.random_range(-9.0..9.0));
                format!("mixture at contacts {}, {}, {}", c + 1, d + 1, e + 1)
            }
        };
        out.push((format!("grasp {i}: {what}"), s));
    }
    out
}

/// Every refusal as degenerate carries remedies in structured fields, its message names
/// each remedy's contact and value, and the remedies applied give a grasp that builds (or
/// is refused only as not force-closure); a grasp with several faults may take one round
/// per screen check (at most four), each with new remedies. At least 200 refusals.
#[test]
fn every_refusals_advice_applied_builds() {
    let grasps = hostile_grasps(22, 420);
    let mut refusals = 0;
    let mut built_after = 0;
    let mut open_after = 0;
    for (name, spec) in &grasps {
        let mut current = spec.clone();
        let mut seen: Vec<Vec<GraspChange>> = Vec::new();
        for round in 0.. {
            assert!(
                round < 4,
                "{name}: still refused after {round} rounds of advice"
            );
            let grasp = Grasp::from_spec(&current, name)
                .unwrap_or_else(|e| panic!("{name}: the advice gives an invalid grasp: {e}"));
            match ForceTable::build(&grasp) {
                Ok(_) => {
                    if round > 0 {
                        built_after += 1;
                    }
                    break;
                }
                Err(Error::NotForceClosure { .. }) => {
                    if round > 0 {
                        open_after += 1;
                    }
                    break;
                }
                Err(e @ Error::Degenerate { .. }) => {
                    refusals += 1;
                    let text = e.to_string();
                    let Error::Degenerate { contacts, .. } = &e else {
                        unreachable!()
                    };
                    let remedies = e.remedies().to_vec();
                    assert!(
                        !remedies.is_empty(),
                        "{name}: a refusal without remedies: {text}"
                    );
                    for r in &remedies {
                        match *r {
                            GraspChange::Set { contact, value, .. } => {
                                assert!(contacts.contains(&contact), "{name}: {r:?}: {text}");
                                let said = match value {
                                    0.0 => "exactly 0".to_owned(),
                                    v => format!("{v:e}"),
                                };
                                assert!(
                                    text.contains(&said),
                                    "{name}: the message does not say the value of {r:?}: {text}"
                                );
                            }
                            GraspChange::Merge { contact, of } => {
                                assert!(contacts.contains(&contact), "{name}: {r:?}: {text}");
                                assert!(contacts.contains(&of), "{name}: {r:?}: {text}");
                            }
                            other => panic!("{name}: a change this test does not know: {other:?}"),
                        }
                    }
                    assert!(
                        !seen.contains(&remedies),
                        "{name}: the same advice twice, {remedies:?}: {text}"
                    );
                    if std::env::var_os("ADVICE_VERBOSE").is_some() {
                        println!("{name}, round {round}: {text}");
                    }
                    seen.push(remedies.clone());
                    current = apply(&current, &remedies);
                }
                Err(e) => panic!("{name}: an error other than a refusal: {e}"),
            }
        }
    }
    println!(
        "{refusals} refusals of {} grasps; after their advice {built_after} built, \
         {open_after} not force-closure",
        grasps.len()
    );
    assert!(refusals >= 200, "only {refusals} refusals");
}
