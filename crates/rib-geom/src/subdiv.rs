//! SubdivisionMesh "catmull-clark" with the tags interpolateboundary, crease, corner and hole.
//!
//! RIB-FACTS §5.2 "SubdivisionMesh tags": nargs holds (#ints, #floats) per tag, consumed in order.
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

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::error::invalid;
use crate::{GeomError, Result, V3};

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

/// A multiply-rotate hasher for integer keys (edge tables are the hot path of refinement).
#[derive(Default)]
struct IntHasher(u64);

impl Hasher for IntHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

type IntMap<K, V> = HashMap<K, V, BuildHasherDefault<IntHasher>>;

/// Faces as one flat vertex list with offsets.
#[derive(Debug, Clone, Default, PartialEq)]
struct Faces {
    verts: Vec<usize>,
    start: Vec<usize>,
}

impl Faces {
    fn with_capacity(nf: usize, nverts: usize) -> Faces {
        let mut start = Vec::with_capacity(nf + 1);
        start.push(0);
        Faces {
            verts: Vec::with_capacity(nverts),
            start,
        }
    }
    fn push(&mut self, f: &[usize]) {
        self.verts.extend_from_slice(f);
        self.start.push(self.verts.len());
    }
    fn len(&self) -> usize {
        self.start.len() - 1
    }
    fn get(&self, f: usize) -> &[usize] {
        &self.verts[self.start[f]..self.start[f + 1]]
    }
    fn iter(&self) -> impl Iterator<Item = &[usize]> + Clone + '_ {
        self.start.windows(2).map(|w| &self.verts[w[0]..w[1]])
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

fn key(a: usize, b: usize) -> (usize, usize) {
    if a < b {
        (a, b)
    } else {
        (b, a)
    }
}

/// The edges of a level: endpoints, faces on each side, each face corner's edge, and the edges and faces
/// at each vertex (as offset tables).
struct Topo {
    edges: Vec<(usize, usize)>,
    edge_faces: Vec<[usize; 2]>,
    edge_nf: Vec<u8>,
    /// Parallel to the faces' flat vertex list: the edge from corner k to corner k + 1.
    face_edges: Vec<usize>,
    index: IntMap<(usize, usize), usize>,
    ve_start: Vec<usize>,
    ve: Vec<usize>,
    vf_start: Vec<usize>,
    vf: Vec<usize>,
}

/// Offset tables of the items per owner.
fn offsets(
    nv: usize,
    pairs: impl Iterator<Item = (usize, usize)> + Clone,
) -> (Vec<usize>, Vec<usize>) {
    let mut start = vec![0usize; nv + 1];
    for (v, _) in pairs.clone() {
        start[v + 1] += 1;
    }
    for i in 0..nv {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut out = vec![0; start[nv]];
    for (v, x) in pairs {
        out[fill[v]] = x;
        fill[v] += 1;
    }
    (start, out)
}

impl Topo {
    fn build(faces: &Faces, nv: usize) -> Result<Topo> {
        let mut index: IntMap<(usize, usize), usize> = IntMap::default();
        index.reserve(faces.verts.len());
        let mut edges = Vec::with_capacity(faces.verts.len() / 2 + 4);
        let mut edge_faces: Vec<[usize; 2]> = Vec::with_capacity(edges.capacity());
        let mut edge_nf: Vec<u8> = Vec::with_capacity(edges.capacity());
        let mut face_edges = Vec::with_capacity(faces.verts.len());
        for (f, fv) in faces.iter().enumerate() {
            for (k, &a) in fv.iter().enumerate() {
                let b = fv[(k + 1) % fv.len()];
                let e = *index.entry(key(a, b)).or_insert_with(|| {
                    edges.push(key(a, b));
                    edge_faces.push([usize::MAX; 2]);
                    edge_nf.push(0);
                    edges.len() - 1
                });
                if edge_nf[e] >= 2 {
                    return invalid(format!(
                        "SubdivisionMesh: edge ({a}, {b}) is shared by more than two faces"
                    ));
                }
                edge_faces[e][edge_nf[e] as usize] = f;
                edge_nf[e] += 1;
                face_edges.push(e);
            }
        }
        let (ve_start, ve) = offsets(
            nv,
            edges
                .iter()
                .enumerate()
                .flat_map(|(e, &(a, b))| [(a, e), (b, e)]),
        );
        let (vf_start, vf) = offsets(
            nv,
            faces
                .iter()
                .enumerate()
                .flat_map(|(f, fv)| fv.iter().map(move |&v| (v, f))),
        );
        Ok(Topo {
            edges,
            edge_faces,
            edge_nf,
            face_edges,
            index,
            ve_start,
            ve,
            vf_start,
            vf,
        })
    }

    fn edge_faces(&self, e: usize) -> &[usize] {
        &self.edge_faces[e][..self.edge_nf[e] as usize]
    }

    fn vert_edges(&self, v: usize) -> &[usize] {
        &self.ve[self.ve_start[v]..self.ve_start[v + 1]]
    }

    fn vert_faces(&self, v: usize) -> &[usize] {
        &self.vf[self.vf_start[v]..self.vf_start[v + 1]]
    }

    fn is_boundary_edge(&self, e: usize) -> bool {
        self.edge_nf[e] < 2
    }

    fn is_boundary_vertex(&self, v: usize) -> bool {
        self.vert_edges(v).iter().any(|&e| self.is_boundary_edge(e))
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Rule {
    Smooth,
    Crease,
    Corner,
}

impl SubdivMesh {
    /// A SubdivisionMesh from the RIB request: scheme, nverts, verts, tags, nargs, intargs, floatargs and
    /// "P" (3 floats a vertex; at least max(verts) + 1 vertices, RIB-FACTS §5.2).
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
        // RIB-FACTS §5.2 "SubdivisionMesh tags": len(nargs) = 2 · ntags.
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

    /// The limit positions of this level's vertices (Catmull–Clark limit masks): smooth
    /// (n²·v + 4·Σ edge neighbours + Σ diagonal neighbours) / (n(n + 5)), crease (a + 4v + b)/6, corner v.
    /// A mesh with non-quad faces, or with finite sharpness left, is refined first (vertex indices are
    /// kept by [`SubdivMesh::subdivide`]), so the result has one point per vertex of `self`.
    pub fn limit_points(&self) -> Result<Vec<V3>> {
        let m = self.limit_ready()?;
        let topo = Topo::build(&m.faces, m.pos.len())?;
        let sharp_of: Vec<f64> = (0..topo.edges.len())
            .map(|e| m.edge_sharpness(&topo, e))
            .collect();
        let mut out = Vec::with_capacity(self.pos.len());
        for v in 0..self.pos.len() {
            let p = m.pos[v];
            let edges = topo.vert_edges(v);
            if edges.is_empty() {
                out.push(p);
                continue;
            }
            let other = |e: usize| {
                let (a, b) = topo.edges[e];
                if a == v {
                    b
                } else {
                    a
                }
            };
            let vs = m.vertex_sharpness(&topo, v);
            let (rule, _) = m.classify(&topo, v, vs, &|e| sharp_of[e]);
            out.push(match rule {
                Rule::Corner => p,
                Rule::Crease => {
                    let s: Vec<usize> = edges
                        .iter()
                        .copied()
                        .filter(|&e| sharp_of[e] > 0.0)
                        .collect();
                    (m.pos[other(s[0])] + p * 4.0 + m.pos[other(s[1])]) * (1.0 / 6.0)
                }
                Rule::Smooth => {
                    let n = edges.len() as f64;
                    let es = edges
                        .iter()
                        .fold(V3::default(), |a, &e| a + m.pos[other(e)]);
                    let ds = topo.vert_faces(v).iter().fold(V3::default(), |a, &f| {
                        let fv = m.faces.get(f);
                        let k = fv.iter().position(|&x| x == v).unwrap_or(0);
                        a + m.pos[fv[(k + 2) % 4]]
                    });
                    (p * (n * n) + es * 4.0 + ds) * (1.0 / (n * (n + 5.0)))
                }
            });
        }
        Ok(out)
    }

    /// `self` refined until every face is a quad and no finite sharpness is left (sharpness still left
    /// after 12 levels counts as infinite). Vertex indices are kept.
    fn limit_ready(&self) -> Result<SubdivMesh> {
        let mut m = self.clone();
        let mut guard = 0;
        while m.faces.iter().any(|f| f.len() != 4)
            || m.corner
                .iter()
                .chain(m.crease.values())
                .any(|&s| s > 0.0 && s.is_finite())
        {
            if guard >= 12 {
                m.corner
                    .iter_mut()
                    .filter(|s| **s > 0.0)
                    .for_each(|s| *s = f64::INFINITY);
                m.crease.values_mut().for_each(|s| *s = f64::INFINITY);
                break;
            }
            m = m.subdivide()?;
            guard += 1;
        }
        Ok(m)
    }

    /// Unit limit normals of this level's vertices where the smooth rule holds: the cross product of the
    /// Catmull–Clark limit tangents t₁ = Σ Aₙ cos(2πi/n) eᵢ + (cos(2πi/n) + cos(2π(i+1)/n)) fᵢ and t₂ (the
    /// same with sin), Aₙ = 1 + cos(2π/n) + cos(π/n)·√(2(9 + cos(2π/n))) (Halstead, Kass and DeRose 1993),
    /// eᵢ and fᵢ the edge and diagonal neighbours in order around the vertex; oriented like the faces'
    /// winding. None at crease, corner and boundary vertices, or where the faces around a vertex are not
    /// wound consistently. Refines first as [`SubdivMesh::limit_points`] does.
    pub fn limit_normals(&self) -> Result<Vec<Option<V3>>> {
        let m = self.limit_ready()?;
        let topo = Topo::build(&m.faces, m.pos.len())?;
        let sharp_of: Vec<f64> = (0..topo.edges.len())
            .map(|e| m.edge_sharpness(&topo, e))
            .collect();
        let mut out = Vec::with_capacity(self.pos.len());
        for v in 0..self.pos.len() {
            let vs = m.vertex_sharpness(&topo, v);
            let (rule, _) = m.classify(&topo, v, vs, &|e| sharp_of[e]);
            out.push(if rule == Rule::Smooth {
                m.smooth_limit_normal(&topo, v)
            } else {
                None
            });
        }
        Ok(out)
    }

    fn smooth_limit_normal(&self, topo: &Topo, v: usize) -> Option<V3> {
        let faces = topo.vert_faces(v);
        let n = faces.len();
        if n < 3 {
            return None;
        }
        // (next, diagonal, previous) of v in each face.
        let corners: Vec<(usize, usize, usize)> = faces
            .iter()
            .map(|&f| {
                let fv = self.faces.get(f);
                let k = fv.iter().position(|&x| x == v).unwrap_or(0);
                (fv[(k + 1) % 4], fv[(k + 2) % 4], fv[(k + 3) % 4])
            })
            .collect();
        let mut order = Vec::with_capacity(n);
        let mut at = 0;
        for _ in 0..n {
            order.push(at);
            let prev = corners[at].2;
            at = corners.iter().position(|c| c.0 == prev)?;
        }
        let mut seen = order.clone();
        seen.sort_unstable();
        seen.dedup();
        if at != 0 || seen.len() != n {
            return None;
        }
        let nf = n as f64;
        let c1 = (std::f64::consts::TAU / nf).cos();
        let an = 1.0 + c1 + (std::f64::consts::PI / nf).cos() * (2.0 * (9.0 + c1)).sqrt();
        let (mut t1, mut t2, mut wind) = (V3::default(), V3::default(), V3::default());
        for (i, &fi) in order.iter().enumerate() {
            let (e, d, prev) = corners[fi];
            let a0 = std::f64::consts::TAU * i as f64 / nf;
            let a1 = std::f64::consts::TAU * (i + 1) as f64 / nf;
            let (pe, pd) = (self.pos[e], self.pos[d]);
            t1 = t1 + pe * (an * a0.cos()) + pd * (a0.cos() + a1.cos());
            t2 = t2 + pe * (an * a0.sin()) + pd * (a0.sin() + a1.sin());
            wind = wind + (pd - self.pos[v]).cross(self.pos[prev] - pe);
        }
        let nrm = t1.cross(t2);
        let nrm = if nrm.dot(wind) < 0.0 { -nrm } else { nrm };
        let u = nrm.normalize();
        (u != V3::default()).then_some(u)
    }

    /// The faces whose limit surface is exactly one uniform bicubic B-spline patch (RENDER-NOTES T2:
    /// regular faces become bicubic B-spline patches): quads that are not holes whose four vertices each
    /// have four quads and four edges around them, none of those edges sharp and no corner tag. The 16
    /// control points are the face's 1-ring, u along corner 0 → 1 and v along corner 0 → 3, u fastest, for
    /// the "b-spline" basis ([`crate::basis_named`]) over [0, 1]². Refining first makes more faces regular.
    pub fn regular_patches(&self) -> Result<Vec<RegularPatch>> {
        let topo = Topo::build(&self.faces, self.pos.len())?;
        let sharp_of: Vec<f64> = (0..topo.edges.len())
            .map(|e| self.edge_sharpness(&topo, e))
            .collect();
        let regular = |v: usize| {
            topo.vert_faces(v).len() == 4
                && topo.vert_edges(v).len() == 4
                && topo
                    .vert_faces(v)
                    .iter()
                    .all(|&f| self.faces.get(f).len() == 4)
                && topo.vert_edges(v).iter().all(|&e| sharp_of[e] == 0.0)
                && self.vertex_sharpness(&topo, v) == 0.0
        };
        let mut out = Vec::new();
        for (f, fv) in self.faces.iter().enumerate() {
            if self.hole[f] || fv.len() != 4 || !fv.iter().all(|&v| regular(v)) {
                continue;
            }
            if let Some(cps) = self.one_ring(&topo, f) {
                out.push(RegularPatch {
                    face: f,
                    origin: self.origin[f],
                    cps,
                });
            }
        }
        Ok(out)
    }

    /// The 4 × 4 control points around regular quad f (row = v, column = u), or None if the faces around
    /// its corners do not close up consistently.
    fn one_ring(&self, topo: &Topo, f: usize) -> Option<[V3; 16]> {
        let fv = self.faces.get(f);
        // Grid cells (row, column) of the face's corners, and the ring of faces at each corner.
        const G: [(i32, i32); 4] = [(1, 1), (1, 2), (2, 2), (2, 1)];
        let mut grid: [Option<usize>; 16] = [None; 16];
        let mut put = |rc: (i32, i32), v: usize| -> bool {
            let i = (rc.0 * 4 + rc.1) as usize;
            match grid[i] {
                Some(w) => w == v,
                None => {
                    grid[i] = Some(v);
                    true
                }
            }
        };
        for k in 0..4 {
            let v = fv[k];
            let g = G[k];
            let (gn, gp) = (G[(k + 1) % 4], G[(k + 3) % 4]);
            let n = (gn.0 - g.0, gn.1 - g.1);
            let p = (gp.0 - g.0, gp.1 - g.1);
            let corner = |face: usize| {
                let q = self.faces.get(face);
                let i = q.iter().position(|&x| x == v)?;
                Some((q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4]))
            };
            // Walk from f across its edge (v, prev), then on around v.
            let ring = topo.vert_faces(v);
            let step = |from: (usize, usize, usize)| {
                ring.iter()
                    .copied()
                    .find(|&x| corner(x).map(|c| c.0) == Some(from.2))
            };
            let c0 = corner(f)?;
            let f1 = step(c0)?;
            let c1 = corner(f1)?;
            let f2 = step(c1)?;
            let c2 = corner(f2)?;
            let f3 = step(c2)?;
            let c3 = corner(f3)?;
            if c3.2 != c0.0 {
                return None;
            }
            let at = |a: i32, b: i32| (g.0 + a * n.0 + b * p.0, g.1 + a * n.1 + b * p.1);
            let ok = put(g, v)
                && put(at(1, 0), c0.0)
                && put(at(1, 1), c0.1)
                && put(at(0, 1), c0.2)
                && put(at(-1, 1), c1.1)
                && put(at(-1, 0), c1.2)
                && put(at(-1, -1), c2.1)
                && put(at(0, -1), c2.2)
                && put(at(1, -1), c3.1);
            if !ok {
                return None;
            }
        }
        let mut cps = [V3::default(); 16];
        for (i, g) in grid.iter().enumerate() {
            cps[i] = self.pos[(*g)?];
        }
        Some(cps)
    }

    /// The levels [`SubdivMesh::to_quads`] refines for `levels` (at least one when a face is not a quad).
    fn effective_levels(&self, levels: usize) -> usize {
        if self.faces.iter().any(|f| f.len() != 4) {
            levels.max(1)
        } else {
            levels
        }
    }

    /// Checks per-vertex data of `width` floats each: a whole number of values, at least max(verts) + 1 of
    /// them (RIB-FACTS §5.2) and at most one per control vertex.
    fn check_data(&self, data: &[f64], width: usize, what: &'static str) -> Result<()> {
        let used = self.faces.verts.iter().max().map_or(0, |&m| m + 1);
        if width == 0
            || !data.len().is_multiple_of(width)
            || data.len() < width * used
            || data.len() > width * self.pos.len()
        {
            return Err(GeomError::Count {
                what,
                expected: width * used,
                got: data.len(),
            });
        }
        Ok(())
    }

    /// Refines "vertex" primitive variables (`width` floats per control vertex) by the same rules as "P":
    /// the values at the vertices of [`SubdivMesh::to_quads`]`(levels, limit)`, `width` floats each.
    /// `data` holds between max(verts) + 1 (RIB-FACTS §5.2) and all the control vertices' values.
    pub fn refine_vertex_data(
        &self,
        levels: usize,
        limit: bool,
        data: &[f64],
        width: usize,
    ) -> Result<Vec<f64>> {
        let n = self.pos.len();
        self.check_data(data, width, "SubdivisionMesh vertex data")?;
        let levels = self.effective_levels(levels);
        let mut out: Vec<f64> = Vec::new();
        let mut nout = 0;
        for c in (0..width).step_by(3) {
            let mut m = self.clone();
            m.pos = (0..n)
                .map(|v| {
                    let at = |k: usize| {
                        if c + k < width {
                            data.get(v * width + c + k).copied().unwrap_or(0.0)
                        } else {
                            0.0
                        }
                    };
                    crate::v3(at(0), at(1), at(2))
                })
                .collect();
            for _ in 0..levels {
                m = m.subdivide()?;
            }
            let vals = if limit { m.limit_points()? } else { m.pos };
            if out.is_empty() {
                nout = vals.len();
                out = vec![0.0; nout * width];
            }
            for (v, q) in vals.iter().enumerate() {
                for (k, x) in q.to_array().iter().enumerate().take(width - c) {
                    out[v * width + c + k] = *x;
                }
            }
        }
        debug_assert_eq!(out.len(), nout * width);
        Ok(out)
    }

    /// Refines "varying" primitive variables (`width` floats per control vertex) linearly, our choice: a
    /// vertex keeps its value, an edge point takes the mean of its ends, a face point the mean of its
    /// corners. Values at the vertices of [`SubdivMesh::to_quads`] (`levels`), `width` floats each.
    pub fn refine_varying_data(
        &self,
        levels: usize,
        data: &[f64],
        width: usize,
    ) -> Result<Vec<f64>> {
        let n = self.pos.len();
        self.check_data(data, width, "SubdivisionMesh varying data")?;
        let mut vals = data.to_vec();
        vals.resize(width * n, 0.0);
        let mut m = self.clone();
        for _ in 0..self.effective_levels(levels) {
            let topo = Topo::build(&m.faces, m.pos.len())?;
            let mut next =
                Vec::with_capacity(vals.len() + width * (topo.edges.len() + m.faces.len()));
            next.extend_from_slice(&vals);
            for &(a, b) in &topo.edges {
                for k in 0..width {
                    next.push(0.5 * (vals[a * width + k] + vals[b * width + k]));
                }
            }
            for fv in m.faces.iter() {
                for k in 0..width {
                    next.push(
                        fv.iter().map(|&v| vals[v * width + k]).sum::<f64>() / fv.len() as f64,
                    );
                }
            }
            vals = next;
            m = m.subdivide()?;
        }
        Ok(vals)
    }

    /// Refines "facevarying" primitive variables (`width` floats per face corner, Σnverts corners face by
    /// face) linearly within each face, our choice (no smoothing across faces). Returns 4 corners per quad
    /// of [`SubdivMesh::to_quads`] (`levels`), in its order, `width` floats each.
    pub fn refine_facevarying_data(
        &self,
        levels: usize,
        data: &[f64],
        width: usize,
    ) -> Result<Vec<f64>> {
        let corners = self.faces.verts.len();
        if width == 0 || data.len() != width * corners {
            return Err(GeomError::Count {
                what: "SubdivisionMesh facevarying data",
                expected: width * corners,
                got: data.len(),
            });
        }
        let mut vals = data.to_vec();
        let mut faces = self.faces.clone();
        let mut hole = self.hole.clone();
        let mean = |xs: &[f64], idx: &[usize], k: usize| {
            idx.iter().map(|&i| xs[i * width + k]).sum::<f64>() / idx.len() as f64
        };
        for _ in 0..self.effective_levels(levels) {
            let mut next = Vec::with_capacity(4 * width * faces.verts.len());
            let mut nf = Faces::with_capacity(faces.verts.len(), 4 * faces.verts.len());
            let mut nh = Vec::with_capacity(faces.verts.len());
            for (f, &hf) in hole.iter().enumerate() {
                let (s0, m) = (faces.start[f], faces.get(f).len());
                let all: Vec<usize> = (s0..s0 + m).collect();
                for k in 0..m {
                    let (c, nx, pv) = (s0 + k, s0 + (k + 1) % m, s0 + (k + m - 1) % m);
                    for j in 0..width {
                        next.push(vals[c * width + j]);
                    }
                    for j in 0..width {
                        next.push(mean(&vals, &[c, nx], j));
                    }
                    for j in 0..width {
                        next.push(mean(&vals, &all, j));
                    }
                    for j in 0..width {
                        next.push(mean(&vals, &[pv, c], j));
                    }
                    nf.push(&[0, 0, 0, 0]);
                    nh.push(hf);
                }
            }
            vals = next;
            faces = nf;
            hole = nh;
        }
        let mut out = Vec::new();
        for (f, &hf) in hole.iter().enumerate() {
            if !hf {
                let s0 = faces.start[f];
                out.extend_from_slice(&vals[s0 * width..(s0 + 4) * width]);
            }
        }
        Ok(out)
    }

    /// Refines `levels` times (at least once when a face is not a quad) and returns the quads that are
    /// not holes. With `limit`, vertices are moved to their limit positions and take limit normals where
    /// [`SubdivMesh::limit_normals`] has one.
    pub fn to_quads(&self, levels: usize, limit: bool) -> Result<QuadMesh> {
        let mut m = self.clone();
        let levels = if m.faces.iter().any(|f| f.len() != 4) {
            levels.max(1)
        } else {
            levels
        };
        for _ in 0..levels {
            m = m.subdivide()?;
        }
        let positions = if limit {
            m.limit_points()?
        } else {
            m.pos.clone()
        };
        let mut quads = Vec::new();
        let mut face_of = Vec::new();
        for (f, fv) in m.faces.iter().enumerate() {
            if !m.hole[f] {
                quads.push([fv[0] as u32, fv[1] as u32, fv[2] as u32, fv[3] as u32]);
                face_of.push(m.origin[f] as u32);
            }
        }
        let mut normals = vec![V3::default(); positions.len()];
        for q in &quads {
            let [a, b, c, d] = q.map(|i| positions[i as usize]);
            let n = (c - a).cross(d - b);
            for &i in q {
                normals[i as usize] = normals[i as usize] + n;
            }
        }
        let mut normals: Vec<V3> = normals.into_iter().map(V3::normalize).collect();
        if limit {
            for (n, l) in normals.iter_mut().zip(m.limit_normals()?) {
                if let Some(l) = l {
                    *n = l;
                }
            }
        }
        Ok(QuadMesh {
            positions,
            normals,
            quads,
            face_of,
        })
    }
}
