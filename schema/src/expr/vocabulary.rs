//! The words of the guard language in one place: its built-in names, its functions with
//! the kind of name each takes, its literals and its operators. The compiler, the
//! validator's reserved names, the reference, the language server's completion and hover
//! all read these tables, so a new word is added here and each of them learns it (the
//! compiler's and the runtime's `match`es list every case, so they fail to build until
//! it is handled).

/// A name a guard reads without the file declaring it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Builtin {
    /// `time_in_state`.
    TimeInState,
    /// `speed`.
    Speed,
    /// `size`.
    Size,
}

impl Builtin {
    /// Every built-in name.
    pub const ALL: [Self; 3] = [Self::TimeInState, Self::Speed, Self::Size];

    /// The name as a guard writes it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::TimeInState => "time_in_state",
            Self::Speed => "speed",
            Self::Size => "size",
        }
    }

    /// What it reads, with its unit.
    #[must_use]
    pub fn meaning(self) -> &'static str {
        match self {
            Self::TimeInState => "seconds since the fish entered its current state",
            Self::Speed => "the fish's speed, in metres per second",
            Self::Size => {
                "the fish's body length, in metres (its own, when its radius is drawn per fish)"
            }
        }
    }

    /// The built-in called `name`, if one is.
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name() == name)
    }
}

/// What a guard function's argument names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Argument {
    /// A tag of `perception.sees`.
    Tag,
    /// A state.
    State,
    /// An event of the species (one it waits for, emits or heeds).
    Event,
}

impl Argument {
    /// The argument as a signature writes it.
    #[must_use]
    pub fn placeholder(self) -> &'static str {
        match self {
            Self::Tag => "TAG",
            Self::State => "STATE",
            Self::Event => "EVENT",
        }
    }

    /// Which names it may be, for the reference.
    #[must_use]
    pub fn accepts(self) -> &'static str {
        match self {
            Self::Tag => "a tag the species lists in `perception.sees`",
            Self::State => "a state of the species (a parent counts while any child is active)",
            Self::Event => {
                "an event of the species: one a transition waits for (`on`), an action emits, or a `source` behaviour heeds; a built-in event only through a `source` behaviour (only `kin_eaten` comes from a place)"
            }
        }
    }
}

/// A function of the guard language: one argument, a name of its [`Argument`] kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// `visible(TAG)`.
    Visible,
    /// `nearest(TAG)`.
    Nearest,
    /// `in(STATE)`.
    In,
    /// `time_in(STATE)`.
    TimeIn,
    /// `heard(EVENT)`.
    Heard,
}

impl Function {
    /// Every function.
    pub const ALL: [Self; 5] = [
        Self::Visible,
        Self::Nearest,
        Self::In,
        Self::TimeIn,
        Self::Heard,
    ];

    /// The name as a guard writes it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Visible => "visible",
            Self::Nearest => "nearest",
            Self::In => "in",
            Self::TimeIn => "time_in",
            Self::Heard => "heard",
        }
    }

    /// What its argument names.
    #[must_use]
    pub fn argument(self) -> Argument {
        match self {
            Self::Visible | Self::Nearest => Argument::Tag,
            Self::In | Self::TimeIn => Argument::State,
            Self::Heard => Argument::Event,
        }
    }

    /// `name(ARG)`.
    #[must_use]
    pub fn signature(self) -> String {
        format!("{}({})", self.name(), self.argument().placeholder())
    }

    /// What it reads, with its unit.
    #[must_use]
    pub fn meaning(self) -> &'static str {
        match self {
            Self::Visible => "how many fish with the tag the fish sees",
            Self::Nearest => {
                "the distance to the nearest fish with the tag it sees, in metres (infinity if none)"
            }
            Self::In => "1 while the state (or one of its children) is active, else 0",
            Self::TimeIn => "seconds since the state was entered",
            Self::Heard => {
                "the distance, in metres, to where the event last came from (infinity if never heard); needs a `source` behaviour heeding the event to remember where"
            }
        }
    }

    /// The function called `name`, if one is.
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Every signature, comma separated, for messages.
    #[must_use]
    pub fn signatures() -> String {
        Self::ALL.map(Self::signature).join(", ")
    }
}

/// The literals, and the number each is.
pub const LITERALS: [(&str, f32); 2] = [("true", 1.0), ("false", 0.0)];

/// The operators, loosest first, each line one precedence level, with its meaning.
pub const OPERATORS: [(&str, &str); 6] = [
    ("or  ||", "either side non-zero: 1, else 0"),
    ("and  &&", "both sides non-zero: 1, else 0"),
    ("not  !", "(prefix) 1 where its operand is 0, else 0"),
    (
        "<  <=  >  >=  ==  !=",
        "compare two numbers: 1 where it holds, else 0 (`=` alone is an error)",
    ),
    ("+  -", "add, subtract (and `-` as a prefix: negate)"),
    ("*  /", "multiply, divide"),
];

/// Whether `name` is a word of the language itself (a built-in or a literal), which no
/// motivation or guard may be called.
#[must_use]
pub fn is_reserved(name: &str) -> bool {
    Builtin::named(name).is_some() || LITERALS.iter().any(|(l, _)| *l == name)
}
