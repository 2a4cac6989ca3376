//! The step path does not allocate: a counting global allocator sees no allocation while
//! a started simulation runs to its duration (its recorder reserves what it needs up front).

mod support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    f();
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn rk4_and_dormand_prince_runs_do_not_allocate() {
    // One test function: the counter is global, and tests in one binary run in parallel.
    let mut rk = aloft::sim::Simulation::from_case("09").unwrap();
    assert_eq!(allocations_during(|| rk.run().unwrap()), 0, "RK4 run allocated");
    let mut dp = aloft::sim::Simulation::new(support::with_dopri("03", 1e-10)).unwrap();
    assert_eq!(
        allocations_during(|| dp.run().unwrap()),
        0,
        "Dormand-Prince run allocated"
    );
}
