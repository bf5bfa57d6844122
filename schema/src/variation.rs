//! Individuals that differ. Any number of a species' body, perception, motivations,
//! behaviours or states may be written as a distribution instead
//! (`cruise_speed = { mean = 1.2, sd = 0.15 }`), drawn once per fish when it spawns.
//!
//! The loader reads each distribution out of the text and puts its central value (the
//! mean, the midpoint, the median) in its place, blank-padded to the same length, so
//! every later check and every span sees an ordinary number at the key: the central
//! value is validated as the key is, and the species as a whole is the typical fish.

use serde_json::Value as Json;
use toml_edit::Value;

use crate::diagnostic::Diagnostic;
use crate::source::{KeyPath, Node, Seg, SourceDoc};
use crate::validate::keys;

/// The tables whose numbers may vary between individuals.
pub const VARYING_TABLES: &[&str] = &["body", "perception", "motivations", "behaviours", "states"];

/// A distribution a number is drawn from, one draw per fish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// `{ mean, sd }`: normal.
    Normal {
        /// The mean.
        mean: f64,
        /// The standard deviation.
        sd: f64,
    },
    /// `{ min, max }`: uniform between the two.
    Uniform {
        /// The smallest value.
        min: f64,
        /// The largest value.
        max: f64,
    },
    /// `{ median, log_sd }`: log-normal, for sizes (the logarithm is normal with
    /// standard deviation `log_sd`, so a fish is as likely to be twice the median as
    /// half of it).
    LogNormal {
        /// The median.
        median: f64,
        /// The standard deviation of the natural logarithm.
        log_sd: f64,
    },
}

impl Distribution {
    /// The value the species stands for in its own right: the mean, the midpoint or the
    /// median.
    #[must_use]
    pub fn central(&self) -> f64 {
        match *self {
            Self::Normal { mean, .. } => mean,
            Self::Uniform { min, max } => min.midpoint(max),
            Self::LogNormal { median, .. } => median,
        }
    }

    /// The share of draws at or below `x`.
    #[must_use]
    pub fn cdf(&self, x: f64) -> f64 {
        use statrs::distribution::{ContinuousCDF as _, LogNormal, Normal, Uniform};
        let point = |at: f64| if x >= at { 1.0 } else { 0.0 };
        match *self {
            Self::Normal { mean, sd } => {
                Normal::new(mean, sd).map_or_else(|_| point(mean), |d| d.cdf(x))
            }
            Self::Uniform { min, max } => {
                Uniform::new(min, max).map_or_else(|_| point(min), |d| d.cdf(x))
            }
            Self::LogNormal { median, log_sd } => {
                LogNormal::new(median.ln(), log_sd).map_or_else(|_| point(median), |d| d.cdf(x))
            }
        }
    }

    /// The value below which a share `p` (strictly between 0 and 1) of draws fall.
    #[must_use]
    pub fn quantile(&self, p: f64) -> f64 {
        use statrs::distribution::{ContinuousCDF as _, LogNormal, Normal, Uniform};
        match *self {
            Self::Normal { mean, sd } => Normal::new(mean, sd).map_or(mean, |d| d.inverse_cdf(p)),
            Self::Uniform { min, max } => Uniform::new(min, max).map_or(min, |d| d.inverse_cdf(p)),
            Self::LogNormal { median, log_sd } => {
                LogNormal::new(median.ln(), log_sd).map_or(median, |d| d.inverse_cdf(p))
            }
        }
    }

    /// The distribution as a file writes it.
    #[must_use]
    pub fn to_toml(&self) -> String {
        match *self {
            Self::Normal { mean, sd } => format!("{{ mean = {mean}, sd = {sd} }}"),
            Self::Uniform { min, max } => format!("{{ min = {min}, max = {max} }}"),
            Self::LogNormal { median, log_sd } => {
                format!("{{ median = {median}, log_sd = {log_sd} }}")
            }
        }
    }
}

/// One key that varies between individuals.
#[derive(Debug, Clone, PartialEq)]
pub struct Varying {
    /// The key, dotted (`body.cruise_speed`, `behaviours.school.speed`).
    pub key: KeyPath,
    /// What its values are drawn from.
    pub distribution: Distribution,
    /// The key's allowed range, from the schema: every draw is clamped into it.
    pub bounds: Bounds,
}

impl Varying {
    /// Whether it is drawn at each kick of a gait (a key of `body.gait`) rather than
    /// once for each fish.
    #[must_use]
    pub fn is_per_kick(&self) -> bool {
        matches!(self.key.0.as_slice(), [Seg::Key(b), Seg::Key(g), ..] if b == "body" && g == "gait")
    }
}

/// A key's allowed range (open ends where the schema gives none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The smallest allowed value.
    pub min: f64,
    /// Whether `min` itself is not allowed.
    pub min_exclusive: bool,
    /// The largest allowed value.
    pub max: f64,
}

impl Bounds {
    /// The allowed value nearest `x`: `x` itself when it is allowed.
    #[must_use]
    pub fn clamp(&self, x: f64) -> f64 {
        let x = x.min(self.max);
        if self.min_exclusive && x <= self.min {
            // The smallest step above an exclusive bound that an f32 key still holds.
            self.min + (self.min.abs() * 1e-6).max(1e-6)
        } else {
            x.max(self.min)
        }
    }

    fn of(schema: &Json) -> Self {
        let get = |k: &str| schema.get(k).and_then(Json::as_f64);
        let exclusive = get("exclusiveMinimum");
        Self {
            min: exclusive.or(get("minimum")).unwrap_or(f64::NEG_INFINITY),
            min_exclusive: exclusive.is_some(),
            max: get("maximum")
                .or(get("exclusiveMaximum"))
                .unwrap_or(f64::INFINITY),
        }
    }

    /// The range in words: `above 0`, `0 to 360`.
    fn describe(&self) -> String {
        let low = if self.min_exclusive {
            "above"
        } else {
            "at least"
        };
        match (self.min.is_finite(), self.max.is_finite()) {
            (true, true) => format!("{} to {}", self.min, self.max),
            (true, false) => format!("{low} {}", self.min),
            (false, true) => format!("at most {}", self.max),
            (false, false) => "any number".to_owned(),
        }
    }

    fn allows(&self, x: f64) -> bool {
        x <= self.max && (x > self.min || (!self.min_exclusive && x >= self.min))
    }
}

/// The keys of a distribution written at a number, with what each is.
pub const DISTRIBUTION_KEYS: [(&str, &str); 6] = [
    ("mean", "the mean of a normal distribution (`{ mean, sd }`)"),
    (
        "sd",
        "the standard deviation of a normal distribution, 0 or more",
    ),
    (
        "min",
        "the smallest value of a uniform distribution (`{ min, max }`)",
    ),
    ("max", "the largest value of a uniform distribution"),
    (
        "median",
        "the median of a log-normal distribution (`{ median, log_sd }`), above 0: for sizes",
    ),
    (
        "log_sd",
        "the standard deviation of a log-normal's natural logarithm, 0 or more",
    ),
];

/// The share of a key's draws beyond which a spread is warned of (clamped into the
/// key's range, or out of the body's speed order): more than one fish in a hundred.
pub const WIDE_SHARE: f64 = 0.01;

/// The body's speeds that must stay in order, slower first, for every fish drawn.
const SPEED_ORDER: [(&str, &str); 2] = [
    ("body.min_speed", "body.cruise_speed"),
    ("body.cruise_speed", "body.max_speed"),
];

/// Speeds whose spreads draw more than [`WIDE_SHARE`] of fish out of the body's order
/// (`min_speed` ≤ `cruise_speed` ≤ `max_speed`): the two keys, the drawn one first, and
/// what share of fish would be out of order.
pub(crate) fn speeds_out_of_order(
    body: &crate::species::Body,
    varying: &[Varying],
) -> Vec<([KeyPath; 2], String)> {
    let value = |key: &str| match key {
        "body.min_speed" => f64::from(body.min_speed),
        "body.cruise_speed" => f64::from(body.cruise_speed),
        _ => f64::from(body.max_speed),
    };
    let drawn = |key: &str| varying.iter().find(|v| v.key.to_string() == key);
    let mut out = Vec::new();
    for (slow, fast) in SPEED_ORDER {
        let share = match (drawn(slow), drawn(fast)) {
            (None, None) => continue,
            (Some(s), None) => 1.0 - s.distribution.cdf(value(fast)),
            (None, Some(f)) => f.distribution.cdf(value(slow)),
            (Some(s), Some(f)) => share_above(&s.distribution, &f.distribution),
        };
        if share > WIDE_SHARE {
            // The drawn key first (the faster one's when both are).
            let keys = if drawn(fast).is_some() {
                [fast, slow]
            } else {
                [slow, fast]
            };
            out.push((
                keys.map(KeyPath::parse),
                format!(
                    "{:.1} % of fish would draw a `{slow}` above their `{fast}`",
                    share * 100.0
                ),
            ));
        }
    }
    out
}

/// The share of independent draws of `a` and `b` in which `a` is the larger: the mean,
/// over `b`'s quantiles, of the share of `a` above each.
fn share_above(a: &Distribution, b: &Distribution) -> f64 {
    const STEPS: u32 = 1000;
    let total: f64 = (0..STEPS)
        .map(|k| 1.0 - a.cdf(b.quantile((f64::from(k) + 0.5) / f64::from(STEPS))))
        .sum();
    total / f64::from(STEPS)
}

/// What reading the distributions out of a file gives.
#[derive(Debug, Default)]
pub(crate) struct Extracted {
    /// The text with each distribution replaced by its central value, as long as before.
    pub text: String,
    /// The keys that vary.
    pub varying: Vec<Varying>,
    /// Distributions written wrong, or where nothing may vary.
    pub diagnostics: Vec<Diagnostic>,
}

/// Finds every distribution in `doc` (parsed from `text`) at a number of `schema`.
pub(crate) fn extract(doc: &SourceDoc, text: &str, schema: &Json) -> Extracted {
    let mut out = Extracted {
        text: text.to_owned(),
        ..Extracted::default()
    };
    visit(doc, doc.root(), &KeyPath::root(), schema, &mut out);
    out
}

fn visit(doc: &SourceDoc, node: Node<'_>, path: &KeyPath, schema: &Json, out: &mut Extracted) {
    if let Some(table) = node.value().and_then(Value::as_inline_table)
        && let Some(key) = keys::schema_at(schema, Some(doc), path)
        && matches!(keys::primary_type(key.schema), Some("number" | "integer"))
    {
        read_one(node, table, path, key.schema, out);
        return;
    }
    for (key, child) in node.entries() {
        visit(doc, child, &path.key(key.get()), schema, out);
    }
    for (i, child) in node.elements().into_iter().enumerate() {
        visit(doc, child, &path.index(i), schema, out);
    }
}

/// Reads one inline table found at a number: a distribution, checked, and put in place.
fn read_one(
    node: Node<'_>,
    table: &toml_edit::InlineTable,
    path: &KeyPath,
    schema: &Json,
    out: &mut Extracted,
) {
    let span = node.span();
    let mut error = |message: String, help: &str| {
        out.diagnostics.push(
            Diagnostic::error("bad-distribution", path.to_string(), message)
                .at(span.clone())
                .help(Some(help.to_owned())),
        );
    };
    let top = path.0.first().and_then(|s| match s {
        Seg::Key(k) => Some(k.as_str()),
        Seg::Index(_) => None,
    });
    if !top.is_some_and(|t| VARYING_TABLES.contains(&t)) {
        error(
            format!("`{path}` is the same for every fish: it cannot be a distribution"),
            "only numbers under body, perception, motivations, behaviours and states vary between individuals",
        );
        return;
    }
    if keys::primary_type(schema) == Some("integer") {
        error(
            format!("`{path}` is a whole number: it cannot be a distribution"),
            "write one number",
        );
        return;
    }
    let bounds = Bounds::of(schema);
    let distribution = match parse(table) {
        Ok(d) => d,
        Err(why) => {
            error(
                format!("`{path}`: {why}"),
                "write { mean = M, sd = S }, { min = A, max = B } or { median = M, log_sd = S }",
            );
            return;
        }
    };
    let outside = match distribution {
        Distribution::Uniform { min, max } => [min, max].into_iter().find(|x| !bounds.allows(*x)),
        Distribution::LogNormal { .. } if bounds.max <= 0.0 => Some(bounds.max),
        _ => None,
    };
    if let Some(x) = outside {
        error(
            format!("`{path}` is drawn between bounds the key does not allow ({x})"),
            "keep `min` and `max` inside the key's range (the reference gives it)",
        );
        return;
    }
    let clamped = distribution.cdf(bounds.min) + (1.0 - distribution.cdf(bounds.max));
    if clamped > WIDE_SHARE {
        out.diagnostics.push(
            Diagnostic::warning(
                "wide-spread",
                path.to_string(),
                format!(
                    "`{path}` = {}: {:.1} % of fish would draw a value outside the key's range ({}) and be clamped to its edge",
                    distribution.to_toml(),
                    clamped * 100.0,
                    bounds.describe()
                ),
            )
            .at(span.clone())
            .help(Some("narrow the spread, or draw between `min` and `max` inside the range".to_owned())),
        );
    }
    if let Some(span) = span {
        replace_keeping_length(&mut out.text, span, distribution.central());
    }
    out.varying.push(Varying {
        key: path.clone(),
        distribution,
        bounds,
    });
}

/// The distribution an inline table writes, or what is wrong with it.
fn parse(table: &toml_edit::InlineTable) -> Result<Distribution, String> {
    let get = |k: &str| -> Result<Option<f64>, String> {
        match table.get(k) {
            None => Ok(None),
            #[expect(clippy::cast_precision_loss, reason = "a parameter of a distribution")]
            Some(Value::Integer(i)) => Ok(Some(*i.value() as f64)),
            Some(Value::Float(f)) if f.value().is_finite() => Ok(Some(*f.value())),
            Some(_) => Err(format!("`{k}` must be a finite number")),
        }
    };
    let names: Vec<&str> = table.iter().map(|(k, _)| k).collect();
    let d = match (names.as_slice(), get("mean")?, get("sd")?) {
        (["mean", "sd"] | ["sd", "mean"], Some(mean), Some(sd)) => {
            Distribution::Normal { mean, sd }
        }
        _ => match (names.as_slice(), get("min")?, get("max")?) {
            (["min", "max"] | ["max", "min"], Some(min), Some(max)) => {
                Distribution::Uniform { min, max }
            }
            _ => match (names.as_slice(), get("median")?, get("log_sd")?) {
                (["median", "log_sd"] | ["log_sd", "median"], Some(median), Some(log_sd)) => {
                    Distribution::LogNormal { median, log_sd }
                }
                _ => {
                    return Err(format!(
                        "`{{ {} }}` is not a distribution",
                        names.join(", ")
                    ));
                }
            },
        },
    };
    match d {
        Distribution::Normal { sd, .. } if sd < 0.0 => {
            Err(format!("`sd` is {sd}; it must be 0 or more"))
        }
        Distribution::Uniform { min, max } if min > max => {
            Err(format!("`min` ({min}) is greater than `max` ({max})"))
        }
        Distribution::LogNormal { median, log_sd } if median <= 0.0 || log_sd < 0.0 => {
            Err(format!(
                "a log-normal needs a median above 0 and `log_sd` of 0 or more (got {median} and {log_sd})"
            ))
        }
        d => Ok(d),
    }
}

/// Writes `x` over `span` of `text`, padded with blanks (line breaks kept) so that every
/// other span in the file stays where it was.
fn replace_keeping_length(text: &mut String, span: std::ops::Range<usize>, x: f64) {
    let old = &text[span.clone()];
    #[expect(clippy::cast_possible_truncation, reason = "the keys are f32s")]
    let mut number = (x as f32).to_string();
    if number.len() > old.len() {
        number = format!("{x:.1e}");
    }
    let rest: String = old
        .chars()
        .skip(number.len())
        .map(|c| if c == '\n' { '\n' } else { ' ' })
        .collect();
    let blanks_for_multibyte = old.len() - number.len() - rest.len();
    text.replace_range(
        span,
        &format!("{number}{rest}{}", " ".repeat(blanks_for_multibyte)),
    );
}

impl crate::Species {
    /// One fish of this species: each key of [`crate::Species::variation`] set to its
    /// value in `values` (in that order; the caller draws and clamps them), and nothing
    /// varying any more. The state machine is compiled again only when a state's number
    /// varies.
    ///
    /// # Errors
    /// A value the file's types refuse (the caller clamps into [`Bounds`], so this means
    /// a schema and a type disagree).
    pub fn individual(&self, values: &[f64]) -> Result<Self, String> {
        let mut table = toml::Value::try_from(&self.file).map_err(|e| e.to_string())?;
        for (v, &x) in self.variation.iter().zip(values) {
            let slot = v.key.0.iter().try_fold(&mut table, |node, seg| match seg {
                Seg::Key(k) => node.get_mut(k.as_str()),
                Seg::Index(i) => node.get_mut(*i),
            });
            match slot {
                Some(slot) => *slot = toml::Value::Float(x),
                None => return Err(format!("`{}` is not in the file", v.key)),
            }
        }
        let file: crate::SpeciesFile = table
            .try_into()
            .map_err(|e: toml::de::Error| e.to_string())?;
        let machine = if self
            .variation
            .iter()
            .any(|v| v.key.0.first() == Some(&Seg::Key("states".into())))
        {
            let text = toml::to_string(&file).map_err(|e| e.to_string())?;
            let doc = SourceDoc::parse(&text).map_err(|e| e.to_string())?;
            crate::validate::species::check(&file, &doc)
                .1
                .ok_or_else(|| "the states no longer compile".to_owned())?
        } else {
            self.machine.clone()
        };
        Ok(Self {
            file,
            machine,
            variation: Vec::new(),
            ..self.clone()
        })
    }
}
