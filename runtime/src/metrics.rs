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

/// Mean distance from each fish to its nearest other fish in the set (no cap on the
/// crowd: a hash grid finds each one's nearest among the few cells around it).
#[must_use]
pub fn mean_nearest_neighbour(world: &World, fish: &[usize]) -> f32 {
    if fish.len() < 2 {
        return 0.0;
    }
    let pos: Vec<Vec3> = fish.iter().map(|&i| world.fish.pos(i)).collect();
    let grid = Buckets::new(&pos, spread_cell(&pos));
    let total: f64 = (0..pos.len())
        .map(|a| f64::from(grid.nearest(&pos, a)))
        .sum();
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = pos.len() as f64;
    #[expect(clippy::cast_possible_truncation, reason = "a distance")]
    let mean = (total / n) as f32;
    mean
}

/// A cell side for `pos`: about one fish per cell where they are spread evenly.
fn spread_cell(pos: &[Vec3]) -> f32 {
    let (lo, hi) = pos.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let extent = (hi - lo).max(Vec3::splat(1e-3));
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = pos.len() as f32;
    // Flat or line-like crowds fill few of the cube's cells: the cell also follows the
    // longest side, so a search never crosses thousands of empty cells.
    (extent.x * extent.y * extent.z / n)
        .cbrt()
        .max(extent.max_element() / n.cbrt())
        .max(1e-3)
}

/// Positions bucketed by cube cell, for neighbour queries in near-linear time.
struct Buckets {
    cell: f32,
    cells: std::collections::HashMap<[i32; 3], Vec<usize>>,
}

impl Buckets {
    fn key(cell: f32, p: Vec3) -> [i32; 3] {
        (p / cell).floor().as_ivec3().to_array()
    }

    fn new(pos: &[Vec3], cell: f32) -> Self {
        let mut cells: std::collections::HashMap<[i32; 3], Vec<usize>> =
            std::collections::HashMap::new();
        for (i, p) in pos.iter().enumerate() {
            cells.entry(Self::key(cell, *p)).or_default().push(i);
        }
        Self { cell, cells }
    }

    /// Calls `visit` with every point in the cells within `ring` cells of `p`'s.
    fn around(&self, p: Vec3, ring: i32, mut visit: impl FnMut(usize)) {
        let [x, y, z] = Self::key(self.cell, p);
        for dx in -ring..=ring {
            for dy in -ring..=ring {
                for dz in -ring..=ring {
                    if let Some(list) = self.cells.get(&[x + dx, y + dy, z + dz]) {
                        list.iter().copied().for_each(&mut visit);
                    }
                }
            }
        }
    }

    /// Distance from point `a` to its nearest other point: rings of cells outwards
    /// until one more ring could not hold anything nearer.
    fn nearest(&self, pos: &[Vec3], a: usize) -> f32 {
        let mut best = f32::INFINITY;
        for ring in 1.. {
            self.around(pos[a], ring, |b| {
                if b != a {
                    best = best.min(pos[a].distance(pos[b]));
                }
            });
            #[expect(clippy::cast_precision_loss, reason = "ring counts are small")]
            let reach = (ring as f32) * self.cell;
            if best <= reach || ring > 64 {
                break;
            }
        }
        if best.is_finite() {
            best
        } else {
            // Alone beyond 64 rings: the plain scan.
            pos.iter()
                .enumerate()
                .filter(|(b, _)| *b != a)
                .map(|(_, q)| pos[a].distance(*q))
                .fold(f32::INFINITY, f32::min)
        }
    }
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
/// largest first (single linkage, found through a hash grid of cells `link` wide: each
/// fish is compared with the fish of the 27 cells around it only).
#[must_use]
pub fn group_members(world: &World, fish: &[usize], link: f32) -> Vec<Vec<usize>> {
    let n = fish.len();
    let pos: Vec<Vec3> = fish.iter().map(|&i| world.fish.pos(i)).collect();
    let grid = Buckets::new(&pos, link.max(1e-3));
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
            grid.around(pos[a], 1, |b| {
                if label[b] == usize::MAX && pos[a].distance(pos[b]) < link {
                    label[b] = g;
                    members.push(fish[b]);
                    stack.push(b);
                }
            });
        }
        members.sort_unstable();
        out.push(members);
    }
    out.sort_by(|a, b| b.len().cmp(&a.len()).then(a[0].cmp(&b[0])));
    out
}

/// The rotation order parameter `M = |Σ r̂ᵢ × v̂ᵢ| / n` of the given fish, `rᵢ` from
/// their centroid: 1 when they circle it all the same way (a mill), near 0 otherwise.
#[must_use]
pub fn rotation(world: &World, fish: &[usize]) -> f32 {
    if fish.len() < 2 {
        return 0.0;
    }
    let c = centroid(world, fish);
    let sum: Vec3 = fish
        .iter()
        .map(|&i| {
            let r = (world.fish.pos(i) - c).normalize_or_zero();
            r.cross(world.fish.vel(i).normalize_or_zero())
        })
        .sum();
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = fish.len() as f32;
    sum.length() / n
}

/// What biologists measure of one species' fish at one moment.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GroupStats {
    /// Living fish.
    pub alive: usize,
    /// Polarisation `P` of all of them.
    pub polarisation: f32,
    /// Rotation `M` of all of them.
    pub rotation: f32,
    /// Number of groups (fish linked by chains of neighbours within the link distance).
    pub groups: usize,
    /// Fish in the largest group.
    pub largest: usize,
    /// Polarisation of the largest group.
    pub largest_polarisation: f32,
    /// Rotation of the largest group, about its own centroid.
    pub largest_rotation: f32,
    /// Mean distance to the nearest fish of the same set.
    pub nearest_neighbour: f32,
}

impl GroupStats {
    /// The measures of `fish`, groups linked within `link` metres.
    #[must_use]
    pub fn of(world: &World, fish: &[usize], link: f32) -> Self {
        let groups = group_members(world, fish, link);
        let largest = groups.first().map_or(&[][..], Vec::as_slice);
        Self {
            alive: fish.len(),
            polarisation: polarisation(world, fish),
            rotation: rotation(world, fish),
            groups: groups.len(),
            largest: largest.len(),
            largest_polarisation: polarisation(world, largest),
            largest_rotation: rotation(world, largest),
            nearest_neighbour: mean_nearest_neighbour(world, fish),
        }
    }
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
