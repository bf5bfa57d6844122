//! Guards as the runtime evaluates them. Most guards are comparisons of one input with
//! one constant, joined by `and`, `or` and `not` (`fear > 0.4`, `calm and sees_mates`):
//! those are rebuilt from the compiled stack program into a small tree of comparisons,
//! which reads its inputs directly and needs no stack, one decision per comparison
//! rather than one per instruction. Anything else (arithmetic, a bare number used as a
//! truth value) keeps the stack program. Both give the same answer, bit for bit.

use shoal_schema::expr::{GuardInputs, Op, Program};

/// One input or constant a comparison reads.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Operand {
    Const(f32),
    Motivation(u16),
    Visible(u16),
    Nearest(u16),
    TimeInState,
    Speed,
    Size,
    InState(u16),
    TimeIn(u16),
    Heard(u16),
}

impl Operand {
    fn of(op: Op) -> Option<Self> {
        Some(match op {
            Op::Const(c) => Self::Const(c),
            Op::Motivation(i) => Self::Motivation(i),
            Op::Visible(i) => Self::Visible(i),
            Op::Nearest(i) => Self::Nearest(i),
            Op::TimeInState => Self::TimeInState,
            Op::Speed => Self::Speed,
            Op::Size => Self::Size,
            Op::InState(i) => Self::InState(i),
            Op::TimeIn(i) => Self::TimeIn(i),
            Op::Heard(i) => Self::Heard(i),
            // Every instruction that computes rather than reads, listed so that a new
            // input cannot fall through unhandled.
            Op::Neg
            | Op::Not
            | Op::Add
            | Op::Sub
            | Op::Mul
            | Op::Div
            | Op::Lt
            | Op::Le
            | Op::Gt
            | Op::Ge
            | Op::Eq
            | Op::Ne
            | Op::And
            | Op::Or => return None,
        })
    }

    #[inline]
    fn value(self, inputs: &impl GuardInputs) -> f32 {
        match self {
            Self::Const(c) => c,
            Self::Motivation(i) => inputs.motivation(usize::from(i)),
            Self::Visible(i) => inputs.visible(usize::from(i)),
            Self::Nearest(i) => inputs.nearest(usize::from(i)),
            Self::TimeInState => inputs.time_in_state(),
            Self::Speed => inputs.speed(),
            Self::Size => inputs.size(),
            Self::InState(i) => f32::from(u8::from(inputs.in_state(usize::from(i)))),
            Self::TimeIn(i) => inputs.time_in(usize::from(i)),
            Self::Heard(i) => inputs.heard(usize::from(i)),
        }
    }
}

/// A node of the comparison tree; children are indices into the tree's nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Node {
    /// `a op b`, `op` one of the comparison instructions.
    Compare(Operand, Op, Operand),
    /// `input op constant`: the commonest comparison, with one input to read.
    Test(Operand, Op, f32),
    Not(u16),
    And(u16, u16),
    Or(u16, u16),
}

/// A guard, in the fastest form that gives the stack program's answers.
#[derive(Debug, Clone, PartialEq)]
pub struct Guard(Form);

#[derive(Debug, Clone, PartialEq)]
enum Form {
    /// Inputs that must all lie within bounds (each possibly negated): `fear > 0.4`,
    /// `fear < 0.1 and visible(kin) > 0`. Nearly every guard a designer writes is this,
    /// and each of its comparisons is one input read and two tests, whatever the order.
    Bounds(Vec<Bound>),
    /// Comparisons that must all hold (each possibly negated): `calm and not sees_mates`.
    /// Most guards are this; it is checked in a plain loop.
    All(Vec<Literal>),
    /// A tree of comparisons; the root is the last node.
    Tree(Vec<Node>),
    /// The stack program.
    Program(Program),
}

impl Guard {
    /// The fastest form of `program`.
    #[must_use]
    pub fn new(program: &Program) -> Self {
        Self(match tree(program) {
            Some(nodes) => {
                let mut all = Vec::new();
                if conjunction(&nodes, nodes.len() - 1, false, &mut all) {
                    match all.iter().map(|l| Bound::of(*l)).collect() {
                        Some(bounds) => Form::Bounds(bounds),
                        None => Form::All(all),
                    }
                } else {
                    Form::Tree(nodes)
                }
            }
            None => Form::Program(program.clone()),
        })
    }

    /// Whether the guard holds (as [`Program::holds`]).
    #[must_use]
    #[inline]
    pub fn holds(&self, inputs: &impl GuardInputs) -> bool {
        match &self.0 {
            Form::Bounds(all) => all.iter().all(|b| b.holds(inputs)),
            Form::All(all) => all.iter().all(|l| l.holds(inputs)),
            Form::Tree(nodes) => nodes
                .len()
                .checked_sub(1)
                .is_some_and(|root| eval(nodes, root, inputs)),
            Form::Program(p) => p.holds(inputs),
        }
    }

    /// Whether the guard was rebuilt as comparisons (a tree or a conjunction).
    #[cfg(test)]
    fn is_tree(&self) -> bool {
        matches!(self.0, Form::Tree(_) | Form::All(_) | Form::Bounds(_))
    }
}

/// One comparison of a conjunction, possibly negated.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Literal {
    a: Operand,
    test: Test,
    b: Operand,
    negated: bool,
}

/// A comparison instruction as a literal decides it: the four orderings are one test
/// with its operands perhaps swapped (`a > b` is `b < a`, `a >= b` is `b < a or b = a`,
/// NaN failing all of them alike), so deciding one takes no jump table.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Test {
    /// `lo < hi`, or `lo <= hi` with `or_equal`; `(lo, hi)` is `(a, b)`, or `(b, a)`
    /// with `swap`.
    Order { swap: bool, or_equal: bool },
    /// Any other (the approximate `==` and `!=`), as the program decides it.
    Other(Op),
}

impl Test {
    fn of(op: Op) -> Self {
        let order = |swap, or_equal| Self::Order { swap, or_equal };
        match op {
            Op::Lt => order(false, false),
            Op::Le => order(false, true),
            Op::Gt => order(true, false),
            Op::Ge => order(true, true),
            op => Self::Other(op),
        }
    }
}

impl Literal {
    #[inline]
    #[expect(
        clippy::needless_bitwise_bool,
        clippy::float_cmp,
        reason = "`lo <= hi` written as `lo < hi or lo = hi` (exact equality, as `<=` has), \
                  both sides cheap enough to take without a branch"
    )]
    fn holds(self, inputs: &impl GuardInputs) -> bool {
        let a = self.a.value(inputs);
        // Most literals compare with a constant: read it without the operand dispatch.
        let b = match self.b {
            Operand::Const(c) => c,
            b => b.value(inputs),
        };
        let holds = match self.test {
            Test::Order { swap, or_equal } => {
                let (lo, hi) = if swap { (b, a) } else { (a, b) };
                (lo < hi) | (or_equal & (lo == hi))
            }
            Test::Other(op) => compare(a, op, b),
        };
        holds != self.negated
    }
}

/// A comparison of one input with a constant, as the closed range of values for which it
/// holds: `x > 0.4` is `next_up(0.4) <= x <= +inf`. There is no `f32` strictly between
/// a constant and the next one up, and NaN fails both ends as it fails every ordering, so
/// the range gives the comparison's answer for every input.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bound {
    input: Operand,
    lo: f32,
    hi: f32,
    negated: bool,
}

impl Bound {
    /// `literal` as a range, if it compares an input with a constant by an ordering (but
    /// not `x > inf` or `x < -inf`: nothing is beyond an infinity, yet `next_up(inf)` is
    /// +inf itself).
    fn of(literal: Literal) -> Option<Self> {
        let Test::Order { swap, or_equal } = literal.test else {
            return None;
        };
        let (input, c, above) = match (literal.a, literal.b) {
            (Operand::Const(_), Operand::Const(_)) => return None,
            // `c < x`, `c <= x`: x above c.
            (Operand::Const(c), input) => (input, c, !swap),
            // `x > c`, `x >= c`: x above c.
            (input, Operand::Const(c)) => (input, c, swap),
            _ => return None,
        };
        // Nothing is beyond an infinity in its own direction.
        if !or_equal && c.is_infinite() && c.is_sign_positive() == above {
            return None;
        }
        let (lo, hi) = match (above, or_equal) {
            (true, true) => (c, f32::INFINITY),
            (true, false) => (c.next_up(), f32::INFINITY),
            (false, true) => (f32::NEG_INFINITY, c),
            (false, false) => (f32::NEG_INFINITY, c.next_down()),
        };
        Some(Self {
            input,
            lo,
            hi,
            negated: literal.negated,
        })
    }

    #[inline]
    #[expect(
        clippy::needless_bitwise_bool,
        reason = "both tests are cheap: taken without a branch"
    )]
    fn holds(self, inputs: &impl GuardInputs) -> bool {
        let x = self.input.value(inputs);
        ((self.lo <= x) & (x <= self.hi)) != self.negated
    }
}

/// Collects node `at` (negated if `negated`) as literals that must all hold, if it is a
/// conjunction of possibly negated comparisons.
fn conjunction(nodes: &[Node], at: usize, negated: bool, all: &mut Vec<Literal>) -> bool {
    let literal = |a, op, b| Literal {
        a,
        test: Test::of(op),
        b,
        negated,
    };
    match nodes[at] {
        Node::Test(a, op, c) => all.push(literal(a, op, Operand::Const(c))),
        Node::Compare(a, op, b) => all.push(literal(a, op, b)),
        Node::Not(x) => match nodes[usize::from(x)] {
            Node::Test(..) | Node::Compare(..) | Node::Not(_) => {
                return conjunction(nodes, usize::from(x), !negated, all);
            }
            // not (a and b) is no conjunction.
            _ => return false,
        },
        Node::And(x, y) if !negated => {
            return conjunction(nodes, usize::from(x), false, all)
                && conjunction(nodes, usize::from(y), false, all);
        }
        _ => return false,
    }
    true
}

/// Evaluates node `at`; comparisons are read in place (no call), so a guard of a few
/// comparisons costs a call per `and`, `or` and `not` only.
#[inline]
fn eval(nodes: &[Node], at: usize, inputs: &impl GuardInputs) -> bool {
    match nodes[at] {
        Node::Test(a, op, c) => compare(a.value(inputs), op, c),
        Node::Compare(a, op, b) => compare(a.value(inputs), op, b.value(inputs)),
        Node::Not(x) => !branch(nodes, x, inputs),
        Node::And(x, y) => branch(nodes, x, inputs) && branch(nodes, y, inputs),
        Node::Or(x, y) => branch(nodes, x, inputs) || branch(nodes, y, inputs),
    }
}

/// A child of a logical node: a comparison in place, anything else by recursion.
#[inline]
fn branch(nodes: &[Node], at: u16, inputs: &impl GuardInputs) -> bool {
    match nodes[usize::from(at)] {
        Node::Test(a, op, c) => compare(a.value(inputs), op, c),
        _ => deeper(nodes, at, inputs),
    }
}

/// The recursive case, kept out of line so `eval` and `branch` stay small.
#[inline(never)]
fn deeper(nodes: &[Node], at: u16, inputs: &impl GuardInputs) -> bool {
    eval(nodes, usize::from(at), inputs)
}

/// The comparison instructions, exactly as the stack program computes them.
#[inline]
fn compare(a: f32, op: Op, b: f32) -> bool {
    match op {
        Op::Lt => a < b,
        Op::Le => a <= b,
        Op::Gt => a > b,
        Op::Ge => a >= b,
        Op::Eq => (a - b).abs() <= f32::EPSILON * a.abs().max(1.0),
        _ => (a - b).abs() > f32::EPSILON * a.abs().max(1.0),
    }
}

/// Rebuilds a program as a comparison tree, if it is one.
fn tree(program: &Program) -> Option<Vec<Node>> {
    /// What the rebuild's stack holds: an operand not yet compared, or a node.
    enum Item {
        Operand(Operand),
        Node(u16),
    }
    let mut nodes = Vec::new();
    let mut stack = Vec::new();
    let push = |nodes: &mut Vec<Node>, node: Node| -> Option<Item> {
        nodes.push(node);
        u16::try_from(nodes.len() - 1).ok().map(Item::Node)
    };
    for op in &program.ops {
        if let Some(operand) = Operand::of(*op) {
            stack.push(Item::Operand(operand));
            continue;
        }
        let item = match op {
            Op::Lt | Op::Le | Op::Gt | Op::Ge | Op::Eq | Op::Ne => {
                let (Some(Item::Operand(b)), Some(Item::Operand(a))) = (stack.pop(), stack.pop())
                else {
                    return None;
                };
                let node = match b {
                    Operand::Const(c) if !matches!(a, Operand::Const(_)) => Node::Test(a, *op, c),
                    _ => Node::Compare(a, *op, b),
                };
                push(&mut nodes, node)?
            }
            Op::Not => {
                let Some(Item::Node(x)) = stack.pop() else {
                    return None;
                };
                push(&mut nodes, Node::Not(x))?
            }
            Op::And | Op::Or => {
                let (Some(Item::Node(y)), Some(Item::Node(x))) = (stack.pop(), stack.pop()) else {
                    return None;
                };
                let node = if *op == Op::And {
                    Node::And(x, y)
                } else {
                    Node::Or(x, y)
                };
                push(&mut nodes, node)?
            }
            _ => return None,
        };
        stack.push(item);
    }
    // One comparison result left, and it is the last node built.
    match stack.as_slice() {
        [Item::Node(root)] if usize::from(*root) + 1 == nodes.len() => Some(nodes),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    struct Inputs([f32; 6]);
    impl GuardInputs for Inputs {
        fn motivation(&self, index: usize) -> f32 {
            self.0[index % 2]
        }
        fn visible(&self, slot: usize) -> f32 {
            self.0[2 + slot % 2]
        }
        fn nearest(&self, _: usize) -> f32 {
            self.0[4]
        }
        fn time_in_state(&self) -> f32 {
            self.0[5]
        }
        fn speed(&self) -> f32 {
            self.0[0] + self.0[5]
        }
    }

    struct Names;
    impl shoal_schema::expr::Resolver for Names {
        fn motivation(&self, name: &str) -> Option<u16> {
            ["hunger", "fear"]
                .iter()
                .position(|n| *n == name)
                .and_then(|i| u16::try_from(i).ok())
        }
        fn tag(&self, name: &str) -> Option<u16> {
            ["kin", "prey"]
                .iter()
                .position(|n| *n == name)
                .and_then(|i| u16::try_from(i).ok())
        }
        fn guard(&self, _: &str) -> Option<Result<Program, String>> {
            None
        }
        fn names(&self) -> Vec<String> {
            Vec::new()
        }
        fn tags(&self) -> Vec<String> {
            Vec::new()
        }
    }

    fn compile(text: &str) -> Program {
        let expr = shoal_schema::expr::parse(text).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        shoal_schema::expr::compile(&expr, &Names).unwrap_or_else(|e| panic!("{text}: {e:?}"))
    }

    const GUARDS: [&str; 14] = [
        "fear > 0.4",
        "fear < 0.1 and visible(kin) > 0",
        "not visible(kin) > 0 and time_in_state > 2",
        "hunger >= 0.6 or nearest(prey) <= 3",
        "not (fear == 0.5 or speed != 1)",
        "hunger + fear > 1",
        "visible(kin)",
        "-fear < -0.5",
        "hunger > 0.7 and (visible(prey) > 0 or time_in_state < 4)",
        "0.5 < fear and 2 >= time_in_state",
        "fear > 0 and hunger < 0",
        "not speed >= 1 and not nearest(prey) < 3",
        "nearest(prey) < 3.5 and speed >= 0",
        "hunger > 0.1 and speed > fear",
    ];

    #[test]
    fn comparisons_become_trees_and_arithmetic_keeps_the_program() {
        let trees: Vec<bool> = GUARDS
            .iter()
            .map(|g| Guard::new(&compile(g)).is_tree())
            .collect();
        assert_eq!(
            trees,
            [
                true, true, true, true, true, false, false, false, true, true, true, true, true,
                true
            ]
        );
    }

    #[test]
    fn comparisons_with_an_infinity_are_bounds_only_where_they_can_be() {
        let literal = |op, c: f32| Literal {
            a: Operand::Speed,
            test: Test::of(op),
            b: Operand::Const(c),
            negated: false,
        };
        // Nothing is above +inf or below -inf, yet the range would let the infinity in.
        assert_eq!(Bound::of(literal(Op::Gt, f32::INFINITY)), None);
        assert_eq!(Bound::of(literal(Op::Lt, f32::NEG_INFINITY)), None);
        let values = [f32::NEG_INFINITY, -1.0, 0.0, 1.0, f32::INFINITY, f32::NAN];
        for (op, c) in [
            (Op::Ge, f32::INFINITY),
            (Op::Le, f32::NEG_INFINITY),
            (Op::Lt, f32::INFINITY),
            (Op::Gt, f32::NEG_INFINITY),
        ] {
            let bound = Bound::of(literal(op, c)).expect("a bound");
            for v in values {
                let inputs = Inputs([v, 0.0, 0.0, 0.0, 0.0, 0.0]);
                assert_eq!(bound.holds(&inputs), compare(v, op, c), "{v} {op:?} {c}");
            }
        }
    }

    proptest! {
        #[test]
        fn trees_answer_as_the_program_does(
            values in proptest::array::uniform6(prop_oneof![
                Just(0.0_f32), Just(0.1), Just(0.4), Just(0.5), Just(1.0), Just(2.0),
                Just(3.0), Just(f32::INFINITY), Just(f32::NAN), -5.0_f32..5.0,
                Just(-0.0), Just(f32::NEG_INFINITY), Just(0.4_f32.next_up()),
                Just(0.1_f32.next_down()), Just(f32::from_bits(1)),
            ])
        ) {
            let inputs = Inputs(values);
            for g in GUARDS {
                let program = compile(g);
                prop_assert_eq!(Guard::new(&program).holds(&inputs), program.holds(&inputs), "{}", g);
            }
        }
    }
}
