//! `--drop REQUEST[:NAME[:PARAM]]`: requests, or parameters of them, left out by name.

use crate::filter::Filter;
use rib_ast::{Item, Request, RequestId};

/// Leaves out requests or parameters:
/// - `Sphere`: every Sphere request;
/// - `Attribute:visibility`, `Option:searchpath`: the Attribute (Option) requests of that name;
/// - `Attribute:visibility:camera`: the parameter `camera` of those requests;
/// - `Polygon:st`: the parameter `st` of every Polygon (a request other than Attribute and Option).
#[derive(Clone, Debug)]
pub struct Drop {
    id: RequestId,
    /// Attribute and Option: the name the request gives.
    name: Option<Vec<u8>>,
    param: Option<Vec<u8>>,
}

impl Drop {
    pub fn parse(spec: &str) -> Result<Drop, String> {
        let mut parts = spec.splitn(3, ':');
        let req = parts.next().unwrap_or("");
        let id = rib_ast::lookup(req.as_bytes())
            .ok_or_else(|| format!("`{req}` is not a RIB request"))?;
        let named = matches!(id, RequestId::RiAttribute | RequestId::RiOption);
        let (name, param) = match (parts.next(), parts.next()) {
            (None, _) => (None, None),
            (Some(n), None) if named => (Some(n), None),
            (Some(p), None) => (None, Some(p)),
            (Some(n), Some(p)) if named => (Some(n), Some(p)),
            (Some(_), Some(_)) => {
                return Err(format!(
                    "`{spec}`: only Attribute and Option take REQUEST:NAME:PARAM (the others REQUEST:PARAM)"
                ))
            }
        };
        if name.is_some_and(str::is_empty) || param.is_some_and(str::is_empty) {
            return Err(format!("`{spec}`: an empty name"));
        }
        if param.is_some() && !id.spec().params {
            return Err(format!("`{spec}`: {req} has no parameter list"));
        }
        Ok(Drop {
            id,
            name: name.map(|s| s.as_bytes().to_vec()),
            param: param.map(|s| s.as_bytes().to_vec()),
        })
    }

    fn matches(&self, r: &Request) -> bool {
        if r.id() != Some(self.id) {
            return false;
        }
        let given = match r {
            Request::RiAttribute(a) => Some(a.name.as_bytes()),
            Request::RiOption(o) => Some(o.name.as_bytes()),
            _ => None,
        };
        self.name.as_deref().is_none_or(|n| given == Some(n))
    }
}

impl Filter for Drop {
    fn item(&mut self, mut item: Item, out: &mut Vec<Item>) {
        if let Ok(r) = &mut item {
            if self.matches(&r.value) {
                let Some(param) = &self.param else {
                    return;
                };
                if let Some(params) = r.value.params_mut() {
                    params.0.retain(|p| p.name() != param.as_slice());
                }
            }
        }
        out.push(item);
    }
}
