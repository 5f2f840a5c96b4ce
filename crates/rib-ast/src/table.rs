//! The request table: one entry per request, read by the parser, validator, writer, encoder and renderer.
//! The entries themselves are written once, in `requests.rs`, next to the typed request structs they generate.

use crate::modes::{BlockRole, Modes};
use crate::requests::RequestId;

pub use crate::requests::REQUESTS;

/// The type of a positional argument (RIB-FACTS §3 notation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArgType {
    /// `i`: an integer token.
    Int,
    /// `f`: an integer or real token.
    Float,
    /// One float of a fixed group that may be written with or without brackets (§1.7 rules 1-2).
    GroupFloat,
    /// `s`: a string token; never bracketed (§1.7 rule 5).
    Str,
    /// `h`: an integer or a string (§1.7 rule 7).
    Handle,
    /// `[i]`: a bracketed integer array.
    Ints,
    /// `[f]`: a bracketed float array.
    Floats,
    /// Color/Opacity: `ncomps` floats, bracketed or loose (§1.7 rule 2).
    LooseFloats,
    /// `[s]`: a bracketed string array.
    Strs,
    /// `M16`: 16 floats in brackets (§1.7 rule 3).
    Matrix,
    /// A bounding box: 6 floats in brackets.
    Bound,
    /// A basis name or a bracketed 16-float matrix (§1.7 rule 4).
    Basis,
}

impl ArgType {
    /// How an argument of this type is described in a message ("a string", "16 numbers in brackets").
    pub const fn describe(self) -> &'static str {
        match self {
            ArgType::Int => "an integer",
            ArgType::Float | ArgType::GroupFloat => "a number",
            ArgType::Str => "a string",
            ArgType::Handle => "an integer or string handle",
            ArgType::Ints => "an array of integers",
            ArgType::Floats => "an array of numbers",
            ArgType::LooseFloats => "numbers",
            ArgType::Strs => "an array of strings",
            ArgType::Matrix => "a matrix of 16 numbers in brackets",
            ArgType::Bound => "a bound of 6 numbers in brackets",
            ArgType::Basis => "a basis name or a matrix of 16 numbers",
        }
    }
}

/// One positional argument of a request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArgSpec {
    pub name: &'static str,
    pub ty: ArgType,
    /// Part of an optional tail: either all optional arguments are given or none (e.g. `DepthOfField`).
    pub optional: bool,
}

/// Per-request flags.
pub mod flags {
    /// An option, frozen at WorldBegin (RIB-FACTS §4.5).
    pub const OPTION: u16 = 1;
    /// May stand in a motion block (the seed's "Moving Commands" table, RIB-FACTS §4.4).
    pub const MOTION: u16 = 1 << 1;
    /// A geometric primitive.
    pub const PRIMITIVE: u16 = 1 << 2;
    /// An Ri call with no RIB keyword (ArchiveRecord, whose RIB form is a comment).
    pub const NO_BINDING: u16 = 1 << 3;
    /// Not in RISpec 3.2: a PRMan (or other renderer's) extension, or a RISpec 3.1 leftover.
    pub const EXTENSION: u16 = 1 << 4;
}

/// Everything the toolkit knows about one request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RequestSpec {
    pub id: RequestId,
    /// The RIB keyword (case-sensitive).
    pub name: &'static str,
    pub args: &'static [ArgSpec],
    /// Whether a parameter list follows the positional arguments.
    pub params: bool,
    /// The modes the request is legal in (RIB-FACTS §4.3).
    pub modes: Modes,
    pub block: BlockRole,
    pub flags: u16,
}

impl RequestSpec {
    pub const fn is_option(&self) -> bool {
        self.flags & flags::OPTION != 0
    }
    pub const fn motion_ok(&self) -> bool {
        self.flags & flags::MOTION != 0
    }
    pub const fn is_primitive(&self) -> bool {
        self.flags & flags::PRIMITIVE != 0
    }
    pub const fn has_binding(&self) -> bool {
        self.flags & flags::NO_BINDING == 0
    }
    pub const fn is_extension(&self) -> bool {
        self.flags & flags::EXTENSION != 0
    }
    /// Number of positional arguments that must be present.
    pub fn required_args(&self) -> usize {
        self.args.iter().filter(|a| !a.optional).count()
    }
}

impl RequestId {
    pub fn spec(self) -> &'static RequestSpec {
        &REQUESTS[self as usize]
    }
    pub fn name(self) -> &'static str {
        self.spec().name
    }
}

const SLOTS: usize = 1024;

/// A hash of a request name from its length and three of its bytes: request names differ there, and it
/// costs the same for `AttributeBegin` as for `Sphere`. Collisions are resolved by probing.
#[inline(always)]
const fn name_hash(b: &[u8]) -> u32 {
    let n = b.len();
    if n == 0 {
        return 0;
    }
    (n as u32).wrapping_mul(0x9e37_79b1)
        ^ (b[0] as u32).wrapping_mul(0x85eb_ca77)
        ^ (b[n / 2] as u32).wrapping_mul(0xc2b2_ae3d)
        ^ (b[n - 1] as u32).wrapping_mul(0x27d4_eb2f)
}

const fn build_index() -> [u16; SLOTS] {
    let mut t = [u16::MAX; SLOTS];
    let mut i = 0;
    while i < REQUESTS.len() {
        if REQUESTS[i].flags & flags::NO_BINDING == 0 {
            let mut s = (name_hash(REQUESTS[i].name.as_bytes()) >> 7) as usize % SLOTS;
            while t[s] != u16::MAX {
                s = (s + 1) % SLOTS;
            }
            t[s] = i as u16;
        }
        i += 1;
    }
    t
}

static INDEX: [u16; SLOTS] = build_index();

/// Finds the request with this RIB keyword (exact, case-sensitive). Requests without a binding are not found.
#[inline]
pub fn lookup(name: &[u8]) -> Option<RequestId> {
    let mut s = (name_hash(name) >> 7) as usize % SLOTS;
    loop {
        let i = INDEX[s];
        if i == u16::MAX {
            return None;
        }
        let spec = &REQUESTS[i as usize];
        if spec.name.as_bytes() == name {
            return Some(spec.id);
        }
        s = (s + 1) % SLOTS;
    }
}

/// Names in the table closest to `name` by edit distance, for "did you mean" help.
pub fn suggest(name: &[u8]) -> Option<&'static str> {
    let lower = name.to_ascii_lowercase();
    let mut best: Option<(usize, &'static str)> = None;
    for spec in REQUESTS.iter().filter(|s| s.has_binding()) {
        let d = edit_distance(&lower, spec.name.to_ascii_lowercase().as_bytes());
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, spec.name));
        }
    }
    best.filter(|&(d, n)| d <= (n.len() / 3).max(1))
        .map(|(_, n)| n)
}

fn edit_distance(a: &[u8], b: &[u8]) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, &ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bound_request_is_found_by_its_name() {
        for (i, spec) in REQUESTS.iter().enumerate() {
            assert_eq!(spec.id as usize, i, "table order");
            if spec.has_binding() {
                assert_eq!(lookup(spec.name.as_bytes()), Some(spec.id), "{}", spec.name);
            }
        }
        assert_eq!(lookup(b"sphere"), None);
        assert_eq!(lookup(b"ArchiveRecord"), None);
        assert_eq!(lookup(b""), None);
    }

    #[test]
    fn names_are_unique() {
        let mut names: Vec<_> = REQUESTS.iter().map(|s| s.name).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n);
    }

    #[test]
    fn suggestions() {
        assert_eq!(suggest(b"Sphre"), Some("Sphere"));
        assert_eq!(suggest(b"worldbegin"), Some("WorldBegin"));
        assert_eq!(suggest(b"Qwertyuiop"), None);
    }
}
