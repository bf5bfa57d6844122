//! Name resolution and code generation: from [`Expr`] to [`Program`].

use std::ops::Range;

use super::ast::{BinOp, Expr, ExprKind};
use super::program::{OPS_LIMIT, Op, Program, STACK_LIMIT};
use super::vocabulary::{Argument, Builtin, Function};

/// Why an expression could not be compiled, and where in its text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct CompileError {
    /// What is wrong.
    pub message: String,
    /// Byte range in the expression text.
    pub span: Range<usize>,
    /// A suggestion, e.g. "did you mean `hunger`?".
    pub help: Option<String>,
}

/// What names mean in one species; supplied by the loader.
pub trait Resolver {
    /// Index of a motivation by name.
    fn motivation(&self, name: &str) -> Option<u16>;
    /// Index of a sensed tag in `perception.sees`.
    fn tag(&self, name: &str) -> Option<u16>;
    /// The compiled program of another named guard (inlined), or `None` if no such guard.
    /// `Some(Err)` when that guard is itself broken or the reference is circular.
    fn guard(&self, name: &str) -> Option<Result<Program, String>>;
    /// Every name a guard may use, for "did you mean" suggestions.
    fn names(&self) -> Vec<String>;
    /// Every tag a guard may use, for suggestions.
    fn tags(&self) -> Vec<String>;
    /// Index of a state by name, for `in(state)` and `time_in(state)`; `None` where
    /// states cannot be named (a motivation of a species without them).
    fn state(&self, name: &str) -> Option<u16> {
        let _ = name;
        None
    }
    /// Every state a guard may name, for suggestions.
    fn states(&self) -> Vec<String> {
        Vec::new()
    }
    /// Index of an event of the species by name, for `heard(event)`.
    fn event(&self, name: &str) -> Option<u16> {
        let _ = name;
        None
    }
    /// Every event a guard may name, for suggestions.
    fn events(&self) -> Vec<String> {
        Vec::new()
    }
}

/// The closest of `candidates` to `word`, if one is close enough to be a likely typo.
#[must_use]
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    candidates
        .into_iter()
        .map(|c| (strsim::jaro_winkler(word, c), c))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| format!("did you mean `{c}`?"))
}

/// Compiles a parsed expression against a species' names.
///
/// # Errors
/// The first unknown name or tag, or an expression too deep for the evaluation stack.
pub fn compile(expr: &Expr, resolver: &dyn Resolver) -> Result<Program, CompileError> {
    let mut program = Program::default();
    let depth = emit(expr, resolver, &mut program)?;
    if depth > STACK_LIMIT {
        return Err(CompileError {
            message: format!("the expression needs a stack of {depth}; at most {STACK_LIMIT}"),
            span: expr.span.clone(),
            help: Some("split it into named guards".into()),
        });
    }
    Ok(program)
}

/// Emits a name: a built-in, a motivation, or a named guard written out in place.
fn emit_name(
    expr: &Expr,
    name: &str,
    r: &dyn Resolver,
    out: &mut Program,
) -> Result<usize, CompileError> {
    let leaf = |out: &mut Program, op| {
        out.ops.push(op);
        Ok(1)
    };
    match Builtin::named(name) {
        Some(Builtin::TimeInState) => leaf(out, Op::TimeInState),
        Some(Builtin::Speed) => leaf(out, Op::Speed),
        Some(Builtin::Size) => leaf(out, Op::Size),
        None => {
            if let Some(i) = r.motivation(name) {
                return leaf(out, Op::Motivation(i));
            }
            match r.guard(name) {
                Some(Ok(program)) => {
                    if out.ops.len() + program.ops.len() > OPS_LIMIT {
                        return Err(CompileError {
                            message: format!(
                                "the guard grows past {OPS_LIMIT} operations once the guards it names are written out"
                            ),
                            span: expr.span.clone(),
                            help: Some("name fewer guards, or each of them fewer times".into()),
                        });
                    }
                    let depth = stack_depth(&program);
                    out.ops.extend(program.ops);
                    Ok(depth)
                }
                Some(Err(why)) => Err(CompileError {
                    message: why,
                    span: expr.span.clone(),
                    help: None,
                }),
                None => {
                    let names = r.names();
                    Err(CompileError {
                        message: format!(
                            "unknown name `{name}`: not a motivation, guard or built-in"
                        ),
                        span: expr.span.clone(),
                        help: suggest(name, names.iter().map(String::as_str))
                            .or_else(|| Some(format!("known names: {}", names.join(", ")))),
                    })
                }
            }
        }
    }
}

/// Emits code for `expr` and returns the stack depth it needs.
fn emit(expr: &Expr, r: &dyn Resolver, out: &mut Program) -> Result<usize, CompileError> {
    let leaf = |out: &mut Program, op| {
        out.ops.push(op);
        Ok(1)
    };
    match &expr.kind {
        ExprKind::Number(n) => leaf(out, Op::Const(*n)),
        ExprKind::Name(name) => emit_name(expr, name, r, out),
        ExprKind::Call {
            function,
            tag,
            tag_span,
        } => emit_call(expr, function, tag, tag_span, r, out),
        ExprKind::Neg(inner) => {
            let d = emit(inner, r, out)?;
            out.ops.push(Op::Neg);
            Ok(d)
        }
        ExprKind::Not(inner) => {
            let d = emit(inner, r, out)?;
            out.ops.push(Op::Not);
            Ok(d)
        }
        ExprKind::Binary(op, left, right) => {
            let dl = emit(left, r, out)?;
            let dr = emit(right, r, out)?;
            out.ops.push(match op {
                BinOp::Mul => Op::Mul,
                BinOp::Div => Op::Div,
                BinOp::Add => Op::Add,
                BinOp::Sub => Op::Sub,
                BinOp::Lt => Op::Lt,
                BinOp::Le => Op::Le,
                BinOp::Gt => Op::Gt,
                BinOp::Ge => Op::Ge,
                BinOp::Eq => Op::Eq,
                BinOp::Ne => Op::Ne,
                BinOp::And => Op::And,
                BinOp::Or => Op::Or,
            });
            Ok(dl.max(dr + 1))
        }
    }
}

/// Emits a call `function(tag)`: its argument resolved as the function's kind of name.
fn emit_call(
    expr: &Expr,
    function: &str,
    tag: &str,
    tag_span: &std::ops::Range<usize>,
    r: &dyn Resolver,
    out: &mut Program,
) -> Result<usize, CompileError> {
    let Some(called) = Function::named(function) else {
        return Err(CompileError {
            message: format!("unknown function `{function}`"),
            span: expr.span.clone(),
            help: suggest(function, Function::ALL.map(Function::name))
                .or_else(|| Some(format!("functions: {}", Function::signatures()))),
        });
    };
    let make: fn(u16) -> Op = match called {
        Function::Visible => Op::Visible,
        Function::Nearest => Op::Nearest,
        Function::In => Op::InState,
        Function::TimeIn => Op::TimeIn,
        Function::Heard => Op::Heard,
    };
    let argument = called.argument();
    let found = match argument {
        Argument::Tag => r.tag(tag),
        Argument::State => r.state(tag),
        Argument::Event => r.event(tag),
    };
    let Some(index) = found else {
        let (message, known, help) = match argument {
            Argument::Tag => (
                format!("unknown tag `{tag}`: `perception.sees` does not list it"),
                r.tags(),
                format!("add \"{tag}\" to `perception.sees`"),
            ),
            Argument::State => {
                let states = r.states();
                let help = format!("states: {}", states.join(", "));
                (
                    format!("unknown state `{tag}` in `{function}({tag})`"),
                    states,
                    help,
                )
            }
            Argument::Event => {
                let events = r.events();
                let help = format!(
                    "the species' events: {} (an event it waits for with `on`, emits, or heeds with a `source` behaviour)",
                    events.join(", ")
                );
                (
                    format!("unknown event `{tag}` in `{function}({tag})`"),
                    events,
                    help,
                )
            }
        };
        return Err(CompileError {
            message,
            span: tag_span.clone(),
            help: suggest(tag, known.iter().map(String::as_str)).or(Some(help)),
        });
    };
    out.ops.push(make(index));
    Ok(1)
}

/// The stack depth a finished program needs.
fn stack_depth(program: &Program) -> usize {
    let (mut depth, mut max) = (0_usize, 0_usize);
    for op in &program.ops {
        match op {
            Op::Const(_)
            | Op::Motivation(_)
            | Op::Visible(_)
            | Op::Nearest(_)
            | Op::TimeInState
            | Op::Speed
            | Op::Size
            | Op::InState(_)
            | Op::TimeIn(_)
            | Op::Heard(_) => depth += 1,
            Op::Neg | Op::Not => {}
            _ => depth = depth.saturating_sub(1),
        }
        max = max.max(depth);
    }
    max
}

#[cfg(test)]
mod tests {
    use super::super::{GuardInputs, parse};
    use super::*;

    struct Names;
    impl Resolver for Names {
        fn motivation(&self, name: &str) -> Option<u16> {
            ["hunger", "fear"]
                .iter()
                .position(|n| *n == name)
                .and_then(|i| u16::try_from(i).ok())
        }
        fn tag(&self, name: &str) -> Option<u16> {
            ["prey", "predator"]
                .iter()
                .position(|n| *n == name)
                .and_then(|i| u16::try_from(i).ok())
        }
        fn guard(&self, name: &str) -> Option<Result<Program, String>> {
            (name == "scared").then(|| {
                let e = parse("fear > 0.5").map_err(|e| e.message)?;
                compile(&e, self).map_err(|e| e.message)
            })
        }
        fn names(&self) -> Vec<String> {
            vec!["hunger".into(), "fear".into(), "scared".into()]
        }
        fn tags(&self) -> Vec<String> {
            vec!["prey".into(), "predator".into()]
        }
    }

    struct Fish {
        hunger: f32,
        fear: f32,
        prey: f32,
    }
    impl GuardInputs for Fish {
        fn motivation(&self, i: usize) -> f32 {
            [self.hunger, self.fear][i]
        }
        fn visible(&self, slot: usize) -> f32 {
            [self.prey, 0.0][slot]
        }
        fn nearest(&self, slot: usize) -> f32 {
            if self.visible(slot) > 0.0 {
                1.0
            } else {
                f32::INFINITY
            }
        }
        fn time_in_state(&self) -> f32 {
            3.0
        }
        fn speed(&self) -> f32 {
            1.0
        }
    }

    fn run(text: &str, fish: &Fish) -> f32 {
        let program = compile(&parse(text).expect("parses"), &Names).expect("compiles");
        program.eval(fish)
    }

    #[test]
    fn evaluates_like_the_paper() {
        let hungry = Fish {
            hunger: 0.9,
            fear: 0.0,
            prey: 2.0,
        };
        let close = |a: f32, b: f32| (a - b).abs() < 1e-6;
        assert!(close(
            run("hunger > 0.7 and visible(prey) > 0", &hungry),
            1.0
        ));
        assert!(close(run("scared or nearest(predator) < 3", &hungry), 0.0));
        assert!(close(run("not scared && time_in_state >= 3", &hungry), 1.0));
        assert!(close(
            run("-(hunger - 1) * 10", &hungry),
            -(0.9_f32 - 1.0) * 10.0
        ));
        assert!(close(run("nearest(prey) + speed", &hungry), 2.0));
    }

    #[test]
    fn unknown_names_suggest_the_closest() {
        let err = compile(&parse("hungr > 0.5").expect("parses"), &Names).expect_err("fails");
        assert_eq!(err.span, 0..5);
        assert_eq!(err.help.as_deref(), Some("did you mean `hunger`?"));
        let err = compile(&parse("visible(pray) > 0").expect("parses"), &Names).expect_err("x");
        assert_eq!(err.span, 8..12);
        assert_eq!(err.help.as_deref(), Some("did you mean `prey`?"));
    }

    #[test]
    fn stack_depth_is_bounded() {
        let deep = (0..20).fold("1".to_string(), |acc, _| format!("1 + ({acc})"));
        let err = compile(&parse(&deep).expect("parses"), &Names).expect_err("too deep");
        assert!(err.message.contains("stack"));
    }
}
