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
mod chain;
pub mod drop;
mod filter;
pub mod frames;
pub mod preview;
pub mod rename;
pub mod set;

pub use bounds::BoundsOnly;
pub use chain::Chain;
pub use drop::Drop;
pub use filter::Filter;
pub use frames::Frames;
pub use preview::Preview;
pub use rename::{Rename, RenameKind};
pub use set::Set;
