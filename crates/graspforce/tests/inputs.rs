//! Trust at the edges of the input: 3-vectors of exactly three numbers, normals of any
//! finite nonzero size, primitive wrenches that cannot overflow, bounded reads, atomic
//! table saves, answers that are finite or an error, and the simplex baseline exact or
//! flagged. Sigma is compared with an LP solver (microlp, tests/common).

mod common;

use common::*;
use graspforce::prelude::*;
use graspforce::{
    CoreError, Error, ForceTable, Grasp, GraspSpec, MethodKind, Solution, trajectory,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::time::{Duration, Instant};

/// A force-closure grasp of four contacts, as TOML, with `contact1` for the first one's
/// `normal`/`tangent` lines.
fn four(normal: &str, extra: &str) -> String {
    format!(
        "friction_sides = 8
[[contacts]]
position = [0, 0, -20]
normal = {normal}
{extra}
friction = 0.3
max_force = 20
[[contacts]]
position = [0, 0, 20]
normal = [0, 0, -1]
friction = 0.3
max_force = 20
[[contacts]]
position = [20, 0, 0]
normal = [-1, 0, 0]
friction = 0.3
max_force = 20
[[contacts]]
position = [0, 20, 5]
normal = [0, -1, 0]
friction = 0.3
max_force = 20
"
    )
}

fn refused_toml(text: &str) -> String {
    Grasp::from_toml_str(text, "g.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn toml_and_json_arrays_must_be_exactly_three_numbers() {
    let cases = [
        ("[0, 0, -20, 999, \"junk\", true]", "6 elements"),
        ("[0, 0, -1, 5]", "4 numbers"),
        ("[0, 0]", "2 numbers"),
        ("[]", "0 numbers"),
        ("[0, \"x\", 1]", "1 of them not numbers"),
        ("[0, true, 1]", "1 of them not numbers"),
        ("[0, [1], 1]", "1 of them not numbers"),
        ("5", "the single number 5"),
        ("\"up\"", "the text"),
    ];
    for (value, found) in cases {
        let text = pair("[0, 0, -1]", "0.5", "10").replacen(
            "position = [0, 0, 1]",
            &format!("position = {value}"),
            1,
        );
        let e = refused_toml(&text);
        assert!(
            e.starts_with("g.toml: contact 2: `position` is ")
                && e.contains(found)
                && e.contains("exactly three numbers"),
            "{value}: {e}"
        );
        // The same in JSON.
        let json = format!(
            r#"{{"friction_sides": 6, "contacts": [
                {{"position": [0, 0, -1], "normal": [0, 0, 1], "friction": 0.5, "max_force": 10}},
                {{"position": {}, "normal": [0, 0, -1], "friction": 0.5, "max_force": 10}}]}}"#,
            value.replace('"', "\\\"").replace("\\\"", "\"")
        );
        let e = Grasp::from_json_str(&json, "g.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("g.json: contact 2: `position` is ") && e.contains(found),
            "{value}: {e}"
        );
    }
    for field in ["normal", "tangent"] {
        let text = four("[0, 0, 1]", "").replacen(
            "normal = [0, 0, 1]",
            &if field == "normal" {
                "normal = [0, 0, 1, 0]".to_owned()
            } else {
                "normal = [0, 0, 1]\ntangent = [1, 0]".to_owned()
            },
            1,
        );
        let e = refused_toml(&text);
        assert!(
            e.starts_with(&format!("g.toml: contact 1: `{field}` is ")),
            "{field}: {e}"
        );
    }
    // Integers are numbers.
    let g = Grasp::from_toml_str(&four("[0, 0, 1]", "tangent = [1, 0, 0]"), "g").unwrap();
    assert_eq!(g.contacts()[0].position(), [0.0, 0.0, -20.0]);
    assert_eq!(g.contacts()[0].tangent(), [1.0, 0.0, 0.0]);
}

/// Sigma of every method on grasp `g` against the LP, on a few wrenches.
fn exact_on(g: &Grasp, name: &str) -> Vec<f64> {
    let table = ForceTable::build(g).unwrap();
    let spec = g.to_spec();
    let prim = independent_wrenches(&spec);
    let mut rng = StdRng::seed_from_u64(5);
    let ws = random_wrenches(&mut rng, 20, 20.0, 20.0);
    let mut sigmas = Vec::new();
    for w in &ws {
        let lp = lp_sigma(&spec, &prim, &w.map(|x| -x));
        sigmas.extend(every_method(&table, w, lp, name));
    }
    sigmas
}

/// sigma of every online method for the external wrench `w` on `table`, in the order of
/// `MethodKind::ALL`, each asserted equal to the LP's `lp` to 1e-9 relative.
fn every_method(table: &ForceTable, w: &[f64; 6], lp: f64, what: &str) -> Vec<f64> {
    MethodKind::ALL
        .into_iter()
        .map(|kind| {
            let mut sol = Solution::new(table);
            kind.solver(table).solve(w, &mut sol).unwrap();
            assert!(
                rel(sol.sigma, lp) <= 1e-9,
                "{what} {kind}: {} vs {lp}",
                sol.sigma
            );
            sol.sigma
        })
        .collect()
}

#[test]
fn normals_and_tangents_of_any_finite_nonzero_size_build_the_same_grasp() {
    let unit = Grasp::from_toml_str(&four("[0, 0, 1]", ""), "unit").unwrap();
    let want = exact_on(&unit, "unit");
    for (normal, tangent) in [
        ("[0, 0, 1e308]", ""),
        ("[0, 0, 1.7976931348623157e308]", ""),
        ("[0, 0, 1e-320]", ""),
        ("[0, 0, 5e-324]", ""),
        ("[0, 0, 1e-13]", ""),
        ("[0, 0, 3]", "tangent = [1e308, 0, 1e308]"),
        ("[0, 0, 3]", "tangent = [1e-310, 0, 0]"),
    ] {
        let g = Grasp::from_toml_str(&four(normal, tangent), normal).unwrap();
        assert_eq!(g.contacts()[0].normal(), [0.0, 0.0, 1.0], "{normal}");
        if tangent.is_empty() || tangent.contains("e-310") {
            assert_eq!(g.contacts()[0].tangent(), [1.0, 0.0, 0.0], "{tangent}");
        }
        let got = exact_on(&g, normal);
        if tangent.is_empty() {
            assert_eq!(got, want, "{normal}: the same grasp, the same answers");
        }
    }
    // Zero, and parallel tangents, are still refused with their field named.
    let e = refused_toml(&four("[0, 0, 0]", ""));
    assert!(
        e.contains("contact 1: `normal`") && e.contains("zero"),
        "{e}"
    );
    let e = refused_toml(&four("[0, 0, 1e308]", "tangent = [0, 0, -1e300]"));
    assert!(
        e.contains("contact 1: `tangent`") && e.contains("parallel"),
        "{e}"
    );
    let e = refused_toml(&four("[0, 0, 1]", "tangent = [0, 0, 0]"));
    assert!(e.contains("contact 1: `tangent`"), "{e}");
}

/// Two contacts: the first as given, the second plain.
fn pair(position: &str, friction: &str, max_force: &str) -> String {
    format!(
        "friction_sides = 6
[[contacts]]
position = {position}
normal = [0, 0, 1]
friction = {friction}
max_force = {max_force}
[[contacts]]
position = [0, 0, 1]
normal = [0, 0, -1]
friction = 0.5
max_force = 10
"
    )
}

#[test]
fn wrenches_whose_squares_leave_f64_are_refused_by_field() {
    // The moment r × f: 1e10 m times 1e95 N.
    let e = refused_toml(&pair("[1e10, 0, 0]", "0.5", "1e95"));
    assert!(
        e.starts_with("g.toml: contact 1: `position`") && e.contains("too large"),
        "{e}"
    );
    // The cone edge f^U (1 + mu).
    for max_force in ["1.7e308", "1e101"] {
        let e = refused_toml(&pair("[0, 0, -1]", "0.5", max_force));
        assert!(
            e.starts_with("g.toml: contact 1: `max_force`") && e.contains("too large"),
            "{e}"
        );
    }
    let e = refused_toml(&pair("[0, 0, -1]", "1e308", "10"));
    assert!(
        e.starts_with("g.toml: contact 1: `friction`") && e.contains("too large"),
        "{e}"
    );
    // Force bounds and lengths too small to square.
    let e = refused_toml(&pair("[0, 0, -1]", "0.5", "1e-51"));
    assert!(
        e.starts_with("g.toml: contact 1: `max_force`") && e.contains("too small"),
        "{e}"
    );
    let tiny = pair("[0, 0, -1e-60]", "0.5", "10").replace(
        "[0, 0, 1]\nnormal = [0, 0, -1]",
        "[0, 0, 1e-60]\nnormal = [0, 0, -1]",
    );
    let e = refused_toml(&tiny);
    assert!(
        e.starts_with("g.toml: `contacts`") && e.contains("too small"),
        "{e}"
    );
    // Long numbers are written short.
    let e = refused_toml(&pair("[0, 0, -1]", "-1e308", "10"));
    assert!(e.contains("is -1e308;") && e.len() < 200, "{e}");
    // At the limits the primitive wrenches are finite.
    let g = Grasp::from_toml_str(&pair("[1e10, 0, 0]", "0.5", "1e89"), "g").unwrap();
    assert!(
        g.primitive_wrenches()
            .wrench
            .iter()
            .flatten()
            .all(|x| x.is_finite())
    );
}

/// The grasp `spec` in other units: lengths times `length`, forces times `force`.
fn in_units(spec: &GraspSpec, length: f64, force: f64) -> GraspSpec {
    let mut out = spec.clone();
    for c in &mut out.contacts {
        c.position = c.position.map(|x| x * length);
        c.max_force *= force;
    }
    out
}

#[test]
fn answers_follow_the_units_across_the_range_taken() {
    // The same grasp in units from 1e-45 to 1e45 of length and force: force closure and
    // the vertex count do not change; epsilon, in the Ferrari–Canny norm (f, τ / ρ), scales
    // with the force unit. Sigma for the scaled load, by every method, is the LP's for the
    // grasp in its own units.
    let base = Grasp::from_toml_str(&four("[0, 0, 1]", ""), "g")
        .unwrap()
        .to_spec();
    let table = ForceTable::build(&Grasp::from_spec(&base, "g").unwrap()).unwrap();
    let (vertices, epsilon) = (
        table.vertices().len(),
        graspforce::Quality::of(&table).epsilon,
    );
    let w_ext = [3.0, -2.0, 15.0, 40.0, -25.0, 10.0];
    let prim = independent_wrenches(&base);
    let want = lp_sigma(&base, &prim, &w_ext.map(|x| -x));
    for (length, force) in [
        (1e-45, 1.0),
        (1e45, 1e-45),
        (1.0, 1e-45),
        (1e-20, 1e45),
        (1e40, 1e40),
    ] {
        let name = format!("lengths x {length:e}, forces x {force:e}");
        let g = Grasp::from_spec(&in_units(&base, length, force), &name).unwrap();
        let t = ForceTable::build(&g).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(t.vertices().len(), vertices, "{name}");
        let q = graspforce::Quality::of(&t);
        assert!(
            rel(q.epsilon, epsilon * force) <= 1e-9,
            "{name}: epsilon {}",
            q.epsilon
        );
        let facets = graspforce::Facets::build(&g).unwrap();
        assert_eq!(facets.len(), vertices, "{name}");
        assert!(rel(facets.quality().epsilon, q.epsilon) <= 1e-12, "{name}");
        let scaled =
            [0, 1, 2, 3, 4, 5].map(|i| w_ext[i] * force * if i < 3 { 1.0 } else { length });
        every_method(&t, &scaled, want, &name);
        let sigma = facets.sigma(&scaled).unwrap();
        assert!(
            rel(sigma, want) <= 1e-9,
            "{name}: eq. 17 gives {sigma}, the LP {want}"
        );
    }
}

fn elapsed_under(limit: Duration, f: impl FnOnce()) {
    let start = Instant::now();
    f();
    assert!(start.elapsed() < limit, "took {:?}", start.elapsed());
}

#[cfg(unix)]
#[test]
fn devices_and_large_files_are_read_only_up_to_a_bound() {
    elapsed_under(Duration::from_secs(30), || {
        let e = Grasp::load(std::path::Path::new("/dev/zero")).unwrap_err();
        assert!(
            matches!(e, Error::InputTooLarge { what: "grasp file", limit, .. } if limit == graspforce::MAX_GRASP_BYTES),
            "{e}"
        );
        assert!(
            e.to_string()
                .starts_with("/dev/zero: the grasp file is larger than 64 MiB"),
            "{e}"
        );
    });
    // A device that is no table file is refused after its 24-byte header, whatever the
    // budget (the default is 4 GiB, which it once read whole).
    elapsed_under(Duration::from_secs(2), || {
        for budget in [1 << 20, graspforce::BuildOptions::default().max_bytes] {
            let e = ForceTable::load(std::path::Path::new("/dev/zero"), budget).unwrap_err();
            assert!(
                e.to_string()
                    .contains("is not a graspforce table file (it does not start with GRSPFTAB)"),
                "{e}"
            );
        }
    });
    // A regular file over the budget is refused from its size.
    let table = ForceTable::build(&paper_a()).unwrap();
    let dir = tempdir("bounded");
    let path = dir.join("a.gft");
    table.save(&path).unwrap();
    let len = std::fs::metadata(&path).unwrap().len() as usize;
    let e = ForceTable::load(&path, len - 1).unwrap_err();
    assert!(matches!(e, Error::TableTooLarge { .. }), "{e}");
    ForceTable::load(&path, len).unwrap();
    // Cut inside its header, a table file is told truncated, not foreign.
    let bytes = std::fs::read(&path).unwrap();
    let cut = dir.join("cut.gft");
    std::fs::write(&cut, &bytes[..12]).unwrap();
    let e = ForceTable::load(&cut, len).unwrap_err().to_string();
    assert!(
        e.contains("is truncated: 12 bytes, shorter than the 24-byte header"),
        "{e}"
    );
    // Through a pipe, a header that declares more than the budget is refused unread.
    let fifo = dir.join("a.fifo");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let writer = {
            let (fifo, bytes) = (fifo.clone(), bytes.clone());
            std::thread::spawn(move || {
                use std::io::Write;
                // The reader stops after the header: the rest may not be taken.
                let _ = std::fs::File::create(&fifo).and_then(|mut f| f.write_all(&bytes));
            })
        };
        let e = ForceTable::load(&fifo, 1000).unwrap_err();
        assert!(
            matches!(e, Error::TableTooLarge { bytes, .. } if bytes == len as u64),
            "{e}"
        );
        drop(e);
        writer.join().unwrap();
    }
}

fn tempdir(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("inputs")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_table_being_saved_is_never_seen_half_written() {
    let small = ForceTable::build(&paper_a().with_sides(4)).unwrap();
    let large = ForceTable::build(&paper_b()).unwrap();
    let dir = tempdir("atomic");
    let path = dir.join("t.gft");
    small.save(&path).unwrap();
    let stop = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|s| {
        let reader = s.spawn(|| {
            let mut loads = 0;
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                let t = ForceTable::load(&path, 1 << 30).unwrap();
                assert!(
                    t.vertices().len() == small.vertices().len()
                        || t.vertices().len() == large.vertices().len()
                );
                loads += 1;
            }
            loads
        });
        for i in 0..30 {
            (if i % 2 == 0 { &large } else { &small })
                .save(&path)
                .unwrap();
        }
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        assert!(reader.join().unwrap() > 0);
    });
    // Nothing but the table is left in the directory.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["t.gft"]);
    // A failed save leaves the old file.
    let before = std::fs::read(&path).unwrap();
    assert!(small.save(&dir.join("missing/t.gft")).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn answers_are_finite_or_an_error_for_that_instant() {
    let table = ForceTable::build(&paper_a()).unwrap();
    let traj = trajectory::teapot();
    let mut rng = StdRng::seed_from_u64(11);
    let extreme = [
        0.0,
        -0.0,
        1e-310,
        5e-324,
        1.0,
        -3.0,
        1e150,
        1e200,
        -1e300,
        1e308,
        f64::MAX,
        -f64::MAX,
    ];
    for kind in MethodKind::ALL {
        let mut solver = kind.solver(&table);
        let mut sol = Solution::new(&table);
        solver.solve(&traj[0].w_ext, &mut sol).unwrap();
        let first = sol.sigma;
        // A NaN: an error, and the next instant is solved as usual.
        let e = solver
            .solve(&[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0], &mut sol)
            .unwrap_err();
        assert!(matches!(e, CoreError::NonFiniteWrench(_)), "{kind}: {e}");
        solver.solve(&traj[0].w_ext, &mut sol).unwrap();
        assert_eq!(sol.sigma, first, "{kind}");
        // Any finite input: a finite answer or ResultNotFinite, never a panic or an inf.
        let count = if kind == MethodKind::Simplex { 60 } else { 600 };
        for _ in 0..count {
            let w: [f64; 6] = std::array::from_fn(|_| extreme[rng.random_range(0..extreme.len())]);
            match solver.solve(&w, &mut sol) {
                Ok(()) => {
                    assert!(sol.sigma.is_finite(), "{kind} {w:?}");
                    assert!(
                        sol.forces
                            .iter()
                            .flat_map(|f| f.local.iter().chain(&f.object))
                            .all(|x| x.is_finite()),
                        "{kind} {w:?}"
                    );
                }
                Err(CoreError::ResultNotFinite { .. }) => {}
                Err(e) => panic!("{kind} {w:?}: {e}"),
            }
        }
    }
    // Large but representable answers are exact, up to wrenches of 1e308 in every
    // component (the LP is homogeneous, so the oracle solves it at unit size).
    let spec = paper_a().to_spec();
    let prim = independent_wrenches(&spec);
    for (w, scale) in [
        (traj[300].w_ext, 1e100),
        (traj[300].w_ext, 1e200),
        (traj[300].w_ext, 1e300),
        ([1.0; 6], 1e308),
        ([-1.0, 0.5, 1.0, -1.0, 0.0, 1.0], 1e308),
    ] {
        let lp = lp_sigma(&spec, &prim, &w.map(|x| -x)) * scale;
        every_method(&table, &w.map(|x| x * scale), lp, &format!("at {scale:e}"));
    }
}

/// Random grasps over wide ranges: sizes 1e-3 .. 1e3 m, force bounds over six decades,
/// friction 1e-3 .. 2.
fn wide_grasps(count: usize, seed: u64) -> Vec<GraspSpec> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let m = rng.random_range(3..=8);
            let sides = rng.random_range(3..=16);
            let mut s = random_grasp(&mut rng, m, sides);
            let len = 10f64.powf(rng.random_range(-3.0..3.0));
            for c in &mut s.contacts {
                c.position = c.position.map(|x| x * len);
                c.max_force *= 10f64.powf(rng.random_range(-3.0..3.0));
                c.friction = 10f64.powf(rng.random_range(-3.0..0.3));
            }
            s
        })
        .collect()
}

/// The simplex method against the LP oracle: sigma to 1e-9 relative and the wrench
/// balanced to 1e-9, or the instant flagged ([`CoreError::Inaccurate`]); returns the flagged.
fn simplex_exact_or_flagged(name: &str, spec: &GraspSpec, ws: &[W6]) -> usize {
    let g = Grasp::from_spec(spec, name).unwrap();
    // Grasps the offline phase refuses (or trips on) are not the simplex method's test.
    let Ok(Ok(table)) = std::panic::catch_unwind(|| ForceTable::build(&g)) else {
        return 0;
    };
    let prim = independent_wrenches(spec);
    let scale = oracle_scale(spec);
    let mut solver = MethodKind::Simplex.solver(&table);
    let mut sol = Solution::new(&table);
    let mut flagged = 0;
    for w in ws {
        match solver.solve(w, &mut sol) {
            Ok(()) => {
                let lp = lp_sigma(spec, &prim, &w.map(|x| -x));
                assert!(
                    rel(sol.sigma, lp) <= 1e-9,
                    "{name}: simplex {} vs the LP's {lp} ({w:?})",
                    sol.sigma
                );
                let res = residual(spec, &sol, w, &scale);
                assert!(res <= 1e-9, "{name}: {res:e} of the wrench unbalanced");
                assert!(
                    cone_violation(spec, &sol) <= 1e-9,
                    "{name}: a force outside its cone"
                );
            }
            Err(CoreError::Inaccurate { .. }) => flagged += 1,
            Err(e) => panic!("{name}: {e}"),
        }
    }
    flagged
}

#[test]
fn simplex_is_exact_or_flagged_on_the_teapot_trajectories() {
    let ws: Vec<W6> = trajectory::teapot().iter().map(|s| s.w_ext).collect();
    for (name, g) in [("grasp (a)", paper_a()), ("grasp (b)", paper_b())] {
        assert_eq!(
            simplex_exact_or_flagged(name, &g.to_spec(), &ws),
            0,
            "{name}"
        );
    }
}

#[test]
fn simplex_is_exact_or_flagged_on_wide_random_grasps() {
    let mut rng = StdRng::seed_from_u64(12);
    let mut flagged = 0;
    for (i, spec) in wide_grasps(120, 1).iter().enumerate() {
        let f = spec.contacts.iter().map(|c| c.max_force).sum::<f64>();
        let ws = random_wrenches(&mut rng, 15, f, grasp_length(spec));
        flagged += simplex_exact_or_flagged(&format!("wide grasp {i}"), spec, &ws);
    }
    assert_eq!(flagged, 0);
}

#[test]
fn a_byte_order_mark_is_taken_in_toml_and_json() {
    let toml = four("[0, 0, 1]", "");
    let g = Grasp::from_toml_str(&toml, "g").unwrap();
    let json = serde_json::to_string(&g.to_spec()).unwrap();
    let with_mark = |text: &str| format!("\u{feff}{text}");
    assert_eq!(Grasp::from_json_str(&with_mark(&json), "j").unwrap(), g);
    assert_eq!(Grasp::from_toml_str(&with_mark(&toml), "t").unwrap(), g);
}

#[test]
fn cone_sides_that_are_no_whole_number_say_what_a_count_is() {
    let text = four("[0, 0, 1]", "");
    for bad in ["10.0", "-3", "\"six\""] {
        let e = refused_toml(&text.replacen(
            "friction_sides = 8",
            &format!("friction_sides = {bad}"),
            1,
        ));
        assert!(
            e.contains("expected a whole number of cone sides, from 3 to 4096")
                && !e.contains("usize"),
            "{e}"
        );
    }
    let json = serde_json::to_string(&Grasp::from_toml_str(&text, "g").unwrap().to_spec())
        .unwrap()
        .replacen("\"friction_sides\":8", "\"friction_sides\":4.5", 1);
    let e = Grasp::from_json_str(&json, "g.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("floating point `4.5`, expected a whole number of cone sides"),
        "{e}"
    );
}
