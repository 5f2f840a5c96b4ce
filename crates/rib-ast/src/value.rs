//! Values as RIB carries them: i32 integers, f32 floats, byte strings, typed arrays.

use crate::decl::Declaration;
use smallvec::SmallVec;
use std::fmt;

/// A RIB string: bytes, not necessarily UTF-8. Up to 16 bytes are stored inline (parameter tokens, shader and
/// basis names), so the common string costs no allocation.
#[derive(Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RString(SmallVec<[u8; 16]>);

impl RString {
    pub fn new(bytes: &[u8]) -> Self {
        RString(SmallVec::from_slice(bytes))
    }
    pub fn as_bytes(&self) -> &[u8] {
        &self.0
    }
    pub fn into_vec(self) -> Vec<u8> {
        self.0.into_vec()
    }
    /// The string as UTF-8 if it is valid UTF-8.
    pub fn as_str(&self) -> Option<&str> {
        std::str::from_utf8(&self.0).ok()
    }
    pub fn to_string_lossy(&self) -> std::borrow::Cow<'_, str> {
        String::from_utf8_lossy(&self.0)
    }
    pub fn len(&self) -> usize {
        self.0.len()
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl std::ops::Deref for RString {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        &self.0
    }
}

impl fmt::Debug for RString {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.to_string_lossy())
    }
}

impl From<&str> for RString {
    fn from(s: &str) -> Self {
        RString::new(s.as_bytes())
    }
}
impl From<&[u8]> for RString {
    fn from(s: &[u8]) -> Self {
        RString::new(s)
    }
}
impl From<Vec<u8>> for RString {
    fn from(s: Vec<u8>) -> Self {
        RString(SmallVec::from_vec(s))
    }
}

/// A light or object handle: an integer sequence number (RISpec) or a string (PRMan), as written (§1.7 rule 7).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Handle {
    Int(i32),
    Str(RString),
}

/// A basis given by name (`"bezier"`) or as a 4x4 matrix (RIB-FACTS §1.7 rule 4).
#[derive(Clone, Debug, PartialEq)]
pub enum BasisValue {
    Name(RString),
    Matrix([f32; 16]),
}

/// A parameter value. A scalar variant is a value written without brackets (§1.7 rule 6); an array variant was
/// bracketed. An empty array `[]` is `Floats(vec![])`, whatever type it is later used as.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Int(i32),
    Float(f32),
    Str(RString),
    Ints(Vec<i32>),
    Floats(Vec<f32>),
    Strs(Vec<RString>),
}

impl Value {
    /// Number of elements (1 for a scalar).
    pub fn len(&self) -> usize {
        match self {
            Value::Int(_) | Value::Float(_) | Value::Str(_) => 1,
            Value::Ints(v) => v.len(),
            Value::Floats(v) => v.len(),
            Value::Strs(v) => v.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn is_array(&self) -> bool {
        matches!(self, Value::Ints(_) | Value::Floats(_) | Value::Strs(_))
    }
    /// The numeric values as f32 (integers converted), or None for strings.
    pub fn to_floats(&self) -> Option<Vec<f32>> {
        match self {
            Value::Int(i) => Some(vec![*i as f32]),
            Value::Float(f) => Some(vec![*f]),
            Value::Ints(v) => Some(v.iter().map(|&i| i as f32).collect()),
            Value::Floats(v) => Some(v.clone()),
            Value::Str(_) | Value::Strs(_) => None,
        }
    }
}

/// One `token value` pair of a parameter list.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The token exactly as written, inline declaration words included (`"uniform float Kd"`).
    pub token: RString,
    /// The inline declaration, when the token carries one and it parses (§5.1).
    pub decl: Option<Declaration>,
    pub value: Value,
}

impl Param {
    pub fn new(token: impl Into<RString>, value: Value) -> Self {
        let token = token.into();
        let decl = Declaration::parse_inline(token.as_bytes()).ok().flatten();
        Param { token, decl, value }
    }

    /// The parameter's name: the token without its inline declaration words.
    pub fn name(&self) -> &[u8] {
        let t = self.token.as_bytes();
        if self.decl.is_none() {
            return t;
        }
        let t = trim_ascii(t);
        match t
            .iter()
            .rposition(|b| b.is_ascii_whitespace() || *b == b']')
        {
            Some(i) => trim_ascii(&t[i + 1..]),
            None => t,
        }
    }
}

fn trim_ascii(b: &[u8]) -> &[u8] {
    let s = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    let e = b
        .iter()
        .rposition(|c| !c.is_ascii_whitespace())
        .map_or(s, |e| e + 1);
    &b[s..e]
}

/// A parameter list: token/value pairs in the order written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamList(pub Vec<Param>);

impl ParamList {
    pub fn new() -> Self {
        ParamList(Vec::new())
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn len(&self) -> usize {
        self.0.len()
    }
    pub fn iter(&self) -> std::slice::Iter<'_, Param> {
        self.0.iter()
    }
    /// The first parameter with this name (inline declaration words ignored).
    pub fn get(&self, name: &str) -> Option<&Param> {
        self.0.iter().find(|p| p.name() == name.as_bytes())
    }
}

/// A positional argument, owned: what the parser hands to a request's constructor.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    Int(i32),
    Float(f32),
    Str(RString),
    Handle(Handle),
    Ints(Vec<i32>),
    Floats(Vec<f32>),
    Strs(Vec<RString>),
    Matrix([f32; 16]),
    Bound([f32; 6]),
    Basis(BasisValue),
}

/// A positional argument, borrowed from a typed request: what the writer, encoder and JSON printer read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArgRef<'a> {
    Int(i32),
    Float(f32),
    Str(&'a RString),
    Handle(&'a Handle),
    Ints(&'a [i32]),
    Floats(&'a [f32]),
    Strs(&'a [RString]),
    Matrix(&'a [f32; 16]),
    Bound(&'a [f32; 6]),
    Basis(&'a BasisValue),
}

/// A Rust field type that holds one positional argument.
pub trait ArgField: Sized {
    fn from_arg(a: Arg) -> Option<Self>;
    fn as_arg(&self) -> ArgRef<'_>;
}

macro_rules! arg_field {
    ($t:ty, $v:ident, |$x:ident| $r:expr) => {
        impl ArgField for $t {
            fn from_arg(a: Arg) -> Option<Self> {
                match a {
                    Arg::$v(x) => Some(x),
                    _ => None,
                }
            }
            fn as_arg(&self) -> ArgRef<'_> {
                let $x = self;
                $r
            }
        }
    };
}
arg_field!(i32, Int, |x| ArgRef::Int(*x));
arg_field!(f32, Float, |x| ArgRef::Float(*x));
arg_field!(RString, Str, |x| ArgRef::Str(x));
arg_field!(Handle, Handle, |x| ArgRef::Handle(x));
arg_field!(Vec<i32>, Ints, |x| ArgRef::Ints(x));
arg_field!(Vec<f32>, Floats, |x| ArgRef::Floats(x));
arg_field!(Vec<RString>, Strs, |x| ArgRef::Strs(x));
arg_field!([f32; 16], Matrix, |x| ArgRef::Matrix(x));
arg_field!([f32; 6], Bound, |x| ArgRef::Bound(x));
arg_field!(BasisValue, Basis, |x| ArgRef::Basis(x));
