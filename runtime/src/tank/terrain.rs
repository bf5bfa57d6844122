//! A heightfield over the floor of the box: the sandy terrain.

use glam::Vec3;
use shoal_schema::Terrain;

/// Heights on a regular grid, bilinearly interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct Heightfield {
    /// Corner of the grid at `(min.x, min.z)`.
    pub origin: [f32; 2],
    /// Size of one cell in x and z.
    pub cell: [f32; 2],
    /// Samples per side (resolution + 1).
    pub samples: usize,
    /// Heights, row-major in z then x.
    pub heights: Vec<f32>,
}

/// A deterministic pseudo-random phase in [0, 2π) from a seed and an index.
fn phase(seed: u64, i: u64) -> f32 {
    let mut z = seed ^ i.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    #[expect(
        clippy::cast_precision_loss,
        reason = "24 random bits are plenty for a phase"
    )]
    let unit = (z >> 40) as f32 / (1u64 << 24) as f32;
    unit * std::f32::consts::TAU
}

impl Heightfield {
    /// Smooth dunes: a sum of a few sines with seeded phases.
    #[must_use]
    pub fn dunes(t: &Terrain, min: Vec3, max: Vec3, seed: u64) -> Self {
        let res = t.resolution.max(2) as usize;
        let samples = res + 1;
        let size = max - min;
        #[expect(
            clippy::cast_precision_loss,
            reason = "grid resolution is at most 1024"
        )]
        let cell = [size.x / res as f32, size.z / res as f32];
        let k = t.dunes * std::f32::consts::TAU;
        let phases: Vec<f32> = (0..6).map(|i| phase(seed, i)).collect();
        let mut heights = Vec::with_capacity(samples * samples);
        for iz in 0..samples {
            for ix in 0..samples {
                #[expect(
                    clippy::cast_precision_loss,
                    reason = "grid resolution is at most 1024"
                )]
                let (u, v) = (ix as f32 / res as f32, iz as f32 / res as f32);
                let wave = 0.5 * (k * u + phases[0]).sin() * (k * 0.7 * v + phases[1]).cos()
                    + 0.3 * (k * 1.3 * (u + v) + phases[2]).sin()
                    + 0.2 * (k * 2.1 * (u - 0.6 * v) + phases[3]).sin();
                heights.push(min.y + t.base + t.amplitude * wave);
            }
        }
        Self {
            origin: [min.x, min.z],
            cell,
            samples,
            heights,
        }
    }

    /// The interpolated height at `(x, z)`, clamped to the grid's edge outside it.
    #[must_use]
    pub fn height(&self, x: f32, z: f32) -> f32 {
        #[expect(
            clippy::cast_precision_loss,
            reason = "grid resolution is at most 1024"
        )]
        let last = (self.samples - 1) as f32;
        let fx = ((x - self.origin[0]) / self.cell[0]).clamp(0.0, last);
        let fz = ((z - self.origin[1]) / self.cell[1]).clamp(0.0, last);
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "clamped to the grid above"
        )]
        let (ix, iz) = (
            (fx.floor() as usize).min(self.samples - 2),
            (fz.floor() as usize).min(self.samples - 2),
        );
        #[expect(
            clippy::cast_precision_loss,
            reason = "grid resolution is at most 1024"
        )]
        let (tx, tz) = (fx - ix as f32, fz - iz as f32);
        let at = |i: usize, j: usize| self.heights[(iz + j) * self.samples + ix + i];
        let near = at(0, 0) + (at(1, 0) - at(0, 0)) * tx;
        let far = at(0, 1) + (at(1, 1) - at(0, 1)) * tx;
        near + (far - near) * tz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terrain() -> Terrain {
        Terrain {
            resolution: 16,
            base: 1.0,
            amplitude: 0.5,
            dunes: 2.0,
        }
    }

    #[test]
    fn heights_stay_within_base_plus_amplitude() {
        let h = Heightfield::dunes(
            &terrain(),
            Vec3::new(-10.0, 0.0, -10.0),
            Vec3::new(10.0, 5.0, 10.0),
            3,
        );
        for &y in &h.heights {
            assert!((0.5..=1.5).contains(&y), "{y}");
        }
        // Interpolation hits the samples exactly and stays between neighbours.
        assert!((h.height(-10.0, -10.0) - h.heights[0]).abs() < 1e-5);
        let mid = h.height(-10.0 + h.cell[0] / 2.0, -10.0);
        let (a, b) = (h.heights[0], h.heights[1]);
        assert!(mid >= a.min(b) - 1e-5 && mid <= a.max(b) + 1e-5);
    }

    #[test]
    fn same_seed_same_dunes() {
        let (lo, hi) = (Vec3::new(-5.0, 0.0, -5.0), Vec3::new(5.0, 5.0, 5.0));
        assert_eq!(
            Heightfield::dunes(&terrain(), lo, hi, 9),
            Heightfield::dunes(&terrain(), lo, hi, 9)
        );
        assert_ne!(
            Heightfield::dunes(&terrain(), lo, hi, 9),
            Heightfield::dunes(&terrain(), lo, hi, 10)
        );
    }
}
