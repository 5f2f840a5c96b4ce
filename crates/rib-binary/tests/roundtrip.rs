//! Properties: tokens written by the token writers decode to the same values (floats bit for bit); a stream
//! decodes to the same tokens however the window grows; and typed requests written by `Encoder` read back,
//! through a small test-local binary reader, as the same requests.
//!
//! The reader below stands in for the real parser (rib-lexer integrates the decoder); it reads only what the
//! encoder writes (binary tokens, ASCII names, brackets and comments).

use proptest::collection::vec;
use proptest::prelude::*;
use rib_ast::{
    ArchiveRecord, Arg, ArgType, BasisValue, Handle, Param, ParamList, RString, Request,
    RequestSpec, UnknownRequest, Value, REQUESTS,
};
use rib_binary::{
    decode, float_values, int_width, put_define_request, put_define_string, put_float32,
    put_float64, put_float_array, put_int, put_real, put_request_ref, put_string, put_string_ref,
    BinError, BinToken, Decoded, Definitions, Encoder, RequestName,
};

// ---------------------------------------------------------------------------------------------------------
// Token level
// ---------------------------------------------------------------------------------------------------------

fn decode_all(b: &[u8]) -> (BinToken<'_>, usize) {
    match decode(b, 0, true) {
        Decoded::Token { token, end } => (token, end),
        d => panic!("{b:02x?}: {d:?}"),
    }
}

/// Any f32 bit pattern, with the special classes weighted up.
fn any_f32() -> BoxedStrategy<f32> {
    prop_oneof![
        3 => any::<u32>().prop_map(f32::from_bits),
        2 => (-100_000i32..100_000, 0u32..30).prop_map(|(m, e)| m as f32 / (1u32 << e.min(24)) as f32),
        1 => prop::sample::select(vec![0.0f32, -0.0, f32::INFINITY, f32::NEG_INFINITY, f32::NAN,
            f32::from_bits(0x7fc0_0001), f32::from_bits(1), f32::MAX, f32::MIN, 0.5, -0.5, 256.0]),
    ]
    .boxed()
}

proptest! {
    #[test]
    fn ints_read_back_in_the_smallest_signed_width(v in any::<i32>()) {
        let mut b = Vec::new();
        put_int(&mut b, v);
        let (t, end) = decode_all(&b);
        prop_assert_eq!(t, BinToken::Int(v));
        prop_assert_eq!(end, b.len());
        let min = (1..=4usize)
            .find(|&n| {
                let half = 1i64 << (8 * n - 1);
                (-half..half).contains(&i64::from(v))
            })
            .unwrap();
        prop_assert_eq!(b.len() - 1, min);
        prop_assert_eq!(int_width(v), min);
    }

    #[test]
    fn reals_read_back_bit_for_bit(v in any_f32()) {
        for write in [put_real as fn(&mut Vec<u8>, f32), put_float32] {
            let mut b = Vec::new();
            write(&mut b, v);
            let (t, end) = decode_all(&b);
            prop_assert_eq!(end, b.len());
            let BinToken::Float(f) = t else { panic!("{t:?}") };
            prop_assert_eq!(f.to_bits(), v.to_bits());
            prop_assert!(b.len() <= 5);
        }
    }

    #[test]
    fn doubles_read_back_as_f32(bits in any::<u64>()) {
        let d = f64::from_bits(bits);
        let mut b = Vec::new();
        put_float64(&mut b, d);
        match decode(&b, 0, true) {
            Decoded::Token { token: BinToken::Float(f), end: 9 } => {
                prop_assert_eq!(f.to_bits(), (d as f32).to_bits());
            }
            Decoded::Error { error: BinError::DoubleOutOfRange(x), end: 9 } => {
                prop_assert!(x.is_finite() && !(x as f32).is_finite());
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn strings_read_back(s in vec(any::<u8>(), 0..600)) {
        let mut b = Vec::new();
        put_string(&mut b, &s);
        let (t, end) = decode_all(&b);
        prop_assert_eq!(t, BinToken::Str(&s));
        prop_assert_eq!(end, b.len());
    }

    #[test]
    fn float_arrays_read_back(v in vec(any_f32(), 0..300)) {
        let mut b = Vec::new();
        put_float_array(&mut b, &v);
        let (t, end) = decode_all(&b);
        prop_assert_eq!(end, b.len());
        let BinToken::FloatArray { count, payload } = t else { panic!("{t:?}") };
        prop_assert_eq!(count, v.len());
        let got: Vec<u32> = float_values(payload).map(f32::to_bits).collect();
        let want: Vec<u32> = v.iter().map(|f| f.to_bits()).collect();
        prop_assert_eq!(got, want);
    }

    /// Decoding a stream through a window that grows in random steps (eof only once all of it is there)
    /// gives the tokens that decoding it whole gives.
    #[test]
    fn a_growing_window_gives_the_same_tokens(toks in vec(token_bytes(), 1..30),
                                              steps in vec(1usize..12, 1..400)) {
        let buf: Vec<u8> = toks.concat();
        let mut whole = Vec::new();
        let mut pos = 0;
        while pos < buf.len() {
            let (t, end) = match decode(&buf, pos, true) {
                Decoded::Token { token, end } => (format!("{token:?}"), end),
                d => panic!("{d:?}"),
            };
            whole.push(t);
            pos = end;
        }
        prop_assert_eq!(whole.len(), toks.len());
        let mut got = Vec::new();
        let (mut pos, mut filled, mut step) = (0, 0, 0);
        while pos < buf.len() {
            let eof = filled == buf.len();
            match decode(&buf[..filled], pos, eof) {
                Decoded::Token { token, end } => {
                    got.push(format!("{token:?}"));
                    pos = end;
                }
                Decoded::NeedMore => {
                    prop_assert!(!eof);
                    filled = (filled + steps[step % steps.len()]).min(buf.len());
                    step += 1;
                }
                d => panic!("{d:?}"),
            }
        }
        prop_assert_eq!(got, whole);
    }
}

/// The bytes of one random binary token.
fn token_bytes() -> BoxedStrategy<Vec<u8>> {
    prop_oneof![
        any::<i32>().prop_map(|v| {
            let mut b = Vec::new();
            put_int(&mut b, v);
            b
        }),
        any_f32().prop_map(|v| {
            let mut b = Vec::new();
            put_real(&mut b, v);
            b
        }),
        vec(any::<u8>(), 0..40).prop_map(|s| {
            let mut b = Vec::new();
            put_string(&mut b, &s);
            b
        }),
        vec(any_f32(), 0..10).prop_map(|v| {
            let mut b = Vec::new();
            put_float_array(&mut b, &v);
            b
        }),
        any::<u16>().prop_map(|n| {
            let mut b = Vec::new();
            put_string_ref(&mut b, n);
            b
        }),
        any::<u8>().prop_map(|c| {
            let mut b = Vec::new();
            put_request_ref(&mut b, c);
            b
        }),
        // A definition and its string: two tokens, counted as one here; keep them apart.
        any::<u8>().prop_map(|c| vec![0o314, c]),
        any::<u16>().prop_map(|n| {
            let mut b = Vec::new();
            put_define_string(&mut b, n, b"");
            b.pop();
            b
        }),
        Just(vec![0o245, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0]),
    ]
    .boxed()
}

#[test]
fn define_writers_decode_as_define_tokens() {
    let mut b = Vec::new();
    put_define_request(&mut b, 9, b"Sphere");
    put_define_string(&mut b, 300, b"Kd");
    let mut d = Definitions::new();
    let mut pos = 0;
    while pos < b.len() {
        let Decoded::Token { token, end } = decode(&b, pos, true) else {
            panic!()
        };
        let Decoded::Token {
            token: BinToken::Str(s),
            end,
        } = decode(&b, end, true)
        else {
            panic!()
        };
        d.complete(token.as_define().unwrap(), s).unwrap();
        pos = end;
    }
    assert_eq!(d.request(9).unwrap().as_bytes(), b"Sphere");
    assert_eq!(d.string(300).unwrap().as_bytes(), b"Kd");
}

// ---------------------------------------------------------------------------------------------------------
// A test-local reader of the encoder's output
// ---------------------------------------------------------------------------------------------------------

#[derive(Debug)]
enum Item {
    Name(RequestName),
    Comment(bool, RString),
    Int(i32),
    Float(f32),
    Str(RString),
    Open,
    Close,
    Floats(Vec<f32>),
}

fn is_name_byte(b: u8) -> bool {
    (0x21..=0x7e).contains(&b) && !matches!(b, b'"' | b'#' | b'[' | b']')
}

fn lex(buf: &[u8]) -> Vec<Item> {
    let mut defs = Definitions::new();
    let mut items = Vec::new();
    let mut pos = 0;
    let next = |pos: usize| match decode(buf, pos, true) {
        Decoded::Token { token, end } => (token, end),
        d => panic!("at {pos}: {d:?}"),
    };
    while pos < buf.len() {
        let b = buf[pos];
        if b >= 0x80 {
            let (t, end) = next(pos);
            pos = end;
            let item = match t {
                BinToken::Int(i) => Item::Int(i),
                BinToken::Float(f) => Item::Float(f),
                BinToken::Str(s) => Item::Str(s.into()),
                BinToken::StrRef(n) => Item::Str(defs.string(n).unwrap().clone()),
                BinToken::FloatArray { payload, .. } => {
                    Item::Floats(float_values(payload).collect())
                }
                BinToken::RequestRef(c) => Item::Name(defs.request(c).unwrap().clone()),
                BinToken::DefineRequest(_) | BinToken::DefineString(_) => {
                    let (BinToken::Str(s), end) = next(pos) else {
                        panic!("define without a string")
                    };
                    defs.complete(t.as_define().unwrap(), s).unwrap();
                    pos = end;
                    continue;
                }
                BinToken::EndOfStream => panic!("0377 written"),
            };
            items.push(item);
            continue;
        }
        match b {
            b' ' | b'\n' => pos += 1,
            b'[' => {
                items.push(Item::Open);
                pos += 1;
            }
            b']' => {
                items.push(Item::Close);
                pos += 1;
            }
            b'#' => {
                let e = pos
                    + buf[pos..]
                        .iter()
                        .position(|&c| c == b'\n')
                        .expect("comment line");
                let structure = buf.get(pos + 1) == Some(&b'#');
                let skip = if structure { 2 } else { 1 };
                items.push(Item::Comment(structure, RString::new(&buf[pos + skip..e])));
                pos = e + 1;
            }
            _ => {
                let e = pos
                    + buf[pos..]
                        .iter()
                        .position(|&c| !is_name_byte(c))
                        .unwrap_or(buf.len() - pos);
                assert!(e > pos, "unexpected byte {b:#x}");
                items.push(Item::Name(RequestName::from_bytes(&buf[pos..e])));
                pos = e;
            }
        }
    }
    items
}

/// A value as the parser groups it: scalars, and arrays (`[` ints or strings `]`, empty = Floats, or one float
/// array token).
fn values(items: &mut std::iter::Peekable<std::vec::IntoIter<Item>>) -> Vec<Value> {
    let mut out = Vec::new();
    while let Some(it) = items.peek() {
        if matches!(it, Item::Name(_) | Item::Comment(..)) {
            break;
        }
        out.push(match items.next().unwrap() {
            Item::Int(i) => Value::Int(i),
            Item::Float(f) => Value::Float(f),
            Item::Str(s) => Value::Str(s),
            Item::Floats(v) => Value::Floats(v),
            Item::Open => {
                let (mut ints, mut strs) = (Vec::new(), Vec::new());
                loop {
                    match items.next().expect("unclosed array") {
                        Item::Close => break,
                        Item::Int(i) => ints.push(i),
                        Item::Str(s) => strs.push(s),
                        other => panic!("{other:?} in an array"),
                    }
                }
                assert!(ints.is_empty() || strs.is_empty());
                if !ints.is_empty() {
                    Value::Ints(ints)
                } else if !strs.is_empty() {
                    Value::Strs(strs)
                } else {
                    Value::Floats(Vec::new())
                }
            }
            other => panic!("{other:?}"),
        });
    }
    out
}

fn to_arg(ty: ArgType, v: Value) -> Arg {
    match (ty, v) {
        (ArgType::Int, Value::Int(i)) => Arg::Int(i),
        (ArgType::Float | ArgType::GroupFloat, Value::Int(i)) => Arg::Float(i as f32),
        (ArgType::Float | ArgType::GroupFloat, Value::Float(f)) => Arg::Float(f),
        (ArgType::Str, Value::Str(s)) => Arg::Str(s),
        (ArgType::Handle, Value::Int(i)) => Arg::Handle(Handle::Int(i)),
        (ArgType::Handle, Value::Str(s)) => Arg::Handle(Handle::Str(s)),
        (ArgType::Ints, Value::Ints(v)) => Arg::Ints(v),
        (ArgType::Ints, Value::Floats(v)) if v.is_empty() => Arg::Ints(Vec::new()),
        (ArgType::Floats | ArgType::LooseFloats, Value::Floats(v)) => Arg::Floats(v),
        (ArgType::Strs, Value::Strs(v)) => Arg::Strs(v),
        (ArgType::Strs, Value::Floats(v)) if v.is_empty() => Arg::Strs(Vec::new()),
        (ArgType::Matrix, Value::Floats(v)) => Arg::Matrix(v.try_into().unwrap()),
        (ArgType::Bound, Value::Floats(v)) => Arg::Bound(v.try_into().unwrap()),
        (ArgType::Basis, Value::Str(s)) => Arg::Basis(BasisValue::Name(s)),
        (ArgType::Basis, Value::Floats(v)) => Arg::Basis(BasisValue::Matrix(v.try_into().unwrap())),
        (ty, v) => panic!("{v:?} for {ty:?}"),
    }
}

fn pairs(values: impl Iterator<Item = Value>) -> ParamList {
    let mut params = Vec::new();
    let mut it = values;
    while let Some(t) = it.next() {
        let Value::Str(token) = t else {
            panic!("parameter name {t:?}")
        };
        params.push(Param::new(token, it.next().expect("parameter value")));
    }
    ParamList(params)
}

/// Splits an unknown request's values as the parser does: the parameter list is the longest tail of
/// (string, value) pairs.
fn split_unknown(name: RString, mut values: Vec<Value>) -> Request {
    let mut split = values.len();
    while split >= 2 && matches!(values[split - 2], Value::Str(_)) {
        split -= 2;
    }
    let tail = values.split_off(split);
    Request::Unknown(UnknownRequest {
        name,
        args: values,
        params: pairs(tail.into_iter()),
    })
}

fn read(buf: &[u8]) -> Vec<Request> {
    let mut items = lex(buf).into_iter().peekable();
    let mut out = Vec::new();
    while let Some(it) = items.next() {
        match it {
            Item::Comment(structure, text) => {
                let t = if structure {
                    ArchiveRecord::STRUCTURE
                } else {
                    ArchiveRecord::COMMENT
                };
                out.push(Request::ArchiveRecord(ArchiveRecord {
                    type_: t.into(),
                    text,
                }));
            }
            Item::Name(RequestName::Unknown(name)) => {
                let vals = values(&mut items);
                out.push(split_unknown(name, vals));
            }
            Item::Name(RequestName::Known(id)) => {
                let spec = id.spec();
                let mut vals = values(&mut items).into_iter().peekable();
                let mut args = Vec::new();
                for a in spec.args {
                    if a.optional {
                        // An optional tail is there when the next value can start it (a parameter list starts
                        // with a string).
                        if matches!(vals.peek(), None | Some(Value::Str(_))) {
                            break;
                        }
                    }
                    args.push(to_arg(a.ty, vals.next().expect("argument")));
                }
                let params = pairs(vals);
                out.push(Request::from_parts(id, args.into_iter(), params).expect("typed request"));
            }
            other => panic!("{other:?} outside a request"),
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------------------
// Request strategies (table-driven, as the workspace round-trip test)
// ---------------------------------------------------------------------------------------------------------

fn int() -> BoxedStrategy<i32> {
    prop_oneof![
        3 => any::<i32>(),
        3 => -300i32..300,
        1 => prop::sample::select(vec![i32::MIN, i32::MAX, 127, 128, -128, -129, 32767, 32768, -32769]),
    ]
    .boxed()
}

/// Any non-NaN f32 (NaN has no equality to compare; bit patterns are checked at token level).
fn float() -> BoxedStrategy<f32> {
    any_f32().prop_filter("not NaN", |f| !f.is_nan()).boxed()
}

fn rstring() -> BoxedStrategy<RString> {
    prop_oneof![
        3 => "[a-z]{0,6}".prop_map(|s| RString::from(s.as_str())),
        1 => vec(any::<u8>(), 0..24).prop_map(RString::from),
    ]
    .boxed()
}

fn value() -> BoxedStrategy<Value> {
    prop_oneof![
        int().prop_map(Value::Int),
        float().prop_map(Value::Float),
        rstring().prop_map(Value::Str),
        vec(int(), 0..6).prop_map(Value::Ints),
        vec(float(), 0..6).prop_map(Value::Floats),
        vec(rstring(), 0..4).prop_map(Value::Strs),
    ]
    .boxed()
}

fn param_list() -> BoxedStrategy<ParamList> {
    vec((rstring(), value()), 0..4)
        .prop_map(|ps| ParamList(ps.into_iter().map(|(t, v)| Param::new(t, v)).collect()))
        .boxed()
}

fn arg(ty: ArgType) -> BoxedStrategy<Arg> {
    match ty {
        ArgType::Int => int().prop_map(Arg::Int).boxed(),
        ArgType::Float | ArgType::GroupFloat => float().prop_map(Arg::Float).boxed(),
        ArgType::Str => rstring().prop_map(Arg::Str).boxed(),
        ArgType::Handle => {
            prop_oneof![int().prop_map(Handle::Int), rstring().prop_map(Handle::Str)]
                .prop_map(Arg::Handle)
                .boxed()
        }
        ArgType::Ints => vec(int(), 0..8).prop_map(Arg::Ints).boxed(),
        ArgType::Floats => vec(float(), 0..8).prop_map(Arg::Floats).boxed(),
        ArgType::LooseFloats => vec(float(), 1..8).prop_map(Arg::Floats).boxed(),
        ArgType::Strs => vec(rstring(), 0..5).prop_map(Arg::Strs).boxed(),
        ArgType::Matrix => prop::array::uniform16(float())
            .prop_map(Arg::Matrix)
            .boxed(),
        ArgType::Bound => prop::array::uniform6(float()).prop_map(Arg::Bound).boxed(),
        ArgType::Basis => prop_oneof![
            rstring().prop_map(BasisValue::Name),
            prop::array::uniform16(float()).prop_map(BasisValue::Matrix),
        ]
        .prop_map(Arg::Basis)
        .boxed(),
    }
}

fn keyword_specs() -> Vec<&'static RequestSpec> {
    REQUESTS.iter().filter(|s| s.has_binding()).collect()
}

fn known_request() -> BoxedStrategy<Request> {
    prop::sample::select(keyword_specs())
        .prop_flat_map(|spec| {
            let required: Vec<_> = spec
                .args
                .iter()
                .filter(|a| !a.optional)
                .map(|a| arg(a.ty))
                .collect();
            let tail: Vec<_> = spec
                .args
                .iter()
                .filter(|a| a.optional)
                .map(|a| arg(a.ty))
                .collect();
            let tail = if tail.is_empty() {
                Just(None).boxed()
            } else {
                prop::option::of(tail).boxed()
            };
            let params = if spec.params {
                param_list()
            } else {
                Just(ParamList::new()).boxed()
            };
            (Just(spec), required, tail, params)
        })
        .prop_map(|(spec, required, tail, params)| {
            let args = required.into_iter().chain(tail.into_iter().flatten());
            Request::from_parts(spec.id, args, params).expect("generated request")
        })
        .boxed()
}

fn unknown_request() -> BoxedStrategy<Request> {
    let name = prop_oneof![
        3 => "[A-Za-z]{1,12}".prop_map(|s| RString::from(s.as_str())),
        1 => vec(any::<u8>(), 1..12).prop_map(RString::from),
    ]
    .prop_filter("not a table keyword", |n| {
        !keyword_specs()
            .iter()
            .any(|s| s.name.as_bytes() == n.as_bytes())
    });
    (name, vec(value(), 0..5), param_list())
        .prop_map(|(name, args, params)| Request::Unknown(UnknownRequest { name, args, params }))
        .boxed()
}

fn comment() -> BoxedStrategy<Request> {
    let byte = any::<u8>().prop_map(|b| if b == b'\n' || b == b'\r' { b'#' } else { b });
    (any::<bool>(), vec(byte, 0..16))
        .prop_map(|(structure, text)| {
            let t = if structure {
                ArchiveRecord::STRUCTURE
            } else {
                ArchiveRecord::COMMENT
            };
            Request::ArchiveRecord(ArchiveRecord {
                type_: t.into(),
                text: text.into(),
            })
        })
        .boxed()
}

fn canonical_value(v: Value) -> Value {
    match v {
        Value::Ints(v) if v.is_empty() => Value::Floats(Vec::new()),
        Value::Strs(v) if v.is_empty() => Value::Floats(Vec::new()),
        v => v,
    }
}

/// The request as a reader gives it back: empty parameter arrays as `Floats`, an unknown request's values
/// regrouped, a comment whose text starts with `#` as a structure line.
fn canonical(r: &Request) -> Request {
    match r.clone() {
        Request::Unknown(u) => {
            let mut values: Vec<Value> = u.args.into_iter().map(canonical_value).collect();
            for p in u.params.0 {
                values.push(Value::Str(p.token));
                values.push(canonical_value(p.value));
            }
            split_unknown(u.name, values)
        }
        Request::ArchiveRecord(rec) if !rec.is_structure() && rec.text.first() == Some(&b'#') => {
            Request::ArchiveRecord(ArchiveRecord {
                type_: ArchiveRecord::STRUCTURE.into(),
                text: RString::from(&rec.text[1..]),
            })
        }
        mut r => {
            if let Some(p) = r.params_mut() {
                *p = ParamList(
                    std::mem::take(p)
                        .0
                        .into_iter()
                        .map(|p| Param::new(p.token, canonical_value(p.value)))
                        .collect(),
                );
            }
            r
        }
    }
}

/// Debug output tells -0.0 from 0.0 and every other pair of distinct non-NaN floats apart.
fn key(rs: &[Request]) -> Vec<String> {
    rs.iter().map(|r| format!("{r:?}")).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn requests_read_back_equal(reqs in vec(prop_oneof![6 => known_request(), 2 => unknown_request(),
                                                          1 => comment()], 1..16)) {
        let mut e = Encoder::new();
        for r in &reqs {
            e.request(r).unwrap();
        }
        let got = read(e.output());
        let want: Vec<Request> = reqs.iter().map(canonical).collect();
        prop_assert_eq!(key(&got), key(&want));
    }
}

/// More than 256 request names and more than 256 table strings in one stream, written in pieces.
#[test]
fn many_names_and_strings_read_back() {
    let mut reqs = Vec::new();
    for i in 0..700 {
        let name = if i % 3 == 0 {
            format!("Ext{i}")
        } else {
            format!("{i} odd")
        };
        reqs.push(Request::Unknown(UnknownRequest {
            name: name.as_bytes().into(),
            args: vec![Value::Int(i)],
            params: ParamList(vec![Param::new(
                format!("p{}", i % 400).as_str(),
                Value::Float(i as f32),
            )]),
        }));
        if i % 7 == 0 {
            reqs.push(Request::Unknown(UnknownRequest {
                name: "Ext0".into(),
                args: vec![],
                params: ParamList::new(),
            }));
        }
    }
    let mut e = Encoder::new();
    let mut buf = Vec::new();
    for r in &reqs {
        e.request(r).unwrap();
        buf.extend(e.take_output());
    }
    assert_eq!(
        key(&read(&buf)),
        key(&reqs.iter().map(canonical).collect::<Vec<_>>())
    );
}
