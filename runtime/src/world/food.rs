//! Food in the tank: items of patches that grow back where they were eaten, and pellets
//! that feedings drop at the surface, which sink and go stale. Fish that sense `food`
//! see the items like fish of a tag; `forage` eats them.

use glam::Vec3;
use rand_xoshiro::Xoshiro128PlusPlus;
use shoal_schema::{Feeding, Food};

use crate::random::{self, unit};
use crate::tank::Tank;

/// One item of food.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoodItem {
    /// Where it is.
    pub pos: Vec3,
    /// What eating it adds to a `decay_topup` motivation's gut.
    pub value: f32,
    /// Whether it can be eaten now.
    pub present: bool,
    /// Seconds until an eaten patch item grows back, or a pellet's age.
    pub clock: f32,
    /// The `[[food]]` entry it belongs to.
    pub source: u16,
}

/// Every food item of the world and the feedings still to come.
#[derive(Debug, Clone, PartialEq)]
pub struct Pantry {
    /// The items, patches' first (always there, eaten or not), then pellets in drop
    /// order.
    pub items: Vec<FoodItem>,
    sources: Vec<Food>,
    /// Per source, how many of its feedings have dropped.
    dropped: Vec<usize>,
    /// The source the host's drops belong to, once it has dropped any.
    host: Option<usize>,
    rng: Xoshiro128PlusPlus,
}

/// The radius of a food item, metres: how near a fish must come to eat it.
pub const FOOD_RADIUS: f32 = 0.05;

impl Pantry {
    /// The scene's food, patches grown, from `seed` (its own stream, so food does not
    /// change the fish's random numbers).
    #[must_use]
    pub fn new(food: &[Food], tank: &Tank, seed: u64) -> Self {
        let mut rng = random::food_stream(seed);
        let mut items = Vec::new();
        for (i, source) in food.iter().enumerate() {
            let Food::Patch(p) = source else { continue };
            for _ in 0..p.items {
                let offset = random::random_direction(&mut rng) * p.radius * unit(&mut rng).cbrt();
                let (pos, _) = tank.constrain(Vec3::from(p.center) + offset, FOOD_RADIUS);
                items.push(FoodItem {
                    pos,
                    value: p.value,
                    present: true,
                    clock: 0.0,
                    source: u16::try_from(i).unwrap_or(u16::MAX),
                });
            }
        }
        Self {
            items,
            dropped: vec![0; food.len()],
            sources: food.to_vec(),
            host: None,
            rng,
        }
    }

    /// Whether there is, or will be, any food at all.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.sources.is_empty()
    }

    /// Items present now.
    #[must_use]
    pub fn present(&self) -> usize {
        self.items.iter().filter(|f| f.present).count()
    }

    /// Marks item `i` eaten; its value, or `None` when someone ate it first.
    pub fn eat(&mut self, i: usize) -> Option<f32> {
        let item = self.items.get_mut(i).filter(|f| f.present)?;
        item.present = false;
        item.clock = match self.sources.get(usize::from(item.source)) {
            Some(Food::Patch(p)) => p.regrow,
            _ => 0.0,
        };
        Some(item.value)
    }

    /// Advances the food by `dt` to `time` seconds: patches regrow, pellets sink and go
    /// stale, and feedings due by `time` drop their pellets.
    pub fn step(&mut self, tank: &Tank, time: f32, dt: f32) {
        let sources = &self.sources;
        for item in &mut self.items {
            match &sources[usize::from(item.source)] {
                Food::Patch(_) => {
                    if !item.present {
                        item.clock -= dt;
                        item.present = item.clock <= 0.0;
                    }
                }
                Food::Drop(d) => {
                    item.clock += dt;
                    let (pos, floor) =
                        tank.constrain(item.pos - Vec3::Y * d.sink * dt, FOOD_RADIUS);
                    // A pellet on the floor stays there.
                    item.pos = if floor.is_some() { item.pos } else { pos };
                    if item.clock >= d.stale_after {
                        item.present = false;
                    }
                }
            }
        }
        // Eaten and stale pellets go; patch items stay to regrow.
        self.items
            .retain(|f| f.present || matches!(sources[usize::from(f.source)], Food::Patch(_)));
        for (i, source) in self.sources.iter().enumerate() {
            let Food::Drop(d) = source else { continue };
            while d.at.get(self.dropped[i]).is_some_and(|&at| at <= time) {
                self.dropped[i] += 1;
                let surface = tank.max.y - 2.0 * FOOD_RADIUS;
                drop_pellets(&mut self.items, &mut self.rng, tank, (d, surface), i);
            }
        }
    }

    /// Drops `count` pellets about `at` now, as the host asks (a game's feeding): they
    /// sink and go stale as a file's feeding does.
    pub fn drop_at(&mut self, tank: &Tank, at: Vec3, count: u32) {
        let feeding = Feeding::by_host([at.x, at.z], count);
        // Every host drop shares one source: its pellets sink and go stale alike.
        let source = *self.host.get_or_insert_with(|| {
            self.sources.push(Food::Drop(feeding.clone()));
            self.dropped.push(0);
            self.sources.len() - 1
        });
        drop_pellets(
            &mut self.items,
            &mut self.rng,
            tank,
            (&feeding, at.y),
            source,
        );
    }
}

/// One feeding: `d.count` pellets at random in its disc, at height `y` (just under the
/// surface for a file's feeding).
fn drop_pellets(
    items: &mut Vec<FoodItem>,
    rng: &mut Xoshiro128PlusPlus,
    tank: &Tank,
    (d, y): (&Feeding, f32),
    source: usize,
) {
    for _ in 0..d.count {
        let angle = unit(rng) * std::f32::consts::TAU;
        let r = d.radius * unit(rng).sqrt();
        let at = Vec3::new(
            d.center[0] + r * angle.cos(),
            y,
            d.center[1] + r * angle.sin(),
        );
        let (pos, _) = tank.constrain(at, FOOD_RADIUS);
        items.push(FoodItem {
            pos,
            value: d.value,
            present: true,
            clock: 0.0,
            source: u16::try_from(source).unwrap_or(u16::MAX),
        });
    }
}
