//! The peer: the `boids` crate from crates.io (Reynolds' separation, alignment and
//! cohesion over a whole flock, optionally in parallel with rayon), the only stand-alone
//! flocking library there that is not tied to a game engine (`bevy_boids`, `bevoids` need
//! Bevy; the rest are demos). It is run with its `rayon` feature on, the same box, density
//! and radii as Shoal's tetras.

use std::time::Instant;

use boids::Flock;
use boids::boids::boid3d::Boid3D;
use cgmath::Vector3;
use shoal_runtime::World;

/// Seconds per step of the peer crate on a flock placed exactly like `world`'s fish,
/// with the tetra's spacing and range as its separation and neighbour radii.
pub fn seconds_per_step(world: &World, spacing: f32, range: f32, dt: f32, steps: u32) -> f64 {
    let mut flock: Flock<Boid3D<f32>, f32> = Flock {
        goal_separation: spacing,
        goal_alignment: range,
        goal_cohesion: range,
        ..Flock::default()
    };
    for (p, v) in world.fish.iter().map(|f| (f.pos, f.vel)) {
        let mut b = Boid3D::new_with_angle(Vector3::new(p.x, p.y, p.z), 0.0);
        // The crate moves a boid by its velocity each update: velocities per step.
        b.velocity = Vector3::new(v.x, v.y, v.z) * dt;
        b.max_speed = 4.0 * dt;
        flock.boids.push(b);
    }
    flock.update();
    let start = Instant::now();
    for _ in 0..steps {
        flock.update();
    }
    start.elapsed().as_secs_f64() / f64::from(steps)
}
