//! A fish body built procedurally from a species' `look.shape` and colours: rings of an
//! elliptical cross-section along +x (nose at x = 0, tail tip at x = 1), a tail fin and a
//! dorsal fin, countershaded vertex colours, and a skin over a straight backbone.

use glam::Vec3;
use shoal_schema::species::{BodyShape, Look};

/// A triangle mesh skinned to a backbone of joints along +x.
#[derive(Debug, Clone, PartialEq)]
pub struct FishMesh {
    /// Vertex positions; the body spans x in [0, 1].
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Vertex colours, linear RGB.
    pub colors: Vec<[f32; 3]>,
    /// Up to four joints per vertex.
    pub joints: Vec<[u16; 4]>,
    /// Their weights, summing to 1.
    pub weights: Vec<[f32; 4]>,
    /// Triangles.
    pub indices: Vec<u32>,
    /// Rest x of each joint, from the nose.
    pub joint_x: Vec<f32>,
}

const RINGS: usize = 28;
const SIDES: usize = 18;
/// Where the body ends and the tail fin begins.
const BODY_END: f32 = 0.84;

/// Height profile along the body, 0 at the nose, 1 at the peak, thin at the peduncle.
fn profile(t: f32, peak: f32) -> f32 {
    if t <= peak {
        (std::f32::consts::FRAC_PI_2 * t / peak).sin().powf(0.6)
    } else {
        let u = (t - peak) / (1.0 - peak);
        0.12 + 0.88 * (1.0 - u * u).max(0.0).sqrt().powf(1.4)
    }
}

/// Joint indices and weights for a vertex at `x`, blending the two nearest joints. A
/// slot of weight 0 names joint 0, as glTF validators expect of unused slots.
#[must_use]
pub fn weights_at(x: f32, joint_x: &[f32]) -> ([u16; 4], [f32; 4]) {
    let (mut joints, weights) = blend_nearest(x, joint_x);
    for (j, w) in joints.iter_mut().zip(weights) {
        if w == 0.0 {
            *j = 0;
        }
    }
    (joints, weights)
}

fn blend_nearest(x: f32, joint_x: &[f32]) -> ([u16; 4], [f32; 4]) {
    let n = joint_x.len();
    let j = joint_x.iter().rposition(|&jx| jx <= x).unwrap_or(0);
    if j + 1 >= n {
        #[expect(clippy::cast_possible_truncation, reason = "at most 64 joints")]
        return ([j as u16, 0, 0, 0], [1.0, 0.0, 0.0, 0.0]);
    }
    let span = (joint_x[j + 1] - joint_x[j]).max(1e-6);
    let f = ((x - joint_x[j]) / span).clamp(0.0, 1.0);
    #[expect(clippy::cast_possible_truncation, reason = "at most 64 joints")]
    ([j as u16, (j + 1) as u16, 0, 0], [1.0 - f, f, 0.0, 0.0])
}

struct Builder<'a> {
    mesh: FishMesh,
    look: &'a Look,
}

#[expect(
    clippy::many_single_char_names,
    reason = "geometry reads best as x, y, z, h, w"
)]
impl Builder<'_> {
    fn vertex(&mut self, p: Vec3, n: Vec3, color: [f32; 3]) -> u32 {
        let (j, w) = weights_at(p.x, &self.mesh.joint_x);
        self.mesh.positions.push(p.to_array());
        self.mesh.normals.push(n.normalize_or(Vec3::Y).to_array());
        self.mesh.colors.push(color);
        self.mesh.joints.push(j);
        self.mesh.weights.push(w);
        #[expect(clippy::cast_possible_truncation, reason = "a few thousand vertices")]
        let i = (self.mesh.positions.len() - 1) as u32;
        i
    }

    /// Countershading: dark back, light belly, an optional stripe and red rear belly.
    fn color(&self, x: f32, y_frac: f32) -> [f32; 3] {
        let l = self.look;
        if let Some(stripe) = l.stripe
            && (y_frac - 0.12).abs() < 0.16
            && x > 0.12
            && x < BODY_END
        {
            return stripe.to_linear();
        }
        if y_frac > 0.05 {
            return l.back.to_linear();
        }
        if let Some(rear) = l.rear_belly
            && x > 0.42
            && y_frac < -0.25
        {
            return rear.to_linear();
        }
        if y_frac < -0.2 {
            return l.belly.to_linear();
        }
        // Blend the flank between back and belly.
        let t = ((y_frac + 0.2) / 0.25).clamp(0.0, 1.0);
        let (a, b) = (l.belly.to_linear(), l.back.to_linear());
        [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t)
    }

    fn body(&mut self, shape: &BodyShape) {
        let mut rings = Vec::new();
        for i in 0..=RINGS {
            #[expect(clippy::cast_precision_loss, reason = "small counts")]
            let t = i as f32 / RINGS as f32;
            let x = t * BODY_END;
            let p = profile(t, shape.peak);
            let (h, w) = (shape.height / 2.0 * p, shape.width / 2.0 * p);
            let mut ring = Vec::new();
            for s in 0..SIDES {
                #[expect(clippy::cast_precision_loss, reason = "small counts")]
                let a = s as f32 / SIDES as f32 * std::f32::consts::TAU;
                let (y, z) = (h * a.cos(), w * a.sin());
                let normal = Vec3::new(0.0, y / (h * h).max(1e-8), z / (w * w).max(1e-8));
                let color = self.color(x, a.cos() * 0.5);
                ring.push(self.vertex(Vec3::new(x, y, z), normal, color));
            }
            rings.push(ring);
        }
        for pair in rings.windows(2) {
            for s in 0..SIDES {
                let (a, b) = (pair[0][s], pair[0][(s + 1) % SIDES]);
                let (c, d) = (pair[1][s], pair[1][(s + 1) % SIDES]);
                self.mesh.indices.extend([a, c, b, b, c, d]);
            }
        }
    }

    fn fin(&mut self, points: [Vec3; 4], normal: Vec3, color: [f32; 3]) {
        let v = points.map(|p| self.vertex(p, normal, color));
        self.mesh
            .indices
            .extend([v[0], v[1], v[2], v[0], v[2], v[3]]);
    }

    fn fins(&mut self, shape: &BodyShape) {
        let back = self.look.back.to_linear();
        let root = BODY_END - 0.03;
        let half = shape.tail / 2.0;
        let tail = if shape.flukes {
            [
                Vec3::new(root, 0.0, -0.01),
                Vec3::new(1.0, 0.0, -half),
                Vec3::new(0.93, 0.0, 0.0),
                Vec3::new(1.0, 0.0, half),
            ]
        } else {
            [
                Vec3::new(root, -0.01, 0.0),
                Vec3::new(1.0, -half * 0.8, 0.0),
                Vec3::new(0.93, 0.0, 0.0),
                Vec3::new(1.0, half, 0.0),
            ]
        };
        let normal = if shape.flukes { Vec3::Y } else { Vec3::Z };
        self.fin(tail, normal, back);
        if shape.dorsal > 0.0 {
            let top = shape.height / 2.0 * 0.9;
            let x0 = shape.peak - 0.05;
            self.fin(
                [
                    Vec3::new(x0, top, 0.0),
                    Vec3::new(x0 + 0.08, top + shape.dorsal, 0.0),
                    Vec3::new(x0 + 0.2, top + shape.dorsal * 0.15, 0.0),
                    Vec3::new(x0 + 0.22, top * 0.8, 0.0),
                ],
                Vec3::Z,
                back,
            );
        }
    }
}

impl FishMesh {
    /// Builds the body for `look` with a backbone of `bones` joints.
    #[must_use]
    pub fn build(look: &Look, bones: u32) -> Self {
        let n = bones.clamp(2, 64);
        #[expect(clippy::cast_precision_loss, reason = "at most 64 joints")]
        let joint_x = (0..n).map(|j| j as f32 / n as f32).collect();
        let mut b = Builder {
            mesh: Self {
                positions: Vec::new(),
                normals: Vec::new(),
                colors: Vec::new(),
                joints: Vec::new(),
                weights: Vec::new(),
                indices: Vec::new(),
                joint_x,
            },
            look,
        };
        b.body(&look.shape);
        b.fins(&look.shape);
        b.mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_blend_the_two_nearest_joints_and_sum_to_one() {
        let joints = [0.0, 0.25, 0.5, 0.75];
        let (j, w) = weights_at(0.3, &joints);
        assert_eq!(j[..2], [1, 2]);
        assert!((w[0] - 0.8).abs() < 1e-5 && (w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert_eq!(weights_at(0.9, &joints).0[0], 3);
        // Exactly on a joint: the unused slot names joint 0.
        let (j, w) = weights_at(0.25, &joints);
        assert_eq!((j, w), ([1, 0, 0, 0], [1.0, 0.0, 0.0, 0.0]));
    }

    #[test]
    fn the_body_spans_nose_to_tail() {
        let mesh = FishMesh::build(&Look::default(), 8);
        let xs: Vec<f32> = mesh.positions.iter().map(|p| p[0]).collect();
        let (lo, hi) = xs
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(lo.abs() < 1e-6 && (hi - 1.0).abs() < 1e-6, "{lo}..{hi}");
        assert_eq!(mesh.positions.len(), mesh.weights.len());
        assert!(
            mesh.indices
                .iter()
                .all(|&i| (i as usize) < mesh.positions.len())
        );
    }
}
