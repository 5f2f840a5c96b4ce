//! `--bounds-only`: each primitive replaced by a box, its bound in object space (a stand-in for a layout or
//! a quick look at a heavy scene).

use crate::filter::Filter;
use rib_ast::{Item, Param, ParamList, PointsPolygons, Request, Value};

/// Replaces each primitive whose bound is known by a box (a PointsPolygons of six quads) over that bound: the
/// quadrics by their parameters (RISpec 3.2 §5.3), a primitive with positions by its `"P"` (or `"Pw"`,
/// divided by w) widened by half its widest `"width"`/`"constantwidth"`, a Procedural or Volume by the bound it
/// gives. Anything else (Blobby, ObjectInstance, Geometry, a height field with "Pz", bad numbers) is kept as
/// it is. Inside a MotionBegin block every primitive becomes a box of the same shape, so the block stays
/// valid.
#[derive(Clone, Copy, Debug, Default)]
pub struct BoundsOnly;

/// `[xmin xmax ymin ymax zmin zmax]`, as Bound writes it.
pub fn bound_of(r: &Request) -> Option<[f32; 6]> {
    let disc = |r: f32, z0: f32, z1: f32| {
        let r = r.abs();
        [-r, r, -r, r, z0.min(z1), z0.max(z1)]
    };
    let b = match r {
        Request::Sphere(s) => {
            let r = s.radius.abs();
            [
                -r,
                r,
                -r,
                r,
                s.zmin.min(s.zmax).max(-r),
                s.zmin.max(s.zmax).min(r),
            ]
        }
        Request::Cylinder(c) => disc(c.radius, c.zmin, c.zmax),
        Request::Cone(c) => disc(c.radius, 0.0, c.height),
        Request::Disk(d) => disc(d.radius, d.height, d.height),
        Request::Paraboloid(p) => disc(p.rmax, p.zmin, p.zmax),
        Request::Hyperboloid(h) => {
            let r = h.x1.hypot(h.y1).max(h.x2.hypot(h.y2));
            disc(r, h.z1, h.z2)
        }
        Request::Torus(t) => {
            let (big, small) = (
                t.majorradius.abs() + t.minorradius.abs(),
                t.minorradius.abs(),
            );
            [-big, big, -big, big, -small, small]
        }
        Request::Procedural(p) => p.bound,
        Request::Volume(v) => v.bound,
        r if r.id().is_some_and(|i| i.spec().is_primitive()) => of_positions(r.params()?)?,
        _ => return None,
    };
    b.iter().all(|x| x.is_finite()).then_some(b)
}

/// The bound of a parameter list's positions, widened by half the widest width.
fn of_positions(params: &ParamList) -> Option<[f32; 6]> {
    let floats = |name: &[u8]| {
        params
            .iter()
            .find(|p| p.name() == name)
            .and_then(|p| p.value.to_floats())
    };
    let points: Vec<[f32; 3]> = if let Some(p) = floats(b"P") {
        p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    } else if let Some(p) = floats(b"Pw") {
        p.chunks_exact(4)
            .map(|c| {
                let w = if c[3] == 0.0 { 1.0 } else { c[3] };
                [c[0] / w, c[1] / w, c[2] / w]
            })
            .collect()
    } else {
        return None;
    };
    let first = points.first()?;
    let mut b = [first[0], first[0], first[1], first[1], first[2], first[2]];
    for p in &points {
        for axis in 0..3 {
            b[2 * axis] = b[2 * axis].min(p[axis]);
            b[2 * axis + 1] = b[2 * axis + 1].max(p[axis]);
        }
    }
    let width = [&b"width"[..], b"constantwidth"]
        .iter()
        .filter_map(|n| floats(n))
        .flatten()
        .fold(0.0f32, |m, w| m.max(w.abs()));
    for (i, x) in b.iter_mut().enumerate() {
        *x += if i % 2 == 0 {
            -width / 2.0
        } else {
            width / 2.0
        };
    }
    Some(b)
}

/// A box over a bound: six quads on the eight corners (corner `i` takes x from bit 0, y from bit 1, z from
/// bit 2).
pub fn bound_box(b: [f32; 6]) -> Request {
    let mut p = Vec::with_capacity(24);
    for i in 0..8 {
        p.extend([b[i & 1], b[2 + ((i >> 1) & 1)], b[4 + ((i >> 2) & 1)]]);
    }
    let vertices = vec![
        0, 2, 3, 1, // -z
        4, 5, 7, 6, // +z
        0, 1, 5, 4, // -y
        2, 6, 7, 3, // +y
        0, 4, 6, 2, // -x
        1, 3, 7, 5, // +x
    ];
    Request::PointsPolygons(Box::new(PointsPolygons {
        nvertices: vec![4; 6],
        vertices,
        params: ParamList(vec![Param::new("P", Value::Floats(p))]),
    }))
}

impl Filter for BoundsOnly {
    fn item(&mut self, mut item: Item, out: &mut Vec<Item>) {
        if let Ok(r) = &mut item {
            if let Some(b) = bound_of(&r.value) {
                r.value = bound_box(b);
            }
        }
        out.push(item);
    }
}
