//! First-order + Newman drift wave loads: 200 components x 6 DOF per evaluation, on the
//! supply vessel's MSS table (36 x 36) and the Otter's Froude-Krylov table (100 x 72);
//! and the default scenario's sea (500 components: 100 frequencies x 5 directions) on the
//! Otter's pontoons, as the node evaluates it every tick.
//! Throughput is reported in evaluations per second ("elem/s").

use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vessel_sim::config::rao_files::read_mss_json;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::environment::rao::froude_krylov::{froude_krylov_raos, BoxPontoon};
use vessel_sim::model::environment::rao::VesselRaos;
use vessel_sim::model::environment::wave_loads::WaveLoadModel;
use vessel_sim::model::environment::waves::WaveComponent;
use vessel_sim::model::rng::Rng;
use vessel_sim::model::Vector6;

/// 40 frequencies x 5 directions (or 200 random directions), random frequencies and phases.
fn components(random_directions: bool) -> Vec<WaveComponent> {
    let mut rng = Rng::new(1);
    let mut out = Vec::with_capacity(200);
    for i in 0..40 {
        for m in 0..5 {
            let omega = 0.3 + 0.04 * (i as f64 + rng.uniform());
            out.push(WaveComponent {
                omega_rad_s: omega,
                amplitude_m: 0.1,
                direction_to_rad: if random_directions {
                    rng.uniform_in(0.0, 2.0 * PI)
                } else {
                    PI + 0.4 * (m as f64 - 2.0)
                },
                wavenumber_rad_m: omega * omega / 9.81,
                phase_rad: rng.uniform_in(0.0, 2.0 * PI),
            });
        }
    }
    out
}

fn bench_table(c: &mut Criterion, name: &str, raos: Arc<VesselRaos>, random_directions: bool) {
    bench_components(c, name, raos, components(random_directions));
}

fn bench_components(
    c: &mut Criterion,
    name: &str,
    raos: Arc<VesselRaos>,
    comps: Vec<WaveComponent>,
) {
    let mut model = WaveLoadModel::new(raos, &comps);
    let mut group = c.benchmark_group("wave_loads");
    group.throughput(Throughput::Elements(1));
    let mut t = 0.0;
    group.bench_function(name, |b| {
        b.iter(|| {
            t += 0.05;
            // A craft sailing and yawing: the heading interpolation changes every call.
            let eta = Vector6::new(3.0 * t, 0.5 * t, 0.0, 0.0, 0.0, 0.3 * (0.01 * t).sin());
            black_box(model.evaluate(&comps, black_box(t), &eta, &Vector6::zeros()))
        })
    });
    group.finish();
}

fn wave_loads(c: &mut Criterion) {
    let supply = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/raos/supply_mss_vessel.json");
    let supply = Arc::new(read_mss_json(&supply).unwrap());
    bench_table(
        c,
        "supply_200_components_first_order_and_drift",
        supply.clone(),
        false,
    );
    bench_table(c, "supply_200_components_200_directions", supply, true);
    let p = |y| BoxPontoon {
        length_m: 2.0,
        beam_m: 0.1875,
        draft_m: 0.104,
        x_m: -0.2,
        y_m: y,
    };
    let freqs: Vec<f64> = (0..100).map(|i| 0.1 + 0.1 * i as f64).collect();
    let otter = froude_krylov_raos(&[p(-0.395), p(0.395)], &freqs, 72, 1025.0, 9.81).unwrap();
    bench_table(
        c,
        "otter_fk_200_components_first_order",
        Arc::new(otter),
        false,
    );
}

fn default_sea(c: &mut Criterion) {
    let scenario = Scenario::embedded_default().unwrap();
    let env = scenario.build_environment(&scenario.environment).unwrap();
    let comps = env.waves().unwrap().field.components().to_vec();
    assert_eq!(comps.len(), 500);
    bench_components(
        c,
        "otter_consistent_default_sea_500_components",
        scenario.raos().expect("the Otter's pontoons"),
        comps,
    );
}

/// The elevation at a moving point in the default sea: `WaveField::elevation` against the
/// libm-cos sum it replaced (reproduced here), for the before/after figures.
fn elevation(c: &mut Criterion) {
    let scenario = Scenario::embedded_default().unwrap();
    let env = scenario.build_environment(&scenario.environment).unwrap();
    let field = env.waves().unwrap().field.clone();
    let comps = field.components().to_vec();
    let mut group = c.benchmark_group("elevation");
    group.throughput(Throughput::Elements(1));
    let mut t = 0.0;
    group.bench_function("default_sea_500_components", |b| {
        b.iter(|| {
            t += 0.01;
            black_box(field.elevation(black_box(t), 2.0 * t, 0.3 * t))
        })
    });
    let kn: Vec<f64> = comps
        .iter()
        .map(|c| c.wavenumber_rad_m * c.direction_to_rad.cos())
        .collect();
    let ke: Vec<f64> = comps
        .iter()
        .map(|c| c.wavenumber_rad_m * c.direction_to_rad.sin())
        .collect();
    group.bench_function("default_sea_500_components_libm_cos_as_before", |b| {
        b.iter(|| {
            t += 0.01;
            let (north, east) = (2.0 * t, 0.3 * t);
            let time_s = black_box(t);
            let mut zeta = 0.0;
            for ((c, kn), ke) in comps.iter().zip(&kn).zip(&ke) {
                let theta = c.omega_rad_s * time_s - (kn * north + ke * east) + c.phase_rad;
                zeta += c.amplitude_m * theta.cos();
            }
            black_box(zeta)
        })
    });
    group.finish();
}

criterion_group!(benches, wave_loads, default_sea, elevation);
criterion_main!(benches);
