//! Requests compared as typed values, not as spelled: numbers by value (an integer and the real of the same
//! value are equal, `1` and `[1]` are the same parameter value) within a tolerance, strings by their bytes,
//! parameters by name and inline declaration (`"uniform float Kd"` and `"float Kd"` are one declaration: a
//! missing class is uniform, RISpec 3.2 §5.1 Declare). And the skeleton hash: everything but the numbers'
//! values, so that requests equal within any tolerance hash alike.

use rib_ast::{ArgRef, BasisValue, Declaration, Handle, Param, Request, Value};
use std::hash::{Hash, Hasher};

/// When two numbers are the same: `|a - b| <= tolerance * max(1, |a|, |b|)` (absolute below 1, relative
/// above), so one tolerance serves coordinates near 0 and large ones alike. 0 asks for equal values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tolerance(pub f64);

impl Tolerance {
    pub fn same(self, a: f64, b: f64) -> bool {
        if a == b || (a.is_nan() && b.is_nan()) {
            return true;
        }
        let scale = 1f64.max(a.abs()).max(b.abs());
        (a - b).abs() <= self.0 * scale
    }
}

/// A value seen as one kind of element list: numbers (integers as reals) or strings.
enum Elems<'a> {
    Ints(&'a [i32]),
    Floats(&'a [f32]),
    Strs(&'a [rib_ast::RString]),
    One(f64),
    Str(&'a rib_ast::RString),
}

impl Elems<'_> {
    fn len(&self) -> usize {
        match self {
            Elems::Ints(v) => v.len(),
            Elems::Floats(v) => v.len(),
            Elems::Strs(v) => v.len(),
            Elems::One(_) | Elems::Str(_) => 1,
        }
    }
    fn num(&self, i: usize) -> Option<f64> {
        match self {
            Elems::Ints(v) => Some(v[i] as f64),
            Elems::Floats(v) => Some(v[i] as f64),
            Elems::One(x) => Some(*x),
            _ => None,
        }
    }
    fn str(&self, i: usize) -> Option<&[u8]> {
        match self {
            Elems::Strs(v) => Some(v[i].as_bytes()),
            Elems::Str(s) => Some(s.as_bytes()),
            _ => None,
        }
    }
    fn is_numeric(&self) -> bool {
        matches!(self, Elems::Ints(_) | Elems::Floats(_) | Elems::One(_))
    }
}

fn value_elems(v: &Value) -> Elems<'_> {
    match v {
        Value::Int(i) => Elems::One(*i as f64),
        Value::Float(f) => Elems::One(*f as f64),
        Value::Str(s) => Elems::Str(s),
        Value::Ints(v) => Elems::Ints(v),
        Value::Floats(v) => Elems::Floats(v),
        Value::Strs(v) => Elems::Strs(v),
    }
}

/// A positional argument as elements; a handle or a basis keeps its kind (an integer handle is not the
/// string "1").
fn arg_elems<'a>(a: &ArgRef<'a>) -> (u8, Elems<'a>) {
    match *a {
        ArgRef::Int(i) => (0, Elems::One(i as f64)),
        ArgRef::Float(f) => (0, Elems::One(f as f64)),
        ArgRef::Str(s) => (1, Elems::Str(s)),
        ArgRef::Handle(Handle::Int(i)) => (2, Elems::One(*i as f64)),
        ArgRef::Handle(Handle::Str(s)) => (3, Elems::Str(s)),
        ArgRef::Ints(v) => (0, Elems::Ints(v)),
        ArgRef::Floats(v) => (0, Elems::Floats(v)),
        ArgRef::Strs(v) => (1, Elems::Strs(v)),
        ArgRef::Matrix(m) => (0, Elems::Floats(m)),
        ArgRef::Bound(b) => (0, Elems::Floats(b)),
        ArgRef::Basis(BasisValue::Matrix(m)) => (4, Elems::Floats(m)),
        ArgRef::Basis(BasisValue::Name(s)) => (5, Elems::Str(s)),
    }
}

/// An empty array `[]` is read as an empty float array whatever it is used as: any empty list matches any.
fn same_elems(a: &Elems, b: &Elems, tol: Tolerance) -> bool {
    let n = a.len();
    if n != b.len() {
        return false;
    }
    if n == 0 {
        return true;
    }
    if a.is_numeric() != b.is_numeric() {
        return false;
    }
    (0..n).all(|i| match (a.num(i), b.num(i)) {
        (Some(x), Some(y)) => tol.same(x, y),
        _ => a.str(i) == b.str(i),
    })
}

/// A declaration with its defaults filled in (§5.1: a missing array size is 1).
fn decl_key(d: &Option<Declaration>) -> Option<(rib_ast::Class, rib_ast::Type, u32, bool)> {
    d.map(|d| (d.class, d.ty, d.array.unwrap_or(1), d.reference))
}

fn same_param(a: &Param, b: &Param, tol: Tolerance) -> bool {
    a.name() == b.name()
        && decl_key(&a.decl) == decl_key(&b.decl)
        && same_elems(&value_elems(&a.value), &value_elems(&b.value), tol)
}

fn params_of(r: &Request) -> &[Param] {
    match r {
        Request::Unknown(u) => &u.params.0,
        _ => r.params().map_or(&[], |p| &p.0),
    }
}

fn args_of(r: &Request) -> Vec<(u8, Elems<'_>)> {
    let mut v = Vec::new();
    match r {
        Request::Unknown(u) => v.extend(u.args.iter().map(|a| (0, value_elems(a)))),
        _ => r.for_each_arg(|_, a| v.push(arg_elems(&a))),
    }
    v
}

/// Whether two requests are the same request with the same values.
pub fn same(a: &Request, b: &Request, tol: Tolerance) -> bool {
    if a.id() != b.id() || a.name() != b.name() {
        return false;
    }
    let (pa, pb) = (params_of(a), params_of(b));
    if pa.len() != pb.len() || !pa.iter().zip(pb).all(|(x, y)| same_param(x, y, tol)) {
        return false;
    }
    let (xa, xb) = (args_of(a), args_of(b));
    xa.len() == xb.len()
        && xa
            .iter()
            .zip(&xb)
            .all(|((ka, ea), (kb, eb))| ka == kb && same_elems(ea, eb, tol))
}

fn hash_elems(e: &Elems, h: &mut impl Hasher) {
    let n = e.len();
    n.hash(h);
    if n == 0 {
        return;
    }
    e.is_numeric().hash(h);
    for i in 0..n {
        if let Some(s) = e.str(i) {
            s.hash(h);
        }
    }
}

/// A hash of everything [`same`] compares but the numbers' values: requests that are the same hash alike
/// under any tolerance.
pub fn skeleton(r: &Request) -> u64 {
    let mut h = rib_ast::fxhash::FxHasher::default();
    r.name().hash(&mut h);
    for (k, e) in args_of(r) {
        k.hash(&mut h);
        hash_elems(&e, &mut h);
    }
    for p in params_of(r) {
        p.name().hash(&mut h);
        decl_key(&p.decl).hash(&mut h);
        hash_elems(&value_elems(&p.value), &mut h);
    }
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rib_ast::Spanned;

    fn reqs(text: &str) -> Vec<Request> {
        let mut s = rib_input::Stream::from_bytes("<t>", text.as_bytes(), Default::default());
        let mut v = Vec::new();
        while let Some(item) = s.next(&mut rib_ast::NeverExpand) {
            let Spanned { value, .. } = item.expect("parses");
            v.push(value);
        }
        v
    }

    fn same_text(a: &str, b: &str, tol: f64) -> bool {
        let (a, b) = (reqs(a), reqs(b));
        assert_eq!((a.len(), b.len()), (1, 1));
        let s = same(&a[0], &b[0], Tolerance(tol));
        if s {
            assert_eq!(skeleton(&a[0]), skeleton(&b[0]), "same requests hash alike");
        }
        s
    }

    #[test]
    fn numbers_compare_by_value_not_by_spelling() {
        assert!(same_text(
            "Sphere 1 -1 1 360",
            "Sphere 1.0 -1e0 1 360.000",
            0.0
        ));
        assert!(same_text(
            "Surface \"plastic\" \"Kd\" 1",
            "Surface \"plastic\" \"Kd\" [1.0]",
            0.0
        ));
        assert!(!same_text("Sphere 1 -1 1 360", "Sphere 1 -1 1 359", 0.0));
        assert!(same_text("Sphere 1 -1 1 360", "Sphere 1 -1 1 359.9", 1e-3));
        assert!(!same_text(
            "Translate 0 0 0.001",
            "Translate 0 0 0.002",
            1e-4
        ));
        assert!(same_text(
            "Translate 0 0 0.001",
            "Translate 0 0 0.002",
            2e-3
        ));
    }

    #[test]
    fn strings_tokens_and_declarations() {
        assert!(!same_text("Surface \"plastic\"", "Surface \"matte\"", 1.0));
        assert!(same_text(
            "Surface \"s\" \"uniform float Kd\" 1",
            "Surface \"s\" \"float  Kd\" 1",
            0.0
        ));
        assert!(!same_text(
            "Surface \"s\" \"varying float Kd\" 1",
            "Surface \"s\" \"float Kd\" 1",
            0.0
        ));
        assert!(!same_text(
            "Surface \"s\" \"Kd\" 1",
            "Surface \"s\" \"Ks\" 1",
            0.0
        ));
        assert!(!same_text(
            "LightSource \"l\" 1",
            "LightSource \"l\" \"1\"",
            0.0
        ));
        assert!(!same_text("Sphere 1 -1 1 360", "Cone 1 -1 1", 0.0));
    }
}
