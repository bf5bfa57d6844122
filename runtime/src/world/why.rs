//! "Why (not)": a probed fish's outgoing transitions at the step it was probed, each
//! guard evaluated part by part on exactly what the fish's guards read then (the world's
//! probe), e.g. `hunger > 0.7` → `0.42 > 0.7` → false. The editor's Why panel and the
//! Bevy plugin's perception show the same text ([`Exit::headline`], [`Exit::lines`]).

use crate::world::{Probe, World};
use shoal_schema::SpeciesFile;
use shoal_schema::expr::{self, BinOp, Expr, ExprKind};

use shoal_schema::validate::species::Names;

/// One part of a guard, evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Its text in the guard.
    pub text: String,
    /// What its operands came to, for a comparison (`0.42 > 0.7`), or what a named guard
    /// stands for.
    pub detail: Option<String>,
    /// Its value (1 or 0 for comparisons and logic).
    pub value: f32,
}

/// One transition the fish could have taken.
#[derive(Debug, Clone, PartialEq)]
pub struct Exit {
    /// Index of the `[[transitions]]` entry.
    pub source_index: usize,
    /// `from → to`, as written.
    pub label: String,
    /// Its priority.
    pub priority: i32,
    /// The event it waits for, and whether the fish had it.
    pub event: Option<(String, bool)>,
    /// The guard as written.
    pub guard: String,
    /// The guard's value.
    pub value: f32,
    /// Its parts, joined by `and` / `or` at the top.
    pub parts: Vec<Part>,
    /// Whether this is the transition the fish took.
    pub fired: bool,
}

impl Exit {
    /// Its first line: `from -> to [index] p priority, on event (received): verdict`.
    #[must_use]
    pub fn headline(&self) -> String {
        let event = self
            .event
            .as_ref()
            .map(|(e, had)| {
                let had = if *had { "received" } else { "not received" };
                format!(", on {e} ({had})")
            })
            .unwrap_or_default();
        let verdict = if self.fired {
            "fired"
        } else {
            truth(self.value)
        };
        format!(
            "{} [{}] p {}{event}: {verdict}",
            self.label, self.source_index, self.priority
        )
    }

    /// One line per part of its guard: `` `part` -> what it read -> value ``.
    #[must_use]
    pub fn lines(&self) -> Vec<String> {
        self.parts
            .iter()
            .map(|part| {
                let detail = part
                    .detail
                    .as_ref()
                    .map(|d| format!(" -> {d}"))
                    .unwrap_or_default();
                let value = if self.parts.len() == 1 || part.detail.is_some() {
                    truth(part.value).to_owned()
                } else {
                    number(part.value)
                };
                format!("`{}`{detail} -> {value}", part.text)
            })
            .collect()
    }

    /// The headline and the parts' lines, indented, as the Why panel shows them.
    #[must_use]
    pub fn text(&self) -> String {
        let mut out = self.headline();
        for line in self.lines() {
            out.push_str("\n    ");
            out.push_str(&line);
        }
        out
    }
}

/// The exits of the probed fish's state, in the order the runtime tried them, each
/// explained. The first one that holds (with its event) is the one that fired.
#[must_use]
pub fn exits(world: &World, probe: &Probe) -> Vec<Exit> {
    let species = world.fish.species(probe.fish as usize);
    let plan = world.plan(species);
    let machine = &plan.species.machine;
    let names = Names::new(&plan.species.file);
    let mut fired_yet = false;
    let Some(list) = plan.exits.get(usize::from(probe.state)) else {
        return Vec::new();
    };
    list.iter()
        .map(|&i| {
            let t = &machine.transitions[usize::from(i)];
            let written = &plan.species.file.transitions[t.source_index];
            let event = t.on.map(|e| {
                let bit = plan.event_bits[e];
                (machine.events[e].clone(), probe.inbox & bit != 0)
            });
            let value = t.guard.eval(probe);
            let holds = value != 0.0 && !value.is_nan();
            let fired = !fired_yet && holds && event.as_ref().is_none_or(|(_, had)| *had);
            fired_yet |= fired;
            Exit {
                source_index: t.source_index,
                label: format!("{} -> {}", written.from, written.to),
                priority: t.priority,
                event,
                guard: written.when.clone(),
                value,
                parts: parts(&written.when, &names, &plan.species.file, probe),
                fired,
            }
        })
        .collect()
}

/// The top-level parts of `guard` (its `and` / `or` operands), evaluated on `probe`.
fn parts(guard: &str, names: &Names<'_>, file: &SpeciesFile, probe: &Probe) -> Vec<Part> {
    parts_within(guard, names, file, probe, 0)
}

/// How deep named guards are opened (the validator bounds their chains).
const NAMED_DEPTH: usize = 4;

fn parts_within(
    guard: &str,
    names: &Names<'_>,
    file: &SpeciesFile,
    probe: &Probe,
    depth: usize,
) -> Vec<Part> {
    let Ok(ast) = expr::parse(guard) else {
        return Vec::new();
    };
    let mut operands = Vec::new();
    flatten(&ast, &mut operands);
    operands
        .into_iter()
        .map(|e| part(guard, e, names, file, probe, depth))
        .collect()
}

/// A named guard opened: what it stands for, and its parts with their values
/// (`afraid = fear > 0.4: 0.12 > 0.4`).
fn named(
    name: &str,
    names: &Names<'_>,
    file: &SpeciesFile,
    probe: &Probe,
    depth: usize,
) -> Option<String> {
    let text = file.guards.get(name)?;
    if depth >= NAMED_DEPTH {
        return Some(format!("{name} = {text}"));
    }
    let inner: Vec<String> = parts_within(text, names, file, probe, depth + 1)
        .into_iter()
        .map(|p| {
            p.detail
                .unwrap_or_else(|| format!("{} = {}", p.text, number(p.value)))
        })
        .collect();
    Some(format!("{name} = {text}: {}", inner.join("; ")))
}

/// The operands of a chain of `and` and `or`.
fn flatten<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match &e.kind {
        ExprKind::Binary(BinOp::And | BinOp::Or, a, b) => {
            flatten(a, out);
            flatten(b, out);
        }
        _ => out.push(e),
    }
}

/// The value of a sub-expression, compiled by the one compiler guards use.
fn value(e: &Expr, names: &Names<'_>, probe: &Probe) -> f32 {
    expr::compile(e, names).map_or(f32::NAN, |p| p.eval(probe))
}

fn part(
    guard: &str,
    e: &Expr,
    names: &Names<'_>,
    file: &SpeciesFile,
    probe: &Probe,
    depth: usize,
) -> Part {
    let text = guard
        .get(e.span.clone())
        .unwrap_or_default()
        .trim()
        .to_owned();
    let detail = match &e.kind {
        ExprKind::Binary(op, a, b) if is_comparison(*op) => Some(format!(
            "{} {} {}",
            number(value(a, names, probe)),
            symbol(*op),
            number(value(b, names, probe))
        )),
        ExprKind::Name(name) => named(name, names, file, probe, depth),
        _ => None,
    };
    Part {
        text,
        detail,
        value: value(e, names, probe),
    }
}

fn is_comparison(op: BinOp) -> bool {
    matches!(
        op,
        BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne
    )
}

fn symbol(op: BinOp) -> &'static str {
    match op {
        BinOp::Lt => "<",
        BinOp::Le => "<=",
        BinOp::Gt => ">",
        BinOp::Ge => ">=",
        BinOp::Eq => "==",
        BinOp::Ne => "!=",
        BinOp::And => "and",
        BinOp::Or => "or",
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
    }
}

/// A value as the panel shows it: short, `∞` for infinity.
#[must_use]
pub fn number(v: f32) -> String {
    if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

/// A truth value as the panel shows it.
#[must_use]
pub fn truth(v: f32) -> &'static str {
    if v != 0.0 && !v.is_nan() {
        "true"
    } else {
        "false"
    }
}
