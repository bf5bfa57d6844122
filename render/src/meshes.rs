//! CPU-side geometry of the tank: terrain, floor, rocks and the box's edges.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use shoal_runtime::Tank;

/// A vertex of a static, lit mesh.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct StaticVertex {
    /// Position.
    pub position: [f32; 3],
    /// Normal.
    pub normal: [f32; 3],
    /// Linear RGB colour.
    pub color: [f32; 3],
}

/// A vertex of a debug line.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    /// Position.
    pub position: [f32; 3],
    /// Linear RGB colour.
    pub color: [f32; 3],
}

/// Sand, in linear RGB.
const SAND: [f32; 3] = [0.40, 0.32, 0.19];
/// Rock, in linear RGB.
const ROCK: [f32; 3] = [0.22, 0.22, 0.24];

/// The floor: the terrain heightfield, or a flat plane at the bottom of the box.
#[must_use]
#[expect(
    clippy::many_single_char_names,
    reason = "grid corners a, b, c, d and coordinates"
)]
pub fn floor(tank: &Tank) -> (Vec<StaticVertex>, Vec<u32>) {
    let n = 64_usize;
    let (lo, hi) = (tank.min, tank.max);
    let mut vertices = Vec::with_capacity((n + 1) * (n + 1));
    #[expect(clippy::cast_precision_loss, reason = "a 65×65 grid")]
    let at = |i: usize, j: usize| {
        let x = lo.x + (hi.x - lo.x) * i as f32 / n as f32;
        let z = lo.z + (hi.z - lo.z) * j as f32 / n as f32;
        Vec3::new(x, tank.floor(x, z), z)
    };
    for j in 0..=n {
        for i in 0..=n {
            let p = at(i, j);
            let dx = at((i + 1).min(n), j) - at(i.saturating_sub(1), j);
            let dz = at(i, (j + 1).min(n)) - at(i, j.saturating_sub(1));
            let normal = dz.cross(dx).normalize_or(Vec3::Y);
            // A little ripple in the colour so the dunes read.
            let shade = 0.9 + 0.1 * ((p.x * 1.7).sin() * (p.z * 1.3).cos());
            vertices.push(StaticVertex {
                position: p.to_array(),
                normal: normal.to_array(),
                color: SAND.map(|c| c * shade),
            });
        }
    }
    let mut indices = Vec::with_capacity(n * n * 6);
    #[expect(clippy::cast_possible_truncation, reason = "a 65×65 grid")]
    for j in 0..n as u32 {
        for i in 0..n as u32 {
            let row = n as u32 + 1;
            let (a, b, c, d) = (
                j * row + i,
                j * row + i + 1,
                (j + 1) * row + i,
                (j + 1) * row + i + 1,
            );
            indices.extend([a, c, b, b, c, d]);
        }
    }
    (vertices, indices)
}

/// A unit sphere for rocks.
#[must_use]
pub fn sphere() -> (Vec<StaticVertex>, Vec<u32>) {
    let (rings, sides) = (12_u32, 24_u32);
    let mut vertices = Vec::new();
    for r in 0..=rings {
        #[expect(clippy::cast_precision_loss, reason = "small counts")]
        let phi = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..=sides {
            #[expect(clippy::cast_precision_loss, reason = "small counts")]
            let theta = std::f32::consts::TAU * s as f32 / sides as f32;
            let p = Vec3::new(phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin());
            vertices.push(StaticVertex {
                position: p.to_array(),
                normal: p.to_array(),
                color: ROCK,
            });
        }
    }
    let mut indices = Vec::new();
    for r in 0..rings {
        for s in 0..sides {
            let row = sides + 1;
            let (a, b, c, d) = (
                r * row + s,
                r * row + s + 1,
                (r + 1) * row + s,
                (r + 1) * row + s + 1,
            );
            indices.extend([a, c, b, b, c, d]);
        }
    }
    (vertices, indices)
}

/// The twelve edges of the world box.
#[must_use]
pub fn box_edges(tank: &Tank) -> Vec<LineVertex> {
    let (lo, hi) = (tank.min, tank.max);
    let corner = |i: u8| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let color = [0.55, 0.75, 0.85];
    let mut out = Vec::new();
    for a in 0..8_u8 {
        for bit in [1_u8, 2, 4] {
            if a & bit == 0 {
                for p in [corner(a), corner(a | bit)] {
                    out.push(LineVertex {
                        position: p.to_array(),
                        color,
                    });
                }
            }
        }
    }
    out
}
