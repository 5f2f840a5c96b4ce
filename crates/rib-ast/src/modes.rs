//! Modes (block kinds) a request may stand in, and the role a request plays in block structure.
//! RIB-FACTS §4.1 (block structure) and §4.3 (validity table).

/// The kinds of Begin/End block a RIB stream nests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlockKind {
    Frame,
    World,
    Attribute,
    Transform,
    Solid,
    Object,
    Motion,
    Archive,
    Resource,
    If,
}

impl BlockKind {
    pub const fn name(self) -> &'static str {
        match self {
            BlockKind::Frame => "Frame",
            BlockKind::World => "World",
            BlockKind::Attribute => "Attribute",
            BlockKind::Transform => "Transform",
            BlockKind::Solid => "Solid",
            BlockKind::Object => "Object",
            BlockKind::Motion => "Motion",
            BlockKind::Archive => "Archive",
            BlockKind::Resource => "Resource",
            BlockKind::If => "If",
        }
    }
}

/// What a request does to the block stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlockRole {
    None,
    Begin(BlockKind),
    /// `ElseIf` and `Else`: close one branch of an If block and open the next.
    Middle(BlockKind),
    End(BlockKind),
}

/// A set of modes, as bits. `B` is the top level of a stream (outside frames and worlds).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Modes(pub u16);

impl Modes {
    pub const B: Modes = Modes(1);
    pub const F: Modes = Modes(1 << 1);
    pub const W: Modes = Modes(1 << 2);
    pub const A: Modes = Modes(1 << 3);
    pub const T: Modes = Modes(1 << 4);
    pub const S: Modes = Modes(1 << 5);
    pub const OB: Modes = Modes(1 << 6);
    pub const M: Modes = Modes(1 << 7);
    /// Not subject to scope checks at all (RIB-FACTS §4.3 "unscoped in Aqsis").
    pub const UNSCOPED: Modes = Modes(1 << 15);

    /// Options: before WorldBegin (§4.3 "options").
    pub const OPTION: Modes = Modes::B.or(Modes::F);
    /// Attributes, transforms: anywhere but inside a motion block needs the motion flag (§4.3).
    pub const ATTRIBUTE: Modes = Modes::OPTION
        .or(Modes::W)
        .or(Modes::A)
        .or(Modes::T)
        .or(Modes::S)
        .or(Modes::OB);
    /// Light sources: not inside an object definition (§4.3 "lights").
    pub const LIGHT: Modes = Modes::OPTION
        .or(Modes::W)
        .or(Modes::A)
        .or(Modes::T)
        .or(Modes::S);
    /// Geometry: only in a world or an object definition (§4.3 "geometry").
    pub const GEOMETRY: Modes = Modes::W
        .or(Modes::A)
        .or(Modes::T)
        .or(Modes::S)
        .or(Modes::OB);
    pub const ANY: Modes = Modes(0xff | (1 << 15));

    pub const fn or(self, other: Modes) -> Modes {
        Modes(self.0 | other.0)
    }
    pub const fn contains(self, other: Modes) -> bool {
        self.0 & other.0 == other.0
    }
    pub const fn is_unscoped(self) -> bool {
        self.0 & Modes::UNSCOPED.0 != 0
    }
}
