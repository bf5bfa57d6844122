//! The guard expression language: predicates over motivations and perception,
//! parsed once at load and compiled to a flat stack program that is cheap to evaluate.
//!
//! ```text
//! expr  := or
//! or    := and (("or" | "||") and)*
//! and   := not (("and" | "&&") not)*
//! not   := ("not" | "!") not | cmp
//! cmp   := sum (("<" | "<=" | ">" | ">=" | "==" | "!=") sum)?
//! sum   := term (("+" | "-") term)*
//! term  := unary (("*" | "/") unary)*
//! unary := "-" unary | atom
//! atom  := number | "true" | "false" | name | name "(" word ")" | "(" expr ")"
//! ```
//!
//! Values are numbers; comparisons and logic give 1 (true) or 0 (false), as in the paper.

mod ast;
mod compile;
mod parser;
mod program;
mod vocabulary;

pub use ast::{BinOp, Expr, ExprKind};
pub use compile::{CompileError, Resolver, compile, suggest};
pub use parser::{ParseError, parse};
pub use program::{GuardInputs, OPS_LIMIT, Op, Program, STACK_LIMIT};
pub use vocabulary::{Argument, Builtin, Function, LITERALS, OPERATORS, is_reserved};
