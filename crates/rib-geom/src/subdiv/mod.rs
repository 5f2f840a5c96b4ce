//! SubdivisionMesh "catmull-clark" with the tags interpolateboundary, crease, corner and hole.
//!
//! RISpec 3.2 RiSubdivisionMesh tags: nargs holds (#ints, #floats) per tag, consumed in order.
//! Rules are Catmull–Clark's, with sharp and semi-sharp creases after DeRose, Kass and Truong (1998):
//! an edge of sharpness s ≥ 1 splits at its midpoint and its halves get s − 1; 0 < s < 1 blends the smooth
//! and sharp edge points; a vertex with two sharp edges takes the crease mask (1 6 1)/8, with more (or a
//! corner tag) it stays put, and a vertex whose rule changes between levels blends the two rules by the
//! mean sharpness of its sharp edges (or its corner sharpness).
//!
//! Choices where the spec is silent:
//! * Hole faces stay in the topology (their neighbours are refined as if they were there) and only their
//!   descendants are left out of the output.
//! * `interpolateboundary` with no int is mode 1 (edges and corners, PRMan's numbering; mode 2 = edges
//!   only, mode 0 = none): boundary edges are infinitely sharp and, in mode 1, a boundary vertex of one
//!   face is a corner. Without the tag the limit surface does not reach the boundary: boundary edges are
//!   still refined as sharp, but every face with a boundary vertex is left out of the output, as a hole.
//! * A crease tag with several floats uses the first for the whole chain; a corner tag takes one float for
//!   all its vertices or one each. Unknown tags are skipped and listed in [`SubdivMesh::ignored_tags`].
//! * An edge shared by more than two faces, a face that repeats a vertex, or a face of fewer than 3
//!   vertices is refused.
//! * Primitive variables: "vertex" data refines with the rules of "P" (the rules are linear and depend
//!   only on topology and sharpness), "varying" and "facevarying" data linearly (no smoothing; PRMan's
//!   facevarying interpolation options are not modelled), "uniform" data follows [`QuadMesh::face_of`].

use crate::error::invalid;
use crate::{GeomError, Result, V3};
use topo::{key, Faces, IntMap, Topo};

mod limit;
mod topo;

/// How boundary edges are interpolated (`interpolateboundary`, PRMan's modes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// No tag (mode 0): faces with a boundary vertex are not output.
    None,
    /// Mode 1 (the tag with no int): boundary edges sharp, boundary vertices of one face are corners.
    EdgesAndCorners,
    /// Mode 2: boundary edges sharp only.
    EdgesOnly,
}

/// A Catmull–Clark control mesh with its tags; [`SubdivMesh::subdivide`] gives the next level.
#[derive(Debug, Clone)]
pub struct SubdivMesh {
    faces: Faces,
    pos: Vec<V3>,
    /// Edge (min, max) → sharpness > 0.
    crease: IntMap<(usize, usize), f64>,
    /// Vertex sharpness (corner tag), 0 where none.
    corner: Vec<f64>,
    /// Faces not output (hole tags, or boundary faces under [`Boundary::None`]).
    hole: Vec<bool>,
    /// The face of the original mesh each face descends from.
    origin: Vec<usize>,
    boundary: Boundary,
    ignored: Vec<String>,
}

/// A refined mesh: quads (holes left out) with per-vertex normals.
#[derive(Debug, Clone, Default)]
pub struct QuadMesh {
    pub positions: Vec<V3>,
    /// Unit normals: with `limit`, the limit normals where the smooth rule holds; elsewhere area-weighted
    /// over the refined quads; oriented like the original faces' winding (dP/du × dP/dv of a quad whose
    /// corners follow it).
    pub normals: Vec<V3>,
    pub quads: Vec<[u32; 4]>,
    /// The original face of each quad (for uniform primitive variables).
    pub face_of: Vec<u32>,
}

impl QuadMesh {
    /// The summed area of the quads (each as two triangles).
    pub fn area(&self) -> f64 {
        self.quads
            .iter()
            .map(|q| {
                let [a, b, c, d] = q.map(|i| self.positions[i as usize]);
                ((b - a).cross(c - a).len() + (c - a).cross(d - a).len()) * 0.5
            })
            .sum()
    }
}
/// A face whose limit surface is one bicubic B-spline patch (see [`SubdivMesh::regular_patches`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularPatch {
    /// The face of this level.
    pub face: usize,
    /// The face of the original mesh it descends from.
    pub origin: usize,
    /// Control points, u fastest, for the "b-spline" basis.
    pub cps: [V3; 16],
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Rule {
    Smooth,
    Crease,
    Corner,
}

impl SubdivMesh {
    /// A SubdivisionMesh from the RIB request: scheme, nverts, verts, tags, nargs, intargs, floatargs and
    /// "P" (3 floats a vertex; at least max(verts) + 1 vertices, RISpec 3.2 RiSubdivisionMesh).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        scheme: &str,
        nverts: &[i32],
        verts: &[i32],
        tags: &[&str],
        nargs: &[i32],
        intargs: &[i32],
        floatargs: &[f64],
        p: &[f64],
    ) -> Result<SubdivMesh> {
        if scheme != "catmull-clark" {
            return invalid(format!(
                "SubdivisionMesh: scheme \"{scheme}\" is not supported (only \"catmull-clark\")"
            ));
        }
        if !p.len().is_multiple_of(3) {
            return invalid(format!(
                "SubdivisionMesh P: {} floats is not a multiple of 3",
                p.len()
            ));
        }
        let npts = p.len() / 3;
        let total: i64 = nverts.iter().map(|&n| n as i64).sum();
        if total != verts.len() as i64 {
            return Err(GeomError::Count {
                what: "SubdivisionMesh verts",
                expected: total.max(0) as usize,
                got: verts.len(),
            });
        }
        let mut faces = Faces::with_capacity(nverts.len(), verts.len());
        let mut at = 0;
        for (f, &n) in nverts.iter().enumerate() {
            if n < 3 {
                return invalid(format!(
                    "SubdivisionMesh: face {f} has {n} vertices (at least 3 needed)"
                ));
            }
            let mut fv = Vec::with_capacity(n as usize);
            for &i in &verts[at..at + n as usize] {
                if i < 0 || i as usize >= npts {
                    return Err(GeomError::Index {
                        what: "SubdivisionMesh verts",
                        index: i as i64,
                        len: npts,
                    });
                }
                if fv.contains(&(i as usize)) {
                    return invalid(format!("SubdivisionMesh: face {f} repeats vertex {i}"));
                }
                fv.push(i as usize);
            }
            at += n as usize;
            faces.push(&fv);
        }
        let pos: Vec<V3> = p
            .chunks_exact(3)
            .map(|c| crate::v3(c[0], c[1], c[2]))
            .collect();
        if pos.iter().any(|q| !q.is_finite()) {
            return invalid("SubdivisionMesh P: a value is not finite");
        }
        let nf = faces.len();
        let mut mesh = SubdivMesh {
            faces,
            pos,
            crease: IntMap::default(),
            corner: vec![0.0; npts],
            hole: vec![false; nf],
            origin: (0..nf).collect(),
            boundary: Boundary::None,
            ignored: Vec::new(),
        };
        let topo = Topo::build(&mesh.faces, npts)?;
        mesh.apply_tags(&topo, tags, nargs, intargs, floatargs)?;
        if mesh.boundary == Boundary::None {
            for (f, fv) in mesh.faces.iter().enumerate() {
                if fv.iter().any(|&v| topo.is_boundary_vertex(v)) {
                    mesh.hole[f] = true;
                }
            }
        }
        Ok(mesh)
    }

    fn apply_tags(
        &mut self,
        topo: &Topo,
        tags: &[&str],
        nargs: &[i32],
        intargs: &[i32],
        floatargs: &[f64],
    ) -> Result<()> {
        // RISpec 3.2 RiSubdivisionMesh tags: len(nargs) = 2 · ntags.
        if nargs.len() != 2 * tags.len() {
            return Err(GeomError::Count {
                what: "SubdivisionMesh nargs",
                expected: 2 * tags.len(),
                got: nargs.len(),
            });
        }
        let (mut ii, mut fi) = (0usize, 0usize);
        let npts = self.pos.len();
        for (t, &tag) in tags.iter().enumerate() {
            let (ni, nf) = (nargs[2 * t], nargs[2 * t + 1]);
            if ni < 0 || nf < 0 {
                return invalid(format!(
                    "SubdivisionMesh tag \"{tag}\": negative argument count"
                ));
            }
            let (ni, nf) = (ni as usize, nf as usize);
            if ii + ni > intargs.len() || fi + nf > floatargs.len() {
                return invalid(format!(
                    "SubdivisionMesh tag \"{tag}\": its arguments run past intargs or floatargs"
                ));
            }
            let ints = &intargs[ii..ii + ni];
            let floats = &floatargs[fi..fi + nf];
            ii += ni;
            fi += nf;
            let vertex = |i: i32| -> Result<usize> {
                if i < 0 || i as usize >= npts {
                    Err(GeomError::Index {
                        what: "SubdivisionMesh tag vertex",
                        index: i as i64,
                        len: npts,
                    })
                } else {
                    Ok(i as usize)
                }
            };
            match tag {
                "interpolateboundary" => {
                    self.boundary = match ints.first() {
                        None | Some(1) => Boundary::EdgesAndCorners,
                        Some(0) => Boundary::None,
                        Some(2) => Boundary::EdgesOnly,
                        Some(m) => {
                            return invalid(format!(
                                "SubdivisionMesh interpolateboundary: unknown mode {m}"
                            ))
                        }
                    }
                }
                "crease" => {
                    if ints.len() < 2 || floats.is_empty() {
                        return invalid(
                            "SubdivisionMesh crease: needs at least 2 vertices and 1 sharpness",
                        );
                    }
                    let s = floats[0];
                    if s.is_nan() {
                        return invalid("SubdivisionMesh crease: sharpness is NaN");
                    }
                    for w in ints.windows(2) {
                        let (a, b) = (vertex(w[0])?, vertex(w[1])?);
                        if !topo.index.contains_key(&key(a, b)) {
                            return invalid(format!(
                                "SubdivisionMesh crease: ({a}, {b}) is not an edge of the mesh"
                            ));
                        }
                        if s > 0.0 {
                            let e = self.crease.entry(key(a, b)).or_insert(0.0);
                            *e = e.max(s);
                        }
                    }
                }
                "corner" => {
                    if floats.len() != 1 && floats.len() != ints.len() {
                        return invalid(
                            "SubdivisionMesh corner: needs one sharpness or one per vertex",
                        );
                    }
                    for (k, &i) in ints.iter().enumerate() {
                        let v = vertex(i)?;
                        let s = if floats.len() == 1 {
                            floats[0]
                        } else {
                            floats[k]
                        };
                        if s.is_nan() {
                            return invalid("SubdivisionMesh corner: sharpness is NaN");
                        }
                        self.corner[v] = self.corner[v].max(s.max(0.0));
                    }
                }
                "hole" => {
                    for &f in ints {
                        if f < 0 || f as usize >= self.faces.len() {
                            return Err(GeomError::Index {
                                what: "SubdivisionMesh hole face",
                                index: f as i64,
                                len: self.faces.len(),
                            });
                        }
                        self.hole[f as usize] = true;
                    }
                }
                other => self.ignored.push(other.to_string()),
            }
        }
        Ok(())
    }

    /// The box of the vertices used by faces: every rule is a convex combination, so it holds the limit
    /// surface too. None without faces.
    pub fn bound(&self) -> Option<(V3, V3)> {
        self.faces
            .verts
            .iter()
            .map(|&v| (self.pos[v], self.pos[v]))
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    }

    /// Tags that were skipped as unknown.
    pub fn ignored_tags(&self) -> &[String] {
        &self.ignored
    }
    /// The vertex positions of this level.
    pub fn positions(&self) -> &[V3] {
        &self.pos
    }
    /// The number of faces of this level.
    pub fn nfaces(&self) -> usize {
        self.faces.len()
    }
    /// The vertex indices of face f of this level; None past the last face.
    pub fn face(&self, f: usize) -> Option<&[usize]> {
        (f < self.faces.len()).then(|| self.faces.get(f))
    }
    /// Whether face f is left out of the output.
    pub fn is_hole(&self, f: usize) -> bool {
        self.hole.get(f).copied().unwrap_or(false)
    }
    /// The boundary mode in force.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }

    fn edge_sharpness(&self, topo: &Topo, e: usize) -> f64 {
        if topo.is_boundary_edge(e) {
            f64::INFINITY
        } else {
            self.crease.get(&topo.edges[e]).copied().unwrap_or(0.0)
        }
    }

    fn vertex_sharpness(&self, topo: &Topo, v: usize) -> f64 {
        let c = self.corner[v];
        if self.boundary == Boundary::EdgesAndCorners && topo.vert_faces(v).len() == 1 {
            return f64::INFINITY;
        }
        c
    }

    fn classify(&self, topo: &Topo, v: usize, vs: f64, es: &dyn Fn(usize) -> f64) -> (Rule, usize) {
        let sharp = topo.vert_edges(v).iter().filter(|&&e| es(e) > 0.0).count();
        let interior_ok = topo.vert_faces(v).len() == topo.vert_edges(v).len();
        let rule = if vs > 0.0 || sharp > 2 {
            Rule::Corner
        } else if sharp == 2 {
            Rule::Crease
        } else if interior_ok {
            Rule::Smooth
        } else {
            Rule::Corner
        };
        (rule, sharp)
    }

    /// One level of Catmull–Clark: every face of n vertices becomes n quads; vertex points keep their
    /// indices, then come edge points, then face points.
    pub fn subdivide(&self) -> Result<SubdivMesh> {
        let nv = self.pos.len();
        let topo = Topo::build(&self.faces, nv)?;
        let ne = topo.edges.len();
        let face_pts: Vec<V3> = self
            .faces
            .iter()
            .map(|fv| {
                fv.iter().fold(V3::default(), |a, &i| a + self.pos[i]) * (1.0 / fv.len() as f64)
            })
            .collect();
        let sharp_of: Vec<f64> = (0..ne).map(|e| self.edge_sharpness(&topo, e)).collect();
        let mut out = Vec::with_capacity(nv + ne + face_pts.len());
        // Vertex points.
        for v in 0..nv {
            out.push(self.vertex_point(&topo, v, &face_pts, &sharp_of));
        }
        // Edge points.
        for (e, &(a, b)) in topo.edges.iter().enumerate() {
            let mid = (self.pos[a] + self.pos[b]) * 0.5;
            let s = sharp_of[e];
            let fs = topo.edge_faces(e);
            let p = if fs.len() != 2 || s >= 1.0 {
                mid
            } else {
                let smooth = (self.pos[a] + self.pos[b] + face_pts[fs[0]] + face_pts[fs[1]]) * 0.25;
                if s > 0.0 {
                    smooth + (mid - smooth) * s
                } else {
                    smooth
                }
            };
            out.push(p);
        }
        out.extend_from_slice(&face_pts);
        // Children.
        let nchild = self.faces.verts.len();
        let mut faces = Faces::with_capacity(nchild, 4 * nchild);
        let mut hole = Vec::with_capacity(nchild);
        let mut origin = Vec::with_capacity(nchild);
        for (f, fv) in self.faces.iter().enumerate() {
            let m = fv.len();
            let fp = nv + ne + f;
            let fe = &topo.face_edges[self.faces.start[f]..self.faces.start[f + 1]];
            for k in 0..m {
                let (e_next, e_prev) = (fe[k], fe[(k + m - 1) % m]);
                faces.push(&[fv[k], nv + e_next, fp, nv + e_prev]);
                hole.push(self.hole[f]);
                origin.push(self.origin[f]);
            }
        }
        let mut crease = IntMap::default();
        for (&(a, b), &s) in &self.crease {
            let s1 = s - 1.0;
            if s1 > 0.0 {
                if let Some(&e) = topo.index.get(&(a, b)) {
                    crease.insert(key(a, nv + e), s1);
                    crease.insert(key(b, nv + e), s1);
                }
            }
        }
        let mut corner = vec![0.0; out.len()];
        for (v, c) in self.corner.iter().enumerate() {
            corner[v] = (c - 1.0).max(0.0);
        }
        Ok(SubdivMesh {
            faces,
            pos: out,
            crease,
            corner,
            hole,
            origin,
            boundary: self.boundary,
            ignored: self.ignored.clone(),
        })
    }

    fn vertex_point(&self, topo: &Topo, v: usize, face_pts: &[V3], sharp_of: &[f64]) -> V3 {
        let p = self.pos[v];
        let edges = topo.vert_edges(v);
        if edges.is_empty() {
            return p;
        }
        let other = |e: usize| {
            let (a, b) = topo.edges[e];
            if a == v {
                b
            } else {
                a
            }
        };
        let vs = self.vertex_sharpness(topo, v);
        let (rule, _) = self.classify(topo, v, vs, &|e| sharp_of[e]);
        let (child, _) = self.classify(topo, v, (vs - 1.0).max(0.0), &|e| {
            (sharp_of[e] - 1.0).max(0.0)
        });
        // `cut` is the sharpness an edge must exceed to count as sharp for the rule (0 at this level, 1 for
        // the child level's rule).
        let apply = |r: Rule, cut: f64| -> V3 {
            match r {
                Rule::Corner => p,
                Rule::Crease => {
                    let s: Vec<usize> = edges
                        .iter()
                        .copied()
                        .filter(|&e| sharp_of[e] > cut)
                        .collect();
                    (self.pos[other(s[0])] + p * 6.0 + self.pos[other(s[1])]) * 0.125
                }
                Rule::Smooth => {
                    let n = edges.len() as f64;
                    let es = edges
                        .iter()
                        .fold(V3::default(), |a, &e| a + self.pos[other(e)]);
                    let fs = topo
                        .vert_faces(v)
                        .iter()
                        .fold(V3::default(), |a, &f| a + face_pts[f]);
                    p * ((n - 2.0) / n) + (es + fs) * (1.0 / (n * n))
                }
            }
        };
        let here = apply(rule, 0.0);
        if rule == child || rule == Rule::Smooth {
            return here;
        }
        // A rule that changes at this level: blend by the sharpness that is running out.
        let alpha = if rule == Rule::Corner && vs > 0.0 && vs < 1.0 {
            vs
        } else {
            let s: Vec<f64> = edges
                .iter()
                .map(|&e| sharp_of[e])
                .filter(|&s| s > 0.0)
                .collect();
            (s.iter().sum::<f64>() / s.len().max(1) as f64).min(1.0)
        };
        if alpha >= 1.0 {
            return here;
        }
        let there = apply(child, 1.0);
        here * alpha + there * (1.0 - alpha)
    }
}
