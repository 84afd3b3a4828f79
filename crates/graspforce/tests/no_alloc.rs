//! The walk's `solve` allocates nothing: counted by a global allocator.

mod common;

use graspforce::prelude::*;
use graspforce::{ForceTable, Grasp, Solution, Walk, trajectory};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the current thread (tests run on threads of their own).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn count() {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is passed unchanged to the system allocator, which upholds the
// `GlobalAlloc` contract; counting touches no allocated memory.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's guarantees for `layout` are the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from this allocator, that is from `System`, with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as for `dealloc`, and `new_size` is the caller's valid size.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn walk_solve_allocates_nothing() {
    let soft = Grasp::load(&common::example("teapot_a_soft.toml")).unwrap();
    for grasp in [common::paper_a(), common::paper_b(), soft] {
        let table = ForceTable::build(&grasp).unwrap();
        let traj = trajectory::teapot();
        let mut solver = Walk::new(&table);
        let mut sol = Solution::new(&table);
        let mut sigma = 0.0;
        let before = allocations();
        for s in &traj {
            solver.solve(&s.w_ext, &mut sol).unwrap();
            sigma += sol.sigma;
        }
        // Cold starts and the exact fallback too.
        solver.reset_warm_start();
        solver.solve(&traj[0].w_ext, &mut sol).unwrap();
        solver.set_max_steps(0);
        solver.reset_warm_start();
        solver.solve(&traj[500].w_ext, &mut sol).unwrap();
        let _ = solver.solve(&[f64::NAN; 6], &mut sol);
        // A wrench whose coordinates overflow: the walk again at unit scale.
        solver.solve(&[1e300; 6], &mut sol).unwrap();
        let _ = solver.solve(&[1e308; 6], &mut sol);
        let _ = solver.solve(&[f64::MAX; 6], &mut sol);
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "solve allocated {} times",
            after - before
        );
        assert!(sigma > 0.0);
    }
}

#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
    assert_eq!(v.len(), 3);
    assert!(allocations() > before);
}
