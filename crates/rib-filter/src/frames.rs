//! `--frames LIST`: the frames kept (and everything outside frame blocks), as `rib fmt --frames` keeps them.

use crate::filter::Filter;
use rib_ast::Item;
use rib_writer::frames::{FrameFilter, FrameSet};

/// Keeps the requests of the frames in a [`FrameSet`] and every request outside frame blocks; parse
/// diagnostics are kept wherever they are.
pub struct Frames(FrameFilter);

impl Frames {
    pub fn new(set: FrameSet) -> Self {
        Frames(FrameFilter::new(set))
    }
}

impl Filter for Frames {
    fn item(&mut self, item: Item, out: &mut Vec<Item>) {
        let keep = match &item {
            Ok(r) => self.0.keep(&r.value),
            Err(_) => true,
        };
        if keep {
            out.push(item);
        }
    }
}
