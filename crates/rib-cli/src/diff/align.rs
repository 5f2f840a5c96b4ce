//! Aligning two runs of a block's children: each child (a request, or a whole Begin ... End block) is one unit,
//! compared by its skeleton hash first and then request by request; Myers' diff (the `similar` crate, in
//! linear space) over the units, and in each run that differs, a second one over the blocks alone by their
//! opening request, so that a block changed inside is shown as the changes inside it, and a block inserted
//! whole as one insertion.

use super::change::{Change, Op, Req};
use super::compare::{same, skeleton, Tolerance};
use rib_ast::{BlockKind, BlockRole, Request};
use std::hash::Hasher;
use std::io;
use std::ops::Range;
use std::time::{Duration, Instant};

/// Blocks nested deeper than this inside a differing block are shown as a deletion and an insertion, not
/// aligned inside (the recursion is bounded whatever the input).
const MAX_NESTING: usize = 128;

/// One alignment gives up looking for the shortest diff after this long and says the rest differs
/// (`similar`'s deadline): only blocks with very many differing children come near it.
const DEADLINE: Duration = Duration::from_secs(2);

/// What a request does to the block structure.
pub fn role(r: &Request) -> BlockRole {
    r.spec().map_or(BlockRole::None, |s| s.block)
}

/// Requests read from one side, with their skeleton hashes; `base` is the index in the side's stream of the
/// first one.
pub struct Buf {
    pub reqs: Vec<Req>,
    skel: Vec<u64>,
    pub base: usize,
}

impl Buf {
    pub fn new(base: usize) -> Self {
        Buf {
            reqs: Vec::new(),
            skel: Vec::new(),
            base,
        }
    }

    pub fn push(&mut self, r: Req) {
        self.skel.push(skeleton(&r.value));
        self.reqs.push(r);
    }

    /// The hash of the requests in `range`.
    fn hash(&self, range: Range<usize>) -> u64 {
        let mut h = rib_ast::fxhash::FxHasher::default();
        h.write_usize(range.len());
        for s in &self.skel[range] {
            h.write_u64(*s);
        }
        h.finish()
    }

    /// The node starting at `start` (a request, or a block to its matching End or to `limit`).
    fn node_at(&self, start: usize, limit: usize) -> Node {
        let mut stack = Vec::new();
        let mut end = start + 1;
        let mut closed = false;
        if let BlockRole::Begin(k) = role(&self.reqs[start].value) {
            stack.push(k);
            while end < limit && !stack.is_empty() {
                nest(&mut stack, role(&self.reqs[end].value));
                end += 1;
            }
            closed = stack.is_empty();
        }
        self.node(start, end, closed)
    }

    pub fn node(&self, start: usize, end: usize, closed: bool) -> Node {
        let block = matches!(role(&self.reqs[start].value), BlockRole::Begin(_));
        Node {
            start,
            end,
            closed,
            block,
            hash: self.hash(start..end),
        }
    }

    /// The children of a block node (or of any run of requests): its nodes in order.
    fn children(&self, range: Range<usize>) -> Vec<Node> {
        let mut v = Vec::new();
        let mut i = range.start;
        while i < range.end {
            let n = self.node_at(i, range.end);
            i = n.end;
            v.push(n);
        }
        v
    }
}

/// The block structure's one rule: a Begin opens a block; an End closes the innermost open block when it is
/// of its kind, and is an ordinary request otherwise (a stray End does not close some outer block).
pub fn nest(stack: &mut Vec<BlockKind>, role: BlockRole) {
    match role {
        BlockRole::Begin(k) => stack.push(k),
        BlockRole::End(k) if stack.last() == Some(&k) => {
            stack.pop();
        }
        _ => {}
    }
}

/// A child of a block in a [`Buf`]: requests `start..end`; a block has its End (`closed`) unless its side
/// ended first.
#[derive(Clone, Copy, Debug)]
pub struct Node {
    pub start: usize,
    pub end: usize,
    pub closed: bool,
    pub block: bool,
    pub hash: u64,
}

impl Node {
    /// A block with its End and something inside: worth resynchronizing on.
    pub fn anchors(&self) -> bool {
        self.block && self.closed && self.end - self.start >= 3
    }
}

/// A node as Myers' diff sees it: equal when its requests are.
struct Unit<'a> {
    buf: &'a Buf,
    node: Node,
    tol: Tolerance,
}

impl PartialEq for Unit<'_> {
    fn eq(&self, o: &Self) -> bool {
        let (a, b) = (&self.node, &o.node);
        a.hash == b.hash
            && a.end - a.start == b.end - b.start
            && self.buf.reqs[a.start..a.end]
                .iter()
                .zip(&o.buf.reqs[b.start..b.end])
                .all(|(x, y)| same(&x.value, &y.value, self.tol))
    }
}

/// A block as the pairing sees it: equal when the opening requests are (a leaf pairs with nothing).
struct Opening<'a>(Unit<'a>);

impl PartialEq for Opening<'_> {
    fn eq(&self, o: &Self) -> bool {
        let (a, b) = (&self.0.node, &o.0.node);
        a.block
            && b.block
            && self.0.buf.skel[a.start] == o.0.buf.skel[b.start]
            && same(
                &self.0.buf.reqs[a.start].value,
                &o.0.buf.reqs[b.start].value,
                self.0.tol,
            )
    }
}

fn openings<'a>(run: &Run<'a>, tol: Tolerance) -> Vec<Opening<'a>> {
    let unit = |n: &Node| Unit {
        buf: run.buf,
        node: *n,
        tol,
    };
    run.nodes.iter().map(|n| Opening(unit(n))).collect()
}

/// Myers' diff's equal runs, `(a, b, len)` in order.
#[derive(Default)]
struct Runs(Vec<(usize, usize, usize)>);

impl similar::algorithms::DiffHook for Runs {
    type Error = std::convert::Infallible;
    fn equal(&mut self, a: usize, b: usize, len: usize) -> Result<(), Self::Error> {
        match self.0.last_mut() {
            Some((x, y, n)) if *x + *n == a && *y + *n == b => *n += len,
            _ => self.0.push((a, b, len)),
        }
        Ok(())
    }
}

fn equal_runs<T: PartialEq>(a: &[T], b: &[T]) -> Vec<(usize, usize, usize)> {
    let mut runs = Runs::default();
    let deadline = Some(Instant::now() + DEADLINE);
    let Ok(()) = similar::algorithms::myers::diff_deadline(
        &mut runs,
        a,
        0..a.len(),
        b,
        0..b.len(),
        deadline,
    );
    runs.0
}

/// The equal runs of two node lists.
pub fn node_runs(
    tol: Tolerance,
    ba: &Buf,
    na: &[Node],
    bb: &Buf,
    nb: &[Node],
) -> Vec<(usize, usize, usize)> {
    let unit = |buf, node: &Node| Unit {
        buf,
        node: *node,
        tol,
    };
    let ua: Vec<Unit> = na.iter().map(|n| unit(ba, n)).collect();
    let ub: Vec<Unit> = nb.iter().map(|n| unit(bb, n)).collect();
    equal_runs(&ua, &ub)
}

/// Where the changes go: the blocks they are in and the one who prints them.
pub struct Ctx<'e> {
    pub tol: Tolerance,
    /// The open blocks, outermost first: each side's opening request.
    pub path: Vec<(Req, Req)>,
    pub emit: &'e mut dyn FnMut(&Change) -> io::Result<()>,
    pub deleted: usize,
    pub inserted: usize,
}

/// One side's run of children: its buffer, its nodes, and the request index just past them (where an
/// insertion after the last goes).
#[derive(Clone, Copy)]
pub struct Run<'a> {
    pub buf: &'a Buf,
    pub nodes: &'a [Node],
    pub end: usize,
}

impl<'a> Run<'a> {
    /// The request index where node `k` starts (or the end).
    fn at(&self, k: usize) -> usize {
        self.nodes.get(k).map_or(self.end, |n| n.start)
    }
    fn sub(&self, r: Range<usize>) -> Run<'a> {
        Run {
            buf: self.buf,
            nodes: &self.nodes[r.clone()],
            end: self.at(r.end),
        }
    }
    fn span(&self) -> Range<usize> {
        self.at(0)..self.end
    }
}

impl Ctx<'_> {
    pub fn change(&mut self, op: Op, at_a: usize, at_b: usize, reqs: &[Req]) -> io::Result<()> {
        if reqs.is_empty() {
            return Ok(());
        }
        match op {
            Op::Delete => self.deleted += reqs.len(),
            Op::Insert => self.inserted += reqs.len(),
        }
        (self.emit)(&Change {
            op,
            at_a,
            at_b,
            requests: reqs,
            path: &self.path,
        })
    }

    /// `a`'s requests `ra` go; `b`'s `rb` come in their place.
    fn replace_whole(&mut self, a: Run, b: Run) -> io::Result<()> {
        let (ra, rb) = (a.span(), b.span());
        let (base_a, base_b) = (a.buf.base, b.buf.base);
        self.change(
            Op::Delete,
            base_a + ra.start,
            base_b + rb.start,
            &a.buf.reqs[ra.clone()],
        )?;
        self.change(
            Op::Insert,
            base_a + ra.end,
            base_b + rb.start,
            &b.buf.reqs[rb],
        )
    }

    /// The changes that make run `a` into run `b`.
    pub fn children(&mut self, a: Run, b: Run) -> io::Result<()> {
        let runs = node_runs(self.tol, a.buf, a.nodes, b.buf, b.nodes);
        let (mut i, mut j) = (0, 0);
        for (x, y, n) in runs.into_iter().chain([(a.nodes.len(), b.nodes.len(), 0)]) {
            if i < x || j < y {
                self.replace(a.sub(i..x), b.sub(j..y))?;
            }
            (i, j) = (x + n, y + n);
        }
        Ok(())
    }

    /// A run of differing children: blocks that open alike are paired and compared inside; the rest goes and
    /// comes whole.
    fn replace(&mut self, a: Run, b: Run) -> io::Result<()> {
        if a.nodes.is_empty() || b.nodes.is_empty() || self.path.len() >= MAX_NESTING {
            return self.replace_whole(a, b);
        }
        let pairs = equal_runs(&openings(&a, self.tol), &openings(&b, self.tol));
        let (mut i, mut j) = (0, 0);
        for (x, y, n) in pairs.into_iter().chain([(a.nodes.len(), b.nodes.len(), 0)]) {
            self.replace_whole(a.sub(i..x), b.sub(j..y))?;
            for k in 0..n {
                self.pair(a.buf, a.nodes[x + k], b.buf, b.nodes[y + k])?;
            }
            (i, j) = (x + n, y + n);
        }
        Ok(())
    }

    /// Two blocks that open alike: the changes inside, then their Ends.
    fn pair(&mut self, ba: &Buf, na: Node, bb: &Buf, nb: Node) -> io::Result<()> {
        let inner = |n: &Node| (n.start + 1)..(n.end - n.closed as usize);
        let (ia, ib) = (inner(&na), inner(&nb));
        let (ca, cb) = (ba.children(ia.clone()), bb.children(ib.clone()));
        self.path
            .push((ba.reqs[na.start].clone(), bb.reqs[nb.start].clone()));
        let r = self.children(
            Run {
                buf: ba,
                nodes: &ca,
                end: ia.end,
            },
            Run {
                buf: bb,
                nodes: &cb,
                end: ib.end,
            },
        );
        self.path.pop();
        r?;
        let end_a = ia.end..na.end;
        let end_b = ib.end..nb.end;
        let alike = na.closed
            && nb.closed
            && same(&ba.reqs[ia.end].value, &bb.reqs[ib.end].value, self.tol);
        if !alike {
            self.change(
                Op::Delete,
                ba.base + end_a.start,
                bb.base + end_b.start,
                &ba.reqs[end_a.clone()],
            )?;
            self.change(
                Op::Insert,
                ba.base + end_a.end,
                bb.base + end_b.start,
                &bb.reqs[end_b],
            )?;
        }
        Ok(())
    }
}
