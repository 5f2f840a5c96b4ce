//! The bounds that keep a reader's memory bounded whatever the input.

/// The largest string or float-array payload (in bytes) a binary token may declare: 1 GiB. A longer declared
/// length is an error (`stringtoobig` / `arraytoobig`) before any of it is read, so a corrupt or hostile
/// length field cannot make a reader buffer without bound.
pub const MAX_TOKEN_BYTES: u64 = 1 << 30;

/// The most bytes of names and strings a [`Definitions`](crate::Definitions) holds at once (64 MiB): defined strings are meant
/// for parameter tokens and shader names, and the bound keeps a stream of definitions from growing memory
/// without limit. Going over it is a `limitcheck` error.
pub const MAX_DEFINED_BYTES: usize = 64 << 20;
