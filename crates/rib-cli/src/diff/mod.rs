//! A semantic diff of two request streams (`rib diff`): requests compared as typed values ([`compare`]),
//! aligned by block structure (`align.rs`), as [`Change`]s.
//!
//! Both streams are read in lockstep while their requests are the same, holding only the requests of the
//! outermost small block entered ([`KEPT_REQUESTS`], [`KEPT_BYTES`]: a difference inside it is aligned from
//! its start, as one child of its own enclosing block). Where they differ, the rest of the enclosing block's
//! children are read on both sides, one child (a request or a whole
//! block) at a time, until either a block of one side matches a block already read on the other (the streams
//! are in step again: what was read before it is aligned, and the rest is read again in lockstep), or both
//! blocks end, or [`WINDOW`] children were read (aligned as they are, the children from their last common one
//! on read again). Memory is bounded by the largest differing block, and by [`WINDOW`] children of it.

mod align;
mod change;
pub mod compare;

use align::{nest, role, Buf, Ctx, Node, Run};
pub use change::{Change, Op, Req};
pub use compare::Tolerance;
use rib_ast::fxhash::FxMap;
use rib_ast::{BlockKind, BlockRole};
use std::collections::VecDeque;
use std::io;

#[cfg(test)]
mod tests;

/// The blocks of one side read so far, by hash: their indices among the children read.
type Seen = FxMap<u64, Vec<usize>>;

/// At most this many children of a differing block are read on each side before they are aligned.
pub const WINDOW: usize = 4096;

/// What a diff found: requests deleted and inserted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    pub deleted: usize,
    pub inserted: usize,
}

impl Summary {
    pub fn same(&self) -> bool {
        self.deleted == 0 && self.inserted == 0
    }
}

/// One stream with the requests read back in front of it.
struct Side<I> {
    iter: I,
    queue: VecDeque<Req>,
    /// The index of the next request.
    pos: usize,
}

impl<I: Iterator<Item = Req>> Side<I> {
    fn peek(&mut self) -> Option<&Req> {
        if self.queue.is_empty() {
            if let Some(r) = self.iter.next() {
                self.queue.push_back(r);
            }
        }
        self.queue.front()
    }

    fn take(&mut self) -> Option<Req> {
        self.peek();
        let r = self.queue.pop_front();
        self.pos += r.is_some() as usize;
        r
    }

    /// Puts requests taken back, to be read again.
    fn unread(&mut self, reqs: Vec<Req>) {
        self.pos -= reqs.len();
        for r in reqs.into_iter().rev() {
            self.queue.push_front(r);
        }
    }

    /// Reads the next child of a block of kind `enclosing` (None: the top level) into `buf`: None when the
    /// block's End (left unread) or the end of the stream comes first.
    fn child(&mut self, buf: &mut Buf, enclosing: Option<BlockKind>) -> Option<Node> {
        let r = self.peek()?;
        if let (Some(k), BlockRole::End(e)) = (enclosing, role(&r.value)) {
            if k == e {
                return None;
            }
        }
        let r = self.take()?;
        let start = buf.reqs.len();
        let mut stack = Vec::new();
        nest(&mut stack, role(&r.value));
        buf.push(r);
        while !stack.is_empty() {
            let Some(r) = self.take() else {
                return Some(buf.node(start, buf.reqs.len(), false));
            };
            nest(&mut stack, role(&r.value));
            buf.push(r);
        }
        Some(buf.node(start, buf.reqs.len(), true))
    }
}

/// How much the diff holds: [`WINDOW`], [`KEPT_REQUESTS`] and [`KEPT_BYTES`] by default (the tests make them
/// small, to take every path on small streams).
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub window: usize,
    pub kept_requests: usize,
    pub kept_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            window: WINDOW,
            kept_requests: KEPT_REQUESTS,
            kept_bytes: KEPT_BYTES,
        }
    }
}

/// Compares two streams of requests, handing each change to `emit` in stream order.
pub fn diff(
    a: impl Iterator<Item = Req>,
    b: impl Iterator<Item = Req>,
    tol: Tolerance,
    emit: &mut dyn FnMut(&Change) -> io::Result<()>,
) -> io::Result<Summary> {
    diff_with(a, b, tol, Limits::default(), emit)
}

/// [`diff`] within other [`Limits`].
pub fn diff_with(
    a: impl Iterator<Item = Req>,
    b: impl Iterator<Item = Req>,
    tol: Tolerance,
    limits: Limits,
    emit: &mut dyn FnMut(&Change) -> io::Result<()>,
) -> io::Result<Summary> {
    let mut e = Engine {
        window: limits.window.max(1),
        a: Side {
            iter: a.fuse(),
            queue: VecDeque::new(),
            pos: 0,
        },
        b: Side {
            iter: b.fuse(),
            queue: VecDeque::new(),
            pos: 0,
        },
        kinds: Vec::new(),
        kept: Kept::default(),
        limits,
        ctx: Ctx {
            tol,
            path: Vec::new(),
            emit,
            deleted: 0,
            inserted: 0,
        },
    };
    e.run()?;
    Ok(Summary {
        deleted: e.ctx.deleted,
        inserted: e.ctx.inserted,
    })
}

struct Engine<'e, A, B> {
    window: usize,
    a: Side<A>,
    b: Side<B>,
    /// The kinds of the blocks open on both sides (`ctx.path` holds their opening requests).
    kinds: Vec<BlockKind>,
    kept: Kept,
    limits: Limits,
    ctx: Ctx<'e>,
}

/// The requests read in lockstep since the opening of the outermost open block that is still small (at most
/// [`KEPT_REQUESTS`] requests and [`KEPT_BYTES`] bytes of input so far, by default): where the streams differ inside it,
/// they are aligned from that block on, as one child of its enclosing block, so that a block inserted before
/// one that opens alike (AttributeBegin before AttributeBegin) is one insertion, not changes inside the other.
#[derive(Default)]
struct Kept {
    /// The index in `kinds` of the block the kept requests start with.
    level: Option<usize>,
    a: Vec<Req>,
    b: Vec<Req>,
    /// Where each open block from `level` on opens, in `a` and `b`.
    opens: Vec<usize>,
    bytes: u64,
}

/// The most requests held while read in lockstep (`Kept`).
pub const KEPT_REQUESTS: usize = 1 << 14;
/// The most bytes of input held while read in lockstep (`Kept`).
pub const KEPT_BYTES: u64 = 1 << 22;

impl Kept {
    /// A pair of requests read in lockstep, at block depth `depth` after them; `opened`/`closed`: what it did.
    fn push(
        &mut self,
        x: Req,
        y: Req,
        depth: usize,
        (opened, closed): (bool, bool),
        limits: &Limits,
    ) {
        if opened && self.level.is_none() {
            self.level = Some(depth - 1);
        }
        let Some(level) = self.level else {
            return;
        };
        if opened {
            self.opens.push(self.a.len());
        }
        self.bytes += x.span.len.max(y.span.len);
        self.a.push(x);
        self.b.push(y);
        if closed {
            self.opens.pop();
            if depth == level {
                *self = Kept::default();
                return;
            }
        }
        // Too much: keep from the next block in instead (or nothing).
        while self.level.is_some()
            && (self.a.len() > limits.kept_requests || self.bytes > limits.kept_bytes)
        {
            if self.opens.len() <= 1 {
                *self = Kept::default();
                break;
            }
            let from = self.opens[1];
            self.a.drain(..from);
            self.b.drain(..from);
            self.opens.remove(0);
            self.opens.iter_mut().for_each(|o| *o -= from);
            self.level = self.level.map(|l| l + 1);
            self.bytes = self.a.iter().map(|r| r.span.len).sum();
        }
    }
}

impl<A: Iterator<Item = Req>, B: Iterator<Item = Req>> Engine<'_, A, B> {
    fn run(&mut self) -> io::Result<()> {
        loop {
            let same = match (self.a.peek(), self.b.peek()) {
                (None, None) => return Ok(()),
                (Some(x), Some(y)) => compare::same(&x.value, &y.value, self.ctx.tol),
                _ => false,
            };
            if !same {
                self.resolve()?;
                continue;
            }
            let (x, y) = (self.a.take(), self.b.take());
            let (Some(x), Some(y)) = (x, y) else {
                unreachable!("both sides had a request")
            };
            let before = self.kinds.len();
            nest(&mut self.kinds, role(&x.value));
            let depth = self.kinds.len();
            if depth > before {
                self.ctx.path.push((x.clone(), y.clone()));
            } else if depth < before {
                self.ctx.path.pop();
            }
            let did = (depth > before, depth < before);
            self.kept.push(x, y, depth, did, &self.limits);
        }
    }

    /// The streams differ here: read the rest of the enclosing block's children on both sides until they are
    /// in step again, and say what changed.
    fn resolve(&mut self) -> io::Result<()> {
        let kept = std::mem::take(&mut self.kept);
        if let Some(level) = kept.level {
            self.a.unread(kept.a);
            self.b.unread(kept.b);
            self.kinds.truncate(level);
            self.ctx.path.truncate(level);
        }
        let enclosing = self.kinds.last().copied();
        let (mut ba, mut bb) = (Buf::new(self.a.pos), Buf::new(self.b.pos));
        let (mut na, mut nb): (Vec<Node>, Vec<Node>) = (Vec::new(), Vec::new());
        // The blocks read so far on each side by hash, to resynchronize on.
        let (mut ha, mut hb) = (Seen::default(), Seen::default());
        let (mut done_a, mut done_b) = (false, false);
        while !(done_a && done_b) {
            if na.len() >= self.window || nb.len() >= self.window {
                return self.window(ba, &na, bb, &nb);
            }
            if !done_a {
                match self.a.child(&mut ba, enclosing) {
                    Some(n) => {
                        na.push(n);
                        if let Some(j) = self.anchor(&ba, &n, &bb, &nb, &hb) {
                            return self.cut(ba, &na, na.len() - 1, bb, &nb, j);
                        }
                        if n.anchors() {
                            ha.entry(n.hash).or_insert_with(Vec::new).push(na.len() - 1);
                        }
                    }
                    None => done_a = true,
                }
            }
            if !done_b {
                match self.b.child(&mut bb, enclosing) {
                    Some(n) => {
                        nb.push(n);
                        if let Some(i) = self.anchor(&bb, &n, &ba, &na, &ha) {
                            return self.cut(ba, &na, i, bb, &nb, nb.len() - 1);
                        }
                        if n.anchors() {
                            hb.entry(n.hash).or_insert_with(Vec::new).push(nb.len() - 1);
                        }
                    }
                    None => done_b = true,
                }
            }
        }
        let (end_a, end_b) = (ba.reqs.len(), bb.reqs.len());
        self.ctx.children(
            Run {
                buf: &ba,
                nodes: &na,
                end: end_a,
            },
            Run {
                buf: &bb,
                nodes: &nb,
                end: end_b,
            },
        )?;
        self.ends()
    }

    /// Both sides are at the End of the enclosing block or at the end of their stream: the Ends.
    fn ends(&mut self) -> io::Result<()> {
        let (x, y) = (self.a.take(), self.b.take());
        if x.is_none() && y.is_none() {
            return Ok(());
        }
        let alike = match (&x, &y) {
            (Some(x), Some(y)) => compare::same(&x.value, &y.value, self.ctx.tol),
            _ => false,
        };
        self.kinds.pop();
        self.kept = Kept::default();
        let (pa, pb) = (self.a.pos, self.b.pos);
        self.ctx.path.pop();
        if alike {
            return Ok(());
        }
        let (xa, ya): (Vec<Req>, Vec<Req>) = (x.into_iter().collect(), y.into_iter().collect());
        let (da, db) = (xa.len(), ya.len());
        self.ctx.change(Op::Delete, pa - da, pb - db, &xa)?;
        self.ctx.change(Op::Insert, pa, pb - db, &ya)
    }

    /// The node of the other side, among `nodes`, that `n` matches: where the streams are in step again.
    fn anchor(
        &self,
        buf: &Buf,
        n: &Node,
        other: &Buf,
        nodes: &[Node],
        seen: &Seen,
    ) -> Option<usize> {
        if !n.anchors() {
            return None;
        }
        let found = seen.get(&n.hash)?;
        found.iter().copied().find(|&k| {
            let m = &nodes[k];
            m.end - m.start == n.end - n.start
                && buf.reqs[n.start..n.end]
                    .iter()
                    .zip(&other.reqs[m.start..m.end])
                    .all(|(x, y)| compare::same(&x.value, &y.value, self.ctx.tol))
        })
    }

    /// The children before nodes `i` of `a` and `j` of `b` are aligned; from those two on (or the end of what
    /// was read), the streams are read again.
    fn cut(
        &mut self,
        mut ba: Buf,
        na: &[Node],
        i: usize,
        mut bb: Buf,
        nb: &[Node],
        j: usize,
    ) -> io::Result<()> {
        let at =
            |buf: &Buf, nodes: &[Node], k: usize| nodes.get(k).map_or(buf.reqs.len(), |n| n.start);
        let (ea, eb) = (at(&ba, na, i), at(&bb, nb, j));
        self.ctx.children(
            Run {
                buf: &ba,
                nodes: &na[..i],
                end: ea,
            },
            Run {
                buf: &bb,
                nodes: &nb[..j],
                end: eb,
            },
        )?;
        self.a.unread(ba.reqs.split_off(ea));
        self.b.unread(bb.reqs.split_off(eb));
        Ok(())
    }

    /// [`WINDOW`] children read with no block to resynchronize on: align them, and read again after their
    /// last common child; when that is in the first half of both windows (or there is none), what follows it
    /// has nothing in common within the windows: go on after them all, so that each window moves on by half a
    /// window at least.
    fn window(&mut self, ba: Buf, na: &[Node], bb: Buf, nb: &[Node]) -> io::Result<()> {
        let runs = align::node_runs(self.ctx.tol, &ba, na, &bb, nb);
        match runs.last() {
            Some(&(x, y, n)) if 2 * (x + n) >= self.window || 2 * (y + n) >= self.window => {
                self.cut(ba, na, x + n, bb, nb, y + n)
            }
            _ => {
                let (end_a, end_b) = (ba.reqs.len(), bb.reqs.len());
                self.ctx.children(
                    Run {
                        buf: &ba,
                        nodes: na,
                        end: end_a,
                    },
                    Run {
                        buf: &bb,
                        nodes: nb,
                        end: end_b,
                    },
                )
            }
        }
    }
}
