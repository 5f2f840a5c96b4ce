//! The limit surface of a subdivision mesh (positions, normals, regular faces as bicubic B-spline patches),
//! primitive variables refined with it, and the refined quads the renderer draws.

use super::topo::{Faces, Topo};
use super::{QuadMesh, RegularPatch, Rule, SubdivMesh};
use crate::{GeomError, Result, V3};

impl SubdivMesh {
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

    /// The faces whose limit surface is exactly one uniform bicubic B-spline patch (Stam 1998:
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
    /// them (RISpec 3.2 RiSubdivisionMesh) and at most one per control vertex.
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
    /// `data` holds between max(verts) + 1 (RISpec 3.2 RiSubdivisionMesh) and all the control vertices' values.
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
