//! The point-mass step for eight fish at once: [`integrate`](super::locomotion::integrate)
//! operation for operation on SIMD lanes, so it gives the same bits, while the square
//! roots and divisions of eight fish share one instruction instead of forming eight
//! chains.

use glam::Vec3;
use wide::f32x8;

use super::locomotion::Limits;

/// Fish per call.
pub const LANES: usize = 8;

/// Eight vectors, one axis per SIMD value.
#[derive(Clone, Copy)]
struct V {
    x: f32x8,
    y: f32x8,
    z: f32x8,
}

impl V {
    fn load(v: &[Vec3; LANES]) -> Self {
        Self {
            x: f32x8::new(v.map(|v| v.x)),
            y: f32x8::new(v.map(|v| v.y)),
            z: f32x8::new(v.map(|v| v.z)),
        }
    }

    fn splat(v: Vec3) -> Self {
        Self {
            x: f32x8::splat(v.x),
            y: f32x8::splat(v.y),
            z: f32x8::splat(v.z),
        }
    }

    fn dot(self, o: Self) -> f32x8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    fn scale(self, s: f32x8) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }

    fn sub(self, o: Self) -> Self {
        Self {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }

    /// `mask ? a : b`, per lane.
    fn pick(mask: f32x8, a: Self, b: Self) -> Self {
        Self {
            x: mask.bitselect(a.x, b.x),
            y: mask.bitselect(a.y, b.y),
            z: mask.bitselect(a.z, b.z),
        }
    }

    fn store(self) -> [Vec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|k| Vec3::new(x[k], y[k], z[k]))
    }
}

/// `integrate` for eight fish: their velocities, up vectors, forces and limits.
/// Returns, per fish, the new velocity, up vector and speed.
#[must_use]
pub fn integrate_lanes(
    vel: &[Vec3; LANES],
    up: &[Vec3; LANES],
    force: &[Vec3; LANES],
    limits: &[Limits; LANES],
    dt: f32,
) -> [(Vec3, Vec3, f32); LANES] {
    let lane = |f: fn(&Limits) -> f32| f32x8::new(std::array::from_fn(|k| f(&limits[k])));
    let max_force = lane(|l| l.max_force);
    let inv_mass = lane(|l| l.inv_mass);
    let min = lane(|l| l.min_speed);
    let max = lane(|l| l.max_speed.max(l.min_speed));
    let banking = lane(|l| l.banking.clamp(0.0, 1.0));
    let (zero, one) = (f32x8::splat(0.0), f32x8::splat(1.0));
    let (vel, up, force) = (V::load(vel), V::load(up), V::load(force));

    let f2 = force.dot(force);
    let force = V::pick(
        f2.simd_gt(max_force * max_force),
        force.scale(max_force / f2.sqrt()),
        force,
    );
    let acc = force.scale(inv_mass);
    let v = vel.add(acc.scale(f32x8::splat(dt)));
    let raw = v.dot(v).sqrt();
    let moving = raw.simd_gt(f32x8::splat(1e-12)) & raw.is_finite();
    let rcp = one / vel.dot(vel).sqrt();
    let old = V::pick(
        rcp.is_finite() & rcp.simd_gt(zero),
        vel.scale(rcp),
        V::splat(Vec3::X),
    );
    let heading = V::pick(moving, v.scale(one / raw), old);
    let fast = raw.simd_gt(max);
    let slow = !fast & (raw.simd_lt(min) | !raw.is_finite());
    let v = V::pick(
        fast,
        heading.scale(max),
        V::pick(slow, heading.scale(min), v),
    );
    let speed = fast.bitselect(max, slow.bitselect(min, raw));
    let lateral = acc.sub(heading.scale(acc.dot(heading)));
    let lean = lateral.scale(f32x8::splat(0.15));
    let desired = V::splat(Vec3::Y).add(lean);
    let blended = up.scale(one - banking).add(desired.scale(banking));
    let across = blended.sub(heading.scale(blended.dot(heading)));
    let rcp = one / across.dot(across).sqrt();
    let ok = rcp.is_finite() & rcp.simd_gt(zero);
    let new_up = V::pick(ok, across.scale(rcp), across).store();
    let (v, heading, speed, ok) = (
        v.store(),
        heading.store(),
        speed.to_array(),
        ok.to_bitmask(),
    );
    std::array::from_fn(|k| {
        // The rare fish whose up vector lies along its heading: any perpendicular.
        let up = if ok & (1 << k) != 0 {
            new_up[k]
        } else {
            heading[k].any_orthonormal_vector()
        };
        (v[k], up, speed[k])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::locomotion::integrate;
    use proptest::prelude::*;

    fn vec3() -> impl Strategy<Value = Vec3> {
        let c = prop_oneof![Just(0.0_f32), Just(1e-20), -50.0_f32..50.0];
        (c.clone(), c.clone(), c).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn limits() -> impl Strategy<Value = Limits> {
        (
            0.1_f32..10.0,
            0.0_f32..20.0,
            0.0_f32..5.0,
            0.0_f32..2.0,
            -0.5_f32..1.5,
        )
            .prop_map(|(mass, max_force, max_speed, min_speed, banking)| Limits {
                inv_mass: 1.0 / mass,
                max_force,
                max_speed,
                min_speed,
                banking,
            })
    }

    proptest! {
        #[test]
        fn eight_at_once_give_the_same_bits_as_one_at_a_time(
            fish in proptest::collection::vec((vec3(), vec3(), vec3(), limits()), LANES),
            dt in 0.0_f32..0.1,
        ) {
            let vel: [Vec3; LANES] = std::array::from_fn(|k| fish[k].0);
            let up: [Vec3; LANES] = std::array::from_fn(|k| fish[k].1);
            let force: [Vec3; LANES] = std::array::from_fn(|k| fish[k].2);
            let lim: [Limits; LANES] = std::array::from_fn(|k| fish[k].3);
            let lanes = integrate_lanes(&vel, &up, &force, &lim, dt);
            for k in 0..LANES {
                let one = integrate(vel[k], up[k], force[k], &lim[k], dt);
                let bits = |(v, u, s): (Vec3, Vec3, f32)| {
                    [v.x, v.y, v.z, u.x, u.y, u.z, s].map(f32::to_bits)
                };
                prop_assert_eq!(bits(lanes[k]), bits(one), "fish {}", k);
            }
        }
    }
}
