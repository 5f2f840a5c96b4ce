//! The quick reads give what the general decoder gives for the same bytes, and decline everything else.

use rib_binary::{
    decode, decode_floats_into, is_request_ref, quick_float_array, quick_request, quick_string,
    BinToken, Decoded, Definitions, RequestName,
};

fn defs() -> Definitions {
    let mut d = Definitions::new();
    d.define_request(1, b"Sphere").unwrap();
    d.define_request(2, b"NotARequest").unwrap();
    d.define_string(0, b"P").unwrap();
    d.define_string(300, b"Cs").unwrap();
    d
}

/// Every token of up to 3 bytes after each code, and float arrays with their counts in 1 to 4 bytes, whole
/// and cut at every length.
fn cases() -> Vec<Vec<u8>> {
    let mut v = Vec::new();
    for code in 0x80u8..=0xff {
        for a in [0u8, 1, 2, 3, 0x2c, 0xff] {
            v.push(vec![code, a, b'x', b'y']);
        }
    }
    for w in 1..=4usize {
        let mut t = vec![0xc8 + w as u8 - 1];
        t.extend(std::iter::repeat_n(0, w - 1));
        t.push(3);
        for k in 0..3 {
            t.extend((k as f32 + 0.25).to_be_bytes());
        }
        v.push(t);
    }
    v.push(vec![0xcb, 0xff, 0xff, 0xff, 0xff]); // over the size limit
    let whole: Vec<Vec<u8>> = v.clone();
    for t in whole {
        for k in 0..t.len() {
            v.push(t[..k].to_vec());
        }
    }
    v
}

#[test]
fn quick_reads_agree_with_the_decoder() {
    let d = defs();
    let (mut requests, mut strings, mut arrays) = (0, 0, 0);
    for t in cases() {
        let general = decode(&t, 0, false);
        if let Some((id, end)) = quick_request(&t, 0, &d) {
            requests += 1;
            let Decoded::Token {
                token: BinToken::RequestRef(c),
                end: e,
            } = general
            else {
                panic!("{t:?}: {general:?}")
            };
            assert_eq!(e, end);
            assert!(matches!(d.request(c), Ok(RequestName::Known(k)) if *k == id));
        }
        assert_eq!(
            is_request_ref(&t, 0, &d),
            matches!(general, Decoded::Token { token: BinToken::RequestRef(c), .. } if d.request(c).is_ok()),
            "{t:?}"
        );
        if let Some((s, end)) = quick_string(&t, 0, &d) {
            strings += 1;
            let Decoded::Token { token, end: e } = general.clone() else {
                panic!("{t:?}: {general:?}")
            };
            assert_eq!(e, end);
            let want: &[u8] = match token {
                BinToken::Str(s) => s,
                BinToken::StrRef(n) => d.string(n).unwrap().as_bytes(),
                other => panic!("{t:?}: {other:?}"),
            };
            assert_eq!(s, want);
        }
        if let Some((payload, end)) = quick_float_array(&t, 0) {
            arrays += 1;
            let Decoded::Token {
                token: BinToken::FloatArray { payload: p, .. },
                end: e,
            } = general
            else {
                panic!("{t:?}: {general:?}")
            };
            assert_eq!((payload, end), (p, e));
            let mut f = Vec::new();
            decode_floats_into(payload, &mut f);
            assert_eq!(f.len(), payload.len() / 4);
        }
    }
    // Each read answered somewhere, and declined the rest (undefined, cut, other codes).
    assert!(
        requests > 0 && strings > 0 && arrays > 0,
        "{requests} {strings} {arrays}"
    );
    assert!(quick_request(&[0xa6, 2], 0, &d).is_none() && is_request_ref(&[0xa6, 2], 0, &d));
    assert!(quick_request(&[0xa6, 9], 0, &d).is_none() && !is_request_ref(&[0xa6, 9], 0, &d));
    assert!(quick_string(&[0xcf, 7], 0, &d).is_none());
    assert_eq!(quick_string(&[0xd0, 1, 44], 0, &d), Some((&b"Cs"[..], 3)));
    // Whole float arrays are answered with any count width.
    for w in 1..=4u8 {
        let mut t = vec![0xc7 + w];
        t.extend(std::iter::repeat_n(0, w as usize - 1));
        t.extend([1, 0, 0, 0x80, 0x3f]);
        assert_eq!(
            quick_float_array(&t, 0).map(|x| x.1),
            Some(t.len()),
            "{t:?}"
        );
    }
}
