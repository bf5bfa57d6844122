//! Behaviour metrics for tests, the CLI and the editor: school polarisation, nearest-
//! neighbour distance, number of groups, distance to the nearest predator.

use glam::Vec3;

use crate::World;

/// The order parameter |Σ v̂ᵢ| / n of the given fish: 1 when all swim the same way.
#[must_use]
pub fn polarisation(world: &World, fish: &[usize]) -> f32 {
    if fish.is_empty() {
        return 0.0;
    }
    let sum: Vec3 = fish
        .iter()
        .map(|&i| world.fish.vel(i).normalize_or_zero())
        .sum();
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = fish.len() as f32;
    sum.length() / n
}

/// Mean distance from each fish to its nearest other fish in the set.
#[must_use]
pub fn mean_nearest_neighbour(world: &World, fish: &[usize]) -> f32 {
    if fish.len() < 2 {
        return 0.0;
    }
    let pos: Vec<Vec3> = fish.iter().map(|&i| world.fish.pos(i)).collect();
    let total: f32 = pos
        .iter()
        .enumerate()
        .map(|(a, p)| {
            pos.iter()
                .enumerate()
                .filter(|(b, _)| *b != a)
                .map(|(_, q)| p.distance(*q))
                .fold(f32::INFINITY, f32::min)
        })
        .sum();
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = pos.len() as f32;
    total / n
}

/// Sizes of the groups of fish linked by chains of neighbours closer than `link`
/// (single linkage), largest first.
#[must_use]
pub fn groups(world: &World, fish: &[usize], link: f32) -> Vec<usize> {
    group_members(world, fish, link)
        .iter()
        .map(Vec::len)
        .collect()
}

/// Members of each group of fish linked by chains of neighbours closer than `link`,
/// largest first.
#[must_use]
pub fn group_members(world: &World, fish: &[usize], link: f32) -> Vec<Vec<usize>> {
    let n = fish.len();
    let mut label = vec![usize::MAX; n];
    let mut out: Vec<Vec<usize>> = Vec::new();
    for start in 0..n {
        if label[start] != usize::MAX {
            continue;
        }
        let g = out.len();
        label[start] = g;
        let mut members = vec![fish[start]];
        let mut stack = vec![start];
        while let Some(a) = stack.pop() {
            for b in 0..n {
                if label[b] == usize::MAX
                    && world.fish.pos(fish[a]).distance(world.fish.pos(fish[b])) < link
                {
                    label[b] = g;
                    members.push(fish[b]);
                    stack.push(b);
                }
            }
        }
        out.push(members);
    }
    out.sort_by(|a, b| b.len().cmp(&a.len()).then(a[0].cmp(&b[0])));
    out
}

/// School polarisation: the polarisation of each group, weighted by its size. Two
/// perfectly aligned schools heading different ways score 1, where [`polarisation`] of
/// all fish would not.
#[must_use]
pub fn school_polarisation(world: &World, fish: &[usize], link: f32) -> f32 {
    if fish.is_empty() {
        return 0.0;
    }
    let groups = group_members(world, fish, link);
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let total: f32 = groups
        .iter()
        .map(|g| polarisation(world, g) * g.len() as f32)
        .sum::<f32>()
        / fish.len() as f32;
    total
}

/// Centroid of the given fish.
#[must_use]
pub fn centroid(world: &World, fish: &[usize]) -> Vec3 {
    if fish.is_empty() {
        return Vec3::ZERO;
    }
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = fish.len() as f32;
    fish.iter().map(|&i| world.fish.pos(i)).sum::<Vec3>() / n
}

/// Distance from `from` to the nearest of `others`.
#[must_use]
pub fn nearest_distance(world: &World, from: usize, others: &[usize]) -> f32 {
    others
        .iter()
        .filter(|&&o| o != from)
        .map(|&o| world.fish.pos(from).distance(world.fish.pos(o)))
        .fold(f32::INFINITY, f32::min)
}
