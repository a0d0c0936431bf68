//! One rule for every command a file gives (a scenario's `commands:`, its timeline's
//! events, a sweep's axes and draws, which are read as scenarios): a command beyond the
//! vessel's limits is refused, naming the limit and, where a unit mistake is the likely
//! cause, which one. Commands over ROS are saturated to the same limits instead (and
//! counted; `io::ros::commands`), since a controller's output cannot be refused.
//!
//! The hints are given only where they are sound for the command's unit:
//! - a shaft speed (rad/s) of at least `RPM_HINT_RATIO` times its limit is more likely a
//!   speed in rpm (1 rad/s = 9.55 rpm) than an overshoot: "rpm given where rad/s is
//!   expected?". Vessel files may choose another speed unit for a plain K n|n| curve
//!   (the PVS semisub's are in rpm); the message says rad/s, the unit the scenario keys
//!   document.
//! - an angle in radians (over ROS) of at least `DEGREES_HINT_RATIO` times its limit that,
//!   read as degrees, is a deflection a fin can have, is likely degrees (1 rad = 57.3 deg).
//!   The scenario's angle keys are in degrees (`*_deg`), so no radian value is ever given
//!   there, and an angle in degrees beyond its limit has no unit mistake to point at.
//! - a force or moment beyond `tau_max` has no unit to confuse (N and N m throughout).

use super::limits::Range;

/// rad/s per rpm: 2 pi / 60.
pub const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

/// A shaft speed this many times its limit (or more) is likely rpm: rpm values are 9.55
/// times the rad/s ones, so a speed commanded in rpm at a third of the thruster's
/// maximum or more lands here, while an overshoot of a rad/s value (a typo, a gain)
/// rarely triples it.
pub const RPM_HINT_RATIO: f64 = 3.0;

/// An angle in radians this many times its limit (or more) may be degrees (57.3 times).
pub const DEGREES_HINT_RATIO: f64 = 10.0;

/// A shaft-speed command `v` (rad/s) against its thruster's range [`lo`, `hi`].
pub fn shaft_speed(v: f64, lo: f64, hi: f64) -> Result<f64, String> {
    let range = Range {
        lo,
        hi,
        lo_open: false,
        unit: "rad/s",
        source: "the thruster's speed_min and speed_max in the vessel file",
    };
    range
        .check(v)
        .map_err(|m| format!("{m}{}", rpm_hint(v, lo, hi).unwrap_or_default()))
}

/// `"; rpm given where rad/s is expected? ..."` if `v` (rad/s) beyond [`lo`, `hi`] is
/// likely a speed in rpm, else None.
pub fn rpm_hint(v: f64, lo: f64, hi: f64) -> Option<String> {
    // The end of the range on `v`'s side; a range that ends at 0 there (a thruster that
    // does not reverse) is measured by its other end.
    let end = if v > 0.0 { hi } else { -lo };
    let end = if end > 0.0 {
        end
    } else {
        lo.abs().max(hi.abs())
    };
    (v.is_finite() && end > 0.0 && v.abs() >= RPM_HINT_RATIO * end).then(|| {
        format!(
            "; rpm given where rad/s is expected? ({} rpm = {:.1} rad/s; the range is {:.0} to {:.0} rpm)",
            v,
            v * RAD_S_PER_RPM,
            lo / RAD_S_PER_RPM,
            hi / RAD_S_PER_RPM
        )
    })
}

/// An angle command `v_deg` (degrees, as the scenario gives them) against the limits
/// [`lo_rad`, `hi_rad`] of the actuator `source` names.
pub fn angle_deg(
    v_deg: f64,
    lo_rad: f64,
    hi_rad: f64,
    source: &'static str,
) -> Result<f64, String> {
    // Degrees to compare in the file's unit; the limit's own rounding (a max_angle_deg
    // read into radians and back) is not a violation.
    let to_deg = |x: f64| (x.to_degrees() * 1e9).round() / 1e9;
    let (lo, hi) = (to_deg(lo_rad), to_deg(hi_rad));
    let tol = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
    if v_deg.is_finite() && v_deg >= lo - tol && v_deg <= hi + tol {
        return Ok(v_deg);
    }
    Range {
        lo,
        hi,
        lo_open: false,
        unit: "deg",
        source,
    }
    .check(v_deg)
}

/// `"; degrees given where radians are expected? ..."` if the angle `v` (rad) beyond its
/// limit `max_rad` is likely in degrees, else None.
pub fn degrees_hint(v: f64, max_rad: f64) -> Option<String> {
    let plausible_in_degrees = v.abs() <= 90.0;
    (v.is_finite()
        && max_rad > 0.0
        && v.abs() >= DEGREES_HINT_RATIO * max_rad
        && plausible_in_degrees)
        .then(|| {
            format!(
                "; degrees given where radians are expected? ({v} deg = {:.4} rad; the limit is {:.1} deg)",
                v.to_radians(),
                max_rad.to_degrees()
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    const OTTER: (f64, f64) = (-101.73666550381692, 103.93086427398005);

    #[test]
    fn an_rpm_speed_gets_the_hint_an_overshoot_does_not() {
        let e = shaft_speed(1500.0, OTTER.0, OTTER.1).unwrap_err();
        assert!(e.contains("got 1500"), "{e}");
        assert!(e.contains("rpm given where rad/s is expected? (1500 rpm = 157.1 rad/s; the range is -972 to 992 rpm)"), "{e}");
        let e = shaft_speed(150.0, OTTER.0, OTTER.1).unwrap_err();
        assert!(e.contains("got 150") && !e.contains("rpm"), "{e}");
        // Astern: measured against speed_min.
        assert!(shaft_speed(-400.0, OTTER.0, OTTER.1)
            .unwrap_err()
            .contains("rpm given"));
        // At the limit: accepted.
        assert_eq!(shaft_speed(OTTER.1, OTTER.0, OTTER.1), Ok(OTTER.1));
        assert_eq!(shaft_speed(OTTER.0, OTTER.0, OTTER.1), Ok(OTTER.0));
        // A thruster that does not reverse: a negative command is refused, measured by
        // the other end for the hint.
        assert!(shaft_speed(-5.0, 0.0, 100.0)
            .unwrap_err()
            .contains("got -5"));
        assert!(rpm_hint(-5.0, 0.0, 100.0).is_none());
        assert!(rpm_hint(-900.0, 0.0, 100.0).is_some());
    }

    #[test]
    fn degrees_for_radians_gets_the_hint() {
        let max = 15f64.to_radians();
        let h = degrees_hint(10.0, max).unwrap();
        assert!(h.contains("degrees given where radians are expected? (10 deg = 0.1745 rad; the limit is 15.0 deg)"), "{h}");
        assert!(degrees_hint(0.5, max).is_none(), "an overshoot in radians");
        assert!(
            degrees_hint(500.0, max).is_none(),
            "no deflection in degrees either"
        );
    }

    #[test]
    fn angles_in_degrees_against_their_limit() {
        let max = 15f64.to_radians();
        assert_eq!(
            angle_deg(15.0, -max, max, "the fin's max_angle_deg"),
            Ok(15.0)
        );
        let e = angle_deg(-20.0, -max, max, "the fin's max_angle_deg").unwrap_err();
        assert!(
            e.contains("got -20") && e.contains("<= 15 deg (the fin's max_angle_deg)"),
            "{e}"
        );
    }
}
