//! `Simulator::step` does not allocate (a counting global allocator watches it).
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::OneLink;
use common::sim::{motor, quintic};
use robot_energy::Drive;
use robot_energy::simulate::{Command, FnReference, SimConfig, Simulator};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test's own thread is watched: the test harness allocates on its threads too.
    static WATCHED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if WATCHED.with(|w| w.get()) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_does_not_allocate() {
    let robot = OneLink::swinging(
        4.0,
        0.3,
        0.05,
        Drive {
            gear_ratio: 80.0,
            gear_efficiency: 0.9,
            gear_efficiency_backward: 0.9,
            inverter: None,
            motor: motor(),
        },
        Some(560.0),
    );
    let reference = FnReference {
        dof: 1,
        duration: 0.2,
        f: |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            (q[0], qd[0], qdd[0]) = quintic(0.0, 0.5, 0.2, t);
        },
    };
    // With and without the trace: its buffers are reserved up front.
    for decimation in [0, 7] {
        let config = SimConfig {
            decimation,
            ..SimConfig::default()
        };
        let mut sim = Simulator::new(&robot, Command::Track(&reference), &config).unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        WATCHED.with(|w| w.set(true));
        let mut steps = 0;
        while !sim.done() {
            sim.step().unwrap();
            steps += 1;
        }
        WATCHED.with(|w| w.set(false));
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert!(steps > 100);
        assert_eq!(
            after - before,
            0,
            "{} allocations in {steps} steps",
            after - before
        );
        let res = sim.finish().unwrap();
        assert!(res.feasible);
    }
}

/// The same with the generated KR 5 arc model: a thousand steps of its default motion.
#[test]
fn stepping_the_generated_kr5_does_not_allocate() {
    use robot_energy::sweep::joint_limits;
    use robot_energy::trajectory::{Profile, Trajectory};
    let shipped = robot_generated::find("kr5_arc").expect("kr5_arc is shipped");
    let robot = robot_spec::load_str(shipped.yaml, shipped.file).unwrap();
    let (a, b) = (
        &robot.pose("start").unwrap().q,
        &robot.pose("goal").unwrap().q,
    );
    let model = shipped.model;
    let tr = Trajectory::ptp(a, b, 1.5, Profile::trapezoid(0.25), &joint_limits(model)).unwrap();
    let mut sim = Simulator::new(model, Command::Track(&tr), &SimConfig::default()).unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    WATCHED.with(|w| w.set(true));
    for _ in 0..1000 {
        sim.step().unwrap();
    }
    WATCHED.with(|w| w.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(
        after - before,
        0,
        "{} allocations in 1000 steps",
        after - before
    );
}
