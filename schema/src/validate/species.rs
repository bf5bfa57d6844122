//! Checks that need the whole species: names, tags, the state graph and the guards.

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::ops::Range;

mod machine;

use crate::compiled::Machine;
use crate::diagnostic::Diagnostic;
use crate::expr::{self, Program, Resolver, suggest};
use crate::source::{KeyPath, SourceDoc};
use crate::species::{Behaviour, FOOD_TAG, KIN_TAG, SpeciesFile};

/// Runs every semantic check; returns the findings and, when there is no error, the machine.
pub fn check(file: &SpeciesFile, doc: &SourceDoc) -> (Vec<Diagnostic>, Option<Machine>) {
    let mut c = Checker {
        file,
        doc,
        out: Vec::new(),
    };
    c.identity();
    c.body();
    c.per_step_noise();
    c.gait();
    c.tags();
    c.names();
    let guards = c.guards();
    let rates = c.rates(&guards);
    let machine = c.machine(&guards).map(|m| Machine { rates, ..m });
    let ok = !c.out.iter().any(Diagnostic::is_error);
    (c.out, machine.filter(|_| ok))
}

struct Checker<'a> {
    file: &'a SpeciesFile,
    doc: &'a SourceDoc,
    out: Vec<Diagnostic>,
}

fn path(text: &str) -> KeyPath {
    KeyPath::parse(text)
}

impl<'a> Checker<'a> {
    /// Records a finding at the value of `at` and returns it for a help line.
    fn push(&mut self, diagnostic: Diagnostic, at: &KeyPath) -> &mut Diagnostic {
        let span = self.doc.value_span(at);
        self.out.push(diagnostic.at(span));
        let last = self.out.len() - 1;
        &mut self.out[last]
    }

    fn error(&mut self, code: &'static str, at: &KeyPath, message: String) -> &mut Diagnostic {
        self.push(Diagnostic::error(code, at.to_string(), message), at)
    }

    fn warn(&mut self, code: &'static str, at: &KeyPath, message: String) -> &mut Diagnostic {
        self.push(Diagnostic::warning(code, at.to_string(), message), at)
    }

    fn identity(&mut self) {
        let name = &self.file.name;
        if !is_snake(name) {
            let fixed: String = name
                .trim()
                .to_lowercase()
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            let d = self.error(
                "bad-name",
                &path("name"),
                format!("species name `{name}` is not snake_case"),
            );
            d.help = Some(format!(
                "use lowercase letters, digits and `_`, e.g. `{fixed}`; put the pretty name in `display_name`"
            ));
        }
    }

    fn body(&mut self) {
        let b = &self.file.body;
        if b.min_speed > b.cruise_speed {
            self.error(
                "speed-order",
                &path("body.min_speed"),
                format!(
                    "`body.min_speed` ({}) is above `body.cruise_speed` ({})",
                    b.min_speed, b.cruise_speed
                ),
            )
            .help = Some("speeds must satisfy min_speed ≤ cruise_speed ≤ max_speed".into());
        }
        if b.cruise_speed > b.max_speed {
            self.error(
                "speed-order",
                &path("body.cruise_speed"),
                format!(
                    "`body.cruise_speed` ({}) is above `body.max_speed` ({})",
                    b.cruise_speed, b.max_speed
                ),
            )
            .help = Some("speeds must satisfy min_speed ≤ cruise_speed ≤ max_speed".into());
        }
    }

    /// A burst-and-coast gait whose numbers cannot make one: a kick no faster than the
    /// speed a glide ends at, faster than the body's top speed, or a kick that lasts the
    /// whole interval (no glide).
    fn gait(&mut self) {
        let b = &self.file.body;
        let crate::species::Gait::BurstCoast(g) = b.gait else {
            return;
        };
        let at = |key: &str| path("body.gait").key(key);
        if g.kick_speed <= b.min_speed {
            self.error(
                "gait-order",
                &at("kick_speed"),
                format!(
                    "`body.gait.kick_speed` ({}) is not above `body.min_speed` ({}), where a glide ends",
                    g.kick_speed, b.min_speed
                ),
            )
            .help = Some("a kick must speed the fish up: min_speed < kick_speed ≤ max_speed".into());
        } else if g.kick_speed > b.max_speed {
            self.error(
                "gait-order",
                &at("kick_speed"),
                format!(
                    "`body.gait.kick_speed` ({}) is above `body.max_speed` ({})",
                    g.kick_speed, b.max_speed
                ),
            )
            .help =
                Some("a kick must speed the fish up: min_speed < kick_speed ≤ max_speed".into());
        }
        // An interval out of range has its own error.
        if g.interval > 0.0 && g.kick_duration >= g.interval {
            self.error(
                "gait-order",
                &at("kick_duration"),
                format!(
                    "`body.gait.kick_duration` ({} s) is not shorter than `body.gait.interval` ({} s): the fish would never glide",
                    g.kick_duration, g.interval
                ),
            )
            .help = Some("the interval runs from one kick's start to the next's: kick_duration < interval".into());
        }
    }

    /// A zone model's `noise` written per step: the same fish would be another animal at
    /// another `dt`, so it is read at a scene's `dt` and the per-second value suggested.
    fn per_step_noise(&mut self) {
        let file = self.file;
        for (name, b) in &file.behaviours {
            let Behaviour::School(school) = b else {
                continue;
            };
            let (Some(sigma), None) = (school.noise, school.noise_rate) else {
                continue;
            };
            let at = path("behaviours").key(name).key("noise");
            let reference = crate::species::School::NOISE_REFERENCE_DT;
            let rate = school.noise_rate_at(reference);
            let d = self.warn(
                "per-step-noise",
                &at,
                format!(
                    "`noise = {sigma}` is radians per step, so this fish turns differently at another `dt`"
                ),
            );
            d.help = Some(format!(
                "write `noise_rate` in rad/√s instead (σ / √dt: `noise_rate = {rate:.4}` at dt = {reference} s); until then each scene converts it at its own `dt`"
            ));
        }
    }

    fn duplicates(&mut self, list: &[String], at: &str) {
        let mut seen = HashSet::new();
        for (i, item) in list.iter().enumerate() {
            if !seen.insert(item) {
                self.error(
                    "duplicate",
                    &path(at).index(i),
                    format!("`{item}` is listed twice in `{at}`"),
                );
            }
        }
    }

    fn tags(&mut self) {
        let file = self.file;
        self.duplicates(&file.tags, "tags");
        self.duplicates(&file.perception.sees, "perception.sees");
        for (tag, meaning) in [(KIN_TAG, "my own species"), (FOOD_TAG, "the scene's food")] {
            if let Some(i) = file.tags.iter().position(|t| t == tag) {
                self.error(
                    "reserved-name",
                    &path("tags").index(i),
                    format!("`{tag}` is reserved: it means \"{meaning}\" in `perception.sees`"),
                );
            }
        }
        for (name, b) in &file.behaviours {
            if matches!(b, Behaviour::Forage(_))
                && !file.perception.sees.iter().any(|t| t == FOOD_TAG)
            {
                self.error(
                    "unknown-tag",
                    &path("behaviours").key(name),
                    format!("behaviour `{name}` forages, but the species does not sense food"),
                )
                .help = Some("add \"food\" to `perception.sees`".into());
            }
        }
        let sees = &file.perception.sees;
        let check = |c: &mut Self, tags: &[String], at: KeyPath| {
            for (i, tag) in tags.iter().enumerate() {
                if !sees.contains(tag) {
                    let help = suggest(tag, sees.iter().map(String::as_str))
                        .unwrap_or_else(|| format!("add \"{tag}\" to `perception.sees`"));
                    c.error(
                        "unknown-tag",
                        &at.index(i),
                        format!("`{tag}` is not a tag this species sees (`perception.sees`)"),
                    )
                    .help = Some(help);
                }
            }
        };
        for (name, m) in &file.motivations {
            let at = path("motivations").key(name);
            check(self, m.tags(), at.key("fears"));
            if let crate::species::Motivation::Proximity(p) = m
                && p.fears.is_empty()
            {
                self.warn(
                    "fear-without-tag",
                    &at,
                    format!("motivation `{name}` fears nothing: `fears` is empty, so it stays 0"),
                )
                .help = Some("list the tags it fears, e.g. fears = [\"predator\"]".into());
            }
        }
        for (name, b) in &file.behaviours {
            if let Some((key, tags)) = b.tags() {
                let at = path("behaviours").key(name);
                check(self, tags, at.key(key));
                if tags.is_empty() && !b.untagged_means_kin() {
                    self.warn(
                        "no-target",
                        &at.key(key),
                        format!(
                            "behaviour `{name}` ({}) lists no tags, so it never acts",
                            b.kind()
                        ),
                    );
                }
            }
        }
    }

    fn names(&mut self) {
        let file = self.file;
        for name in file.motivations.keys() {
            if crate::expr::is_reserved(name) {
                self.error(
                    "reserved-name",
                    &path("motivations").key(name),
                    format!("`{name}` is a built-in name of the guard language"),
                );
            }
        }
        for name in file.guards.keys() {
            let at = path("guards").key(name);
            if crate::expr::is_reserved(name) {
                self.error(
                    "reserved-name",
                    &at,
                    format!("`{name}` is a built-in name of the guard language"),
                );
            } else if file.motivations.contains_key(name) {
                self.error(
                    "duplicate",
                    &at,
                    format!("guard `{name}` has the name of a motivation, so `{name}` in a guard would be ambiguous"),
                )
                .help = Some("rename the guard, e.g. `is_{name}`".to_owned().replace("{name}", name));
            }
        }
    }

    /// The span in the file of `inner`, a byte range of `decoded`, the value of the string
    /// at `at`, for pointing into expressions. When the source spells the string differently
    /// from its value (escapes such as `\t`, line continuations) offsets into the value do
    /// not carry over to the file, so the whole string is underlined instead.
    fn string_span(
        &self,
        at: &KeyPath,
        decoded: &str,
        inner: &Range<usize>,
    ) -> Option<Range<usize>> {
        let outer = self.doc.value_span(at)?;
        let raw = self.doc.text().get(outer.clone())?;
        let quotes = if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
            3
        } else {
            1
        };
        let mut body = raw
            .get(quotes..raw.len().saturating_sub(quotes))
            .unwrap_or_default();
        if quotes == 3 {
            // A newline right after the opening quotes is not part of the value.
            body = body
                .strip_prefix("\r\n")
                .or_else(|| body.strip_prefix('\n'))
                .unwrap_or(body);
        }
        let same = body == decoded
            && inner.start <= inner.end
            && body.is_char_boundary(inner.start)
            && body.is_char_boundary(inner.end);
        match raw.len().checked_sub(quotes + body.len()) {
            Some(open) if same => {
                let offset = outer.start + open;
                Some(offset + inner.start..offset + inner.end)
            }
            _ => Some(outer),
        }
    }

    /// Compiles one expression, reporting parse and name errors inside the string.
    fn expression(&mut self, text: &str, at: &KeyPath, names: &Names<'_>) -> Option<Program> {
        let (message, span, help, code) = match expr::parse(text) {
            Err(e) => (e.message, e.span, None, "guard-syntax"),
            Ok(ast) => match expr::compile(&ast, names) {
                Ok(program) => return Some(program),
                Err(e) => {
                    let code = if e.message.starts_with("unknown tag") {
                        "unknown-tag"
                    } else if e.message.starts_with("unknown state") {
                        "unknown-state"
                    } else if e.message.contains("refers to itself") {
                        "guard-cycle"
                    } else if e.message.contains("at most")
                        || e.message.contains("a chain of more than")
                        || e.message.contains("operations once")
                    {
                        "guard-too-large"
                    } else {
                        "unknown-name"
                    };
                    (e.message, e.span, e.help, code)
                }
            },
        };
        let span = self.string_span(at, text, &span);
        self.out.push(
            Diagnostic::error(
                code,
                at.to_string(),
                format!("in guard `{}`: {message}", elide(text, 80)),
            )
            .at(span)
            .help(help),
        );
        None
    }

    fn guards(&mut self) -> Names<'a> {
        let file = self.file;
        let names = Names::new(file);
        for (name, text) in &file.guards {
            self.expression(text, &path("guards").key(name), &names);
        }
        names
    }
}

/// Whether `name` is `snake_case`: a lowercase letter, then lowercase letters, digits
/// and `_` (species, state and event names).
#[must_use]
pub fn is_snake(name: &str) -> bool {
    !name.is_empty()
        && name.starts_with(|c: char| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// How many named guards may name one another in a row: the resolver inlines them one
/// within another, so the chain's length is bounded rather than the stack.
pub const MAX_GUARD_NESTING: usize = 32;

/// Resolves names in guards for one species: motivations, sensed tags, states, and
/// other guards (inlined, cycles and over-long chains refused). Tools that compile an
/// expression against a species (the editor's breakpoints and "why (not)") use it too.
pub struct Names<'a> {
    file: &'a SpeciesFile,
    compiled: RefCell<HashMap<String, Result<Program, String>>>,
    visiting: RefCell<Vec<String>>,
}

impl<'a> Names<'a> {
    /// The names of `file`.
    #[must_use]
    pub fn new(file: &'a SpeciesFile) -> Self {
        Self {
            file,
            compiled: RefCell::default(),
            visiting: RefCell::default(),
        }
    }
}

impl Resolver for Names<'_> {
    fn motivation(&self, name: &str) -> Option<u16> {
        self.file
            .motivations
            .get_index_of(name)
            .and_then(|i| u16::try_from(i).ok())
    }

    fn tag(&self, name: &str) -> Option<u16> {
        self.file
            .perception
            .sees
            .iter()
            .position(|t| t == name)
            .and_then(|i| u16::try_from(i).ok())
    }

    fn guard(&self, name: &str) -> Option<Result<Program, String>> {
        let text = self.file.guards.get(name)?;
        if let Some(done) = self.compiled.borrow().get(name) {
            return Some(done.clone());
        }
        if self.visiting.borrow().iter().any(|v| v == name) {
            let mut chain = self.visiting.borrow().clone();
            chain.push(name.to_owned());
            return Some(Err(format!(
                "guard `{name}` refers to itself: {}",
                chain.join(" → ")
            )));
        }
        if self.visiting.borrow().len() >= MAX_GUARD_NESTING {
            let chain = self.visiting.borrow();
            return Some(Err(format!(
                "guard `{name}` is named through a chain of more than {MAX_GUARD_NESTING} guards ({} → … → {name}): name fewer guards in a row",
                chain.first().map_or(name, String::as_str)
            )));
        }
        self.visiting.borrow_mut().push(name.to_owned());
        let result = match expr::parse(text) {
            Err(_) => Err(format!("guard `{name}` does not parse")),
            Ok(ast) => expr::compile(&ast, self).map_err(|e| {
                if [
                    "refers to itself",
                    "a chain of more than",
                    "operations once",
                ]
                .iter()
                .any(|m| e.message.contains(m))
                {
                    e.message
                } else {
                    format!("guard `{name}` is invalid")
                }
            }),
        };
        self.visiting.borrow_mut().pop();
        self.compiled
            .borrow_mut()
            .insert(name.to_owned(), result.clone());
        Some(result)
    }

    fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.file.motivations.keys().cloned().collect();
        names.extend(self.file.guards.keys().cloned());
        names.extend(expr::Builtin::ALL.map(|b| b.name().to_owned()));
        names
    }

    fn tags(&self) -> Vec<String> {
        self.file.perception.sees.clone()
    }

    fn state(&self, name: &str) -> Option<u16> {
        self.file
            .states
            .get_index_of(name)
            .and_then(|i| u16::try_from(i).ok())
    }

    fn states(&self) -> Vec<String> {
        self.file.states.keys().cloned().collect()
    }

    fn event(&self, name: &str) -> Option<u16> {
        self.file
            .event_names()
            .iter()
            .position(|e| e == name)
            .and_then(|i| u16::try_from(i).ok())
    }

    fn events(&self) -> Vec<String> {
        self.file.event_names()
    }
}

/// `text` cut to about `max` characters with `…` when longer, so a long guard is not
/// echoed whole in every message about it.
fn elide(text: &str, max: usize) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(max) {
        None => text.into(),
        Some((at, _)) => format!("{}…", &text[..at]).into(),
    }
}
