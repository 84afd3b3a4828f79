//! Criterion benchmarks of grasp evaluation: in batches (`graspforce::batch`), 500 random
//! grasps of 3-5 contacts with 4-8 cone sides, on one thread and on every core, reported
//! per grasp (`graspforce quality` adds reading the files); and one grasp at a time, the
//! quality-only path ([`Facets::build`]) against the full table ([`ForceTable::build`])
//! for K = 9, 12, 16, 24, 40 and 64 primitive wrenches.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspforce::batch::evaluate;
use graspforce::prelude::*;
use graspforce::{ContactSpec, Facets, ForceTable, Grasp, GraspSpec};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::hint::black_box;

/// A unit vector, uniform on the sphere.
fn unit(rng: &mut StdRng) -> [f64; 3] {
    loop {
        let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 0.1 && n <= 1.0 {
            return v.map(|x| x / n);
        }
    }
}

/// Contacts on a sphere of radius 20-60 with inward normals tilted at random, as a grasp
/// sampler proposes them: many force-closure, some not.
fn candidates(count: usize) -> Vec<Grasp> {
    let mut rng = StdRng::seed_from_u64(15);
    (0..count)
        .map(|i| {
            let m = rng.random_range(3..=5);
            let sides = rng.random_range(4..=8);
            candidate(&mut rng, m, sides, i)
        })
        .collect()
}

/// One candidate of `m` contacts with `sides`-sided cones.
fn candidate(rng: &mut StdRng, m: usize, sides: usize, i: usize) -> Grasp {
    let contacts = (0..m)
        .map(|_| {
            let (d, t) = (unit(rng), unit(rng));
            let r = rng.random_range(20.0..60.0);
            let n: [f64; 3] = std::array::from_fn(|k| -d[k] + 0.4 * t[k]);
            let len = n.iter().map(|x| x * x).sum::<f64>().sqrt();
            ContactSpec {
                position: d.map(|x| x * r),
                normal: n.map(|x| x / len),
                friction: rng.random_range(0.3..1.0),
                max_force: rng.random_range(5.0..20.0),
                tangent: None,
                ..Default::default()
            }
        })
        .collect();
    let spec = GraspSpec {
        friction_sides: sides,
        contacts,
        ..Default::default()
    };
    Grasp::from_spec(&spec, &format!("candidate {i}")).expect("a valid grasp")
}

/// `count` force-closure candidates of `m` contacts with `sides`-sided cones.
fn force_closure(m: usize, sides: usize, count: usize) -> Vec<Grasp> {
    let mut rng = StdRng::seed_from_u64(9);
    let mut out = Vec::new();
    while out.len() < count {
        let g = candidate(&mut rng, m, sides, out.len());
        if Facets::build(&g).is_ok() {
            out.push(g);
        }
    }
    out
}

fn one_grasp(c: &mut Criterion) {
    let mut group = c.benchmark_group("one_grasp");
    group.sample_size(10);
    for (m, sides) in [(3, 3), (3, 4), (4, 4), (4, 6), (10, 4), (8, 8)] {
        let grasps = force_closure(m, sides, 20);
        group.throughput(Throughput::Elements(grasps.len() as u64));
        let k = m * sides;
        group.bench_function(format!("facets_K{k}"), |b| {
            b.iter(|| {
                for g in &grasps {
                    black_box(Facets::build(black_box(g)).map(|f| f.quality()).ok());
                }
            })
        });
        group.bench_function(format!("table_K{k}"), |b| {
            b.iter(|| {
                for g in &grasps {
                    black_box(ForceTable::build(black_box(g)).ok());
                }
            })
        });
    }
    group.finish();
}

fn batch(c: &mut Criterion) {
    let grasps = candidates(500);
    let mut group = c.benchmark_group("quality");
    group.sample_size(10);
    group.throughput(Throughput::Elements(grasps.len() as u64));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool of one thread");
    group.bench_function("one_thread", |b| {
        b.iter(|| one.install(|| evaluate(black_box(&grasps), None)))
    });
    group.bench_function("every_core", |b| {
        b.iter(|| evaluate(black_box(&grasps), None))
    });
    group.finish();
}

criterion_group!(benches, batch, one_grasp);
criterion_main!(benches);
