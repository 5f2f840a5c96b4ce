//! Filters run one after another.

use crate::filter::Filter;
use rib_ast::Item;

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
