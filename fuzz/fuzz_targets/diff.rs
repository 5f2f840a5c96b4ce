//! Fuzz target over `rib diff`'s alignment (rib_cli::diff) with two streams made from the input: its first
//! byte picks the tolerance, the limits and how the second stream is made from the rest (the two halves; or
//! the first half with a run of its bytes replaced by the second half, so that both share most requests).
//!
//! * Nothing panics or hangs, whatever the block structure (unbalanced, stray Ends, nesting deep).
//! * A stream has no change against itself.
//! * The changes, in stream order, name places in both streams that fit, a deletion names the first stream's
//!   requests and an insertion the second's, and replayed on the first stream they give the second: each
//!   request kept the same (within the tolerance) as the second stream's at its place.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rib_cli::diff::{compare::same, diff_with, Limits, Op, Req, Tolerance};
use rib_lexer::Parser;

fn requests(data: &[u8]) -> Vec<Req> {
    Parser::from_bytes(data).filter_map(Result::ok).collect()
}

type Changes = Vec<(Op, usize, usize, Vec<Req>)>;

fn changes(a: &[Req], b: &[Req], tol: Tolerance, limits: Limits) -> Changes {
    let mut v = Vec::new();
    let (ia, ib) = (a.iter().cloned(), b.iter().cloned());
    let summary = diff_with(ia, ib, tol, limits, &mut |c| {
        v.push((c.op, c.at_a, c.at_b, c.requests.to_vec()));
        Ok(())
    })
    .expect("the emitter never fails");
    let n: usize = v.iter().map(|c| c.3.len()).sum();
    assert_eq!(summary.deleted + summary.inserted, n);
    v
}

fn replay(a: &[Req], b: &[Req], changes: &Changes, tol: Tolerance) {
    let mut out: Vec<&Req> = Vec::new();
    let mut cur = 0;
    for (op, at_a, at_b, reqs) in changes {
        assert!(*at_a >= cur && *at_a <= a.len(), "a change out of order");
        out.extend(&a[cur..*at_a]);
        cur = *at_a;
        assert_eq!(out.len(), *at_b, "the place in the second stream");
        assert!(!reqs.is_empty(), "an empty change");
        match op {
            Op::Delete => {
                assert!(cur + reqs.len() <= a.len());
                for (x, y) in a[cur..].iter().zip(reqs) {
                    assert_eq!(x.span, y.span, "a deletion of the first stream's requests");
                }
                cur += reqs.len();
            }
            Op::Insert => {
                for (k, r) in reqs.iter().enumerate() {
                    assert_eq!(r.span, b[at_b + k].span, "an insertion of the second's requests");
                }
                out.extend(reqs);
            }
        }
    }
    out.extend(&a[cur..]);
    assert_eq!(out.len(), b.len());
    for (x, y) in out.iter().zip(b) {
        assert!(same(&x.value, &y.value, tol), "{:?} kept for {:?}", x.value, y.value);
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&ctrl, rest)) = data.split_first() else {
        return;
    };
    let tol = Tolerance([0.0, 1e-3, 0.5, 10.0][(ctrl & 3) as usize]);
    let limits = match (ctrl >> 2) & 3 {
        0 => Limits::default(),
        k => Limits {
            window: k as usize,
            kept_requests: (ctrl >> 4 & 3) as usize,
            kept_bytes: u64::MAX,
        },
    };
    let half = rest.len() / 2;
    let (x, y) = rest.split_at(half);
    let b_bytes: Vec<u8> = if ctrl & 0x40 == 0 {
        y.to_vec()
    } else {
        // The first half with a run of it replaced by the second half.
        let at = y.first().map_or(0, |&k| k as usize % (x.len() + 1));
        let len = y.get(1).map_or(0, |&k| k as usize % 8).min(x.len() - at);
        [&x[..at], y.get(2..).unwrap_or(&[]), &x[at + len..]].concat()
    };
    let (a, b) = (requests(x), requests(&b_bytes));
    assert!(changes(&a, &a, tol, limits).is_empty(), "a stream differs from itself");
    let c = changes(&a, &b, tol, limits);
    replay(&a, &b, &c, tol);
});
