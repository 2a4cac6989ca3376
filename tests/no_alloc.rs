//! The step path does not allocate: a counting global allocator sees no allocation while a
//! simulation runs to its duration (events, inputs and external loads set between steps, the
//! observation read, stop conditions checked), except the recorder's columns growing
//! (geometrically, so a few times per column); run again after `reset`, which keeps that
//! memory, it sees none.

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

/// A run's allocations: at most the recorder's growth the first time (each column doubles,
/// so about log2(samples) times), none at all after a reset.
fn check_run(
    label: &str,
    sim: &mut aloft::sim::Simulation,
    between_steps: impl Fn(&mut aloft::sim::Simulation),
) {
    let run = |sim: &mut aloft::sim::Simulation| {
        while sim.time() < sim.scenario().duration {
            between_steps(sim);
            sim.step().unwrap();
        }
    };
    let first = allocations_during(|| run(sim));
    let columns = sim.recorder().names().len();
    let samples = sim.recorder().len();
    let growth = columns * (samples.ilog2() as usize + 2);
    assert!(
        first <= growth,
        "{label}: {first} allocations, more than the recorder's growth ({growth})"
    );
    sim.reset();
    assert_eq!(
        allocations_during(|| run(sim)),
        0,
        "{label}: a second run allocated"
    );
}

#[test]
fn runs_allocate_nothing_but_the_recorders_growth() {
    // One test function: the counter is global, and tests in one binary run in parallel.
    let models = support::models();
    let mut rk = aloft::sim::Simulation::from_case("09", &models).unwrap();
    check_run("RK4, case 09", &mut rk, |_| {});
    let mut dp = aloft::sim::Simulation::new(support::with_dopri("03", 1e-10)).unwrap();
    check_run("Dormand-Prince, case 03", &mut dp, |_| {});
    // The F-16 with its control law's states, the case's timed events, an input set between
    // steps by name, external loads, the observation, and a stop condition on a model output.
    let mut v: serde_json::Value = serde_json::from_str(aloft::cases::json("13p2").unwrap()).unwrap();
    v["stop"] = serde_json::json!({"when": [{"channel": "powerLeverAngle_pct", "above": 99}]});
    let scenario = aloft::scenario::Scenario::from_value(&v, &models).unwrap();
    let mut f16 = aloft::sim::Simulation::new(scenario).unwrap();
    f16.set_observation(&["elevatorDeflection_deg".into()]).unwrap();
    let obs = std::cell::RefCell::new(vec![0.0; f16.observation_len()]);
    check_run("F-16, case 13p2", &mut f16, |sim| {
        let t = sim.time();
        sim.set_input("pilotControl_lat", if t > 10.0 { 0.01 } else { 0.0 })
            .unwrap();
        let push = aloft::sim::Disturbance {
            moment: aloft::math::DVec3::new(if t > 12.0 { 10.0 } else { 0.0 }, 0.0, 0.0),
            ..aloft::sim::Disturbance::default()
        };
        sim.set_disturbance(push).unwrap();
        sim.observe(&mut obs.borrow_mut()).unwrap();
    });
}
