//! GNSS receiver at the antenna: WGS-84 latitude, longitude and ellipsoidal height.
//!
//! The simulated world is a plane (sea surface D = 0), mapped onto the ellipsoid by the
//! azimuthal equidistant projection centred at the origin (phi0, lambda0, h0): the point
//! (N, E, D) lies at distance s = sqrt(N^2 + E^2) along the geodesic leaving the origin
//! with azimuth atan2(E, N), at height h0 - D. That is the geodesic direct problem, solved
//! with Karney's algorithm (geographiclib-rs) to round-off. A craft on the sea stays at
//! sea level at any distance, unlike a tangent plane through ECEF (d^2 / 2R high).
//!
//! Errors are added in metres before the map: per horizontal axis (N, E) and vertically a
//! first-order Gauss-Markov drift plus white noise; no fix while the antenna is under
//! the water surface (D_antenna > -wave elevation). Velocity over ground at the antenna,
//! NED, with white noise; a dual-antenna receiver adds the baseline's true heading.

use geographiclib_rs::{DirectGeodesic, Geodesic};

use super::noise::{AxisNoise, NoiseParameters, TriadNoise};
use super::{GnssReading, Mounting, Reading, SensorInput, World};
use crate::model::rng::Rng;
use crate::model::Vector3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GnssParameters {
    /// Per horizontal axis (north, east), m.
    pub horizontal: NoiseParameters,
    /// Vertical, m.
    pub vertical: NoiseParameters,
    /// Velocity over ground per axis, m/s.
    pub velocity: NoiseParameters,
    /// Dual antenna: the baseline from this antenna to the second, BODY, m, and the
    /// heading's noise, rad.
    pub dual_antenna: Option<(Vector3, NoiseParameters)>,
}

/// The geodesic map of the flat world onto WGS-84, centred at the scenario origin.
#[derive(Clone, Copy, Debug)]
pub struct GeodeticMap {
    geodesic: Geodesic,
    lat0_deg: f64,
    lon0_deg: f64,
    h0_m: f64,
}

impl GeodeticMap {
    pub fn new(lat0_deg: f64, lon0_deg: f64, h0_m: f64) -> Self {
        Self {
            geodesic: Geodesic::wgs84(),
            lat0_deg,
            lon0_deg,
            h0_m,
        }
    }

    pub fn from_world(world: &World) -> Self {
        Self::new(
            world.origin_lat_deg,
            world.origin_lon_deg,
            world.origin_height_m,
        )
    }

    /// (latitude deg, longitude deg in [-180, 180], ellipsoidal height m) of NED `p`.
    pub fn geodetic(&self, p: &Vector3) -> (f64, f64, f64) {
        let s = p.x.hypot(p.y);
        let (lat, lon) = if s == 0.0 {
            (self.lat0_deg, self.lon0_deg)
        } else {
            let azimuth_deg = p.y.atan2(p.x).to_degrees();
            self.geodesic
                .direct(self.lat0_deg, self.lon0_deg, azimuth_deg, s)
        };
        (lat, lon, self.h0_m - p.z)
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Gnss {
    pub parameters: GnssParameters,
    map: GeodeticMap,
    north: AxisNoise,
    east: AxisNoise,
    down: AxisNoise,
    velocity: TriadNoise,
    heading: Option<(Vector3, AxisNoise)>,
}

impl Gnss {
    pub fn new(p: GnssParameters, world: &World, h_s: f64, rng: &mut Rng) -> Self {
        Self {
            parameters: p,
            map: GeodeticMap::from_world(world),
            north: AxisNoise::new(p.horizontal, h_s, rng),
            east: AxisNoise::new(p.horizontal, h_s, rng),
            down: AxisNoise::new(p.vertical, h_s, rng),
            velocity: TriadNoise::new(p.velocity, Vector3::zeros(), h_s, rng),
            heading: p
                .dual_antenna
                .map(|(b, n)| (b, AxisNoise::new(n, h_s, rng))),
        }
    }

    /// Variances: horizontal per axis (m^2), vertical (m^2), velocity per axis ((m/s)^2),
    /// heading (rad^2, dual antenna).
    pub fn variances(&self) -> (f64, f64, f64, Option<f64>) {
        let p = &self.parameters;
        (
            p.horizontal.variance(),
            p.vertical.variance(),
            p.velocity.variance(),
            p.dual_antenna.map(|(_, n)| n.variance()),
        )
    }

    /// One sample; `bias` (N, E, D, m) is a fault offset.
    pub fn measure(
        &mut self,
        input: &SensorInput,
        mounting: &Mounting,
        bias: &Vector3,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> Reading {
        let p = mounting.position_ned(input);
        let measured = Vector3::new(
            self.north.measure(p.x, bias.x, noise_scale, rng),
            self.east.measure(p.y, bias.y, noise_scale, rng),
            self.down.measure(p.z, bias.z, noise_scale, rng),
        );
        let v_ned = input.rotation * mounting.velocity_body(input);
        let velocity_ned_mps = self
            .velocity
            .measure(&v_ned, &Vector3::zeros(), noise_scale, rng);
        let heading_rad = self.heading.as_mut().map(|(baseline, noise)| {
            let b = input.rotation * *baseline;
            let psi = b.y.atan2(b.x);
            crate::model::kinematics::wrap_pi(noise.measure(psi, 0.0, noise_scale, rng))
        });
        let fix = p.z < -input.environment.wave_elevation_m;
        let (latitude_deg, longitude_deg, height_m) = self.map.geodetic(&measured);
        Reading::Gnss(GnssReading {
            fix,
            latitude_deg,
            longitude_deg,
            height_m,
            velocity_ned_mps,
            heading_rad,
        })
    }
}
