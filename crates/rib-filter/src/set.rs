//! `--set REQUEST`: an option or attribute set (or overridden) wherever it applies.

use crate::filter::Filter;
use rib_ast::{Item, ParamList, Request, RequestId, Spanned};

/// Sets a request's value for the whole stream.
/// - `Option "NAME" params` / `Attribute "NAME" params`: each parameter overrides the same parameter of every
///   Option (Attribute) of that name, or is added to it; where no such Option was given before a WorldBegin
///   (since the last WorldEnd), the Option is given just before it; the Attribute is given just after each
///   WorldBegin (the world's default, which an Attribute of that name later in the world still overrides).
/// - Any other option or attribute request (`PixelSamples 4 4`, `ShadingRate 2`): every request of that name
///   is replaced by it; an option (Format, PixelSamples, ...) not given before a WorldBegin is given just
///   before it, an attribute just after each WorldBegin.
#[derive(Clone, Debug)]
pub struct Set {
    value: Request,
    /// Given (or overridden) since the last WorldEnd.
    seen: bool,
}

impl Set {
    pub fn new(value: Request) -> Result<Set, String> {
        if value.id().is_none() {
            return Err("--set takes a RIB request of the request table".into());
        }
        let spec = value.id().map(|i| i.spec());
        // An option, or an attribute (legal wherever attributes are, RISpec 3.2 §4.3's "attributes"; the
        // transformations share those modes, and no block may be set).
        let settable = spec.is_some_and(|s| {
            (s.is_option() || s.modes == rib_ast::Modes::ATTRIBUTE)
                && s.block == rib_ast::BlockRole::None
        });
        if !settable {
            return Err(format!(
                "--set {}: only an option or an attribute can be set",
                String::from_utf8_lossy(value.name())
            ));
        }
        Ok(Set { value, seen: false })
    }

    fn named(&self) -> Option<(&[u8], &ParamList)> {
        match &self.value {
            Request::RiOption(o) => Some((o.name.as_bytes(), &o.params)),
            Request::RiAttribute(a) => Some((a.name.as_bytes(), &a.params)),
            _ => None,
        }
    }

    /// Overrides `r` in place when it is the request set; true when it was.
    fn apply(&self, r: &mut Request) -> bool {
        if r.id() != self.value.id() {
            return false;
        }
        let Some((name, params)) = self.named() else {
            *r = self.value.clone();
            return true;
        };
        let (given, list) = match r {
            Request::RiOption(o) => (o.name.as_bytes(), &mut o.params),
            Request::RiAttribute(a) => (a.name.as_bytes(), &mut a.params),
            _ => return false,
        };
        if given != name {
            return false;
        }
        for p in params.iter() {
            match list.0.iter_mut().find(|q| q.name() == p.name()) {
                Some(q) => *q = p.clone(),
                None => list.0.push(p.clone()),
            }
        }
        true
    }

    fn is_option(&self) -> bool {
        self.value.id().is_some_and(|i| i.spec().is_option())
    }

    fn given(&self, at: rib_ast::Span) -> Item {
        // Placed where it is added (an inserted request has no text of its own; the file is none of the
        // stream's, so that nothing takes its place for a blank line).
        Ok(Spanned {
            value: self.value.clone(),
            span: rib_ast::Span {
                len: 0,
                file: u32::MAX,
                ..at
            },
        })
    }
}

impl Filter for Set {
    fn item(&mut self, mut item: Item, out: &mut Vec<Item>) {
        let Ok(r) = &mut item else {
            out.push(item);
            return;
        };
        if self.apply(&mut r.value) {
            self.seen = true;
        }
        match r.value.id() {
            Some(RequestId::WorldBegin) => {
                let span = r.span;
                if self.is_option() && !self.seen {
                    out.push(self.given(span));
                }
                out.push(item);
                if !self.is_option() {
                    out.push(self.given(span));
                }
                return;
            }
            Some(RequestId::WorldEnd) => self.seen = false,
            _ => {}
        }
        out.push(item);
    }
}
