//! 4x4 matrices in RenderMan's convention: points are row vectors, `p' = p · M`, and a concatenated
//! transform applies before the current one (`CTM = T · CTM`, RISpec 3.2 §4.3 "Transformations"). The
//! workspace's one matrix type: the renderer's transformation stack and Blobby's primitives use it.

use crate::{v3, V3};

/// A 4x4 matrix, row-major, applied to row vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct M4(pub [[f64; 4]; 4]);

impl Default for M4 {
    fn default() -> Self {
        M4::IDENTITY
    }
}

/// sin and cos of an angle in degrees, exact (0, ±1) at multiples of 90 (so that Rotate 90 gives an exact matrix).
pub fn sin_cos_deg(deg: f64) -> (f64, f64) {
    let r = deg.rem_euclid(360.0);
    if r == 0.0 {
        (0.0, 1.0)
    } else if r == 90.0 {
        (1.0, 0.0)
    } else if r == 180.0 {
        (0.0, -1.0)
    } else if r == 270.0 {
        (-1.0, 0.0)
    } else {
        let a = deg.to_radians();
        (a.sin(), a.cos())
    }
}

impl M4 {
    pub const IDENTITY: M4 = M4([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);

    /// From RIB's 16 floats, row-major as written.
    pub fn from_rib(m: &[f32; 16]) -> M4 {
        let mut r = [[0.0; 4]; 4];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = m[i * 4 + j] as f64;
            }
        }
        M4(r)
    }

    /// `self · o`: a point goes through `self` first, then `o`.
    pub fn mul(&self, o: &M4) -> M4 {
        let (a, b) = (&self.0, &o.0);
        let mut r = [[0.0; 4]; 4];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j];
            }
        }
        M4(r)
    }

    pub fn translate(d: V3) -> M4 {
        let mut m = M4::IDENTITY;
        m.0[3] = [d.x, d.y, d.z, 1.0];
        m
    }

    pub fn scale(s: V3) -> M4 {
        let mut m = M4::IDENTITY;
        m.0[0][0] = s.x;
        m.0[1][1] = s.y;
        m.0[2][2] = s.z;
        m
    }

    /// Rotation by `deg` degrees about `axis` (RISpec 3.2 RiRotate); exact at multiples of 90 degrees
    /// about a coordinate axis. None for a zero axis.
    pub fn rotate(deg: f64, axis: V3) -> Option<M4> {
        let l = axis.len();
        if !(l > 0.0 && l.is_finite()) {
            return None;
        }
        let k = axis * (1.0 / l);
        let (s, c) = sin_cos_deg(deg);
        let t = 1.0 - c;
        // Column-vector Rodrigues matrix R; RenderMan's row-vector matrix is its transpose.
        let r = [
            [
                t * k.x * k.x + c,
                t * k.x * k.y - s * k.z,
                t * k.x * k.z + s * k.y,
            ],
            [
                t * k.x * k.y + s * k.z,
                t * k.y * k.y + c,
                t * k.y * k.z - s * k.x,
            ],
            [
                t * k.x * k.z - s * k.y,
                t * k.y * k.z + s * k.x,
                t * k.z * k.z + c,
            ],
        ];
        let mut m = M4::IDENTITY;
        for (i, row) in r.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                m.0[j][i] = *x;
            }
        }
        Some(m)
    }

    /// RiPerspective: a perspective transform with `fov` degrees (RISpec 3.2 RiPerspective).
    pub fn perspective(fov: f64) -> M4 {
        let (s, c) = sin_cos_deg(fov / 2.0);
        let cot = c / s;
        M4([
            [cot, 0.0, 0.0, 0.0],
            [0.0, cot, 0.0, 0.0],
            [0.0, 0.0, 1.0, 1.0],
            [0.0, 0.0, -1.0, 0.0],
        ])
    }

    /// Skew (RISpec 3.2 RiSkew): a shear moving points along d2 in proportion to their d1 component,
    /// so that d1 turns by `deg` toward d2. Shear factor cot(α − θ) − cot(α) where α is the angle between the
    /// axes. None when the axes are parallel or the angle is out of range.
    pub fn skew(deg: f64, d1: V3, d2: V3) -> Option<M4> {
        let a = d1.normalize();
        let b = d2.normalize();
        let right = a.cross(b);
        if right.len() < 1e-12 {
            return None;
        }
        let alpha = a.dot(b).clamp(-1.0, 1.0).acos();
        let theta = deg.to_radians();
        if !(theta < alpha && theta > alpha - std::f64::consts::PI) {
            return None;
        }
        // Frame: b, and a⊥ = the part of the plane perpendicular to b.
        let ap = b.cross(right).normalize();
        let s = 1.0 / (alpha - theta).tan() - 1.0 / alpha.tan();
        // p' = p + s · (p · ap) · b
        let mut m = M4::IDENTITY;
        let ap = [ap.x, ap.y, ap.z];
        let bb = [b.x, b.y, b.z];
        for (i, api) in ap.iter().enumerate() {
            for (j, bj) in bb.iter().enumerate() {
                m.0[i][j] += s * api * bj;
            }
        }
        Some(m)
    }

    /// A point through the matrix (with the homogeneous divide).
    pub fn point(&self, p: V3) -> V3 {
        let m = &self.0;
        let x = p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0] + m[3][0];
        let y = p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1] + m[3][1];
        let z = p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2] + m[3][2];
        let w = p.x * m[0][3] + p.y * m[1][3] + p.z * m[2][3] + m[3][3];
        if w == 1.0 {
            v3(x, y, z)
        } else {
            v3(x / w, y / w, z / w)
        }
    }

    /// A direction through the upper 3x3.
    pub fn vector(&self, p: V3) -> V3 {
        let m = &self.0;
        v3(
            p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0],
            p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1],
            p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2],
        )
    }

    /// Determinant of the upper 3x3 (its sign is the handedness of the transform).
    pub fn det3(&self) -> f64 {
        let m = &self.0;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }

    /// The cofactor matrix of the upper 3x3: it maps a normal as `det · M⁻ᵀ` does and is defined for singular
    /// matrices too. Rows are the images of the axis normals.
    pub fn cofactor3(&self) -> [[f64; 3]; 3] {
        let m = &self.0;
        let c = |r0: usize, r1: usize, c0: usize, c1: usize| {
            m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
        };
        // For row vectors, n' = n · cof(M) where cof(M)[i][j] = (-1)^(i+j) minor(i, j).
        [
            [c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)],
            [-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)],
            [c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)],
        ]
    }
}

impl M4 {
    /// Component-wise `(1 − w)·self + w·o` (seed text: values change linearly between knots).
    pub fn lerp(&self, o: &M4, w: f64) -> M4 {
        if w == 0.0 {
            return *self;
        }
        let mut r = self.0;
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x += (o.0[i][j] - *x) * w;
            }
        }
        M4(r)
    }

    /// The general inverse by Gauss-Jordan elimination with partial pivoting; None when singular (a pivot
    /// below 1e-300 or not finite).
    pub fn inverse(&self) -> Option<M4> {
        let mut a = self.0;
        let mut r = M4::IDENTITY.0;
        for c in 0..4 {
            let p = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
            if a[p][c].abs() < 1e-300 || !a[p][c].is_finite() {
                return None;
            }
            a.swap(c, p);
            r.swap(c, p);
            let d = a[c][c];
            for k in 0..4 {
                a[c][k] /= d;
                r[c][k] /= d;
            }
            for i in 0..4 {
                if i != c {
                    let f = a[i][c];
                    if f != 0.0 {
                        for k in 0..4 {
                            a[i][k] -= f * a[c][k];
                            r[i][k] -= f * r[c][k];
                        }
                    }
                }
            }
        }
        Some(M4(r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_90_four_times_is_identity_bit_for_bit() {
        for axis in [v3(1.0, 0.0, 0.0), v3(0.0, 1.0, 0.0), v3(0.0, 0.0, 3.0)] {
            let r = M4::rotate(90.0, axis).unwrap();
            let m = r.mul(&r).mul(&r).mul(&r);
            assert_eq!(m, M4::IDENTITY);
            assert_eq!(M4::rotate(-270.0, axis).unwrap(), r);
        }
        // Not the exact identity through the generic path: the exact branch matters.
        let a = 90f64.to_radians();
        assert_ne!(a.cos(), 0.0);
    }

    #[test]
    fn rotate_z_90_maps_x_to_y() {
        let r = M4::rotate(90.0, v3(0.0, 0.0, 1.0)).unwrap();
        assert_eq!(r.point(v3(1.0, 0.0, 0.0)), v3(0.0, 1.0, 0.0));
    }

    #[test]
    fn skew_turns_the_first_axis_by_the_angle() {
        let m = M4::skew(30.0, v3(0.0, 1.0, 0.0), v3(1.0, 1.0, 0.0)).unwrap();
        let y = m.vector(v3(0.0, 1.0, 0.0)).normalize();
        let ang = y.dot(v3(0.0, 1.0, 0.0)).acos().to_degrees();
        assert!((ang - 30.0).abs() < 1e-9, "{ang}");
        assert!((m.det3() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_inverse_undoes_the_matrix_and_a_singular_one_has_none() {
        let m = M4::rotate(30.0, v3(1.0, 2.0, 3.0))
            .unwrap()
            .mul(&M4::translate(v3(1.0, -2.0, 0.5)))
            .mul(&M4::scale(v3(2.0, 3.0, 0.5)));
        let i = m.inverse().unwrap();
        let p = v3(0.3, -1.2, 4.0);
        assert!((i.point(m.point(p)) - p).len() < 1e-12);
        assert!(M4::scale(v3(1.0, 0.0, 1.0)).inverse().is_none());
        let mut nan = M4::IDENTITY;
        nan.0[0][0] = f64::NAN;
        assert!(nan.inverse().is_none());
    }
}
