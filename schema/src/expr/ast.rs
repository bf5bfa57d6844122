//! The parsed form of a guard expression.

use std::ops::Range;

use super::vocabulary::{Argument, Function};

/// A node of a parsed expression with its byte span inside the expression text.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    /// What the node is.
    pub kind: ExprKind,
    /// Byte range of the node in the expression text.
    pub span: Range<usize>,
}

/// The kinds of expression node.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A number literal (`true` is 1, `false` is 0).
    Number(f32),
    /// A name: a motivation, another guard, or a built-in (`time_in_state`, `speed`).
    Name(String),
    /// A function of one name: a perception query over a tag (`visible(prey)`,
    /// `nearest(predator)`) or a question about a state (`in(flee)`, `time_in(threatened)`).
    Call {
        /// The function name.
        function: String,
        /// The argument: a tag or a state name.
        tag: String,
        /// Span of the argument.
        tag_span: Range<usize>,
    },
    /// Arithmetic negation.
    Neg(Box<Expr>),
    /// Logical not: 1 when the operand is 0.
    Not(Box<Expr>),
    /// A binary operation.
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

impl Expr {
    /// The states the expression asks about (`in(flee)`, `time_in(threatened)`), each
    /// with the span of its name, in text order.
    #[must_use]
    pub fn states_asked(&self) -> Vec<(&str, Range<usize>)> {
        let mut found = Vec::new();
        let mut stack = vec![self];
        while let Some(e) = stack.pop() {
            match &e.kind {
                ExprKind::Call {
                    function,
                    tag,
                    tag_span,
                } if Function::named(function).is_some_and(|f| f.argument() == Argument::State) => {
                    found.push((tag.as_str(), tag_span.clone()));
                }
                ExprKind::Neg(inner) | ExprKind::Not(inner) => stack.push(inner),
                ExprKind::Binary(_, left, right) => stack.extend([&**left, &**right]),
                ExprKind::Number(_) | ExprKind::Name(_) | ExprKind::Call { .. } => {}
            }
        }
        found.sort_by_key(|(_, span)| span.start);
        found
    }
}

/// Binary operators, lowest precedence last.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `and`, `&&`
    And,
    /// `or`, `||`
    Or,
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_states_asked_about_are_found_with_their_spans_and_nothing_else() {
        let text = "calm and time_in(flee) > 1 or not in(school) and visible(prey) > 0";
        let expr = super::super::parse(text).expect("parses");
        let asked: Vec<(&str, &str)> = expr
            .states_asked()
            .into_iter()
            .map(|(state, span)| (state, &text[span]))
            .collect();
        assert_eq!(asked, [("flee", "flee"), ("school", "school")]);
    }
}
