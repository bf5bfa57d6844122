//! The parsed form of a guard expression.

use std::ops::Range;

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
