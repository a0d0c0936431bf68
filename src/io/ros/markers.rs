//! rviz2 / Foxglove markers (visualization_msgs/msg/MarkerArray), built on a thread of
//! their own from snapshots the tick loop hands over at `ros.markers_rate_hz` (simulation
//! time, at most 10 per wall second): the tick thread only copies a state and, on a marker
//! tick, the wave field; the surface is evaluated here.
//!
//! Topics (relative to the node's namespace), marker namespaces `<prefix><name>` so that
//! several vessels in one tf tree and one rviz2 display never collide:
//! - `markers/sea`: the sea surface around the craft, a TRIANGLE_LIST over a square grid
//!   centred where the last environment sample read the elevation, heights in the world
//!   frame (up in ENU, down in NED) and vertex colours by elevation (dark blue troughs to
//!   white crests at +-2 standard deviations of the sea). The grid's centre vertex is
//!   `environment/wave_elevation` of the same tick.
//! - `markers/loads`: one ARROW per thruster along its thrust in the thruster's frame
//!   (half the hull length at the largest thrust any thruster can give; astern points
//!   back), and one ARROW from CO per environment force (wind, waves, drift, current and
//!   their sum, body frame, half the hull length at all thrusters' largest thrust
//!   together: what the actuators must hold), each with a TEXT_VIEW_FACING label in N.
//! - `markers/environment`: the wind (one hull length per 10 m/s, drawn a quarter hull
//!   length above the water) and the current (one hull length per 1 m/s) at the craft, as
//!   the air and water move, world frame.
//! - `markers/track`: the craft's path so far, a LINE_STRIP of its position at each of the
//!   last `TRACK_POINTS` marker ticks (also those whose frame was skipped), world frame.

use std::collections::VecDeque;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use ros2_client::{Message, Node, Publisher, QosProfile};
use serde::{Deserialize, Serialize};

use super::frames::Frames;
use super::host::{SimHost, ThrusterInfo, WaveSurface};
use super::messages::{Header, Point, Pose, RosMsg, Time, Vector3};
use super::plan::FrameIds;
use super::robot_description::{hull, hull_length_m};
use super::topics::Names;
use crate::config::ros::FrameConvention;
use crate::config::vessel::VesselConfig;
use crate::model::environment::waves::WaveField;
use crate::model::simulator::{State, StepOutput};
use crate::model::Vector3 as V3;

macro_rules! viz_msg {
    ($pkg:literal, $ty:ident) => {
        impl Message for $ty {}
        impl RosMsg for $ty {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = stringify!($ty);
        }
    };
}

/// builtin_interfaces/msg/Duration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Duration32 {
    pub sec: i32,
    pub nanosec: u32,
}

/// std_msgs/msg/ColorRGBA.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRGBA {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

/// sensor_msgs/msg/CompressedImage (a marker's texture; always empty here).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    pub header: Header,
    pub format: String,
    pub data: Vec<u8>,
}

/// visualization_msgs/msg/UVCoordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UvCoordinate {
    pub u: f32,
    pub v: f32,
}

/// visualization_msgs/msg/MeshFile.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshFile {
    pub filename: String,
    pub data: Vec<u8>,
}

/// visualization_msgs/msg/Marker (the same fields in Humble, Jazzy and Kilted).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    pub header: Header,
    pub ns: String,
    pub id: i32,
    pub type_: i32,
    pub action: i32,
    pub pose: Pose,
    pub scale: Vector3,
    pub color: ColorRGBA,
    pub lifetime: Duration32,
    pub frame_locked: bool,
    pub points: Vec<Point>,
    pub colors: Vec<ColorRGBA>,
    pub texture_resource: String,
    pub texture: CompressedImage,
    pub uv_coordinates: Vec<UvCoordinate>,
    pub text: String,
    pub mesh_resource: String,
    pub mesh_file: MeshFile,
    pub mesh_use_embedded_materials: bool,
}

/// visualization_msgs/msg/MarkerArray.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MarkerArray {
    pub markers: Vec<Marker>,
}
viz_msg!("visualization_msgs", MarkerArray);

pub const ARROW: i32 = 0;
pub const LINE_STRIP: i32 = 4;
pub const TEXT_VIEW_FACING: i32 = 9;
pub const TRIANGLE_LIST: i32 = 11;
pub const ADD: i32 = 0;

/// Grid cells per side of the sea patch (an even number: a vertex sits at the centre).
pub const SEA_CELLS: usize = 24;
/// Points kept in the track.
pub const TRACK_POINTS: usize = 2000;
/// Snapshots per wall second at most (as fast as possible, lockstep).
const MAX_WALL_RATE_HZ: f64 = 10.0;

/// The sea as the last environment sample read it, owned.
#[derive(Clone, Debug)]
pub struct Sea {
    pub field: WaveField,
    pub ramp: f64,
    pub time_s: f64,
    pub north_m: f64,
    pub east_m: f64,
}

/// What one marker frame is built from.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub stamp: Time,
    pub state: State,
    pub output: StepOutput,
    pub sea: Option<Sea>,
    /// The craft's positions (NED north, east; z = 0) at each marker tick since the last
    /// snapshot handed over, this one's last: the track keeps every marker tick even when
    /// frames are skipped (wall-rate limit, a busy marker thread).
    pub track: Vec<V3>,
    /// The world was reset since the last snapshot handed over: the track starts again
    /// from `track`.
    pub restart_track: bool,
}

/// The scales and names a frame needs, fixed for a run.
#[derive(Clone, Debug)]
pub struct Scene {
    pub frames: Frames,
    pub ids: FrameIds,
    pub thrusters: Vec<ThrusterInfo>,
    /// Hull length overall, m.
    pub length_m: f64,
    /// The largest thrust any thruster gives, N (> 0).
    pub thrust_ref_n: f64,
    /// All thrusters' largest thrust together, N (> 0).
    pub force_ref_n: f64,
}

impl Scene {
    pub fn new(
        vessel: Option<&VesselConfig>,
        frames: Frames,
        ids: FrameIds,
        thrusters: Vec<ThrusterInfo>,
    ) -> Self {
        let length_m = vessel.map(|v| hull_length_m(&hull(v))).unwrap_or(1.0);
        let thrust_ref_n = thrusters.iter().fold(0.0f64, |m, t| m.max(t.max_thrust_n));
        let force_ref_n: f64 = thrusters.iter().map(|t| t.max_thrust_n).sum();
        // A craft without thrusters: the loads' scale is its weight's thousandth.
        let fallback = vessel
            .map(|v| 1e-3 * v.rigid_body.mass_kg * v.gravity_mps2)
            .unwrap_or(1.0)
            .max(1e-9);
        Self {
            frames,
            ids,
            thrusters,
            length_m,
            thrust_ref_n: if thrust_ref_n > 0.0 {
                thrust_ref_n
            } else {
                fallback
            },
            force_ref_n: if force_ref_n > 0.0 {
                force_ref_n
            } else {
                fallback
            },
        }
    }

    fn ns(&self, name: &str) -> String {
        format!("{}{name}", self.ids.prefix)
    }

    fn marker(&self, stamp: Time, frame: &str, name: &str, id: i32, type_: i32) -> Marker {
        Marker {
            header: Header {
                stamp,
                frame_id: frame.to_string(),
            },
            ns: self.ns(name),
            id,
            type_,
            action: ADD,
            scale: Vector3::new(1.0, 1.0, 1.0),
            color: ColorRGBA {
                r: 1.0,
                g: 1.0,
                b: 1.0,
                a: 1.0,
            },
            ..Marker::default()
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn arrow(
        &self,
        stamp: Time,
        frame: &str,
        name: &str,
        id: i32,
        from: Vector3,
        to: Vector3,
        color: ColorRGBA,
    ) -> Marker {
        let l = self.length_m;
        Marker {
            points: vec![point(from), point(to)],
            // Shaft diameter, head diameter, head length.
            scale: Vector3::new(0.02 * l, 0.05 * l, 0.08 * l),
            color,
            ..self.marker(stamp, frame, name, id, ARROW)
        }
    }

    fn up(&self) -> f64 {
        if self.frames.convention == FrameConvention::EnuFlu {
            1.0
        } else {
            -1.0
        }
    }

    /// The sea patch: half-width, m, from the hull and the sea's longest energetic wave.
    pub fn sea_half_width_m(&self, field: &WaveField) -> f64 {
        let dominant = field
            .components()
            .iter()
            .max_by(|a, b| a.amplitude_m.total_cmp(&b.amplitude_m))
            .filter(|c| c.wavenumber_rad_m > 0.0)
            .map(|c| 2.0 * std::f64::consts::PI / c.wavenumber_rad_m)
            .unwrap_or(0.0);
        (2.0 * self.length_m)
            .max(0.75 * dominant)
            .clamp(5.0, 1000.0)
    }

    /// `markers/sea`.
    pub fn sea(&self, s: &Snapshot) -> MarkerArray {
        let n = SEA_CELLS;
        let (north0, east0, half, sigma) = match &s.sea {
            Some(sea) => (
                sea.north_m,
                sea.east_m,
                self.sea_half_width_m(&sea.field),
                sea.ramp * sea.field.variance_m2().sqrt(),
            ),
            None => (
                s.state.eta[0],
                s.state.eta[1],
                (2.0 * self.length_m).clamp(5.0, 1000.0),
                0.0,
            ),
        };
        let d = 2.0 * half / n as f64;
        let up = self.up();
        // Vertex (i, j): north0 + (i - n/2) d, east0 + (j - n/2) d.
        let offset = |i: usize| (i as f64 - (n / 2) as f64) * d;
        let zeta = match &s.sea {
            Some(sea) => sea_grid(sea, n, d),
            None => vec![0.0; (n + 1) * (n + 1)],
        };
        let mut grid = Vec::with_capacity((n + 1) * (n + 1));
        for i in 0..=n {
            for j in 0..=n {
                let (north, east) = (north0 + offset(i), east0 + offset(j));
                let z = zeta[i * (n + 1) + j];
                let mut p = point(self.frames.world_vec(&V3::new(north, east, 0.0)));
                p.z = up * z;
                grid.push((p, sea_colour(z, sigma)));
            }
        }
        let mut m = self.marker(s.stamp, &self.ids.world, "sea", 0, TRIANGLE_LIST);
        m.points.reserve(6 * n * n);
        m.colors.reserve(6 * n * n);
        let at = |i: usize, j: usize| i * (n + 1) + j;
        for i in 0..n {
            for j in 0..n {
                for k in [
                    at(i, j),
                    at(i + 1, j),
                    at(i + 1, j + 1),
                    at(i, j),
                    at(i + 1, j + 1),
                    at(i, j + 1),
                ] {
                    m.points.push(grid[k].0);
                    m.colors.push(grid[k].1);
                }
            }
        }
        MarkerArray { markers: vec![m] }
    }

    /// `markers/loads`.
    pub fn loads(&self, s: &Snapshot) -> MarkerArray {
        let l = self.length_m;
        let suffix = if self.frames.convention == FrameConvention::EnuFlu {
            ""
        } else {
            "_frd"
        };
        let mut markers = Vec::new();
        let dark = ColorRGBA {
            r: 0.9,
            g: 0.2,
            b: 0.1,
            a: 1.0,
        };
        for (i, (t, st)) in self.thrusters.iter().zip(&s.state.thrusters).enumerate() {
            let frame = format!("{}thruster_{}{}", self.ids.prefix, t.name, suffix);
            let len = 0.5 * l * st.thrust_n / self.thrust_ref_n;
            markers.push(self.arrow(
                s.stamp,
                &frame,
                "thrust",
                i as i32,
                Vector3::default(),
                Vector3::new(len, 0.0, 0.0),
                dark,
            ));
        }
        let lo = &s.output.loads;
        let rgba = |r, g, b| ColorRGBA { r, g, b, a: 0.9 };
        for (i, (name, six, colour)) in [
            ("wind", &lo.wind, rgba(0.8, 0.8, 0.8)),
            ("waves", &lo.waves, rgba(0.1, 0.4, 1.0)),
            ("drift", &lo.drift, rgba(0.6, 0.2, 0.8)),
            ("current", &lo.current, rgba(0.1, 0.8, 0.3)),
            ("environment", &lo.environment, rgba(1.0, 0.1, 0.1)),
        ]
        .into_iter()
        .enumerate()
        {
            let f = V3::new(six[0], six[1], six[2]);
            let tip = self.frames.body_vec(&(f * (0.5 * l / self.force_ref_n)));
            let body = &self.ids.body;
            markers.push(self.arrow(
                s.stamp,
                body,
                "wrench",
                i as i32,
                Vector3::default(),
                tip,
                colour,
            ));
            let mut text = self.marker(s.stamp, body, "wrench_label", i as i32, TEXT_VIEW_FACING);
            text.pose.position = point(tip);
            text.pose.position.z += self.up() * 0.05 * l;
            text.scale.z = 0.06 * l;
            text.color = colour;
            text.text = format!("{name} {:.0} N", f.norm());
            markers.push(text);
        }
        MarkerArray { markers }
    }

    /// `markers/environment`.
    pub fn environment(&self, s: &Snapshot) -> MarkerArray {
        let l = self.length_m;
        let e = &s.output.environment;
        let at = V3::new(s.state.eta[0], s.state.eta[1], 0.0);
        let lift = V3::new(0.0, 0.0, -0.25 * l); // NED: up is -z
        let world = &self.ids.world;
        let w = self.frames.world_vec(&(at + lift));
        let wt = self
            .frames
            .world_vec(&(at + lift + e.wind_ned_mps * (l / 10.0)));
        let c = self.frames.world_vec(&at);
        let ct = self.frames.world_vec(&(at + e.current_ned_mps * l));
        MarkerArray {
            markers: vec![
                self.arrow(
                    s.stamp,
                    world,
                    "wind",
                    0,
                    w,
                    wt,
                    ColorRGBA {
                        r: 0.9,
                        g: 0.9,
                        b: 0.9,
                        a: 0.9,
                    },
                ),
                self.arrow(
                    s.stamp,
                    world,
                    "current",
                    0,
                    c,
                    ct,
                    ColorRGBA {
                        r: 0.0,
                        g: 0.9,
                        b: 0.8,
                        a: 0.9,
                    },
                ),
            ],
        }
    }

    /// `markers/track` from the positions kept so far (world frame, NED in).
    pub fn track(&self, stamp: Time, ned: &VecDeque<V3>) -> MarkerArray {
        let mut m = self.marker(stamp, &self.ids.world, "track", 0, LINE_STRIP);
        m.scale = Vector3::new(0.02 * self.length_m, 0.0, 0.0);
        m.color = ColorRGBA {
            r: 1.0,
            g: 0.9,
            b: 0.0,
            a: 1.0,
        };
        m.points = ned
            .iter()
            .map(|p| point(self.frames.world_vec(p)))
            .collect();
        MarkerArray { markers: vec![m] }
    }
}

/// The elevation (m, up) at the (n + 1)^2 vertices (i, j) of a grid of spacing `d` centred on
/// the sample point, row i north, column j east: zeta = ramp sum_k A_k cos(theta_k), theta_k
/// as `WaveField::elevation` forms it. Separated per axis, e^{i theta} = e^{i theta_k(centre)}
/// e^{-i kn dN} e^{-i ke dE}: 2 (n + 1) K sine-cosine pairs and (n + 1)^2 K multiply-adds
/// instead of (n + 1)^2 K cosines (the default sea: 500 components, 625 vertices).
fn sea_grid(sea: &Sea, n: usize, d: f64) -> Vec<f64> {
    let comps = sea.field.components();
    let k = comps.len();
    let offset = |i: usize| (i as f64 - (n / 2) as f64) * d;
    // Per component: A e^{i theta} at the centre, and the per-vertex factors along N and E.
    let mut centre = Vec::with_capacity(k);
    let mut along_n = vec![(0.0, 0.0); (n + 1) * k];
    let mut along_e = vec![(0.0, 0.0); (n + 1) * k];
    for (c_i, c) in comps.iter().enumerate() {
        let (sin_chi, cos_chi) = c.direction_to_rad.sin_cos();
        let (kn, ke) = (c.wavenumber_rad_m * cos_chi, c.wavenumber_rad_m * sin_chi);
        let theta = c.omega_rad_s * sea.time_s - (kn * sea.north_m + ke * sea.east_m) + c.phase_rad;
        let (s, co) = theta.sin_cos();
        centre.push((c.amplitude_m * co, c.amplitude_m * s));
        for i in 0..=n {
            let (s, co) = (-kn * offset(i)).sin_cos();
            along_n[i * k + c_i] = (co, s);
            let (s, co) = (-ke * offset(i)).sin_cos();
            along_e[i * k + c_i] = (co, s);
        }
    }
    let mut row = vec![(0.0, 0.0); k];
    let mut out = Vec::with_capacity((n + 1) * (n + 1));
    for i in 0..=n {
        for (c_i, r) in row.iter_mut().enumerate() {
            let (a, b) = centre[c_i];
            let (x, y) = along_n[i * k + c_i];
            *r = (a * x - b * y, a * y + b * x);
        }
        for j in 0..=n {
            let e = &along_e[j * k..(j + 1) * k];
            let z: f64 = row.iter().zip(e).map(|(r, e)| r.0 * e.0 - r.1 * e.1).sum();
            out.push(sea.ramp * z);
        }
    }
    out
}

fn point(v: Vector3) -> Point {
    Point {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

/// Dark blue at -2 sigma to white at +2 sigma.
fn sea_colour(zeta: f64, sigma: f64) -> ColorRGBA {
    let s = if sigma > 0.0 {
        (0.5 + zeta / (4.0 * sigma)).clamp(0.0, 1.0) as f32
    } else {
        0.5
    };
    ColorRGBA {
        r: 0.05 + 0.9 * s,
        g: 0.2 + 0.75 * s,
        b: 0.5 + 0.5 * s,
        a: 0.85,
    }
}

/// The marker topics' publishers, owned by the marker thread.
pub struct MarkerPubs {
    sea: Publisher<MarkerArray>,
    loads: Publisher<MarkerArray>,
    environment: Publisher<MarkerArray>,
    track: Publisher<MarkerArray>,
}

/// The tick loop's side: hands a snapshot over on marker ticks, never waits.
pub struct MarkerFeed {
    tx: mpsc::SyncSender<Box<Snapshot>>,
    every_ticks: u64,
    min_wall_interval: Duration,
    last_wall: Option<Instant>,
    /// Track points not yet handed over.
    pending: Vec<V3>,
    /// A reset not yet handed over.
    restart_track: bool,
}

impl MarkerFeed {
    /// A feed that hands a snapshot over every `every_ticks` ticks, at most
    /// `max_wall_rate_hz` a wall second, and the receiving end (capacity one: a frame
    /// still being built makes the next one be skipped).
    pub fn new(every_ticks: u64, max_wall_rate_hz: f64) -> (Self, mpsc::Receiver<Box<Snapshot>>) {
        let (tx, rx) = mpsc::sync_channel(1);
        (
            Self {
                tx,
                every_ticks: every_ticks.max(1),
                min_wall_interval: Duration::from_secs_f64(1.0 / max_wall_rate_hz),
                last_wall: None,
                pending: Vec::with_capacity(16),
                restart_track: false,
            },
            rx,
        )
    }

    /// The world was reset: the track drawn so far ends, the next frame's starts afresh.
    pub fn reset(&mut self) {
        self.pending.clear();
        self.restart_track = true;
    }

    /// After tick `tick` (stamped `stamp`): on a marker tick, copy what the frame needs.
    pub fn after_tick(&mut self, host: &dyn SimHost, tick: u64, stamp: Time) {
        self.after_tick_of(
            host.state(),
            host.output(),
            host.wave_surface(),
            tick,
            stamp,
        );
    }

    /// `after_tick` for one craft of a world: its state, the step's output, its sea.
    pub fn after_tick_of(
        &mut self,
        state: &State,
        output: &StepOutput,
        wave_surface: Option<WaveSurface<'_>>,
        tick: u64,
        stamp: Time,
    ) {
        if !tick.is_multiple_of(self.every_ticks) {
            return;
        }
        if self.pending.len() == TRACK_POINTS {
            self.pending.remove(0);
        }
        let eta = &state.eta;
        self.pending.push(V3::new(eta[0], eta[1], 0.0));
        let now = Instant::now();
        if self
            .last_wall
            .is_some_and(|t| now.duration_since(t) < self.min_wall_interval)
        {
            return;
        }
        self.last_wall = Some(now);
        let snapshot = Box::new(Snapshot {
            stamp,
            state: state.clone(),
            output: output.clone(),
            sea: wave_surface.map(|w| Sea {
                field: w.field.clone(),
                ramp: w.ramp,
                time_s: w.time_s,
                north_m: w.north_m,
                east_m: w.east_m,
            }),
            track: std::mem::replace(&mut self.pending, Vec::with_capacity(16)),
            restart_track: std::mem::take(&mut self.restart_track),
        });
        // A busy marker thread skips this frame (its track points wait for the next): the
        // loop never waits for it.
        if let Err(e) = self.tx.try_send(snapshot) {
            let s = match e {
                mpsc::TrySendError::Full(s) | mpsc::TrySendError::Disconnected(s) => s,
            };
            self.pending = s.track;
            self.restart_track |= s.restart_track;
        }
    }
}

/// Builds and publishes frames until the feed is dropped; hands the publishers back so
/// that the caller decides when they go.
fn run(scene: Scene, pubs: MarkerPubs, rx: mpsc::Receiver<Box<Snapshot>>) -> MarkerPubs {
    let mut track = Track::default();
    while let Ok(s) = rx.recv() {
        let [sea, loads, environment, track] = scene.frame(&s, &mut track);
        let _ = pubs.sea.publish(sea);
        let _ = pubs.loads.publish(loads);
        let _ = pubs.environment.publish(environment);
        let _ = pubs.track.publish(track);
    }
    pubs
}

/// The craft's positions so far (NED), the last `TRACK_POINTS`.
#[derive(Clone, Debug, Default)]
pub struct Track(VecDeque<V3>);

impl Scene {
    /// One frame: sea, loads, environment, track (the track grows by this snapshot).
    pub fn frame(&self, s: &Snapshot, track: &mut Track) -> [MarkerArray; 4] {
        if s.restart_track {
            track.0.clear();
        }
        for p in &s.track {
            if track.0.len() == TRACK_POINTS {
                track.0.pop_front();
            }
            track.0.push_back(*p);
        }
        [
            self.sea(s),
            self.loads(s),
            self.environment(s),
            self.track(s.stamp, &track.0),
        ]
    }
}

/// Create the marker topics and start their thread; None when `rate_hz` is 0.
#[allow(clippy::too_many_arguments)]
pub fn start(
    node: &mut Node,
    names: &Names,
    qos: &QosProfile,
    published: &mut Vec<String>,
    scene: Scene,
    rate_hz: f64,
    publish_rate_hz: f64,
    publish_every: u64,
) -> Result<Option<(MarkerFeed, std::thread::JoinHandle<MarkerPubs>)>, String> {
    if rate_hz <= 0.0 {
        return Ok(None);
    }
    let mut make = |name: &str| -> Result<Publisher<MarkerArray>, String> {
        let full = names.resolve(name);
        let topic =
            ros2_client::Name::parse(&full).map_err(|e| format!("bad topic name {full}: {e:?}"))?;
        let t = node
            .create_topic(&topic, MarkerArray::type_name(), qos)
            .map_err(|e| format!("topic {name}: {e:?}"))?;
        let p = node
            .create_publisher(&t, None)
            .map_err(|e| format!("publisher {name}: {e:?}"))?;
        published.push(full);
        Ok(p)
    };
    let pubs = MarkerPubs {
        sea: make("markers/sea")?,
        loads: make("markers/loads")?,
        environment: make("markers/environment")?,
        track: make("markers/track")?,
    };
    // Marker ticks are publishing ticks, so every frame has its state on the other topics.
    let per_publication = (publish_rate_hz / rate_hz).round().max(1.0) as u64;
    let (feed, rx) = MarkerFeed::new(publish_every * per_publication, MAX_WALL_RATE_HZ);
    let handle = std::thread::Builder::new()
        .name("sim-markers".into())
        .spawn(move || run(scene, pubs, rx))
        .map_err(|e| format!("marker thread: {e}"))?;
    Ok(Some((feed, handle)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::environment::waves::WaveComponent;
    use crate::model::Vector6;

    fn scene(convention: FrameConvention) -> Scene {
        Scene {
            frames: Frames::new(convention),
            ids: FrameIds {
                world: "world".into(),
                body: "otter/base_link".into(),
                world_companion: "world_ned".into(),
                body_companion: "otter/base_link_frd".into(),
                prefix: "otter/".into(),
            },
            thrusters: Vec::new(),
            length_m: 2.0,
            thrust_ref_n: 100.0,
            force_ref_n: 200.0,
        }
    }

    #[test]
    fn a_reset_starts_the_track_afresh() {
        let scene = scene(FrameConvention::NedFrd);
        let snap = |points: &[(f64, f64)], restart_track| Snapshot {
            stamp: Time::default(),
            state: State::new(Vector6::zeros(), Vector6::zeros()),
            output: StepOutput::default(),
            sea: None,
            track: points.iter().map(|&(n, e)| V3::new(n, e, 0.0)).collect(),
            restart_track,
        };
        let strip = |a: &MarkerArray| -> Vec<(f64, f64)> {
            a.markers[0].points.iter().map(|p| (p.x, p.y)).collect()
        };
        let mut track = Track::default();
        scene.frame(&snap(&[(0.0, 0.0), (1.0, 0.5)], false), &mut track);
        let [.., before] = scene.frame(&snap(&[(2.0, 1.0)], false), &mut track);
        assert_eq!(strip(&before), [(0.0, 0.0), (1.0, 0.5), (2.0, 1.0)]);
        let [.., after] = scene.frame(&snap(&[(0.0, 0.0), (0.1, 0.0)], true), &mut track);
        assert_eq!(strip(&after), [(0.0, 0.0), (0.1, 0.0)]);
    }

    #[test]
    fn sea_patch_is_the_regular_wave_written_out() {
        // A regular wave travelling toward 30 deg: zeta = A cos(w t - k (N cos chi + E sin chi) + eps).
        let (a, w, chi, eps) = (0.7, 0.9, 30f64.to_radians(), 0.4);
        let k = w * w / 9.81;
        let field = WaveField::from_components(vec![WaveComponent {
            omega_rad_s: w,
            amplitude_m: a,
            direction_to_rad: chi,
            wavenumber_rad_m: k,
            phase_rad: eps,
        }]);
        let mut state = State::new(Vector6::zeros(), Vector6::zeros());
        state.eta[0] = 3.0;
        state.eta[1] = -4.0;
        let snap = Snapshot {
            stamp: Time::default(),
            state,
            output: StepOutput::default(),
            sea: Some(Sea {
                field,
                ramp: 0.5,
                time_s: 12.5,
                north_m: 3.0,
                east_m: -4.0,
            }),
            track: Vec::new(),
            restart_track: false,
        };
        for convention in [FrameConvention::EnuFlu, FrameConvention::NedFrd] {
            let m = &scene(convention).sea(&snap).markers[0];
            assert_eq!(m.points.len(), 6 * SEA_CELLS * SEA_CELLS);
            assert_eq!(m.colors.len(), m.points.len());
            for p in &m.points {
                let (north, east, up) = match convention {
                    FrameConvention::EnuFlu => (p.y, p.x, p.z),
                    FrameConvention::NedFrd => (p.x, p.y, -p.z),
                };
                let zeta =
                    0.5 * a * (w * 12.5 - k * (north * chi.cos() + east * chi.sin()) + eps).cos();
                assert!((up - zeta).abs() < 1e-12, "{up} vs {zeta}");
            }
        }
    }

    #[test]
    fn sea_grid_equals_the_field_summed_at_each_vertex() {
        // A spread sea of 60 components: the separated sum is the direct one at every vertex.
        let comps: Vec<WaveComponent> = (0..60)
            .map(|i| {
                let w = 0.3 + 0.05 * i as f64;
                WaveComponent {
                    omega_rad_s: w,
                    amplitude_m: 0.02 + 0.01 * (i % 7) as f64,
                    direction_to_rad: 0.1 * i as f64,
                    wavenumber_rad_m: w * w / 9.81,
                    phase_rad: 1.3 * i as f64,
                }
            })
            .collect();
        let sea = Sea {
            field: WaveField::from_components(comps),
            ramp: 0.8,
            time_s: 3601.25,
            north_m: 120.0,
            east_m: -45.0,
        };
        let (n, d) = (SEA_CELLS, 3.5);
        let grid = sea_grid(&sea, n, d);
        for i in 0..=n {
            for j in 0..=n {
                let north = sea.north_m + (i as f64 - (n / 2) as f64) * d;
                let east = sea.east_m + (j as f64 - (n / 2) as f64) * d;
                let direct = sea.ramp * sea.field.elevation(sea.time_s, north, east);
                assert!((grid[i * (n + 1) + j] - direct).abs() < 1e-11, "{i} {j}");
            }
        }
    }
}
