//! The point-mass step for eight fish at once: [`integrate`](super::locomotion::integrate)
//! operation for operation on SIMD lanes, so it gives the same bits, while the square
//! roots and divisions of eight fish share one instruction instead of forming eight
//! chains.

use glam::{Quat, Vec3};
use wide::f32x8;

use super::locomotion::{Limits, body_axes};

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

    fn cross(self, o: Self) -> Self {
        Self {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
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

/// The rotations of eight bodies, [`body_axes`] as quaternions (−x to the heading, +y
/// to the banked up), for a host that mirrors every fish into its own scene each step.
/// Branch-free on the lanes; a lane whose heading or up is degenerate (a body at rest,
/// an up along the heading) takes [`body_axes`] one at a time.
#[must_use]
pub fn body_rotations(vel: &[Vec3; LANES], up: &[Vec3; LANES]) -> [Quat; LANES] {
    let one = f32x8::splat(1.0);
    let (vel_l, up_l) = (V::load(vel), V::load(up));
    let v2 = vel_l.dot(vel_l);
    let heading = vel_l.scale(one / v2.sqrt());
    let across = up_l.sub(heading.scale(up_l.dot(heading)));
    let (a2, u2) = (across.dot(across), up_l.dot(up_l));
    // Well away from the degenerate cases, where rounding could pick another axis.
    let tiny = f32x8::splat(1e-24);
    let ok = v2.simd_gt(tiny)
        & a2.simd_gt(tiny)
        & a2.simd_gt(u2 * f32x8::splat(1e-8))
        & (v2 + u2).is_finite();
    let rcp_up = one / a2.sqrt();
    let back = heading.scale(f32x8::splat(-1.0));
    let top = across.scale(rcp_up);
    let side = back.cross(top);
    let q = matrix_to_quat(&[
        [back.x, top.x, side.x],
        [back.y, top.y, side.y],
        [back.z, top.z, side.z],
    ]);
    let (qx, qy, qz, w) = (
        q[0].to_array(),
        q[1].to_array(),
        q[2].to_array(),
        q[3].to_array(),
    );
    let ok = ok.to_bitmask();
    std::array::from_fn(|k| {
        if ok & (1 << k) != 0 {
            Quat::from_xyzw(qx[k], qy[k], qz[k], w[k])
        } else {
            Quat::from_mat3(&body_axes(vel[k], up[k]))
        }
    })
}

/// Shepperd's method on the lanes: the rotation matrix `m` (rows of columns) as a unit
/// quaternion `[x, y, z, w]`, each lane from the largest of its trace and diagonal (so
/// no lane divides by a small number), the four cases computed and picked per lane.
fn matrix_to_quat(m: &[[f32x8; 3]; 3]) -> [f32x8; 4] {
    let (one, quarter) = (f32x8::splat(1.0), f32x8::splat(0.25));
    let [[m00, m01, m02], [m10, m11, m12], [m20, m21, m22]] = *m;
    let trace = m00 + m11 + m22;
    // Per case: `s = 2·sqrt(1 + ±diagonal)`, that part `s/4`, the others from `m`.
    let case = |d: f32x8, parts: [f32x8; 3], big: usize| -> [f32x8; 4] {
        let s = (one + d).max(f32x8::splat(1e-12)).sqrt() * f32x8::splat(2.0);
        let inv = one / s;
        let mut others = parts.into_iter();
        std::array::from_fn(|k| {
            if k == big {
                s * quarter
            } else {
                others.next().map_or(one, |p| p * inv)
            }
        })
    };
    // [x, y, z, w] with the largest part at index `big`, the others in order.
    let w_case = case(trace, [m21 - m12, m02 - m20, m10 - m01], 3);
    let x_case = case(m00 - m11 - m22, [m01 + m10, m02 + m20, m21 - m12], 0);
    let y_case = case(m11 - m00 - m22, [m01 + m10, m12 + m21, m02 - m20], 1);
    let z_case = case(m22 - m00 - m11, [m02 + m20, m12 + m21, m10 - m01], 2);
    let use_w = trace.simd_gt(f32x8::splat(0.0));
    let use_x = !use_w & m00.simd_ge(m11) & m00.simd_ge(m22);
    let use_y = !use_w & !use_x & m11.simd_ge(m22);
    std::array::from_fn(|k| {
        use_w.bitselect(
            w_case[k],
            use_x.bitselect(x_case[k], use_y.bitselect(y_case[k], z_case[k])),
        )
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

    proptest! {
        #[test]
        fn eight_rotations_at_once_turn_the_body_as_its_axes_do(
            vel in proptest::array::uniform8(vec3()),
            up in proptest::array::uniform8(vec3()),
        ) {
            let rotations = body_rotations(&vel, &up);
            for k in 0..LANES {
                let axes = body_axes(vel[k], up[k]);
                let q = rotations[k];
                prop_assert!((q.length() - 1.0).abs() < 1e-4, "a unit quaternion: {q}");
                for (axis, want) in [(Vec3::X, axes.x_axis), (Vec3::Y, axes.y_axis)] {
                    let got = q * axis;
                    prop_assert!(got.distance(want) < 1e-3, "{axis} to {got}, not {want}");
                }
            }
        }
    }
}
