//! `WaveLoadModel::evaluate` allocates nothing (the step must not allocate).

mod rao_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use rao_support::repo_config;
use vessel_sim::config::rao_files::read_mss_json;
use vessel_sim::model::environment::wave_loads::WaveLoadModel;
use vessel_sim::model::environment::waves::WaveComponent;
use vessel_sim::model::Vector6;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only this thread's allocations count: the test harness allocates on its own threads.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluate_does_not_allocate() {
    let raos = Arc::new(read_mss_json(&repo_config().join("raos/supply_mss_vessel.json")).unwrap());
    let comps: Vec<WaveComponent> = (0..100)
        .map(|i| {
            let omega = 0.3 + 0.015 * i as f64;
            WaveComponent {
                omega_rad_s: omega,
                amplitude_m: 0.2,
                direction_to_rad: 0.3 * (i % 4) as f64,
                wavenumber_rad_m: omega * omega / 9.81,
                phase_rad: 0.1 * i as f64,
            }
        })
        .collect();
    let mut model = WaveLoadModel::new(raos, &comps);
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut sum = 0.0;
    for i in 0..1000 {
        let t = 0.1 * i as f64;
        let eta = Vector6::new(2.0 * t, 0.0, 0.0, 0.0, 0.0, 0.01 * t);
        let l = model.evaluate(&comps, t, &eta, &Vector6::zeros());
        sum += l.first_order[2] + l.drift[0];
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    // The counter does see this thread's allocations.
    let probe = std::hint::black_box(Box::new(sum));
    let after_probe = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(false));
    assert!(after_probe > after && *probe == sum);
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "evaluate allocated");
}
