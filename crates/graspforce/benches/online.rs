//! Criterion benchmarks of the online methods (Table I) and the offline phase, for people
//! who profile. `graspforce bench` reports the per-instant distribution; here each sample
//! is a whole warm-started pass over the teapot trajectory, reported per instant.

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use graspforce::prelude::*;
use graspforce::{AllVertices, PaperWalk, Simplex};
use graspforce::{ForceTable, Grasp, Method, Solution, Vec6, Walk, trajectory};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

fn grasp(name: &str) -> Grasp {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    Grasp::load(&path).expect("bundled example")
}

fn pass<M: Method>(method: &mut M, wrenches: &[Vec6], out: &mut Solution) {
    for w in wrenches {
        method.solve(black_box(w), out).expect("finite wrench");
    }
}

fn online(c: &mut Criterion) {
    let wrenches: Vec<Vec6> = trajectory::teapot().iter().map(|s| s.w_ext).collect();
    for name in ["teapot_a.toml", "teapot_b.toml"] {
        let table = ForceTable::build(&grasp(name)).expect("force-closure grasp");
        let mut out = Solution::new(&table);
        let mut group = c.benchmark_group(format!("online/{}", name.trim_end_matches(".toml")));
        group.throughput(Throughput::Elements(wrenches.len() as u64));
        let mut walk = Walk::new(&table);
        group.bench_function("walk", |b| b.iter(|| pass(&mut walk, &wrenches, &mut out)));
        let mut paper = PaperWalk::new(&table);
        group.bench_function("paper", |b| {
            b.iter(|| pass(&mut paper, &wrenches, &mut out))
        });
        let mut all = AllVertices::new(&table);
        group.bench_function("all_vertices", |b| {
            b.iter(|| pass(&mut all, &wrenches, &mut out))
        });
        group.finish();

        let mut group = c.benchmark_group(format!("simplex/{}", name.trim_end_matches(".toml")));
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(10));
        group.throughput(Throughput::Elements(100));
        let mut simplex = Simplex::new(&table);
        group.bench_function("simplex", |b| {
            b.iter(|| pass(&mut simplex, &wrenches[..100], &mut out))
        });
        group.finish();

        let mut group = c.benchmark_group(format!("cold_start/{}", name.trim_end_matches(".toml")));
        let mut walk = Walk::new(&table);
        let mut i = 0;
        group.bench_function("walk", |b| {
            b.iter_batched(
                || {
                    i = (i + 397) % wrenches.len();
                    wrenches[i]
                },
                |w| {
                    walk.reset_warm_start();
                    walk.solve(&w, &mut out).expect("finite wrench");
                },
                BatchSize::SmallInput,
            )
        });
        group.finish();
    }
}

/// The walk on the soft-fingertip teapot grasp (a) against the point-contact grasp (a) with
/// a table of about the same size (12 sides: 1382 vertices and 2534 bases, against the soft
/// grasp's 1122 and 2511), over the teapot trajectory.
fn contact_models(c: &mut Criterion) {
    let wrenches: Vec<Vec6> = trajectory::teapot().iter().map(|s| s.w_ext).collect();
    let mut group = c.benchmark_group("contact_models/walk");
    group.throughput(Throughput::Elements(wrenches.len() as u64));
    for (label, g) in [
        ("soft teapot_a, 6 sides", grasp("teapot_a_soft.toml")),
        (
            "point teapot_a, 12 sides",
            grasp("teapot_a.toml").with_sides(12),
        ),
    ] {
        let table = ForceTable::build(&g).expect("force-closure grasp");
        let mut out = Solution::new(&table);
        let mut walk = Walk::new(&table);
        group.bench_function(label, |b| b.iter(|| pass(&mut walk, &wrenches, &mut out)));
    }
    group.finish();
}

fn offline(c: &mut Criterion) {
    let mut group = c.benchmark_group("offline");
    group.sample_size(20);
    for name in ["teapot_a.toml", "teapot_b.toml"] {
        let g = grasp(name);
        group.bench_function(name.trim_end_matches(".toml"), |b| {
            b.iter(|| ForceTable::build(black_box(&g)).expect("force-closure grasp"))
        });
    }
    group.finish();
}

criterion_group!(benches, online, contact_models, offline);
criterion_main!(benches);
