//! Encoder vectors: the token writers byte for byte (smallest signed widths at every boundary, fixed point only
//! where exact and shorter, string and array length forms), and whole requests (request codes, the string
//! table, comments, refusals).

use rib_ast::{
    ArchiveRecord, Color, Param, ParamList, RString, Request, Sphere, Surface, UnknownRequest,
    Value,
};
use rib_binary::{
    decode, fixed_form, int_width, put_define_string, put_float64, put_float_array, put_int,
    put_real, put_string, put_string_ref, BinToken, Decoded, EncodeError, Encoder,
    MAX_INTERNED_LEN,
};

fn bytes_of(f: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    let mut v = Vec::new();
    f(&mut v);
    v
}

#[test]
fn smallest_signed_integer_width_at_every_boundary() {
    let cases: &[(i32, &[u8])] = &[
        (0, &[0o200, 0x00]),
        (1, &[0o200, 0x01]),
        (-1, &[0o200, 0xff]),
        (127, &[0o200, 0x7f]),
        (128, &[0o201, 0x00, 0x80]),
        (-128, &[0o200, 0x80]),
        (-129, &[0o201, 0xff, 0x7f]),
        (200, &[0o201, 0o000, 0o310]),
        (255, &[0o201, 0x00, 0xff]),
        (300, &[0o201, 0o001, 0o054]),
        (32767, &[0o201, 0x7f, 0xff]),
        (32768, &[0o202, 0x00, 0x80, 0x00]),
        (-32768, &[0o201, 0x80, 0x00]),
        (-32769, &[0o202, 0xff, 0x7f, 0xff]),
        (65535, &[0o202, 0x00, 0xff, 0xff]),
        (8_388_607, &[0o202, 0x7f, 0xff, 0xff]),
        (8_388_608, &[0o203, 0x00, 0x80, 0x00, 0x00]),
        (-8_388_608, &[0o202, 0x80, 0x00, 0x00]),
        (-8_388_609, &[0o203, 0xff, 0x7f, 0xff, 0xff]),
        (16_777_215, &[0o203, 0x00, 0xff, 0xff, 0xff]),
        (i32::MAX, &[0o203, 0x7f, 0xff, 0xff, 0xff]),
        (i32::MIN, &[0o203, 0x80, 0x00, 0x00, 0x00]),
    ];
    for &(v, want) in cases {
        let got = bytes_of(|o| put_int(o, v));
        assert_eq!(got, want, "{v}");
        assert_eq!(int_width(v), want.len() - 1);
        assert_eq!(
            decode(&got, 0, true),
            Decoded::Token {
                token: BinToken::Int(v),
                end: got.len()
            }
        );
        // The top bit of the first payload byte is the sign.
        assert_eq!(got[1] & 0x80 != 0, v < 0, "{v}");
    }
}

#[test]
fn reals_use_fixed_point_only_where_exact_and_shorter() {
    let cases: &[(f32, &[u8])] = &[
        (0.0, &[0o204, 0x00]),
        (0.25, &[0o204, 0x40]),
        (-0.5, &[0o204, 0x80]),
        // 0.5 * 256 = 128 needs 2 signed bytes.
        (0.5, &[0o205, 0x00, 0x80]),
        (1.5, &[0o205, 0x01, 0x80]),
        (-1.0, &[0o205, 0xff, 0x00]),
        (5.0, &[0o205, 0x05, 0x00]),
        (1000.0, &[0o206, 0x03, 0xe8, 0x00]),
        (1000.5, &[0o206, 0x03, 0xe8, 0x80]),
        // d = 2: 1/65536 is 1, padded to 2 bytes (d <= w+1).
        (1.0 / 65536.0, &[0o211, 0x00, 0x01]),
        (0.123_046_875, &[0o211, 0x1f, 0x80]), // 8064/65536
        // d = 3: 1/2^24 is 1, padded to 3 bytes.
        (1.0 / 16_777_216.0, &[0o216, 0x00, 0x00, 0x01]),
        // No exact fixed point in 4 bytes or fewer: float32.
        (0.001, &[0o244, 0x3a, 0x83, 0x12, 0x6f]),
        (0.1, &[0o244, 0x3d, 0xcc, 0xcc, 0xcd]),
        (40000.5, &[0o244, 0x47, 0x1c, 0x40, 0x80]), // 10240128 needs 4 bytes: no shorter
        (1e10, &[0o244, 0x50, 0x15, 0x02, 0xf9]),
        (-0.0, &[0o244, 0x80, 0x00, 0x00, 0x00]), // fixed point has no -0
        (f32::INFINITY, &[0o244, 0x7f, 0x80, 0x00, 0x00]),
        (
            f32::from_bits(0x7fc0_0001),
            &[0o244, 0x7f, 0xc0, 0x00, 0x01],
        ),
    ];
    for &(v, want) in cases {
        let got = bytes_of(|o| put_real(o, v));
        assert_eq!(got, want, "{v}");
        match decode(&got, 0, true) {
            Decoded::Token {
                token: BinToken::Float(f),
                end,
            } => {
                assert_eq!(f.to_bits(), v.to_bits(), "{v}");
                assert_eq!(end, got.len());
            }
            d => panic!("{v}: {d:?}"),
        }
    }
    assert_eq!(fixed_form(0.25), Some((0o204, 64)));
    assert_eq!(fixed_form(0.001), None);
}

#[test]
fn float64_writer() {
    let got = bytes_of(|o| put_float64(o, 0.5));
    assert_eq!(got, [0o245, 0x3f, 0xe0, 0, 0, 0, 0, 0, 0]);
}

#[test]
fn string_length_forms() {
    let s = |n: usize| vec![b'q'; n];
    assert_eq!(bytes_of(|o| put_string(o, b"")), [0o220]);
    assert_eq!(bytes_of(|o| put_string(o, b"a.tif")), b"\x95a.tif");
    let got = bytes_of(|o| put_string(o, &s(15)));
    assert_eq!(got[0], 0o237);
    assert_eq!(got.len(), 16);
    let got = bytes_of(|o| put_string(o, &s(16)));
    assert_eq!(&got[..2], [0o240, 16]);
    assert_eq!(got.len(), 18);
    let got = bytes_of(|o| put_string(o, &s(255)));
    assert_eq!(&got[..2], [0o240, 0o377]);
    let got = bytes_of(|o| put_string(o, &s(256)));
    assert_eq!(&got[..3], [0o241, 0o001, 0o000]);
    let got = bytes_of(|o| put_string(o, &s(65536)));
    assert_eq!(&got[..4], [0o242, 1, 0, 0]);
    assert_eq!(got.len(), 4 + 65536);
    for n in [0, 15, 16, 255, 256, 65535, 65536] {
        let b = bytes_of(|o| put_string(o, &s(n)));
        assert_eq!(
            decode(&b, 0, true),
            Decoded::Token {
                token: BinToken::Str(&s(n)),
                end: b.len()
            }
        );
    }
}

#[test]
fn float_array_count_forms() {
    assert_eq!(bytes_of(|o| put_float_array(o, &[])), [0o310, 0]);
    assert_eq!(
        bytes_of(|o| put_float_array(o, &[1.0])),
        [0o310, 1, 0x3f, 0x80, 0, 0]
    );
    let b = bytes_of(|o| put_float_array(o, &[0.0; 255]));
    assert_eq!(&b[..2], [0o310, 0o377]);
    let b = bytes_of(|o| put_float_array(o, &[0.0; 256]));
    assert_eq!(&b[..3], [0o311, 1, 0]);
    assert_eq!(b.len(), 3 + 1024);
    let b = bytes_of(|o| put_float_array(o, &vec![0.0; 65536]));
    assert_eq!(&b[..4], [0o312, 1, 0, 0]);
}

#[test]
fn string_table_forms() {
    assert_eq!(
        bytes_of(|o| put_define_string(o, 3, b"Kd")),
        b"\xcd\x03\x92Kd"
    );
    assert_eq!(
        bytes_of(|o| put_define_string(o, 256, b"Kd")),
        b"\xce\x01\x00\x92Kd"
    );
    assert_eq!(bytes_of(|o| put_string_ref(o, 255)), [0o317, 0o377]);
    assert_eq!(bytes_of(|o| put_string_ref(o, 256)), [0o320, 1, 0]);
}

fn surface(name: &str, params: ParamList) -> Request {
    Request::Surface(Surface {
        name: name.into(),
        params,
    })
}

fn enc(requests: &[Request]) -> Vec<u8> {
    let mut e = Encoder::new();
    for r in requests {
        e.request(r).unwrap();
    }
    e.into_output()
}

#[test]
fn a_repeated_string_is_defined_once_and_referenced_after() {
    let kd = || ParamList(vec![Param::new("Kd", Value::Float(0.5))]);
    let out = enc(&[surface("plastic", kd()), surface("plastic", kd())]);
    let mut want = Vec::new();
    // Surface: code 0 defined, then referenced.
    want.extend_from_slice(&[0o314, 0, 0o227]);
    want.extend_from_slice(b"Surface");
    want.extend_from_slice(&[0o246, 0]);
    // "plastic": string 0 defined, then referenced.
    want.extend_from_slice(&[0o315, 0, 0o227]);
    want.extend_from_slice(b"plastic");
    want.extend_from_slice(&[0o317, 0]);
    // "Kd": string 1; 0.5 as fixed point.
    want.extend_from_slice(&[0o315, 1, 0o222]);
    want.extend_from_slice(b"Kd");
    want.extend_from_slice(&[0o317, 1, 0o205, 0x00, 0x80]);
    // The second request: references only.
    want.extend_from_slice(&[0o246, 0, 0o317, 0, 0o317, 1, 0o205, 0x00, 0x80]);
    assert_eq!(out, want);
}

#[test]
fn loose_group_floats_and_float_arrays() {
    let sphere = Request::Sphere(Sphere {
        radius: 1.0,
        zmin: -1.0,
        zmax: 0.5,
        thetamax: 360.0,
        params: ParamList::new(),
    });
    let color = Request::Color(Color {
        color: vec![1.0, 0.5, 0.0],
    });
    let out = enc(&[sphere, color]);
    let mut want = vec![0o314, 0, 0o226];
    want.extend_from_slice(b"Sphere");
    // Integral floats as integer tokens (float arguments accept integers), 0.5 as fixed point.
    want.extend_from_slice(&[
        0o246, 0, 0o200, 1, 0o200, 0xff, 0o205, 0x00, 0x80, 0o201, 0x01, 0x68,
    ]);
    want.extend_from_slice(&[0o314, 1, 0o225]);
    want.extend_from_slice(b"Color");
    want.extend_from_slice(&[0o246, 1, 0o310, 3]);
    for f in [1.0f32, 0.5, 0.0] {
        want.extend_from_slice(&f.to_be_bytes());
    }
    assert_eq!(out, want);
}

#[test]
fn values_keep_their_shape() {
    let params = ParamList(vec![
        Param::new("i", Value::Int(3)),
        Param::new("f", Value::Float(3.0)),
        Param::new("s", Value::Str("x".into())),
        Param::new("is", Value::Ints(vec![1, -1])),
        Param::new("fs", Value::Floats(vec![2.0])),
        Param::new("ss", Value::Strs(vec!["a".into(), "b".into()])),
    ]);
    let mut e = Encoder::new();
    e.request(&surface("s", params)).unwrap();
    let out = e.output();
    // Skip "Surface" code definition and the "s" name.
    let mut want = Vec::new();
    want.extend_from_slice(&[0o315, 1, 0o221, b'i', 0o317, 1, 0o200, 3]);
    want.extend_from_slice(&[0o315, 2, 0o221, b'f', 0o317, 2, 0o205, 3, 0]); // a real, not an integer
                                                                             // "s" is string 0 already (the shader name): a reference, then the value inline.
    want.extend_from_slice(&[0o317, 0, 0o221, b'x']);
    want.extend_from_slice(&[0o315, 3, 0o222, b'i', b's', 0o317, 3]);
    want.extend_from_slice(b"[\x80\x01\x80\xff]");
    want.extend_from_slice(&[
        0o315, 4, 0o222, b'f', b's', 0o317, 4, 0o310, 1, 0x40, 0, 0, 0,
    ]);
    want.extend_from_slice(&[0o315, 5, 0o222, b's', b's', 0o317, 5]);
    want.extend_from_slice(b"[\x91a\x91b]");
    assert!(out.ends_with(&want), "{out:02x?}");
}

#[test]
fn more_than_256_request_names() {
    let unknown = |name: &[u8]| {
        Request::Unknown(UnknownRequest {
            name: RString::new(name),
            args: vec![],
            params: ParamList::new(),
        })
    };
    let mut e = Encoder::new();
    for i in 0..256 {
        e.request(&unknown(format!("R{i}").as_bytes())).unwrap();
    }
    e.take_output();
    // Codes are kept across take_output.
    e.request(&unknown(b"R7")).unwrap();
    assert_eq!(e.take_output(), [0o246, 7]);
    // The 257th name: ASCII and a space.
    e.request(&unknown(b"R256")).unwrap();
    assert_eq!(e.take_output(), b"R256 ");
    e.request(&unknown(b"R256")).unwrap();
    assert_eq!(e.take_output(), b"R256 ");
    // A name that is not a valid ASCII request name takes over a code (round robin from 0).
    e.request(&unknown(b"9 lives")).unwrap();
    let mut want = vec![0o314, 0, 0o227];
    want.extend_from_slice(b"9 lives");
    want.extend_from_slice(&[0o246, 0]);
    assert_eq!(e.take_output(), want);
    e.request(&unknown(b"9 lives")).unwrap();
    assert_eq!(e.take_output(), [0o246, 0]);
    // R0 lost its code: now ASCII.
    e.request(&unknown(b"R0")).unwrap();
    assert_eq!(e.take_output(), b"R0 ");
    e.request(&unknown(b"\xffname")).unwrap();
    assert_eq!(&e.take_output()[..2], [0o314, 1]);
}

#[test]
fn the_string_table_fills_at_65536() {
    let mut e = Encoder::new();
    for i in 0..65536u32 {
        e.table_string(format!("s{i}").as_bytes());
    }
    let out = e.take_output();
    // String 256 is defined with 0316 and referenced with 0320.
    let mut want = vec![0o316, 1, 0, 0o224];
    want.extend_from_slice(b"s256");
    want.extend_from_slice(&[0o320, 1, 0]);
    assert!(out.windows(want.len()).any(|w| w == want));
    e.table_string(b"s65535");
    assert_eq!(e.take_output(), [0o320, 0xff, 0xff]);
    // Full: a new string is inline.
    e.table_string(b"new");
    assert_eq!(e.take_output(), b"\x93new");
    // Too long for the table: inline.
    let mut e = Encoder::new();
    let long = vec![b'x'; MAX_INTERNED_LEN + 1];
    e.table_string(&long);
    e.table_string(&long);
    let one = {
        let mut v = Vec::new();
        put_string(&mut v, &long);
        v
    };
    assert_eq!(e.output(), [one.clone(), one].concat());
}

#[test]
fn comments_are_ascii_lines() {
    let rec = |t: &str, text: &str| {
        Request::ArchiveRecord(ArchiveRecord {
            type_: t.into(),
            text: text.into(),
        })
    };
    let out = enc(&[
        rec(ArchiveRecord::STRUCTURE, "RenderMan RIB"),
        rec(ArchiveRecord::COMMENT, " a comment"),
        surface("matte", ParamList::new()),
        rec(ArchiveRecord::COMMENT, "after"),
    ]);
    let mut want = b"##RenderMan RIB\n# a comment\n".to_vec();
    want.extend_from_slice(&[0o314, 0, 0o227]);
    want.extend_from_slice(b"Surface");
    want.extend_from_slice(&[0o246, 0, 0o315, 0, 0o225]);
    want.extend_from_slice(b"matte");
    want.extend_from_slice(&[0o317, 0]);
    want.extend_from_slice(b"\n#after\n");
    assert_eq!(out, want);
}

#[test]
fn refused_requests_write_nothing() {
    let mut e = Encoder::new();
    let bad = Request::ArchiveRecord(ArchiveRecord {
        type_: ArchiveRecord::COMMENT.into(),
        text: "two\nlines".into(),
    });
    assert_eq!(e.request(&bad), Err(EncodeError::CommentLineBreak));
    let bad = Request::Unknown(UnknownRequest {
        name: RString::new(b""),
        args: vec![Value::Int(1)],
        params: ParamList::new(),
    });
    assert_eq!(e.request(&bad), Err(EncodeError::EmptyRequestName));
    assert!(e.output().is_empty());
    assert!(EncodeError::CommentLineBreak
        .to_string()
        .contains("line break"));
}

#[test]
fn unknown_requests_are_written_as_they_are() {
    let out = enc(&[Request::Unknown(UnknownRequest {
        name: "Ext".into(),
        args: vec![Value::Float(2.0), Value::Int(2), Value::Str("a".into())],
        params: ParamList(vec![Param::new("k", Value::Floats(vec![]))]),
    })]);
    let mut want = vec![0o314, 0, 0o223];
    want.extend_from_slice(b"Ext");
    want.extend_from_slice(&[0o246, 0, 0o205, 2, 0, 0o200, 2, 0o221, b'a']);
    want.extend_from_slice(&[0o315, 0, 0o221, b'k', 0o317, 0, 0o310, 0]);
    assert_eq!(out, want);
}
