//! The one trait every filter implements.

use rib_ast::Item;

/// A rewriter of a stream of items.
pub trait Filter {
    /// One item of the stream, in order: push onto `out` what is to stand in its place (the item itself to
    /// keep it, nothing to leave it out, several to add requests).
    fn item(&mut self, item: Item, out: &mut Vec<Item>);
    /// The end of the stream: push whatever is still held.
    fn finish(&mut self, _out: &mut Vec<Item>) {}
}
