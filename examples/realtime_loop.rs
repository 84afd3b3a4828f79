//! A 1 kHz control loop over the paper's teapot trajectory (5 s, 5000 ticks): the offline
//! table is built before the loop; each tick takes the external wrench, solves, and would
//! send the forces to the fingers. Prints the solve time per tick and how late the ticks
//! started.
//!
//! `cargo run --release --example realtime_loop [GRASP] [--spin]`
//!
//! By default the loop sleeps between ticks (waking 200 µs early and spinning to the
//! deadline), as a loop that shares its core would; the first solve after a sleep then
//! reads the table from a cold cache. With `--spin` it busy-waits the whole period, as a
//! loop on a dedicated core would.

use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, Solution, Walk, trajectory};
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dedicated = args.iter().any(|a| a == "--spin");
    let path = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/teapot_a.toml")
        });
    let grasp = Grasp::load(&path)?;
    let table = ForceTable::build(&grasp)?;
    println!(
        "{}: {} vertices, {} bases, offline phase {:.1} ms",
        path.canonicalize().unwrap_or(path.clone()).display(),
        table.vertices().len(),
        table.bases().len(),
        table.offline_time().as_secs_f64() * 1e3
    );

    // Everything the loop needs is allocated here, before it starts.
    let period = Duration::from_millis(1);
    let ticks = 5000;
    let mut solver = Walk::new(&table);
    let mut answer = Solution::new(&table);
    let mut solve_times = Vec::with_capacity(ticks);
    let mut worst_late = Duration::ZERO;
    let mut steps = 0u64;

    let start = Instant::now();
    for tick in 0..ticks {
        // Sleep until shortly before the tick, then spin: waking from a sleep is late by
        // the scheduler's jitter, and spinning keeps the core and its caches awake.
        let deadline = start + period * tick as u32;
        let spin = if dedicated {
            period
        } else {
            Duration::from_micros(200)
        };
        let now = Instant::now();
        if now + spin < deadline {
            std::thread::sleep(deadline - now - spin);
        }
        while Instant::now() < deadline {
            std::hint::spin_loop();
        }
        worst_late = worst_late.max(Instant::now().saturating_duration_since(deadline));

        let t = tick as f64 * period.as_secs_f64();
        let w_ext = trajectory::teapot_wrench(t);
        let a = Instant::now();
        solver.solve(&w_ext, &mut answer)?;
        solve_times.push(a.elapsed());
        steps += u64::from(answer.steps);
        // Here a controller would command each finger with answer.forces[i].object.
    }

    solve_times.sort();
    let median = solve_times[ticks / 2];
    let worst = *solve_times.last().expect("ticks ran");
    println!(
        "{ticks} ticks at 1 kHz ({}): solve median {:?}, worst {:?} ({:.2} walk steps a \
         tick); worst tick start {:?} late",
        if dedicated {
            "spinning"
        } else {
            "sleeping between ticks"
        },
        median,
        worst,
        steps as f64 / ticks as f64,
        worst_late
    );
    println!(
        "last tick: sigma {:.4}, contact forces {:?}",
        answer.sigma,
        answer
            .forces
            .iter()
            .map(|f| f.object.map(|x| (x * 1000.0).round() / 1000.0))
            .collect::<Vec<_>>()
    );
    Ok(())
}
