//! Reynolds' point mass (MODEL.md §5.3): truncate the force, integrate, clamp the speed
//! between the cruising minimum and the maximum, and bank into turns.

use glam::Vec3;

/// The limits of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Mass.
    pub mass: f32,
    /// Largest force.
    pub max_force: f32,
    /// Top speed.
    pub max_speed: f32,
    /// A fish never goes slower.
    pub min_speed: f32,
    /// How fast "up" follows the turn, 0..1.
    pub banking: f32,
}

/// One integration step: returns the new velocity and the new up vector.
#[must_use]
pub fn integrate(vel: Vec3, up: Vec3, force: Vec3, limits: &Limits, dt: f32) -> (Vec3, Vec3) {
    let force = force.clamp_length_max(limits.max_force);
    let acc = force / limits.mass;
    let mut v = vel + acc * dt;
    let speed = v.length();
    if speed > limits.max_speed {
        v *= limits.max_speed / speed;
    } else if speed < limits.min_speed {
        // Never stop dead: keep the old heading if the new one vanished.
        let dir = v
            .try_normalize()
            .or_else(|| vel.try_normalize())
            .unwrap_or(Vec3::X);
        v = dir * limits.min_speed;
    }
    let heading = v.try_normalize().unwrap_or(Vec3::X);
    // Bank: lean "up" towards the centripetal part of the acceleration, like a fish
    // rolling into a turn, then re-orthogonalise against the heading.
    let lateral = acc - heading * acc.dot(heading);
    let desired_up = (Vec3::Y + lateral * 0.15)
        .try_normalize()
        .unwrap_or(Vec3::Y);
    let blended = up.lerp(desired_up, limits.banking.clamp(0.0, 1.0));
    let new_up = (blended - heading * blended.dot(heading))
        .try_normalize()
        .unwrap_or_else(|| heading.any_orthonormal_vector());
    (v, new_up)
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: Limits = Limits {
        mass: 2.0,
        max_force: 4.0,
        max_speed: 3.0,
        min_speed: 0.5,
        banking: 0.3,
    };

    #[test]
    fn force_and_speed_are_truncated() {
        let (v, _) = integrate(Vec3::X, Vec3::Y, Vec3::X * 1000.0, &LIMITS, 0.1);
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
        let (v, up) = integrate(Vec3::X * 0.6, Vec3::Y, Vec3::X * -4.0, &LIMITS, 0.1);
        assert!((v.length() - 0.5).abs() < 1e-5, "{v}");
        assert!(up.dot(v).abs() < 1e-5);
    }

    #[test]
    fn turning_banks_the_up_vector() {
        let (v, up) = integrate(Vec3::X, Vec3::Y, Vec3::Z * 4.0, &LIMITS, 0.1);
        assert!(up.z > 0.0, "leans into the turn: {up}");
        assert!(up.dot(v.normalize()).abs() < 1e-5);
    }
}
