//! The topology of one subdivision level: faces as one flat vertex list, the edges with the faces on each
//! side, and the edges and faces at each vertex, with the integer hasher of its edge tables.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::error::invalid;
use crate::Result;

/// A multiply-rotate hasher for integer keys (edge tables are the hot path of refinement).
#[derive(Default)]
pub(super) struct IntHasher(u64);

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

pub(super) type IntMap<K, V> = HashMap<K, V, BuildHasherDefault<IntHasher>>;

/// Faces as one flat vertex list with offsets.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Faces {
    pub(super) verts: Vec<usize>,
    pub(super) start: Vec<usize>,
}

impl Faces {
    pub(super) fn with_capacity(nf: usize, nverts: usize) -> Faces {
        let mut start = Vec::with_capacity(nf + 1);
        start.push(0);
        Faces {
            verts: Vec::with_capacity(nverts),
            start,
        }
    }
    pub(super) fn push(&mut self, f: &[usize]) {
        self.verts.extend_from_slice(f);
        self.start.push(self.verts.len());
    }
    pub(super) fn len(&self) -> usize {
        self.start.len() - 1
    }
    pub(super) fn get(&self, f: usize) -> &[usize] {
        &self.verts[self.start[f]..self.start[f + 1]]
    }
    pub(super) fn iter(&self) -> impl Iterator<Item = &[usize]> + Clone + '_ {
        self.start.windows(2).map(|w| &self.verts[w[0]..w[1]])
    }
}

pub(super) fn key(a: usize, b: usize) -> (usize, usize) {
    if a < b {
        (a, b)
    } else {
        (b, a)
    }
}

/// The edges of a level: endpoints, faces on each side, each face corner's edge, and the edges and faces
/// at each vertex (as offset tables).
pub(super) struct Topo {
    pub(super) edges: Vec<(usize, usize)>,
    pub(super) edge_faces: Vec<[usize; 2]>,
    pub(super) edge_nf: Vec<u8>,
    /// Parallel to the faces' flat vertex list: the edge from corner k to corner k + 1.
    pub(super) face_edges: Vec<usize>,
    pub(super) index: IntMap<(usize, usize), usize>,
    pub(super) ve_start: Vec<usize>,
    pub(super) ve: Vec<usize>,
    pub(super) vf_start: Vec<usize>,
    pub(super) vf: Vec<usize>,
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
    pub(super) fn build(faces: &Faces, nv: usize) -> Result<Topo> {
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

    pub(super) fn edge_faces(&self, e: usize) -> &[usize] {
        &self.edge_faces[e][..self.edge_nf[e] as usize]
    }

    pub(super) fn vert_edges(&self, v: usize) -> &[usize] {
        &self.ve[self.ve_start[v]..self.ve_start[v + 1]]
    }

    pub(super) fn vert_faces(&self, v: usize) -> &[usize] {
        &self.vf[self.vf_start[v]..self.vf_start[v + 1]]
    }

    pub(super) fn is_boundary_edge(&self, e: usize) -> bool {
        self.edge_nf[e] < 2
    }

    pub(super) fn is_boundary_vertex(&self, v: usize) -> bool {
        self.vert_edges(v).iter().any(|&e| self.is_boundary_edge(e))
    }
}
