//! Procedural (RISpec 3.2 §5.7): the input layer expands a DelayedReadArchive or RunProgram in place when the
//! renderer answers its question (`rib_ast::ExpandProcedural`) with a level of detail: the area of the
//! procedural's bound in raster pixels, from the state of its request. Off screen, in a frame not rendered
//! or inside an object definition it is not expanded.

use super::State;
use crate::math::{v3, V3};
use rib_ast::Span;

impl State {
    /// A bound (object space, xmin xmax ymin ymax zmin zmax) against the frame: its raster area in pixels,
    /// or None when it is off screen (outside the sides or the clipping range).
    fn bound_on_screen(&self, b: &[f32; 6]) -> Option<f64> {
        let cam = self.current_camera();
        let corners: Vec<V3> = (0..8)
            .map(|i| {
                self.ctm.point(v3(
                    f64::from(b[i & 1]),
                    f64::from(b[2 + ((i >> 1) & 1)]),
                    f64::from(b[4 + ((i >> 2) & 1)]),
                ))
            })
            .collect();
        let lo = corners.iter().fold(corners[0], |a, &c| a.min(c));
        let hi = corners.iter().fold(corners[0], |a, &c| a.max(c));
        if hi.z < cam.near || lo.z > cam.far || cam.box_outside_sides(lo, hi) {
            return None;
        }
        // Area of the projected corners' box, clamped to the frame; the whole frame when the bound reaches
        // behind the eye.
        let (w, h) = (f64::from(self.options.xres), f64::from(self.options.yres));
        if lo.z <= cam.near.max(1e-9) {
            return Some(w * h);
        }
        let r: Vec<(f64, f64)> = corners.iter().map(|&c| cam.raster(c)).collect();
        let x0 = r
            .iter()
            .map(|p| p.0)
            .fold(f64::INFINITY, f64::min)
            .clamp(0.0, w);
        let x1 = r
            .iter()
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max)
            .clamp(0.0, w);
        let y0 = r
            .iter()
            .map(|p| p.1)
            .fold(f64::INFINITY, f64::min)
            .clamp(0.0, h);
        let y1 = r
            .iter()
            .map(|p| p.1)
            .fold(f64::NEG_INFINITY, f64::max)
            .clamp(0.0, h);
        Some((x1 - x0) * (y1 - y0))
    }

    /// A Procedural request: the warnings the renderer gives about it (its expansion is the input layer's,
    /// through [`State::procedural_detail`]).
    pub(super) fn procedural(&mut self, x: &rib_ast::Procedural, span: Span) {
        if !self.active {
            return;
        }
        if self.recording.is_some() {
            self.warn(
                "procedural in object",
                span,
                "Procedural inside ObjectBegin/ObjectEnd is not expanded: skipped",
            );
            return;
        }
        if self.bound_on_screen(&x.bound).is_none() {
            return;
        }
        match x.subdivfunc.as_bytes() {
            b"DelayedReadArchive" if x.args.is_empty() => self.warn(
                "DelayedReadArchive args",
                span,
                "Procedural \"DelayedReadArchive\" without a file name: skipped",
            ),
            b"RunProgram" if x.args.is_empty() => self.warn(
                "RunProgram args",
                span,
                "Procedural \"RunProgram\" without a program: skipped",
            ),
            _ => {}
        }
    }

    /// The level of detail to expand a procedural at, where it stands: the raster area of its bound, or None
    /// when it is off screen, in a frame not rendered, inside ObjectBegin, or a DelayedReadArchive or
    /// RunProgram without its first argument (each warned of at its request).
    pub(crate) fn procedural_detail(&self, x: &rib_ast::Procedural) -> Option<f64> {
        if !self.active || self.recording.is_some() {
            return None;
        }
        let detail = self.bound_on_screen(&x.bound)?;
        match x.subdivfunc.as_bytes() {
            b"DelayedReadArchive" | b"RunProgram" if x.args.is_empty() => None,
            _ => Some(detail),
        }
    }
}
