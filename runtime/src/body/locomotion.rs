//! Reynolds' point mass (docs/model.md, "Locomotion"): truncate the force, integrate,
//! clamp the speed between the cruising minimum and the maximum, bank into turns, and
//! keep the fish in the water.

use glam::{Mat3, Vec3};
use shoal_schema::species::Body;

use crate::tank::Tank;

/// A fish's axes in world space, as its models are drawn: its nose points along −x (so
/// `−x` is the heading), `+y` is its banked back, `z` completes a right-handed frame.
#[must_use]
pub fn body_axes(vel: Vec3, up: Vec3) -> Mat3 {
    // Tiny lengths (squares below normal floats) would normalise imprecisely.
    let heading = if vel.length_squared() > 1e-24 {
        vel.normalize()
    } else {
        Vec3::X
    };
    let x = -heading;
    let across = up - heading * up.dot(heading);
    // An up (nearly) along the heading says nothing of the bank: any perpendicular.
    let a2 = across.length_squared();
    let y = if a2 > up.length_squared() * 1e-8 && a2 > 1e-24 {
        across.normalize()
    } else {
        heading.any_orthonormal_vector()
    };
    Mat3::from_cols(x, y, x.cross(y))
}

/// The limits of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// 1 / mass (kept inverted: a step multiplies instead of divides).
    pub inv_mass: f32,
    /// Largest force.
    pub max_force: f32,
    /// Top speed.
    pub max_speed: f32,
    /// A fish never goes slower.
    pub min_speed: f32,
    /// How fast "up" follows the turn, 0..1.
    pub banking: f32,
}

impl Limits {
    /// The limits of a species' body.
    #[must_use]
    pub fn of(body: &Body) -> Self {
        Self {
            inv_mass: 1.0 / body.mass,
            max_force: body.max_force,
            max_speed: body.max_speed,
            min_speed: body.min_speed,
            banking: body.banking,
        }
    }
}

/// One step of the point mass: returns the new velocity, the banked up vector and the
/// new speed. Each length is taken once and reused: square roots and divisions are most
/// of this function's cost, and it runs for every fish every step.
#[must_use]
pub fn integrate(vel: Vec3, up: Vec3, force: Vec3, limits: &Limits, dt: f32) -> (Vec3, Vec3, f32) {
    let max_force = limits.max_force;
    let f2 = force.length_squared();
    let force = if f2 > max_force * max_force {
        force * (max_force / f2.sqrt())
    } else {
        force
    };
    let acc = force * limits.inv_mass;
    let v = vel + acc * dt;
    let raw = v.length();
    // A fish that all but stopped keeps its old heading.
    let heading = if raw > 1e-12 && raw.is_finite() {
        v * (1.0 / raw)
    } else {
        vel.try_normalize().unwrap_or(Vec3::X)
    };
    let (min, max) = (limits.min_speed, limits.max_speed.max(limits.min_speed));
    let (v, speed) = if raw > max {
        (heading * max, max)
    } else if raw < min || !raw.is_finite() {
        (heading * min, min)
    } else {
        (v, raw)
    };
    let lateral = acc - heading * acc.dot(heading);
    // Not normalised (one root less per fish): the blend is normalised below, so the
    // lean has the same direction; a hard turn only makes "up" follow it a little faster.
    // "Up" is only drawn, never steered by.
    let desired_up = Vec3::Y + lateral * 0.15;
    let blended = up.lerp(desired_up, limits.banking.clamp(0.0, 1.0));
    let new_up = (blended - heading * blended.dot(heading))
        .try_normalize()
        .unwrap_or_else(|| heading.any_orthonormal_vector());
    (v, new_up, speed)
}

/// Moves a fish at `pos` by its integrated `(velocity, up, speed)` for `dt` seconds and
/// keeps it in the water: one that hits a wall, the floor or a rock slides along it
/// instead of pushing in, never slower than its minimum speed. Returns the new position,
/// velocity, up vector and speed.
#[must_use]
pub fn settle(
    tank: &Tank,
    body: &Body,
    pos: Vec3,
    moved: (Vec3, Vec3, f32),
    dt: f32,
) -> (Vec3, Vec3, Vec3, f32) {
    settle_touching(tank, body, pos, moved, dt).0
}

/// As [`settle`], and whether the fish touched the tank, the terrain or a rock.
#[must_use]
pub fn settle_touching(
    tank: &Tank,
    body: &Body,
    pos: Vec3,
    (mut vel, up, mut speed): (Vec3, Vec3, f32),
    dt: f32,
) -> ((Vec3, Vec3, Vec3, f32), bool) {
    let (pos, normal) = tank.constrain(pos + vel * dt, body.radius);
    if let Some(n) = normal {
        let into = vel.dot(n);
        if into < 0.0 {
            vel -= n * into;
        }
        if vel.length() < body.min_speed {
            vel = (vel + n * body.min_speed).normalize_or(n) * body.min_speed;
        }
        speed = vel.length();
    }
    ((pos, vel, up, speed), normal.is_some())
}

/// An integrated `(velocity, up, speed)` for a body that steers its heading only: it
/// keeps the heading the step gave it, and its speed relaxes from `previous`'s towards
/// `cruise` at `rate` per second (the share `1 − e^(−rate·dt)` of the gap each step, the
/// same at any step), within the body's speed limits. What pushed the body turned it;
/// none of it, nor Euler's lengthening of a velocity pushed across, changes how fast it
/// swims.
#[must_use]
pub fn at_cruise(
    previous: Vec3,
    moved: (Vec3, Vec3, f32),
    (cruise, rate): (f32, f32),
    limits: &Limits,
    dt: f32,
) -> (Vec3, Vec3, f32) {
    let (vel, up, integrated) = moved;
    let speed = previous.length();
    let speed = (speed + (cruise - speed) * (1.0 - (-rate * dt).exp()))
        .clamp(limits.min_speed, limits.max_speed.max(limits.min_speed));
    // The integrator's own bits where it already gives that speed (a body whose limits
    // pin its speed, as Couzin's do).
    if speed.to_bits() == integrated.to_bits() {
        return moved;
    }
    let Some(heading) = vel.try_normalize() else {
        return moved;
    };
    (heading * speed, up, speed)
}

/// `vel` turned back towards `previous` so that the heading changes by at most
/// `max_angle` radians (its speed kept): a body's `max_turn_rate` times the step.
#[must_use]
pub fn limit_turn(previous: Vec3, vel: Vec3, max_angle: f32) -> Vec3 {
    let (Some(from), Some(to)) = (previous.try_normalize(), vel.try_normalize()) else {
        return vel;
    };
    let angle = from.dot(to).clamp(-1.0, 1.0).acos();
    if angle <= max_angle {
        return vel;
    }
    let axis = from
        .cross(to)
        .try_normalize()
        .unwrap_or_else(|| from.any_orthonormal_vector());
    glam::Quat::from_axis_angle(axis, max_angle) * from * vel.length()
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: Limits = Limits {
        inv_mass: 0.5,
        max_force: 4.0,
        max_speed: 3.0,
        min_speed: 0.5,
        banking: 0.3,
    };

    #[test]
    fn force_and_speed_are_truncated() {
        let (v, _, _) = integrate(Vec3::X, Vec3::Y, Vec3::X * 1000.0, &LIMITS, 0.1);
        // 4 N / 2 kg = 2 m/s² over 0.1 s: +0.2 m/s, not +50.
        assert!((v.x - 1.2).abs() < 1e-5, "{v}");
        let mut v = Vec3::X;
        for _ in 0..1000 {
            v = integrate(v, Vec3::Y, Vec3::X * 4.0, &LIMITS, 0.1).0;
        }
        assert!((v.length() - 3.0).abs() < 1e-5);
    }

    #[test]
    fn a_fish_never_stops_dead() {
        let (v, up, _) = integrate(Vec3::X * 0.6, Vec3::Y, Vec3::X * -4.0, &LIMITS, 0.1);
        assert!((v.length() - 0.5).abs() < 1e-5, "{v}");
        assert!(up.dot(v).abs() < 1e-5);
    }

    #[test]
    fn a_heading_steered_body_relaxes_to_its_cruise_speed_alike_at_any_step() {
        // From 1 m/s towards a cruise of 3 at 2 per second: 3 − 2·e^(−2) after a second,
        // whatever the step, and whatever the integrator made of the speed.
        let limits = Limits {
            min_speed: 0.5,
            max_speed: 6.0,
            ..LIMITS
        };
        for (dt, steps) in [(0.1_f32, 10), (0.01, 100)] {
            let mut v = Vec3::X;
            for _ in 0..steps {
                let pushed = (v * 1.7, Vec3::Y, v.length() * 1.7);
                v = at_cruise(v, pushed, (3.0, 2.0), &limits, dt).0;
            }
            let want = 3.0 - 2.0 * (-2.0_f32).exp();
            assert!(
                (v.length() - want).abs() < 1e-3,
                "at dt = {dt}: {} m/s, not {want}",
                v.length()
            );
        }
    }

    #[test]
    fn turning_banks_the_up_vector() {
        let (v, up, _) = integrate(Vec3::X, Vec3::Y, Vec3::Z * 4.0, &LIMITS, 0.1);
        assert!(up.z > 0.0, "leans into the turn: {up}");
        assert!(up.dot(v.normalize()).abs() < 1e-5);
    }
}
