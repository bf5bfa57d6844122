//! The compiled, flat form of a guard: a stack program with no allocation at run time.

/// Deepest stack a compiled guard may use; deeper expressions are refused at load.
pub const STACK_LIMIT: usize = 16;

/// Most operations one compiled guard may hold once the named guards it uses are
/// inlined: named guards that each use the next twice would otherwise double it at
/// every link.
pub const OPS_LIMIT: usize = 4096;

/// One instruction of a compiled guard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// Push a constant.
    Const(f32),
    /// Push the value of the species' motivation at this index.
    Motivation(u16),
    /// Push how many fish with the tag at this index of `perception.sees` are visible.
    Visible(u16),
    /// Push the distance to the nearest visible fish with that tag (infinity if none).
    Nearest(u16),
    /// Push seconds spent in the current state.
    TimeInState,
    /// Push the fish's speed in metres per second.
    Speed,
    /// Push the fish's body length in metres (twice its `body.radius`: its own, for a
    /// fish drawn from a distribution).
    Size,
    /// Push 1 if the state at this index is active (the leaf or one of its ancestors).
    InState(u16),
    /// Push seconds since the state at this index was entered, 0 if it is not active.
    TimeIn(u16),
    /// Push the distance to where the event at this index of the species' events last
    /// came from (the nearest fish that emitted it), infinity if it never has.
    Heard(u16),
    /// Negate the top.
    Neg,
    /// Logical not of the top.
    Not,
    /// Pop two, push their sum.
    Add,
    /// Pop two, push their difference.
    Sub,
    /// Pop two, push their product.
    Mul,
    /// Pop two, push their quotient.
    Div,
    /// Pop two, push 1 if less than.
    Lt,
    /// Pop two, push 1 if less or equal.
    Le,
    /// Pop two, push 1 if greater than.
    Gt,
    /// Pop two, push 1 if greater or equal.
    Ge,
    /// Pop two, push 1 if equal.
    Eq,
    /// Pop two, push 1 if not equal.
    Ne,
    /// Pop two, push 1 if both are non-zero.
    And,
    /// Pop two, push 1 if either is non-zero.
    Or,
}

/// What a guard can read about one fish at one step.
pub trait GuardInputs {
    /// Value of motivation `index` in [0, 1].
    fn motivation(&self, index: usize) -> f32;
    /// Number of visible fish with sensed tag `slot`.
    fn visible(&self, slot: usize) -> f32;
    /// Distance to the nearest visible fish with sensed tag `slot`, infinity if none.
    fn nearest(&self, slot: usize) -> f32;
    /// Seconds in the current state.
    fn time_in_state(&self) -> f32;
    /// Current speed.
    fn speed(&self) -> f32;
    /// The fish's body length in metres.
    fn size(&self) -> f32 {
        0.0
    }
    /// Whether state `state` is active: the fish's state or one of its ancestors.
    fn in_state(&self, state: usize) -> bool {
        let _ = state;
        false
    }
    /// Seconds since the active state `state` was entered; 0 when it is not active.
    fn time_in(&self, state: usize) -> f32 {
        let _ = state;
        0.0
    }
    /// Distance to where event `event` (an index into the species' events) last came
    /// from; infinity when it never has.
    fn heard(&self, event: usize) -> f32 {
        let _ = event;
        f32::INFINITY
    }
}

/// A compiled guard expression.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Program {
    /// The instructions, in evaluation order.
    pub ops: Vec<Op>,
}

fn truth(b: bool) -> f32 {
    if b { 1.0 } else { 0.0 }
}

impl Program {
    /// Evaluates the program; a result other than 0 means the guard holds.
    #[must_use]
    pub fn eval(&self, inputs: &impl GuardInputs) -> f32 {
        let mut stack = [0.0_f32; STACK_LIMIT];
        let mut top = 0_usize;
        for op in &self.ops {
            let value = match *op {
                Op::Const(c) => c,
                Op::Motivation(i) => inputs.motivation(usize::from(i)),
                Op::Visible(i) => inputs.visible(usize::from(i)),
                Op::Nearest(i) => inputs.nearest(usize::from(i)),
                Op::TimeInState => inputs.time_in_state(),
                Op::Speed => inputs.speed(),
                Op::Size => inputs.size(),
                Op::InState(i) => truth(inputs.in_state(usize::from(i))),
                Op::TimeIn(i) => inputs.time_in(usize::from(i)),
                Op::Heard(i) => inputs.heard(usize::from(i)),
                Op::Neg => {
                    stack[top - 1] = -stack[top - 1];
                    continue;
                }
                Op::Not => {
                    stack[top - 1] = truth(stack[top - 1] == 0.0);
                    continue;
                }
                binary => {
                    top -= 1;
                    let (a, b) = (stack[top - 1], stack[top]);
                    stack[top - 1] = match binary {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        Op::Mul => a * b,
                        Op::Div => a / b,
                        Op::Lt => truth(a < b),
                        Op::Le => truth(a <= b),
                        Op::Gt => truth(a > b),
                        Op::Ge => truth(a >= b),
                        Op::Eq => truth((a - b).abs() <= f32::EPSILON * a.abs().max(1.0)),
                        Op::Ne => truth((a - b).abs() > f32::EPSILON * a.abs().max(1.0)),
                        Op::And => truth(a != 0.0 && b != 0.0),
                        _ => truth(a != 0.0 || b != 0.0),
                    };
                    continue;
                }
            };
            stack[top] = value;
            top += 1;
        }
        stack[0]
    }

    /// Whether the guard holds: non-zero and not NaN.
    #[must_use]
    pub fn holds(&self, inputs: &impl GuardInputs) -> bool {
        let v = self.eval(inputs);
        v != 0.0 && !v.is_nan()
    }
}
