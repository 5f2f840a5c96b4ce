//! The NDJSON form of the typed stream (`rib json`): one object per request. Floats are printed in the
//! shortest form that reads back to the same f32, always with a `.` or an exponent, so that a reader can tell
//! `1.0` (a real) from `1` (an integer) as RIB does.

use rib_ast::{ArgRef, BasisValue, Handle, Param, RString, Request, Span, Value};
use std::fmt::Write;

pub fn push_f32(out: &mut String, f: f32) {
    if f.is_finite() {
        let mut b = ryu::Buffer::new();
        out.push_str(b.format_finite(f));
    } else if f.is_nan() {
        out.push_str("\"NaN\"");
    } else if f > 0.0 {
        out.push_str("\"inf\"");
    } else {
        out.push_str("\"-inf\"");
    }
}

pub fn push_str(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// A RIB string: a JSON string when it is UTF-8, else `{"bytes":[...]}`.
pub fn push_rstring(out: &mut String, s: &RString) {
    match s.as_str() {
        Some(s) => push_str(out, s),
        None => {
            out.push_str("{\"bytes\":[");
            for (i, b) in s.as_bytes().iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                let _ = write!(out, "{b}");
            }
            out.push_str("]}");
        }
    }
}

fn push_list<T>(out: &mut String, items: &[T], mut f: impl FnMut(&mut String, &T)) {
    out.push('[');
    for (i, x) in items.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        f(out, x);
    }
    out.push(']');
}

fn push_int(out: &mut String, i: i32) {
    let _ = write!(out, "{i}");
}

pub fn push_value(out: &mut String, v: &Value) {
    match v {
        Value::Int(i) => push_int(out, *i),
        Value::Float(f) => push_f32(out, *f),
        Value::Str(s) => push_rstring(out, s),
        Value::Ints(v) => push_list(out, v, |o, i| push_int(o, *i)),
        Value::Floats(v) => push_list(out, v, |o, f| push_f32(o, *f)),
        Value::Strs(v) => push_list(out, v, push_rstring),
    }
}

fn push_arg(out: &mut String, a: ArgRef<'_>) {
    match a {
        ArgRef::Int(i) => push_int(out, i),
        ArgRef::Float(f) => push_f32(out, f),
        ArgRef::Str(s) => push_rstring(out, s),
        ArgRef::Handle(Handle::Int(i)) => push_int(out, *i),
        ArgRef::Handle(Handle::Str(s)) => push_rstring(out, s),
        ArgRef::Ints(v) => push_list(out, v, |o, i| push_int(o, *i)),
        ArgRef::Floats(v) => push_list(out, v, |o, f| push_f32(o, *f)),
        ArgRef::Strs(v) => push_list(out, v, push_rstring),
        ArgRef::Matrix(m) => push_list(out, m, |o, f| push_f32(o, *f)),
        ArgRef::Bound(b) => push_list(out, b, |o, f| push_f32(o, *f)),
        ArgRef::Basis(BasisValue::Name(s)) => push_rstring(out, s),
        ArgRef::Basis(BasisValue::Matrix(m)) => push_list(out, m, |o, f| push_f32(o, *f)),
    }
}

fn push_param(out: &mut String, p: &Param) {
    out.push_str("{\"token\":");
    push_rstring(out, &p.token);
    if let Some(d) = &p.decl {
        out.push_str(",\"decl\":{\"class\":");
        push_str(out, d.class.name());
        out.push_str(",\"type\":");
        push_str(out, d.ty.name());
        let _ = write!(out, ",\"size\":{}", d.size());
        if d.reference {
            out.push_str(",\"reference\":true");
        }
        out.push('}');
    }
    out.push_str(",\"value\":");
    push_value(out, &p.value);
    out.push('}');
}

pub fn push_span(out: &mut String, s: &Span) {
    let _ = write!(out, "{{\"offset\":{},\"length\":{}", s.offset, s.len);
    if s.line > 0 {
        let _ = write!(out, ",\"line\":{},\"column\":{}", s.line, s.col);
    }
    out.push('}');
}

/// One request as a JSON object (no trailing newline).
pub fn push_request(out: &mut String, r: &Request, span: &Span) {
    out.push_str("{\"request\":");
    push_rstring(out, &RString::from(r.name()));
    match r {
        Request::Unknown(u) => {
            out.push_str(",\"unknown\":true,\"args\":");
            push_list(out, &u.args, push_value);
        }
        _ => {
            out.push_str(",\"args\":{");
            let mut first = true;
            r.for_each_arg(|spec, a| {
                if !first {
                    out.push(',');
                }
                first = false;
                push_str(out, spec.name);
                out.push(':');
                push_arg(out, a);
            });
            out.push('}');
        }
    }
    if let Some(p) = r.params() {
        out.push_str(",\"params\":");
        push_list(out, &p.0, push_param);
    }
    out.push_str(",\"span\":");
    push_span(out, span);
    out.push('}');
}
