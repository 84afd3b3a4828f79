//! Tables written to bytes and read back: bit-identical answers, and damaged files refused
//! with a message, never a panic.

mod common;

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
    assert!(refused(&longer).contains("truncated or padded"));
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
