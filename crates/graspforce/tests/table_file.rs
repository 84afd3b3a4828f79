//! Tables written to bytes and read back: bit-identical answers, and damaged files refused
//! with a message, never a panic.

mod common;

use graspforce::prelude::*;
use graspforce::{ForceTable, MethodKind, Solution, trajectory};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn same_answers(a: &ForceTable, b: &ForceTable) {
    let traj = trajectory::teapot();
    for kind in MethodKind::ALL {
        let (mut ma, mut mb) = (kind.solver(a), kind.solver(b));
        let (mut sa, mut sb) = (Solution::new(a), Solution::new(b));
        let step = if kind == MethodKind::Simplex { 25 } else { 1 };
        for s in traj.iter().step_by(step) {
            ma.solve(&s.w_ext, &mut sa).unwrap();
            mb.solve(&s.w_ext, &mut sb).unwrap();
            // Bit for bit: the same f64 values, not merely close.
            assert_eq!(sa.sigma.to_bits(), sb.sigma.to_bits(), "{kind}");
            assert_eq!(sa.vertex, sb.vertex, "{kind}");
            for (fa, fb) in sa.forces.iter().zip(&sb.forces) {
                for (x, y) in fa
                    .local
                    .iter()
                    .chain(&fa.object)
                    .zip(fb.local.iter().chain(&fb.object))
                {
                    assert_eq!(x.to_bits(), y.to_bits(), "{kind}");
                }
            }
        }
    }
}

#[test]
fn a_saved_table_gives_bit_identical_forces() {
    for grasp in [common::paper_a(), common::paper_b()] {
        let built = ForceTable::build(&grasp).unwrap();
        let dir = std::env::temp_dir().join(format!("graspforce-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.gft");
        built.save(&path).unwrap();
        let loaded = ForceTable::load(&path, 1 << 30).unwrap();
        assert_eq!(loaded.vertices(), built.vertices());
        assert_eq!(loaded.bases(), built.bases());
        assert_eq!(loaded.grasp(), built.grasp());
        same_answers(&built, &loaded);
        std::fs::remove_file(&path).unwrap();
    }
}

fn refused(bytes: &[u8]) -> String {
    match ForceTable::from_bytes(bytes, "x.gft") {
        Ok(_) => panic!("a damaged table was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn flipped_bits_truncation_and_random_bytes_are_refused() {
    let good = ForceTable::build(&common::paper_a()).unwrap().to_bytes();
    let mut rng = StdRng::seed_from_u64(6);
    for i in 0..300 {
        let mut b = good.clone();
        let at = if i < 24 {
            i
        } else {
            rng.random_range(0..b.len())
        };
        b[at] ^= 1 << rng.random_range(0..8);
        let e = refused(&b);
        assert!(e.starts_with("x.gft: the table file "), "{e}");
    }
    for len in [0, 7, 8, 23, 24, 25, 1000, good.len() / 2, good.len() - 1] {
        let e = refused(&good[..len]);
        assert!(
            e.contains("not a graspforce table") || e.contains("truncated"),
            "{len}: {e}"
        );
    }
    let mut longer = good.clone();
    longer.push(0);
    assert!(refused(&longer).contains("is padded"));
    for _ in 0..100 {
        let n = rng.random_range(0..4096);
        let b: Vec<u8> = (0..n).map(|_| rng.random()).collect();
        refused(&b);
    }
    let mut other = good.clone();
    other[8] = 9;
    assert!(refused(&other).contains("version 9"));
}

#[test]
fn random_payloads_under_a_valid_header_are_refused() {
    // A header and checksum that match: the decoder and the index checks must catch it.
    let mut rng = StdRng::seed_from_u64(7);
    let good = ForceTable::build(&common::paper_a()).unwrap().to_bytes();
    for i in 0..400 {
        let payload: Vec<u8> = if i % 2 == 0 {
            (0..rng.random_range(0..2000))
                .map(|_| rng.random())
                .collect()
        } else {
            // A real payload with a few bytes changed (then re-checksummed).
            let mut p = good[24..].to_vec();
            for _ in 0..rng.random_range(1..4) {
                let at = rng.random_range(0..p.len());
                p[at] = rng.random();
            }
            p
        };
        let mut b = good[..8].to_vec();
        b.extend_from_slice(&1u32.to_le_bytes());
        b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        b.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        b.extend_from_slice(&payload);
        if let Ok(t) = ForceTable::from_bytes(&b, "x.gft") {
            // A change that kept every index valid (a float, say) may load; it must still
            // solve without panicking.
            let mut solver = MethodKind::Walk.solver(&t);
            let mut sol = Solution::new(&t);
            for s in trajectory::teapot().iter().step_by(50) {
                let _ = solver.solve(&s.w_ext, &mut sol);
            }
        }
    }
}

/// A file of the test fixtures.
fn fixture(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// The format version in a table file's header.
fn format_version(bytes: &[u8]) -> u32 {
    assert_eq!(&bytes[..8], b"GRSPFTAB");
    u32::from_le_bytes(bytes[8..12].try_into().unwrap())
}

/// Every number of an answer: sigma, then each contact's local force, object-frame force
/// and torsion.
fn answer_numbers(s: &Solution) -> Vec<f64> {
    std::iter::once(s.sigma)
        .chain(s.forces.iter().flat_map(|f| f.numbers().copied()))
        .collect()
}

/// A table file of format version 1, written by the release before the contact models
/// (`tests/fixtures/README.md`), loads: its grasp is the grasp file's (point contacts, no
/// torsion anywhere, inscribed), its wrenches are the ones computed here from that file,
/// its polytope is the subset search's, and every answer of its walk (and of the paper's
/// walk and the scan of all vertices) equals a freshly built table's to 1e-12 relative
/// and microlp's sigma on the wrenches computed here to 1e-9.
#[test]
fn a_version_1_table_file_still_loads() {
    use common::models::model_wrenches;
    let path = fixture("teapot_a_v1.gftab");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(
        format_version(&bytes),
        1,
        "the fixture is not of format version 1"
    );
    let old = ForceTable::load(&path, 1 << 20).unwrap_or_else(|e| panic!("{e}"));
    let grasp = graspforce::Grasp::load(&fixture("teapot_a_4.toml")).unwrap();
    assert_eq!(old.grasp(), &grasp);
    assert_eq!(old.grasp().model_counts(), [4, 0, 0]);
    assert!(old.grasp().all_point());
    assert_eq!(old.grasp().friction_sides(), 4);
    assert_eq!(old.grasp().cone_approximation().name(), "inscribed");
    for c in old.grasp().contacts() {
        assert_eq!((c.torsional_friction(), c.friction_sides()), (0.0, None));
    }
    let spec = grasp.to_spec();
    let theirs = model_wrenches(&spec);
    let w = old.wrenches();
    assert_eq!((w.len(), w.first.as_slice()), (16, &[0, 4, 8, 12, 16][..]));
    assert!(w.torsion.iter().all(|&t| t == 0.0));
    assert!(old.generators().iter().all(|e| e.torsion == 0.0));
    for (a, b) in w.wrench.iter().zip(&theirs) {
        for r in 0..6 {
            assert!(
                (a[r] - b[r]).abs() <= 1e-12 * (1.0 + b[r].abs()),
                "{a:?} != {b:?}"
            );
        }
    }
    for l in 0..old.vertices().len() {
        assert!(old.force_maps(l).iter().all(|d| d[3] == [0.0; 6]));
    }
    let (vertices, _) = common::table_hull::assert_table_matches_subset_search(
        "the version 1 table",
        &old,
        &theirs,
    );
    let fresh = ForceTable::build(&grasp).unwrap();
    assert_eq!(fresh.vertices().len(), vertices);

    let mut rng = StdRng::seed_from_u64(16);
    let mut wrenches: Vec<common::W6> = trajectory::teapot().iter().map(|s| s.w_ext).collect();
    wrenches.extend(common::random_wrenches(&mut rng, 200, 60.0, 80.0));
    let scale = common::oracle_scale(&spec);
    let mut worst = (0.0f64, 0.0f64);
    for kind in [MethodKind::Walk, MethodKind::Paper, MethodKind::AllVertices] {
        let (mut a, mut b) = (kind.solver(&old), kind.solver(&fresh));
        let (mut sa, mut sb) = (Solution::new(&old), Solution::new(&fresh));
        for w_ext in &wrenches {
            a.solve(w_ext, &mut sa).unwrap();
            b.solve(w_ext, &mut sb).unwrap();
            let size = sb
                .forces
                .iter()
                .flat_map(|f| f.numbers())
                .fold(sb.sigma.abs(), |m, x| m.max(x.abs()));
            for (x, y) in answer_numbers(&sa).iter().zip(answer_numbers(&sb)) {
                let e = (x - y).abs() / size;
                assert!(
                    e <= 1e-12,
                    "{kind}: {x} but {y} from a fresh table, w_ext {w_ext:?}"
                );
                worst.0 = worst.0.max(e);
            }
            let want = common::lp_sigma(&spec, &theirs, &w_ext.map(|x| -x));
            let e = common::rel(sa.sigma, want);
            assert!(e <= 1e-9, "{kind}: sigma {} but the LP's {want}", sa.sigma);
            worst.1 = worst.1.max(e);
            if kind == MethodKind::Walk {
                let res = common::residual(&spec, &sa, w_ext, &scale);
                assert!(res <= 1e-9, "equilibrium residual {res:e}");
            }
        }
    }
    eprintln!(
        "version 1 table: {vertices} vertices; {} wrenches; worst difference from a fresh \
         table {:e}, from the LP {:e}",
        wrenches.len(),
        worst.0,
        worst.1
    );
}

/// The version 1 fixture with its first contact's normal zeroed (the bytes edited, the
/// checksum fixed) is refused: the loader checks what it decodes before it becomes a
/// contact, and says which contact and field, what is valid, and to rebuild the table.
#[test]
fn a_version_1_table_file_with_a_zero_normal_is_refused() {
    let bytes = std::fs::read(fixture("teapot_a_v1.gftab")).unwrap();
    assert_eq!(format_version(&bytes), 1);
    // The payload: the cone sides (one byte), the number of contacts (one byte), then the
    // first contact's position and normal, three little-endian f64 each.
    let mut payload = bytes[24..].to_vec();
    let grasp = graspforce::Grasp::load(&fixture("teapot_a_4.toml")).unwrap();
    let normal: Vec<f64> = payload[26..50]
        .chunks(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(normal, grasp.contacts()[0].normal(), "the fixture's layout");
    payload[26..50].fill(0);
    let mut forged = bytes[..20].to_vec();
    forged.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    forged.extend_from_slice(&payload);
    let e = refused(&forged);
    assert_eq!(
        e,
        "x.gft: the table file has inconsistent table data: contact 1: `normal` is [0.0, 0.0, \
         0.0], of length 0; a contact frame's vectors are unit vectors (to 1e-9); rebuild it \
         from its grasp"
    );
}

/// A table of format version 2 of a grasp mixing the three models (with cones of their
/// own sides, soft contacts, frictionless ones), inscribed and circumscribed: saved and
/// loaded, it is the same table (saving it again gives the same bytes), and every method
/// gives bit-identical answers, torsions included.
#[test]
fn a_version_2_table_of_a_mixed_grasp_round_trips() {
    use common::models::{
        MixedOptions, Model, Shape, model_force_closure, random_mixed_grasp, shape,
    };
    let options = MixedOptions {
        contacts: (4, 6),
        sides: (3, 8),
        max_wrenches: 120,
        circumscribed: 0.5,
    };
    let mut rng = StdRng::seed_from_u64(17);
    let dir = tempfile::tempdir().unwrap();
    for approximation in ["inscribed", "circumscribed"] {
        let spec = loop {
            let mut g = random_mixed_grasp(&mut rng, &options);
            g.cone_approximation = common::models::by_name(approximation);
            let all = Model::ALL
                .iter()
                .all(|&m| g.contacts.iter().any(|c| Model::of(c) == m))
                && g.contacts.iter().any(|c| shape(c) == Shape::Rings);
            let own = g.contacts.iter().any(|c| c.friction_sides.is_some());
            if all && own && model_force_closure(&g) == Some(true) {
                break g;
            }
        };
        let grasp = graspforce::Grasp::from_spec(&spec, approximation).unwrap();
        let built = ForceTable::build(&grasp).unwrap();
        let path = dir.path().join(format!("{approximation}.gftab"));
        built.save(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(format_version(&bytes), graspforce::table_file::VERSION);
        assert_eq!(graspforce::table_file::VERSION, 2);
        let loaded = ForceTable::load(&path, 1 << 30).unwrap();
        assert_eq!(
            loaded.to_bytes(),
            bytes,
            "{approximation}: saved again, other bytes"
        );
        assert_eq!(loaded.grasp(), built.grasp());
        assert_eq!(loaded.wrenches(), built.wrenches());
        assert_eq!(loaded.vertices(), built.vertices());
        assert_eq!(loaded.bases(), built.bases());
        assert_eq!(loaded.generators(), built.generators());
        assert!(built.wrenches().torsion.iter().any(|&t| t != 0.0));
        let wrenches = common::random_wrenches(&mut rng, 300, 40.0, common::grasp_length(&spec));
        for kind in MethodKind::ALL {
            let (mut a, mut b) = (kind.solver(&built), kind.solver(&loaded));
            let (mut sa, mut sb) = (Solution::new(&built), Solution::new(&loaded));
            let step = if kind == MethodKind::Simplex { 10 } else { 1 };
            for w_ext in wrenches.iter().step_by(step) {
                a.solve(w_ext, &mut sa).unwrap();
                b.solve(w_ext, &mut sb).unwrap();
                assert_eq!(sa.vertex, sb.vertex, "{approximation}, {kind}");
                assert_eq!(sa.basis, sb.basis, "{approximation}, {kind}");
                for (x, y) in answer_numbers(&sa).iter().zip(answer_numbers(&sb)) {
                    assert_eq!(x.to_bits(), y.to_bits(), "{approximation}, {kind}");
                }
            }
        }
    }
}

/// The same grasp built twice, with the same options, gives the same bytes: the build
/// time, which differs, is not stored.
#[test]
fn building_the_same_grasp_twice_gives_the_same_bytes() {
    for grasp in [common::paper_a(), common::paper_b()] {
        let first = ForceTable::build(&grasp).unwrap();
        // A slower build (another grasp built between) takes another time.
        let _ = ForceTable::build(&grasp.with_sides(12)).unwrap();
        let second = ForceTable::build(&grasp).unwrap();
        assert_ne!(first.offline_time(), second.offline_time());
        let (a, b) = (first.to_bytes(), second.to_bytes());
        assert!(a == b, "two builds of one grasp differ in their bytes");
        // And a loaded table saves as the same bytes.
        let loaded = ForceTable::from_bytes(&a, "x.gft").unwrap();
        assert!(loaded.to_bytes() == a);
    }
}

/// A header whose length disagrees with the data says how many bytes follow (all of them,
/// read from the file), and a payload that does not decode says where, in words.
#[test]
fn a_wrong_length_or_an_undecodable_payload_is_told_in_words() {
    let good = ForceTable::build(&common::paper_a()).unwrap().to_bytes();
    let payload = good.len() - 24;
    let dir = std::env::temp_dir().join(format!("graspforce-len-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("zero.gft");
    let mut zero = good.clone();
    zero[12..20].copy_from_slice(&0u64.to_le_bytes());
    std::fs::write(&path, &zero).unwrap();
    let e = ForceTable::load(&path, 1 << 30).unwrap_err().to_string();
    assert!(
        e.contains(&format!(
            "is padded: its header promises 0 bytes of table data after the 24-byte header, \
             but {payload} follow"
        )),
        "{e}"
    );
    let mut long = good.clone();
    long[12..20].copy_from_slice(&(payload as u64 + 10).to_le_bytes());
    std::fs::write(&path, &long).unwrap();
    let e = ForceTable::load(&path, 1 << 30).unwrap_err().to_string();
    assert!(
        e.contains(&format!(
            "is truncated: its header promises {} bytes of table data after the 24-byte \
             header, but {payload} follow",
            payload + 10
        )),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();

    // A payload cut short, re-checksummed: it ends in the middle of a part.
    let reheader = |p: &[u8]| {
        let mut b = good[..12].to_vec();
        b.extend_from_slice(&(p.len() as u64).to_le_bytes());
        b.extend_from_slice(&crc32fast::hash(p).to_le_bytes());
        b.extend_from_slice(p);
        b
    };
    let e = refused(&reheader(&good[24..24 + payload / 2]));
    assert!(
        e.contains("has table data that ends in the middle of ")
            && e.contains("the file is damaged, or was written by a graspforce whose")
            && e.contains("rebuild it from its grasp")
            && !e.to_lowercase().contains("serde"),
        "{e}"
    );
    // A bad value at the start: the cone sides, a varint of ten 0xff bytes.
    let mut bad = vec![0xff; 10];
    bad.extend_from_slice(&good[25..]);
    let e = refused(&reheader(&bad));
    assert!(
        e.contains("cannot be read as the cone sides (which start at byte 0 of its"),
        "{e}"
    );
    assert!(!e.to_lowercase().contains("serde"), "{e}");
    // Bytes after the last part.
    let mut more = good[24..].to_vec();
    more.extend_from_slice(&[0, 0, 0]);
    let e = refused(&reheader(&more));
    assert!(
        e.contains("has 3 bytes of table data after its last part"),
        "{e}"
    );
}
