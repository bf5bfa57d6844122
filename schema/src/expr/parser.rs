//! A recursive-descent parser for guard expressions.

use std::ops::Range;

use super::ast::{BinOp, Expr, ExprKind};

/// Why an expression did not parse, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// What is wrong.
    pub message: String,
    /// Byte range in the expression text.
    pub span: Range<usize>,
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Number(f32),
    Ident(String),
    Op(&'static str),
    LParen,
    RParen,
}

struct Lexed {
    token: Token,
    span: Range<usize>,
}

const OPERATORS: [&str; 14] = [
    "<=", ">=", "==", "!=", "&&", "||", "<", ">", "!", "+", "-", "*", "/", "=",
];

fn lex(text: &str) -> Result<Vec<Lexed>, ParseError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_digit() || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            let literal = &text[start..i];
            let value: f32 = literal.parse().map_err(|_| ParseError {
                message: format!("`{literal}` is not a number"),
                span: start..i,
            })?;
            out.push(Lexed {
                token: Token::Number(value),
                span: start..i,
            });
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push(Lexed {
                token: Token::Ident(text[start..i].to_owned()),
                span: start..i,
            });
        } else if c == b'(' || c == b')' {
            i += 1;
            let token = if c == b'(' {
                Token::LParen
            } else {
                Token::RParen
            };
            out.push(Lexed {
                token,
                span: start..i,
            });
        } else if let Some(op) = OPERATORS.iter().find(|op| text[i..].starts_with(**op)) {
            i += op.len();
            if *op == "=" {
                return Err(ParseError {
                    message: "`=` is not an operator here: compare with `==`".into(),
                    span: start..i,
                });
            }
            out.push(Lexed {
                token: Token::Op(op),
                span: start..i,
            });
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            return Err(ParseError {
                message: format!("unexpected character `{ch}`"),
                span: start..start + ch.len_utf8(),
            });
        }
    }
    Ok(out)
}

struct Parser<'a> {
    tokens: &'a [Lexed],
    pos: usize,
    end: usize,
    depth: usize,
}

/// Nesting deeper than this is refused rather than risking the stack on hostile input.
const MAX_DEPTH: usize = 64;

/// Longer expressions are refused: they belong in several named guards, and the limit keeps
/// every later tree walk shallow.
const MAX_TOKENS: usize = 256;

/// Parses one guard expression.
///
/// # Errors
/// A [`ParseError`] naming the offending token's span.
pub fn parse(text: &str) -> Result<Expr, ParseError> {
    let tokens = lex(text)?;
    if tokens.is_empty() {
        return Err(ParseError {
            message: "the expression is empty".into(),
            span: 0..text.len(),
        });
    }
    if tokens.len() > MAX_TOKENS {
        return Err(ParseError {
            message: format!(
                "the expression is longer than {MAX_TOKENS} tokens: split it into named guards"
            ),
            span: 0..text.len(),
        });
    }
    let mut parser = Parser {
        tokens: &tokens,
        pos: 0,
        end: text.len(),
        depth: 0,
    };
    let expr = parser.or()?;
    if let Some(extra) = parser.tokens.get(parser.pos) {
        return Err(ParseError {
            message: "unexpected text after the end of the expression".into(),
            span: extra.span.clone(),
        });
    }
    Ok(expr)
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos).map(|t| &t.token)
    }

    fn here(&self) -> Range<usize> {
        self.tokens
            .get(self.pos)
            .map_or(self.end..self.end, |t| t.span.clone())
    }

    fn eat_op(&mut self, ops: &[(&str, BinOp)]) -> Option<BinOp> {
        let op = match self.peek()? {
            Token::Op(op) => ops.iter().find(|(o, _)| o == op)?.1,
            Token::Ident(word) => ops.iter().find(|(o, _)| o == word)?.1,
            _ => return None,
        };
        self.pos += 1;
        Some(op)
    }

    fn binary(left: Expr, op: BinOp, right: Expr) -> Expr {
        let span = left.span.start..right.span.end;
        Expr {
            kind: ExprKind::Binary(op, Box::new(left), Box::new(right)),
            span,
        }
    }

    fn or(&mut self) -> Result<Expr, ParseError> {
        let mut left = self.and()?;
        while let Some(op) = self.eat_op(&[("or", BinOp::Or), ("||", BinOp::Or)]) {
            let right = self.and()?;
            left = Self::binary(left, op, right);
        }
        Ok(left)
    }

    fn and(&mut self) -> Result<Expr, ParseError> {
        let mut left = self.not()?;
        while let Some(op) = self.eat_op(&[("and", BinOp::And), ("&&", BinOp::And)]) {
            let right = self.not()?;
            left = Self::binary(left, op, right);
        }
        Ok(left)
    }

    fn not(&mut self) -> Result<Expr, ParseError> {
        let start = self.here().start;
        if matches!(self.peek(), Some(Token::Op("!")))
            || matches!(self.peek(), Some(Token::Ident(w)) if w == "not")
        {
            self.pos += 1;
            let inner = self.nested(Self::not)?;
            let span = start..inner.span.end;
            return Ok(Expr {
                kind: ExprKind::Not(Box::new(inner)),
                span,
            });
        }
        self.comparison()
    }

    fn comparison(&mut self) -> Result<Expr, ParseError> {
        const CMP: [(&str, BinOp); 6] = [
            ("<", BinOp::Lt),
            ("<=", BinOp::Le),
            (">", BinOp::Gt),
            (">=", BinOp::Ge),
            ("==", BinOp::Eq),
            ("!=", BinOp::Ne),
        ];
        let left = self.sum()?;
        if let Some(op) = self.eat_op(&CMP) {
            let right = self.sum()?;
            if self.eat_op(&CMP).is_some() {
                return Err(ParseError {
                    message: "comparisons do not chain: join them with `and`".into(),
                    span: self.tokens[self.pos - 1].span.clone(),
                });
            }
            return Ok(Self::binary(left, op, right));
        }
        Ok(left)
    }

    fn sum(&mut self) -> Result<Expr, ParseError> {
        let mut left = self.term()?;
        while let Some(op) = self.eat_op(&[("+", BinOp::Add), ("-", BinOp::Sub)]) {
            let right = self.term()?;
            left = Self::binary(left, op, right);
        }
        Ok(left)
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut left = self.unary()?;
        while let Some(op) = self.eat_op(&[("*", BinOp::Mul), ("/", BinOp::Div)]) {
            let right = self.unary()?;
            left = Self::binary(left, op, right);
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        let start = self.here().start;
        if matches!(self.peek(), Some(Token::Op("-"))) {
            self.pos += 1;
            let inner = self.nested(Self::unary)?;
            let span = start..inner.span.end;
            return Ok(Expr {
                kind: ExprKind::Neg(Box::new(inner)),
                span,
            });
        }
        self.atom()
    }

    fn nested(&mut self, f: fn(&mut Self) -> Result<Expr, ParseError>) -> Result<Expr, ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ParseError {
                message: format!("the expression nests deeper than {MAX_DEPTH} levels"),
                span: self.here(),
            });
        }
        let result = f(self);
        self.depth -= 1;
        result
    }

    fn expect(&mut self, want: &Token, what: &str) -> Result<Range<usize>, ParseError> {
        let span = self.here();
        if self.peek() == Some(want) {
            self.pos += 1;
            Ok(span)
        } else {
            Err(ParseError {
                message: format!("expected {what}"),
                span,
            })
        }
    }

    fn atom(&mut self) -> Result<Expr, ParseError> {
        let span = self.here();
        let Some(token) = self.peek().cloned() else {
            return Err(ParseError {
                message: "the expression ends too early: expected a value".into(),
                span,
            });
        };
        self.pos += 1;
        let kind = match token {
            Token::Number(n) => ExprKind::Number(n),
            Token::Ident(word) if word == "true" => ExprKind::Number(1.0),
            Token::Ident(word) if word == "false" => ExprKind::Number(0.0),
            Token::Ident(word) if ["and", "or", "not"].contains(&word.as_str()) => {
                return Err(ParseError {
                    message: format!("expected a value, found `{word}`"),
                    span,
                });
            }
            Token::Ident(word) => {
                if self.peek() == Some(&Token::LParen) {
                    self.pos += 1;
                    let tag_span = self.here();
                    let Some(Token::Ident(tag)) = self.peek().cloned() else {
                        return Err(ParseError {
                            message: format!(
                                "`{word}(…)` takes a name, e.g. `visible(prey)` or `in(flee)`"
                            ),
                            span: tag_span,
                        });
                    };
                    self.pos += 1;
                    let close = self.expect(&Token::RParen, "`)` after the name")?;
                    return Ok(Expr {
                        kind: ExprKind::Call {
                            function: word,
                            tag,
                            tag_span,
                        },
                        span: span.start..close.end,
                    });
                }
                ExprKind::Name(word)
            }
            Token::LParen => {
                let inner = self.nested(Self::or)?;
                let close = self.expect(&Token::RParen, "`)`")?;
                return Ok(Expr {
                    kind: inner.kind,
                    span: span.start..close.end,
                });
            }
            Token::RParen | Token::Op(_) => {
                return Err(ParseError {
                    message: "expected a value".into(),
                    span,
                });
            }
        };
        Ok(Expr { kind, span })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_binds_comparison_tighter_than_and() {
        let e = parse("hunger > 0.7 and visible(prey) > 0").expect("parses");
        let ExprKind::Binary(BinOp::And, l, r) = e.kind else {
            panic!("top is not `and`: {e:?}");
        };
        assert!(matches!(l.kind, ExprKind::Binary(BinOp::Gt, _, _)));
        assert!(matches!(r.kind, ExprKind::Binary(BinOp::Gt, _, _)));
    }

    #[test]
    fn errors_point_at_the_token() {
        let err = parse("fear > > 1").expect_err("fails");
        assert_eq!(err.span, 7..8);
        let err = parse("visible(").expect_err("fails");
        assert_eq!(err.span, 8..8);
        let err = parse("fear = 1").expect_err("fails");
        assert!(err.message.contains("=="));
    }

    #[test]
    fn deep_nesting_is_refused_not_overflowed() {
        let text = format!("{}1{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(parse(&text).is_err());
        let text = "-".repeat(10_000) + "1";
        assert!(parse(&text).is_err());
    }
}
