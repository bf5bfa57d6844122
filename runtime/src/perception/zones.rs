//! The zones of Couzin et al. (2002) around a schooling fish: what it senses of its mates
//! in each, gathered in the same pass as everything else it sees.

use glam::Vec3;

use super::senses::Neighbour;

/// The outer radii of the three zones, from the fish's centre, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zones {
    /// Repulsion: mates closer than this are avoided (`r_r`).
    pub repulsion: f32,
    /// Orientation: mates closer than this (and not repelling) are aligned with
    /// (`r_r + Δr_o`).
    pub orientation: f32,
    /// Attraction: mates closer than this (and farther than orientation) are headed for
    /// (`r_r + Δr_o + Δr_a`).
    pub attraction: f32,
}

/// Sums over the mates in view, zone by zone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZoneSense {
    /// Mates in the zone of repulsion.
    pub repelled: u32,
    /// Σ r̂ᵢⱼ over them (unit vectors towards each).
    pub towards_repelling: Vec3,
    /// Mates in the zone of orientation.
    pub aligned: u32,
    /// Σ v̂ⱼ over them.
    pub headings: Vec3,
    /// Mates in the zone of attraction.
    pub attracted: u32,
    /// Σ r̂ᵢⱼ over them.
    pub towards_attracting: Vec3,
}

impl ZoneSense {
    /// No mate in any zone.
    pub const EMPTY: Self = Self {
        repelled: 0,
        towards_repelling: Vec3::ZERO,
        aligned: 0,
        headings: Vec3::ZERO,
        attracted: 0,
        towards_attracting: Vec3::ZERO,
    };

    /// Adds a mate in view to the zone its distance puts it in.
    #[inline]
    pub fn add(&mut self, n: &Neighbour, zones: &Zones) {
        let d = n.distance;
        let towards = n.offset * n.inv_distance;
        if d < zones.repulsion {
            self.repelled += 1;
            self.towards_repelling += towards;
        } else if d < zones.orientation {
            self.aligned += 1;
            self.headings += n.velocity.normalize_or_zero();
        } else if d < zones.attraction {
            self.attracted += 1;
            self.towards_attracting += towards;
        }
    }

    /// The direction Couzin's rules ask for, given the fish's own `heading`: away from
    /// repelling mates if there are any; else the mean of the orientation and attraction
    /// directions that are present (the fish's own heading counts in orientation); `None`
    /// with no mate in any zone.
    #[must_use]
    pub fn desired(&self, heading: Vec3) -> Option<Vec3> {
        if self.repelled > 0 {
            return Some((-self.towards_repelling).normalize_or(-heading));
        }
        let orient = (self.aligned > 0).then(|| (self.headings + heading).normalize_or_zero());
        let attract = (self.attracted > 0).then(|| self.towards_attracting.normalize_or_zero());
        match (orient, attract) {
            (Some(o), Some(a)) => Some((o + a).normalize_or(o)),
            (Some(d), None) | (None, Some(d)) => Some(d),
            (None, None) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mate(offset: Vec3, velocity: Vec3) -> Neighbour {
        Neighbour {
            index: 0,
            offset,
            distance: offset.length(),
            inv_distance: 1.0 / offset.length(),
            velocity,
            hunting: false,
            crowd: 0,
        }
    }

    const ZONES: Zones = Zones {
        repulsion: 1.0,
        orientation: 3.0,
        attraction: 8.0,
    };

    #[test]
    fn repulsion_overrides_the_other_zones() {
        let mut z = ZoneSense::EMPTY;
        z.add(&mate(Vec3::X * 0.5, Vec3::Z), &ZONES);
        z.add(&mate(Vec3::Z * 5.0, Vec3::Z), &ZONES);
        let d = z.desired(Vec3::X).expect("a direction");
        assert!((d - -Vec3::X).length() < 1e-6, "{d}");
    }

    #[test]
    fn orientation_and_attraction_are_averaged() {
        let mut z = ZoneSense::EMPTY;
        z.add(&mate(Vec3::Y * 2.0, Vec3::Z), &ZONES);
        z.add(&mate(Vec3::X * 5.0, Vec3::Z), &ZONES);
        z.add(&mate(Vec3::X * 9.0, Vec3::Y), &ZONES); // beyond every zone
        let d = z.desired(Vec3::Z).expect("a direction");
        assert!((d - (Vec3::Z + Vec3::X).normalize()).length() < 1e-6, "{d}");
        assert_eq!((z.repelled, z.aligned, z.attracted), (0, 1, 1));
        assert_eq!(ZoneSense::EMPTY.desired(Vec3::Z), None);
    }
}
