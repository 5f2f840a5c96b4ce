//! A filter of your own, as a Rif filter is in C++: this one leaves out every light and renames a surface,
//! reading RIB on standard input and writing it, formatted, on standard output.
//!
//! `cargo run -p rib-filter --example no_lights < scene.rib`

use rib_ast::{Item, RString, Request};
use rib_filter::{Chain, Filter};
use std::io::{self, Write};

/// Leaves out LightSource and AreaLightSource (and the Illuminate requests that name them).
struct NoLights;

impl Filter for NoLights {
    fn item(&mut self, item: Item, out: &mut Vec<Item>) {
        let light = matches!(
            &item,
            Ok(r) if matches!(
                r.value,
                Request::LightSource(_) | Request::AreaLightSource(_) | Request::Illuminate(_)
            )
        );
        if !light {
            out.push(item);
        }
    }
}

fn main() -> io::Result<()> {
    let mut chain = Chain::new();
    chain.push(NoLights);
    chain.push(rib_filter::Rename {
        kind: rib_filter::RenameKind::Surface,
        from: RString::new(b"plastic"),
        to: RString::new(b"matte"),
    });
    // The input layer reads standard input (gzip and binary too).
    let mut stream = rib_input::Stream::open("-", rib_input::Options::default())?;
    let stdout = io::stdout();
    let mut w = rib_writer::RibWriter::new(stdout.lock(), &rib_writer::Format::default());
    let mut out = Vec::new();
    while let Some(item) = stream.next(&mut rib_ast::NeverExpand) {
        chain.item(item, &mut out);
        for item in out.drain(..) {
            match item {
                Ok(r) => w
                    .request(&r.value)
                    .map_err(|e| io::Error::other(e.to_string()))?,
                Err(e) => eprintln!("{}:{}: {}", e.span.line, e.span.col, e.message),
            }
        }
    }
    chain.finish(&mut out);
    for r in out.into_iter().flatten() {
        w.request(&r.value)
            .map_err(|e| io::Error::other(e.to_string()))?;
    }
    w.finish()?.flush()
}
