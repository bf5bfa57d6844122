//! Which way fish head at the start, as an experiment sets them off.

use glam::{Quat, Vec3};
use rand_xoshiro::Xoshiro128PlusPlus;
use shoal_schema::StartHeading;

use crate::random::{random_direction, unit};

/// The starting velocity of a fish at `pos` moving at `speed`, headed as `heading` says
/// about the vertical axis through `axis` (for a mill), drawn from the fish's `rng`.
pub(crate) fn start_velocity(
    heading: StartHeading,
    pos: Vec3,
    axis: Vec3,
    speed: f32,
    rng: &mut Xoshiro128PlusPlus,
) -> Vec3 {
    let direction = match heading {
        StartHeading::Aligned { direction, spread } => {
            turned(Vec3::from(direction).normalize_or(Vec3::X), spread, rng)
        }
        StartHeading::Random => random_direction(rng),
        StartHeading::Mill { clockwise, spread } => {
            let out = (pos - axis) * Vec3::new(1.0, 0.0, 1.0);
            // Anticlockwise seen from above (+y): up × out points along the turn.
            let tangent = Vec3::Y.cross(out).normalize_or(Vec3::X);
            let tangent = if clockwise { -tangent } else { tangent };
            turned(tangent, spread, rng)
        }
    };
    direction * speed
}

/// `direction` turned about a random axis square to it by a random angle of up to
/// `spread` degrees.
fn turned(direction: Vec3, spread: f32, rng: &mut Xoshiro128PlusPlus) -> Vec3 {
    if spread <= 0.0 {
        return direction;
    }
    let axis = direction
        .cross(random_direction(rng))
        .normalize_or(direction.any_orthonormal_vector());
    let angle = spread.to_radians() * unit(rng);
    Quat::from_axis_angle(axis, angle) * direction
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::fish_stream;

    #[test]
    fn aligned_starts_stay_within_the_spread() {
        let mut rng = fish_stream(7, 0);
        let heading = StartHeading::Aligned {
            direction: [0.0, 0.0, 2.0],
            spread: 20.0,
        };
        for _ in 0..1000 {
            let v = start_velocity(heading, Vec3::ZERO, Vec3::ZERO, 1.5, &mut rng);
            assert!((v.length() - 1.5).abs() < 1e-4);
            let angle = v.angle_between(Vec3::Z).to_degrees();
            assert!(angle <= 20.0 + 1e-3, "turned {angle}°");
        }
    }

    #[test]
    fn a_mill_turns_round_the_axis_either_way() {
        let mut rng = fish_stream(7, 0);
        let at = Vec3::new(2.0, 1.0, 0.0);
        let axis = Vec3::new(0.0, 5.0, 0.0);
        let spin = |clockwise, rng: &mut _| {
            let v = start_velocity(
                StartHeading::Mill {
                    clockwise,
                    spread: 0.0,
                },
                at,
                axis,
                1.0,
                rng,
            );
            // The angular momentum about +y: positive anticlockwise seen from above.
            (at - axis).cross(v).y
        };
        assert!(spin(false, &mut rng) > 0.99);
        assert!(spin(true, &mut rng) < -0.99);
    }
}
