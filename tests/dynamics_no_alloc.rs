//! A step allocates nothing: counted by a global allocator around 10,000 steps of each
//! catalogue vessel (thrusters, tau, current, quaternion attitude, masked C_A).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::{Vector3, Vector6};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_do_not_allocate() {
    for name in ["otter", "remus100", "supply"] {
        let v = VesselConfig::from_catalogue(name).unwrap().unwrap();
        let n = v.thrusters.len();
        let n_fins = v.fins.len();
        let mut sim = Simulator::new(
            v.vessel,
            v.thrusters,
            Environment::calm(),
            State::at_rest(),
            0.01,
        )
        .with_fins(v.fins);
        let c = Commands {
            tau_body: Vector6::new(1.0, 0.5, 0.0, 0.0, 0.0, 0.2),
            thruster_speed: vec![20.0; n],
            thruster_angle_rad: vec![0.0; n],
            fin_angle_rad: vec![0.1; n_fins],
        };
        let sample = EnvironmentSample {
            current_ned_mps: Vector3::new(0.2, 0.1, 0.0),
            ..Default::default()
        };
        sim.step(&c).unwrap();
        let before = ALLOCS.load(Ordering::SeqCst);
        for k in 0..10_000 {
            if k % 2 == 0 {
                sim.step(&c).unwrap();
            } else {
                sim.step_with_sample(&c, sample.clone()).unwrap();
            }
        }
        let after = ALLOCS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in 10,000 steps",
            after - before
        );
    }
}
