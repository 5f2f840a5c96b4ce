//! Stream rewriters over the typed stream's items, as PRMan's Rif filters are over Ri calls: a [`Filter`]
//! takes each item and hands on what the stream is to hold instead (the item, nothing, or more), and a
//! [`Chain`] runs filters in order. The filters `rib filter` offers live here, one a file: [`Rename`] shaders
//! and textures, [`Drop`] requests or parameters, [`Set`] options and attributes, [`Preview`] resolution and
//! samples, [`Frames`] to keep, [`BoundsOnly`] to replace geometry with its bound.
//!
//! A filter of your own is a few lines:
//!
//! ```
//! use rib_ast::{Item, Request};
//! use rib_filter::Filter;
//!
//! /// Leaves out every light.
//! struct NoLights;
//!
//! impl Filter for NoLights {
//!     fn item(&mut self, item: Item, out: &mut Vec<Item>) {
//!         if !matches!(&item, Ok(r) if matches!(r.value, Request::LightSource(_))) {
//!             out.push(item);
//!         }
//!     }
//! }
//! ```
//!
//! Architecture invariant: filters see items only (no bytes, no files); parse diagnostics pass through
//! untouched, and a filter hands on every item it was not asked to change or leave out.

pub mod bounds;
pub mod drop;
pub mod frames;
pub mod preview;
pub mod rename;
pub mod set;

pub use bounds::BoundsOnly;
pub use drop::Drop;
pub use frames::Frames;
pub use preview::Preview;
pub use rename::{Rename, RenameKind};
pub use set::Set;

use rib_ast::Item;

/// A rewriter of a stream of items.
pub trait Filter {
    /// One item of the stream, in order: push onto `out` what is to stand in its place (the item itself to
    /// keep it, nothing to leave it out, several to add requests).
    fn item(&mut self, item: Item, out: &mut Vec<Item>);
    /// The end of the stream: push whatever is still held.
    fn finish(&mut self, _out: &mut Vec<Item>) {}
}

/// Filters applied in order: what the first hands on goes to the second, and so on.
#[derive(Default)]
pub struct Chain {
    filters: Vec<Box<dyn Filter>>,
    /// Reused between items.
    scratch: Vec<Item>,
}

impl Chain {
    pub fn new() -> Self {
        Chain::default()
    }

    /// Appends a filter (applied after those already in the chain).
    pub fn push(&mut self, f: impl Filter + 'static) {
        self.filters.push(Box::new(f));
    }

    pub fn is_empty(&self) -> bool {
        self.filters.is_empty()
    }

    /// Runs `item` through every filter; what comes out of the last is pushed onto `out`.
    pub fn item(&mut self, item: Item, out: &mut Vec<Item>) {
        if self.filters.is_empty() {
            out.push(item);
            return;
        }
        let mut batch = std::mem::take(&mut self.scratch);
        batch.clear();
        batch.push(item);
        self.run_from(0, batch, out);
    }

    /// The end of the stream: each filter's held items go through the filters after it.
    pub fn finish(&mut self, out: &mut Vec<Item>) {
        for i in 0..self.filters.len() {
            let mut held = Vec::new();
            self.filters[i].finish(&mut held);
            self.run_from(i + 1, held, out);
        }
    }

    fn run_from(&mut self, first: usize, mut batch: Vec<Item>, out: &mut Vec<Item>) {
        for f in &mut self.filters[first..] {
            let mut next = Vec::with_capacity(batch.len());
            for it in batch.drain(..) {
                f.item(it, &mut next);
            }
            batch = next;
        }
        out.append(&mut batch);
        self.scratch = batch;
    }
}
