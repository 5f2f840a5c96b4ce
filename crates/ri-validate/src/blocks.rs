//! The block stack, with what the rules ask of it per request kept up to date at each push and pop, so that
//! no request scans the stack: a stream nested a million blocks deep lints in time linear in its length.
//! Only the rare paths that report or close many blocks at once (an overlap, the end of the stream) read a
//! stretch of it, and every block they read is then closed.

use crate::motion::Motion;
use rib_ast::{BlockKind, Modes, Span};

const KINDS: usize = 10;

fn index(kind: BlockKind) -> usize {
    kind as usize
}

/// One open block.
#[derive(Debug)]
pub struct Open {
    pub kind: BlockKind,
    /// Where its Begin stands.
    pub span: Span,
    pub begin: &'static str,
    /// The world a fragment starts in: never reported, never needs closing.
    pub implied: bool,
    /// For If blocks: an Else was seen.
    pub else_seen: bool,
    pub motion: Option<Box<Motion>>,
    /// ColorSamples' count when the block opened (FrameEnd restores the options, RISpec 3.2 RiFrameBegin).
    pub ncomps: u32,
    /// The Basis steps when the block opened (restored at the End of an attribute-saving block).
    pub steps: Option<(u32, u32)>,
    /// The depth of the ScopedCoordinateSystem stack when the block opened (restored likewise).
    pub coordsys: usize,
    /// The innermost block of the same kind below this one.
    below: Option<usize>,
    /// The stream's mode with this block on top: the innermost block that has a mode, motion blocks skipped
    /// (`B` when there is none), and the innermost Frame, World or Object block (`B` likewise).
    inner: Modes,
    base: Modes,
}

impl Open {
    /// A block as it opens; its place in the stack is filled in by `Stack::push`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: BlockKind,
        span: Span,
        begin: &'static str,
        implied: bool,
        motion: Option<Box<Motion>>,
        ncomps: u32,
        steps: Option<(u32, u32)>,
        coordsys: usize,
    ) -> Self {
        Open {
            kind,
            span,
            begin,
            implied,
            else_seen: false,
            motion,
            ncomps,
            steps,
            coordsys,
            below: None,
            inner: Modes::B,
            base: Modes::B,
        }
    }
}

/// The mode bit a block puts the stream in; None for the blocks that do not change it (RISpec 3.2's
/// block structure; Resource scoping is its own mechanism, If blocks are a filter, archives are recorded).
pub fn mode_of(kind: BlockKind) -> Option<Modes> {
    Some(match kind {
        BlockKind::Frame => Modes::F,
        BlockKind::World => Modes::W,
        BlockKind::Attribute => Modes::A,
        BlockKind::Transform => Modes::T,
        BlockKind::Solid => Modes::S,
        BlockKind::Object => Modes::OB,
        BlockKind::Motion => Modes::M,
        BlockKind::Archive | BlockKind::Resource | BlockKind::If => return None,
    })
}

/// The open blocks, innermost last.
#[derive(Default)]
pub struct Stack {
    open: Vec<Open>,
    /// The innermost open block of each kind.
    last: [Option<usize>; KINDS],
    /// How many blocks of each kind are open.
    count: [usize; KINDS],
    /// Blocks read by the queries, for the test that holds them to constant work per request.
    #[cfg(test)]
    pub reads: std::cell::Cell<u64>,
}

impl Stack {
    fn read(&self, _n: usize) {
        #[cfg(test)]
        self.reads.set(self.reads.get() + _n as u64);
    }

    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.open.len()
    }

    pub fn push(&mut self, mut o: Open) {
        self.read(1);
        let k = index(o.kind);
        let (inner, base) = self.context();
        o.below = self.last[k];
        o.inner = match mode_of(o.kind) {
            Some(m) if o.kind != BlockKind::Motion => m,
            _ => inner,
        };
        o.base = match o.kind {
            BlockKind::Frame | BlockKind::World | BlockKind::Object => {
                mode_of(o.kind).expect("mode")
            }
            _ => base,
        };
        self.last[k] = Some(self.open.len());
        self.count[k] += 1;
        self.open.push(o);
    }

    pub fn pop(&mut self) -> Option<Open> {
        self.read(1);
        let o = self.open.pop()?;
        let k = index(o.kind);
        self.last[k] = o.below;
        self.count[k] -= 1;
        Some(o)
    }

    /// Puts a block under all the others (a fragment's implied world, decided after some blocks opened):
    /// the only operation that rebuilds the stack, once per stream.
    pub fn insert_bottom(&mut self, o: Open) {
        let rest = std::mem::take(&mut self.open);
        *self = Stack::default();
        self.push(o);
        for o in rest {
            self.push(o);
        }
    }

    pub fn last(&self) -> Option<&Open> {
        self.read(1);
        self.open.last()
    }

    pub fn last_mut(&mut self) -> Option<&mut Open> {
        self.read(1);
        self.open.last_mut()
    }

    pub fn get(&self, depth: usize) -> &Open {
        self.read(1);
        &self.open[depth]
    }

    /// The depth of the innermost open block of this kind.
    pub fn innermost(&self, kind: BlockKind) -> Option<usize> {
        self.read(1);
        self.last[index(kind)]
    }

    /// The innermost open block of this kind.
    pub fn find(&self, kind: BlockKind) -> Option<&Open> {
        self.innermost(kind).map(|i| &self.open[i])
    }

    pub fn contains(&self, kind: BlockKind) -> bool {
        self.read(1);
        self.count[index(kind)] > 0
    }

    /// Whether every open block is of one of these kinds.
    pub fn only(&self, kinds: &[BlockKind]) -> bool {
        self.read(1);
        let allowed: usize = kinds.iter().map(|&k| self.count[index(k)]).sum();
        allowed == self.open.len()
    }

    /// The innermost block that has a mode (Resource, If and Archive blocks are transparent), skipping motion
    /// blocks; and the innermost Frame, World or Object block. Both as mode bits (`B` at the top level).
    pub fn context(&self) -> (Modes, Modes) {
        self.read(1);
        self.open
            .last()
            .map_or((Modes::B, Modes::B), |o| (o.inner, o.base))
    }

    /// The blocks above `depth`, outermost first: read only to report and close them all.
    pub fn above(&self, depth: usize) -> &[Open] {
        let s = &self.open[depth + 1..];
        self.read(s.len());
        s
    }

    /// Closes every block, outermost first.
    pub fn drain(&mut self) -> impl Iterator<Item = Open> + '_ {
        self.last = [None; KINDS];
        self.count = [0; KINDS];
        self.read(self.open.len());
        self.open.drain(..)
    }
}

#[cfg(test)]
mod tests {
    use crate::{Options, Validator};

    /// Lints `depth` nested blocks opened by `begin`, with `body` inside each, all closed, inside `prefix`
    /// (what opens and closes around them, split by `|`); returns the
    /// requests read and the blocks of the stack read.
    fn work(prefix: &str, begin: &str, body: &str, end: &str, depth: usize) -> (u64, u64) {
        let (prefix, suffix) = prefix.split_once('|').expect("prefix|suffix");
        let mut src = String::from(prefix);
        for _ in 0..depth {
            src.push_str(begin);
            src.push_str(body);
        }
        for _ in 0..depth {
            src.push_str(end);
        }
        src.push_str(suffix);
        let mut v = Validator::new(Options::default());
        let mut out = Vec::new();
        let mut requests = 0;
        for item in rib_lexer::parse_bytes(src.as_bytes()) {
            requests += 1;
            v.item(&item, &mut out);
        }
        v.finish(&mut out);
        assert!(out.is_empty(), "{out:#?}");
        (requests, v.stack_reads())
    }

    /// Each request reads a bounded number of blocks, however deep the stack: the work is linear in the
    /// stream's length (before, every request scanned the whole stack, quadratic in the depth).
    #[test]
    fn each_request_reads_a_bounded_part_of_the_stack() {
        let cases = [
            // Inside a world: the modes of every request, at every depth.
            (
                "WorldBegin\n|WorldEnd\n",
                "AttributeBegin\n",
                "Sphere 1 -1 1 360\nSurface \"plastic\"\n",
                "AttributeEnd\n",
            ),
            // Outside any world (no World block to find) and before the fragment question is settled.
            (
                "|",
                "TransformBegin\n",
                "Translate 1 0 0\n",
                "TransformEnd\n",
            ),
            (
                "Format 64 48 1\n|",
                "AttributeBegin\n",
                "Attribute \"identifier\" \"name\" \"a\"\n",
                "AttributeEnd\n",
            ),
            // In an object definition, in If blocks.
            (
                "ObjectBegin 1\n|ObjectEnd\n",
                "AttributeBegin\n",
                "Sphere 1 -1 1 360\n",
                "AttributeEnd\n",
            ),
            (
                "WorldBegin\n|WorldEnd\n",
                "IfBegin \"1\"\n",
                "Sphere 1 -1 1 360\nElse\n",
                "IfEnd\n",
            ),
        ];
        for (prefix, begin, body, end) in cases {
            for depth in [10, 1000, 20_000] {
                let (requests, reads) = work(prefix, begin, body, end, depth);
                assert!(
                    reads <= 8 * requests,
                    "{begin:?} x {depth}: {reads} blocks read for {requests} requests"
                );
            }
        }
    }
}
