//! What the rviz2 markers cost. The tick loop pays `MarkerFeed::after_tick`: a modulo on
//! most ticks, and on a marker tick (5 Hz of a 100 Hz loop: 1 tick in 20) a copy of the
//! state, the step output and the wave field (the default scenario's 500 components)
//! handed to the marker thread. The marker thread pays one frame: the 25 x 25 sea grid
//! (625 elevations), the arrows, labels and the track.
//!   cargo bench --bench markers
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use vessel_sim::config::ros::FrameConvention;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::ros::frames::Frames;
use vessel_sim::io::ros::host::SimHost;
use vessel_sim::io::ros::markers::{MarkerFeed, Scene, Track};
use vessel_sim::io::ros::messages::Time;
use vessel_sim::io::ros::node::FrameIds;
use vessel_sim::io::ros::sim_host::ScenarioHost;
use vessel_sim::model::simulator::Commands;

fn host() -> ScenarioHost {
    let mut h = ScenarioHost::new(Scenario::embedded_default().unwrap()).unwrap();
    let n = h.thrusters().len();
    let c = Commands {
        thruster_speed: vec![80.0; n],
        thruster_angle_rad: vec![0.0; n],
        ..Default::default()
    };
    let set = vec![true; n];
    // In the default sea at full strength (ramped in over 10 s).
    for _ in 0..1500 {
        h.step(&c, &set, &set, &[]).unwrap();
    }
    h
}

fn bench(c: &mut Criterion) {
    let h = host();
    // No wall-rate limit, so that every marker tick hands a snapshot over.
    let (mut feed, rx) = MarkerFeed::new(20, f64::INFINITY);
    let drain = std::thread::spawn(move || {
        let mut last = None;
        while let Ok(s) = rx.recv() {
            last = Some(s);
        }
        last
    });
    let mut tick = 0u64; // multiples of 20: marker ticks
    c.bench_function("after_tick, not a marker tick", |b| {
        b.iter(|| {
            tick += 20;
            feed.after_tick(black_box(&h), black_box(tick + 1), Time::default())
        })
    });
    c.bench_function("after_tick, marker tick (snapshot handed over)", |b| {
        b.iter(|| {
            tick += 20;
            feed.after_tick(black_box(&h), black_box(tick), Time::default())
        })
    });
    drop(feed);
    let snapshot = *drain.join().unwrap().expect("a snapshot");
    let scene = Scene::new(
        h.vessel_config(),
        Frames::new(FrameConvention::EnuFlu),
        FrameIds {
            world: "world".into(),
            body: "base_link".into(),
            world_companion: "world_ned".into(),
            body_companion: "base_link_frd".into(),
            prefix: String::new(),
        },
        h.thrusters(),
    );
    let mut track = Track::default();
    c.bench_function("one marker frame (marker thread)", |b| {
        b.iter(|| black_box(scene.frame(black_box(&snapshot), &mut track)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
