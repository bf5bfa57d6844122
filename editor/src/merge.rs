//! Three-way merging of a species file changed on disk while it has unsaved edits: the
//! text the edits started from, the disk's and the editor's. Lines only one side changed
//! take that side's text; lines both changed differently are a clash for the user.

use crate::command::Side;

/// One stretch of a merge.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Part {
    /// Text both sides agree on (or only one changed).
    Agreed(String),
    /// Lines both sides changed, differently.
    Clash {
        /// The editor's lines.
        mine: String,
        /// The disk's lines.
        disk: String,
        /// Whose lines the user chose, once chosen.
        chosen: Option<Side>,
    },
}

/// A disk change that clashes with unsaved edits, until every clash is settled.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Conflict {
    /// The text on disk.
    pub disk: String,
    /// The merge, stretch by stretch.
    pub parts: Vec<Part>,
}

/// What merging gives.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Merged {
    /// Every change fits with every other: the merged text.
    Clean(String),
    /// Some lines clash.
    Clashes(Conflict),
}

/// Merges `mine` and `disk`, both edited from `base`.
#[must_use]
pub fn three_way(base: &str, mine: &str, disk: &str) -> Merged {
    match diffy::merge(base, mine, disk) {
        Ok(text) => Merged::Clean(text),
        Err(marked) => {
            let conflict = Conflict {
                disk: disk.to_owned(),
                parts: parts_of(&marked),
            };
            match conflict.resolved() {
                Some(text) => Merged::Clean(text),
                None => Merged::Clashes(conflict),
            }
        }
    }
}

/// The stretches of a merge written with diff3 conflict markers (`<<<<<<<` ours,
/// `|||||||` base, `=======` theirs, `>>>>>>>`). A clash whose lines are the same keys
/// on all three sides, each changed by one side only (two neighbouring keys edited, one
/// by each), is merged key by key: only lines both changed differently clash.
fn parts_of(marked: &str) -> Vec<Part> {
    #[derive(PartialEq)]
    enum At {
        Agreed,
        Mine,
        Base,
        Disk,
    }
    let mut parts: Vec<Part> = Vec::new();
    let mut agreed = String::new();
    let (mut mine, mut base, mut disk) = (String::new(), String::new(), String::new());
    let mut at = At::Agreed;
    for line in marked.split_inclusive('\n') {
        let text = line.trim_end_matches(['\n', '\r']);
        match at {
            At::Agreed if text.starts_with("<<<<<<<") => at = At::Mine,
            At::Mine if text.starts_with("|||||||") => at = At::Base,
            At::Mine | At::Base if text == "=======" => at = At::Disk,
            At::Disk if text.starts_with(">>>>>>>") => {
                let (m, b, d) = (
                    std::mem::take(&mut mine),
                    std::mem::take(&mut base),
                    std::mem::take(&mut disk),
                );
                let merged = by_key(&b, &m, &d).unwrap_or_else(|| {
                    vec![Part::Clash {
                        mine: m,
                        disk: d,
                        chosen: None,
                    }]
                });
                for part in merged {
                    match part {
                        Part::Agreed(text) => agreed.push_str(&text),
                        clash @ Part::Clash { .. } => {
                            if !agreed.is_empty() {
                                parts.push(Part::Agreed(std::mem::take(&mut agreed)));
                            }
                            parts.push(clash);
                        }
                    }
                }
                at = At::Agreed;
            }
            At::Agreed => agreed.push_str(line),
            At::Mine => mine.push_str(line),
            At::Base => base.push_str(line),
            At::Disk => disk.push_str(line),
        }
    }
    if !agreed.is_empty() {
        parts.push(Part::Agreed(agreed));
    }
    parts
}

/// Lines merged one by one when the three sides have the same keys in the same order:
/// a line one side changed takes that side's, a line both changed differently is a
/// clash of its own. `None` when the keys do not line up.
fn by_key(base: &str, mine: &str, disk: &str) -> Option<Vec<Part>> {
    let key = |line: &str| line.split('=').next().unwrap_or(line).trim().to_owned();
    let lines = |t: &str| {
        t.split_inclusive('\n')
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    let (b, m, d) = (lines(base), lines(mine), lines(disk));
    let aligned = b.len() == m.len()
        && b.len() == d.len()
        && b.iter()
            .zip(&m)
            .zip(&d)
            .all(|((b, m), d)| key(b) == key(m) && key(b) == key(d));
    aligned.then(|| {
        b.iter()
            .zip(m)
            .zip(d)
            .map(|((b, m), d)| {
                if m == *b || m == d {
                    Part::Agreed(d)
                } else if d == *b {
                    Part::Agreed(m)
                } else {
                    Part::Clash {
                        mine: m,
                        disk: d,
                        chosen: None,
                    }
                }
            })
            .collect()
    })
}

impl Conflict {
    /// How many clashes are still to settle.
    #[must_use]
    pub fn open(&self) -> usize {
        self.parts
            .iter()
            .filter(|p| matches!(p, Part::Clash { chosen: None, .. }))
            .count()
    }

    /// Settles every clash with `side`.
    pub fn choose_all(&mut self, side: Side) {
        for part in &mut self.parts {
            if let Part::Clash { chosen, .. } = part {
                *chosen = Some(side);
            }
        }
    }

    /// Settles clash `index` (counting clashes only) with `side`.
    pub fn choose(&mut self, index: usize, side: Side) {
        let clash = self
            .parts
            .iter_mut()
            .filter_map(|p| match p {
                Part::Clash { chosen, .. } => Some(chosen),
                Part::Agreed(_) => None,
            })
            .nth(index);
        if let Some(chosen) = clash {
            *chosen = Some(side);
        }
    }

    /// The merged text, once every clash is settled.
    #[must_use]
    pub fn resolved(&self) -> Option<String> {
        self.parts
            .iter()
            .map(|p| match p {
                Part::Agreed(text) => Some(text.as_str()),
                Part::Clash { mine, disk, chosen } => chosen.map(|side| match side {
                    Side::Mine => mine.as_str(),
                    Side::Disk => disk.as_str(),
                }),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "name = \"tetra\"\nmass = 12.0\n\n[body]\nlength = 0.04\nmax_speed = 0.3\ncruise_speed = 0.1\n";

    #[test]
    fn changes_to_different_keys_merge_cleanly() {
        let mine = BASE.replace("cruise_speed = 0.1", "cruise_speed = 0.2");
        let disk = BASE.replace("mass = 12.0", "mass = 14.0");
        let Merged::Clean(text) = three_way(BASE, &mine, &disk) else {
            panic!("a clash");
        };
        assert!(
            text.contains("mass = 14.0") && text.contains("cruise_speed = 0.2"),
            "{text}"
        );
    }

    #[test]
    fn changes_to_neighbouring_keys_merge_key_by_key() {
        let mine = BASE.replace("max_speed = 0.3", "max_speed = 0.5");
        let disk = BASE.replace("cruise_speed = 0.1", "cruise_speed = 0.2");
        let Merged::Clean(text) = three_way(BASE, &mine, &disk) else {
            panic!("a clash");
        };
        assert!(
            text.contains("max_speed = 0.5") && text.contains("cruise_speed = 0.2"),
            "{text}"
        );
    }

    #[test]
    fn changes_to_one_key_clash_until_chosen() {
        let mine = BASE.replace("mass = 12.0", "mass = 13.0");
        let disk = BASE.replace("mass = 12.0", "mass = 14.0");
        let Merged::Clashes(mut c) = three_way(BASE, &mine, &disk) else {
            panic!("no clash");
        };
        assert_eq!(c.open(), 1);
        assert_eq!(c.resolved(), None);
        c.choose(0, Side::Disk);
        assert_eq!(c.resolved().as_deref(), Some(disk.as_str()));
        c.choose(0, Side::Mine);
        assert_eq!(c.resolved().as_deref(), Some(mine.as_str()));
    }
}
