//! Properties of `rib diff`'s alignment (rib_cli::diff) over small generated streams, balanced or not: a
//! stream has no change against itself, and the deletions and insertions reported against another, replayed
//! on the first stream, give the second's typed requests, in order and at the places they name. Checked for
//! the default limits and for tiny ones (a block's children aligned a few at a time; blocks not held at all
//! while read in lockstep, so that a difference is aligned inside the innermost block).

use proptest::prelude::*;
use rib_cli::diff::{compare::same, diff, diff_with, Limits, Op, Req, Tolerance};

/// A small vocabulary, so that generated streams share requests and blocks (and open alike) often.
const LINES: &[&str] = &[
    "AttributeBegin",
    "AttributeEnd",
    "AttributeBegin",
    "AttributeEnd",
    "TransformBegin",
    "TransformEnd",
    "WorldBegin",
    "WorldEnd",
    "FrameBegin 1",
    "FrameBegin 2",
    "FrameEnd",
    "Sphere 1 -1 1 360",
    "Sphere 2 -1 1 360.0",
    "Color [1 0 0]",
    "Color [1.0 0 0.5]",
    "Surface \"plastic\" \"Kd\" [0.5]",
    "Surface \"plastic\" \"Kd\" 0.5",
    "Translate 0 0 1",
    "# a comment",
    "MotionBegin [0 1]",
    "MotionEnd",
];

fn line() -> impl Strategy<Value = &'static str> {
    prop::sample::select(LINES)
}

fn stream() -> impl Strategy<Value = Vec<&'static str>> {
    prop::collection::vec(line(), 0..40)
}

/// An edit of a stream: delete, insert or replace one line at a position (taken modulo the length).
#[derive(Clone, Debug)]
enum Edit {
    Delete(usize),
    Insert(usize, &'static str),
    Replace(usize, &'static str),
    /// A whole attribute block inserted.
    Block(usize, Vec<&'static str>),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), line()).prop_map(|(i, l)| Edit::Insert(i, l)),
        (any::<usize>(), line()).prop_map(|(i, l)| Edit::Replace(i, l)),
        (any::<usize>(), prop::collection::vec(line(), 0..5)).prop_map(|(i, v)| Edit::Block(i, v)),
    ]
}

fn edited(a: &[&'static str], edits: &[Edit]) -> Vec<&'static str> {
    let mut b = a.to_vec();
    for e in edits {
        let at = |i: usize, n: usize| if n == 0 { 0 } else { i % n };
        match e {
            Edit::Delete(i) if !b.is_empty() => {
                let i = at(*i, b.len());
                b.remove(i);
            }
            Edit::Delete(_) => {}
            Edit::Insert(i, l) => {
                let i = at(*i, b.len() + 1);
                b.insert(i, l);
            }
            Edit::Replace(i, l) if !b.is_empty() => {
                let i = at(*i, b.len());
                b[i] = l;
            }
            Edit::Replace(..) => {}
            Edit::Block(i, v) => {
                let i = at(*i, b.len() + 1);
                let block = std::iter::once("AttributeBegin")
                    .chain(v.iter().copied())
                    .chain(std::iter::once("AttributeEnd"));
                b.splice(i..i, block);
            }
        }
    }
    b
}

fn reqs(lines: &[&str]) -> Vec<Req> {
    let text = lines.join("\n");
    let mut s = rib_input::Stream::from_bytes("<t>", text.as_bytes(), Default::default());
    let mut v = Vec::new();
    while let Some(item) = s.next(&mut rib_ast::NeverExpand) {
        v.push(item.expect("every line of the vocabulary parses"));
    }
    v
}

/// The changes of `a` against `b`, as (op, at_a, at_b, requests).
type Changes = Vec<(Op, usize, usize, Vec<Req>)>;

/// Tiny limits: a window of `w` children, and blocks held in lockstep up to `k` requests.
fn tiny((w, k): (usize, usize)) -> Option<Limits> {
    Some(Limits {
        window: w,
        kept_requests: k,
        kept_bytes: u64::MAX,
    })
}

fn changes(a: &[Req], b: &[Req], limits: Option<Limits>) -> Changes {
    let mut v = Vec::new();
    let mut emit = |c: &rib_cli::diff::Change| {
        v.push((c.op, c.at_a, c.at_b, c.requests.to_vec()));
        Ok(())
    };
    let (ia, ib) = (a.iter().cloned(), b.iter().cloned());
    let summary = match limits {
        None => diff(ia, ib, Tolerance(0.0), &mut emit),
        Some(l) => diff_with(ia, ib, Tolerance(0.0), l, &mut emit),
    }
    .expect("no output error");
    let deleted: usize = v
        .iter()
        .filter(|c| c.0 == Op::Delete)
        .map(|c| c.3.len())
        .sum();
    let inserted: usize = v
        .iter()
        .filter(|c| c.0 == Op::Insert)
        .map(|c| c.3.len())
        .sum();
    assert_eq!((summary.deleted, summary.inserted), (deleted, inserted));
    v
}

/// Replays `changes` on `a`, checking each change's places; the result must be `b`.
fn replay(a: &[Req], b: &[Req], changes: &Changes) -> Result<(), TestCaseError> {
    let mut out: Vec<Req> = Vec::new();
    let mut cur = 0;
    for (op, at_a, at_b, reqs) in changes {
        prop_assert!(*at_a >= cur && *at_a <= a.len(), "changes in stream order");
        out.extend_from_slice(&a[cur..*at_a]);
        cur = *at_a;
        prop_assert_eq!(out.len(), *at_b, "the change's place in the second stream");
        prop_assert!(!reqs.is_empty());
        match op {
            Op::Delete => {
                prop_assert!(cur + reqs.len() <= a.len());
                for (x, y) in a[cur..cur + reqs.len()].iter().zip(reqs) {
                    prop_assert_eq!(
                        x.span,
                        y.span,
                        "a deletion names the first stream's requests"
                    );
                }
                cur += reqs.len();
            }
            Op::Insert => {
                for (k, r) in reqs.iter().enumerate() {
                    prop_assert_eq!(
                        r.span,
                        b[at_b + k].span,
                        "an insertion is the second's requests"
                    );
                }
                out.extend_from_slice(reqs);
            }
        }
    }
    out.extend_from_slice(&a[cur..]);
    prop_assert_eq!(out.len(), b.len());
    for (x, y) in out.iter().zip(b) {
        prop_assert!(
            same(&x.value, &y.value, Tolerance(0.0)),
            "{:?} vs {:?}",
            x.value,
            y.value
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn a_stream_has_no_change_against_itself(a in stream(), w in (1usize..6, 0usize..6)) {
        let a = reqs(&a);
        prop_assert!(changes(&a, &a, None).is_empty());
        prop_assert!(changes(&a, &a, tiny(w)).is_empty());
    }

    #[test]
    fn the_changes_replayed_give_the_second_stream(
        a in stream(),
        edits in prop::collection::vec(edit(), 0..6),
        w in (1usize..6, 0usize..6),
    ) {
        let b = edited(&a, &edits);
        let (ra, rb) = (reqs(&a), reqs(&b));
        replay(&ra, &rb, &changes(&ra, &rb, None))?;
        replay(&ra, &rb, &changes(&ra, &rb, tiny(w)))?;
        replay(&rb, &ra, &changes(&rb, &ra, None))?;
    }

    #[test]
    fn unrelated_streams_too(a in stream(), b in stream(), w in (1usize..6, 0usize..6)) {
        let (ra, rb) = (reqs(&a), reqs(&b));
        replay(&ra, &rb, &changes(&ra, &rb, None))?;
        replay(&ra, &rb, &changes(&ra, &rb, tiny(w)))?;
    }
}

/// One edit shows as exactly that edit.
#[test]
fn one_inserted_block_is_one_insertion_wherever_it_goes() {
    let a = [
        "WorldBegin",
        "AttributeBegin",
        "Color [1 0 0]",
        "Sphere 1 -1 1 360",
        "AttributeEnd",
        "AttributeBegin",
        "Sphere 1 -1 1 360",
        "AttributeEnd",
        "WorldEnd",
    ];
    for at in 1..a.len() {
        let b = edited(
            &a,
            &[Edit::Block(
                at,
                vec!["Translate 0 0 1", "Sphere 2 -1 1 360.0"],
            )],
        );
        let (ra, rb) = (reqs(&a), reqs(&b));
        let c = changes(&ra, &rb, None);
        // Inserted where it is, or (the same stream) after an AttributeEnd that ends like it, before one.
        assert_eq!(c.len(), 1, "one change for a block inserted at {at}: {c:?}");
        assert_eq!((c[0].0, c[0].3.len()), (Op::Insert, 4), "at {at}");
    }
}
