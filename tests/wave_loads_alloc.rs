//! `WaveLoadModel::evaluate` allocates nothing (the step must not allocate).

mod alloc_support;
mod rao_support;

use std::sync::Arc;

use alloc_support::count_allocations;
use rao_support::repo_config;
use vessel_sim::config::rao_files::read_mss_json;
use vessel_sim::model::environment::wave_loads::WaveLoadModel;
use vessel_sim::model::environment::waves::WaveComponent;
use vessel_sim::model::Vector6;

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
    let (sum, n) = count_allocations(|| {
        let mut sum = 0.0;
        for i in 0..1000 {
            let t = 0.1 * i as f64;
            let eta = Vector6::new(2.0 * t, 0.0, 0.0, 0.0, 0.0, 0.01 * t);
            let l = model.evaluate(&comps, t, &eta, &Vector6::zeros());
            sum += l.first_order[2] + l.drift[0];
        }
        sum
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "evaluate allocated {n} times");
}
