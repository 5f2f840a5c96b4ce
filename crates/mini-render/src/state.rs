//! The renderer's graphics state (graphics-state.txt; RIB-FACTS §7 defaults): options frozen at WorldBegin,
//! the attribute and transform stacks, the current shaders and lights. It reads typed requests after the
//! validator has seen them and asks the validator for declarations and color samples.

use crate::camera::{Camera, Lens, Projection};
use crate::dice::{Primitive, Vars};
use crate::film::{Channels, Exposure, Film, Quantize};
use crate::filter::{Filter, Kind};
use crate::lights::{Base, Light, LightKeys, LightParams};
use crate::math::{keys_at, v3, Rgb, M4, V3};
use crate::shaders::{ShaderParams, Surface, Volume};
use crate::shapes;
use crate::shapes::patch::{self, Basis};
use ri_validate::Validator;
use rib_ast::{BasisValue, Handle, ParamList, Request, Span};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;

mod geometry;
pub mod more;

/// PixelSamples above this a direction are clamped to it.
pub const MAX_SAMPLES: u32 = 64;

/// Options (RIB-FACTS §7.1 defaults).
#[derive(Clone, Debug)]
pub struct Options {
    pub xres: u32,
    pub yres: u32,
    pub pixel_aspect: f64,
    pub frame_aspect: Option<f64>,
    pub screen: Option<[f64; 4]>,
    pub crop: [f64; 4],
    pub projection: Projection,
    pub near: f64,
    pub far: f64,
    pub samples: (u32, u32),
    pub filter: Filter,
    pub film: Film,
    pub displays: Vec<Display>,
    pub jitter: bool,
    pub eyesplits: u32,
    /// The ColorSamples n×3 matrix to RGB, when not RGB.
    pub nrgb: Option<Vec<f64>>,
    /// Shutter open and close (RIB-FACTS §7.1: 0 0, no motion blur).
    pub shutter: (f64, f64),
    /// DepthOfField with a finite fstop; None: a pinhole.
    pub lens: Option<Lens>,
    /// A test setting, `Option "mini-render" "integer lenshalf" [1]`: lens samples on the half x ≥ 0 of the
    /// aperture only, so the parallax of layers in front of and behind the focal plane shows (RENDER-NOTES
    /// §4.25 (b)).
    pub lens_half: bool,
    /// The sampling seed (`Settings::seed`; 0 for the usual pattern).
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 0,
            xres: 640,
            yres: 480,
            pixel_aspect: 1.0,
            frame_aspect: None,
            screen: None,
            crop: [0.0, 1.0, 0.0, 1.0],
            projection: Projection::Orthographic,
            // RI_EPSILON and RI_INFINITY (RIB-FACTS §6.1).
            near: 1e-10,
            far: 1e38,
            samples: (2, 2),
            filter: Filter::default(),
            film: Film::default(),
            displays: Vec::new(),
            jitter: true,
            // Aqsis and Pixie's default (RENDER-NOTES §1.8).
            eyesplits: 10,
            nrgb: None,
            shutter: (0.0, 0.0),
            lens: None,
            lens_half: false,
        }
    }
}

/// One Display request (a `+` name adds an output; a plain name replaces the list).
#[derive(Clone, Debug, PartialEq)]
pub struct Display {
    pub name: String,
    pub ty: String,
    pub channels: Channels,
    /// The display's own "quantize" [zero one min max] and "dither" (RIB-FACTS §6.1), over Quantize.
    pub quantize: Option<Quantize>,
    pub span: Span,
}

/// Attributes (RIB-FACTS §7.2 defaults).
#[derive(Clone, Debug)]
pub struct Attributes {
    pub color: Rgb,
    pub opacity: Rgb,
    pub surface: Surface,
    pub atmosphere: Option<Volume>,
    pub shading_rate: f64,
    /// ShadingInterpolation "smooth".
    pub smooth: bool,
    pub sides: u32,
    /// Orientation "outside" (left-handed); ReverseOrientation toggles it.
    pub outside: bool,
    pub matte: bool,
    /// Indices of the lights on, sorted.
    pub lights: Arc<[usize]>,
    /// TextureCoordinates at the four corners.
    pub st: [[f64; 2]; 4],
    /// The Basis matrices (u, v); the steps are the validator's (`basis_steps`).
    pub basis: Arc<[Basis; 2]>,
    /// TrimCurve: the trim loops applied to later NuPatches (an attribute, RIB-FACTS §3 TrimCurve row).
    pub trim: Option<Arc<rib_geom::nurbs::TrimLoops>>,
    /// Color and Opacity given in a motion block: (time, value) keys, linearly between them (seed text);
    /// `color` and `opacity` hold the first.
    pub color_keys: Option<Arc<[(f64, Rgb)]>>,
    pub opacity_keys: Option<Arc<[(f64, Rgb)]>>,
    /// Surface and Atmosphere given in a motion block, every key naming the same shader: (time, shader) keys,
    /// their parameters linearly between them (graphics-state.txt "Motion": shader variables change linearly
    /// between knots); `surface` and `atmosphere` hold the first.
    pub surface_keys: Option<Arc<[(f64, Surface)]>>,
    pub atmosphere_keys: Option<Arc<[(f64, Volume)]>>,
}

impl Attributes {
    /// Whether colours or shaders move (keys of Color, Opacity, Surface or Atmosphere from a motion block).
    pub fn moving_shading(&self) -> bool {
        self.color_keys.is_some()
            || self.opacity_keys.is_some()
            || self.surface_keys.is_some()
            || self.atmosphere_keys.is_some()
    }
}

impl Default for Attributes {
    fn default() -> Self {
        Attributes {
            color: [1.0; 3],
            opacity: [1.0; 3],
            surface: Surface::Default,
            atmosphere: None,
            shading_rate: 1.0,
            smooth: false,
            sides: 2,
            outside: true,
            matte: false,
            lights: Arc::new([]),
            st: [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]],
            basis: Arc::new([patch::BEZIER, patch::BEZIER]),
            trim: None,
            color_keys: None,
            opacity_keys: None,
            surface_keys: None,
            atmosphere_keys: None,
        }
    }
}

/// Settings from the command line that override the file.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    pub samples: Option<u32>,
    pub shading_rate: Option<f64>,
    pub res: Option<(u32, u32)>,
}

/// Everything one frame renders.
#[derive(Debug)]
pub struct Scene {
    pub frame: Option<i32>,
    pub options: Options,
    pub camera: Camera,
    pub prims: Vec<Primitive>,
    pub lights: Vec<Light>,
}

/// A renderer warning: once per kind.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub span: Span,
    pub message: String,
}

/// An ObjectBegin block being recorded or recorded: shapes with their transform relative to the block.
type Maker = Arc<dyn Fn() -> Box<dyn shapes::Shape> + Send + Sync>;

/// Transformation keys of a moving coordinate system: (time, matrix), times increasing.
type Keys = Arc<[(f64, M4)]>;

/// The lights on a primitive at each of its motion times (`State::light_cache`).
type LightCache = (Arc<[usize]>, Vec<f64>, Option<Arc<[Vec<Light>]>>);

/// A MotionBegin block being read (RENDER-NOTES §1.10): one request a key.
struct MotionBlock {
    times: Vec<f64>,
    /// The key the next request gives.
    next: usize,
    /// The current transformation before the block, as keys (one when static).
    base: Vec<(f64, M4)>,
    /// The transformation after each key's request (a moving transformation).
    xforms: Vec<M4>,
    /// The primitives each key's request made (a deforming primitive).
    shapes: Vec<Vec<(Maker, Vars)>>,
    /// Each key's Color (true) or Opacity (false).
    colors: Vec<Rgb>,
    color_kind: bool,
    /// Each key's Surface: its shader name and the shader.
    surfaces: Vec<(Vec<u8>, Surface)>,
    /// Each key's Atmosphere (None: not built in).
    atmospheres: Vec<(Vec<u8>, Option<Volume>)>,
    /// Each key's LightSource: its shader name, its handle and its parameters (None: casts no light).
    lights: Vec<(Vec<u8>, Handle, Option<LightParams>)>,
    span: Span,
}

#[derive(Default)]
struct Object {
    prims: Vec<(Maker, M4, Arc<Attributes>, Vars)>,
}

pub struct State {
    /// Procedurals to expand where they stand (state/more.rs decides, the Renderer reads or runs them).
    pub expansions: Vec<more::Expansion>,
    overrides: Overrides,
    options: Options,
    frame_options: Vec<Options>,
    attrs: Arc<Attributes>,
    /// The current transformation; its first key when it moves.
    ctm: M4,
    /// The keys of a moving current transformation (None: static).
    ctm_keys: Option<Keys>,
    stack: Vec<(Option<Arc<Attributes>>, M4, Option<Keys>)>,
    world_to_camera: M4,
    /// The keys of a moving camera (a motion block before WorldBegin).
    world_keys: Option<Keys>,
    coordsys: HashMap<Vec<u8>, (M4, Option<Keys>)>,
    in_world: bool,
    frame: Option<i32>,
    worlds: i32,
    /// Build the current world's primitives (false when --frame skips it).
    active: bool,
    frame_filter: Option<i32>,
    prims: Vec<Primitive>,
    lights: Vec<Light>,
    /// The keys of each light given in a motion block (None: a still light), by its index in `lights`, whose
    /// entry is the light at shutter open.
    light_keys: Vec<Option<Arc<LightKeys>>>,
    /// Whether any light of this world moves: without one, nothing about lights is looked at per primitive.
    moving_lights: bool,
    /// The lights at each motion time of the last primitive lit by a moving light (the lights on, the times),
    /// shared by the primitives after it that have the same.
    light_cache: Option<LightCache>,
    light_handles: HashMap<Handle, usize>,
    objects: HashMap<Handle, Arc<Object>>,
    recording: Option<(Handle, Object, M4)>,
    motion: Option<MotionBlock>,
    warned: HashSet<String>,
    shared_ctm: Option<Arc<M4>>,
    follow_archives: bool,
    pub warnings: Vec<Warning>,
}

/// Params of one shader call resolved through the validator's declarations.
struct Resolved<'a> {
    params: &'a ParamList,
    nrgb: Option<&'a [f64]>,
}

impl ShaderParams for Resolved<'_> {
    fn float(&self, name: &str) -> Option<f64> {
        let v = self.params.get(name)?.value.to_floats()?;
        v.first().map(|&x| x as f64)
    }
    fn color(&self, name: &str) -> Option<Rgb> {
        let v = self.params.get(name)?.value.to_floats()?;
        to_rgb(&v, self.nrgb)
    }
}

fn to_rgb(v: &[f32], nrgb: Option<&[f64]>) -> Option<Rgb> {
    match nrgb {
        None => (v.len() >= 3).then(|| [v[0] as f64, v[1] as f64, v[2] as f64]),
        Some(m) => {
            let n = m.len() / 3;
            if v.len() < n {
                return None;
            }
            let mut c = [0.0; 3];
            for (i, x) in v.iter().take(n).enumerate() {
                for (k, ck) in c.iter_mut().enumerate() {
                    *ck += *x as f64 * m[i * 3 + k];
                }
            }
            Some(c)
        }
    }
}

fn f(x: f32) -> f64 {
    x as f64
}

/// The value of (time, value) keys at `t`: linearly between the two keys around it (graphics-state.txt
/// "Motion": parameter values change linearly over the intervals between knots), the first or the last
/// outside them.
fn value_at<T: Clone>(keys: &[(f64, T)], t: f64, lerp: impl Fn(&T, &T, f64) -> T) -> T {
    let times: smallvec::SmallVec<[f64; 8]> = keys.iter().map(|k| k.0).collect();
    let (i, j, w) = crate::math::bracket(&times, t);
    if i == j || w == 0.0 {
        keys[i].1.clone()
    } else {
        lerp(&keys[i].1, &keys[j].1, w)
    }
}

fn lerp_rgb(a: &Rgb, b: &Rgb, w: f64) -> Rgb {
    [0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * w)
}

impl State {
    /// `follow_archives`: the input layer reads ReadArchive's files in place (nothing to do here).
    pub fn new(overrides: Overrides, frame_filter: Option<i32>, follow_archives: bool) -> State {
        let mut s = State {
            expansions: Vec::new(),
            overrides,
            options: Options::default(),
            frame_options: Vec::new(),
            attrs: Arc::new(Attributes::default()),
            ctm: M4::IDENTITY,
            ctm_keys: None,
            stack: Vec::new(),
            world_to_camera: M4::IDENTITY,
            world_keys: None,
            coordsys: HashMap::new(),
            in_world: false,
            frame: None,
            worlds: 0,
            active: true,
            frame_filter,
            prims: Vec::new(),
            lights: Vec::new(),
            light_keys: Vec::new(),
            moving_lights: false,
            light_cache: None,
            light_handles: HashMap::new(),
            objects: HashMap::new(),
            recording: None,
            motion: None,
            warned: HashSet::new(),
            shared_ctm: None,
            follow_archives,
            warnings: Vec::new(),
        };
        s.apply_overrides();
        s
    }

    fn apply_overrides(&mut self) {
        if let Some(n) = self.overrides.samples {
            let n = n.clamp(1, MAX_SAMPLES);
            self.options.samples = (n, n);
        }
        if let Some((w, h)) = self.overrides.res {
            self.options.xres = w;
            self.options.yres = h;
        }
        if let Some(r) = self.overrides.shading_rate {
            Arc::make_mut(&mut self.attrs).shading_rate = r;
        }
    }

    /// Warns once per `kind`.
    pub fn warn(&mut self, kind: &str, span: Span, message: impl Into<String>) {
        if self.warned.insert(kind.to_string()) {
            self.warnings.push(Warning {
                span,
                message: message.into(),
            });
        }
    }

    fn nrgb(&self) -> Option<&[f64]> {
        self.options.nrgb.as_deref()
    }

    fn attrs_mut(&mut self) -> &mut Attributes {
        Arc::make_mut(&mut self.attrs)
    }

    /// One request, right after the validator saw it (declarations are the validator's). Returns a finished
    /// frame at WorldEnd.
    pub fn request(&mut self, r: &Request, span: Span, v: &Validator) -> Option<Scene> {
        if self.motion.is_some() && !matches!(r, Request::MotionEnd(_)) {
            return self.motion_key(r, span, v);
        }
        self.request_now(r, span, v)
    }

    /// One request of a motion block (RENDER-NOTES §1.10; graphics-state.txt's table of what may move):
    /// transformations, primitives, Color, Opacity, Surface, Atmosphere and LightSource become keys;
    /// Displacement, Interior, Exterior and AreaLightSource are not supported at all (each key warns as
    /// outside a block); anything else (Projection) takes its first key, with one warning naming it.
    fn motion_key(&mut self, r: &Request, span: Span, v: &Validator) -> Option<Scene> {
        let mb = self.motion.as_mut()?;
        let k = mb.next;
        mb.next += 1;
        // More requests than times is the validator's error; nothing renders then.
        let t = *mb.times.get(k)?;
        let transform = matches!(
            r,
            Request::Transform(_)
                | Request::ConcatTransform(_)
                | Request::Perspective(_)
                | Request::Translate(_)
                | Request::Rotate(_)
                | Request::Scale(_)
                | Request::Skew(_)
                | Request::Identity(_)
        );
        if transform {
            // Each key applies to the transformation as it was at that key's time.
            self.ctm = keys_at(&mb.base, t);
            self.ctm_keys = None;
            let world = self.world_to_camera;
            if let Some(w) = &self.world_keys {
                self.world_to_camera = keys_at(w, t);
            }
            self.request_now(r, span, v);
            self.world_to_camera = world;
            let m = self.ctm;
            if let Some(mb) = self.motion.as_mut() {
                mb.xforms.push(m);
            }
            return None;
        }
        if let Request::Color(rib_ast::Color { color: c, .. })
        | Request::Opacity(rib_ast::Opacity { color: c, .. }) = r
        {
            let rgb = to_rgb(c, self.options.nrgb.as_deref());
            if let (Some(rgb), Some(mb)) = (rgb, self.motion.as_mut()) {
                mb.colors.push(rgb);
                mb.color_kind = matches!(r, Request::Color(_));
            }
            return if k == 0 {
                self.request_now(r, span, v)
            } else {
                None
            };
        }
        // graphics-state.txt "Motion": shader variables change linearly between knots; every key is read
        // (its warnings too), the first is the current shader until MotionEnd.
        if let Request::Surface(x) = r {
            let s = self.surface_shader(x, span);
            if k == 0 {
                let a = self.attrs_mut();
                a.surface = s.clone();
                a.surface_keys = None;
            }
            if let Some(mb) = self.motion.as_mut() {
                mb.surfaces.push((x.name.as_bytes().to_vec(), s));
            }
            return None;
        }
        if let Request::Atmosphere(x) = r {
            let s = self.atmosphere_shader(x, span);
            if k == 0 {
                let a = self.attrs_mut();
                a.atmosphere = s.clone();
                a.atmosphere_keys = None;
            }
            if let Some(mb) = self.motion.as_mut() {
                mb.atmospheres.push((x.name.as_bytes().to_vec(), s));
            }
            return None;
        }
        // A light's parameters change linearly between knots too: the first key makes the light (on from
        // here, as outside a block), MotionEnd gives it its keys.
        if let Request::LightSource(x) = r {
            let p = self.light_params(&x.name, &x.params, span);
            if let (0, Some(p)) = (k, &p) {
                self.add_light(&x.handle, p);
            }
            if let Some(mb) = self.motion.as_mut() {
                mb.lights
                    .push((x.name.as_bytes().to_vec(), x.handle.clone(), p));
            }
            return None;
        }
        if matches!(
            r,
            Request::Displacement(_)
                | Request::Interior(_)
                | Request::Exterior(_)
                | Request::AreaLightSource(_)
        ) {
            // Ignored with their own warning (once a shader name): nothing to interpolate.
            return self.request_now(r, span, v);
        }
        if r.spec().is_some_and(|s| s.is_primitive()) {
            // `add` keeps the primitives of this key (`mb.next - 1`).
            return self.request_now(r, span, v);
        }
        if k == 0 {
            return self.request_now(r, span, v);
        }
        if !matches!(r, Request::Bound(_) | Request::Detail(_)) {
            let name = String::from_utf8_lossy(r.name()).into_owned();
            self.warn(
                &format!("moving {name}"),
                span,
                format!("{name} in a motion block is not interpolated: its first key is used"),
            );
        }
        None
    }

    /// The end of a motion block: a moving transformation becomes the current one; a deforming primitive's
    /// keys become one moving primitive.
    fn motion_end(&mut self) {
        let Some(mb) = self.motion.take().filter(|mb| !mb.times.is_empty()) else {
            return;
        };
        if !mb.xforms.is_empty() {
            let block: Vec<(f64, M4)> = mb.times.iter().copied().zip(mb.xforms).collect();
            let keys = if mb.base.len() <= 1 {
                block
            } else {
                // Both move: keys at every time of either, the block's change relative to the base
                // interpolated between its own keys (exact at them).
                let rel: Option<Vec<(f64, M4)>> = block
                    .iter()
                    .map(|(t, m)| Some((*t, m.mul(&invert(&keys_at(&mb.base, *t))?))))
                    .collect();
                let mut times: Vec<f64> = block
                    .iter()
                    .map(|k| k.0)
                    .chain(mb.base.iter().map(|k| k.0))
                    .collect();
                times.sort_by(f64::total_cmp);
                times.dedup();
                match rel {
                    Some(rel) => times
                        .iter()
                        .map(|&t| match block.iter().find(|k| k.0 == t) {
                            Some(k) => (t, k.1),
                            None => (t, keys_at(&rel, t).mul(&keys_at(&mb.base, t))),
                        })
                        .collect(),
                    None => block,
                }
            };
            // RENDER-NOTES §4.24: keys interpolate linearly, so a large rotation between two keys shrinks
            // what moves between them (to nothing at 180 degrees): finite, but worth a warning.
            let shrinks = keys.windows(2).any(|w| {
                let (a, b) = (w[0].1.det3().abs(), w[1].1.det3().abs());
                w[0].1.lerp(&w[1].1, 0.5).det3().abs() < 0.25 * a.min(b)
            });
            if shrinks {
                self.warn(
                    "motion rotation",
                    mb.span,
                    "a moving transformation turns far between two keys: linear interpolation shrinks it \
                     between them; give more keys",
                );
            }
            self.ctm = keys[0].1;
            self.ctm_keys = if keys.iter().all(|k| k.1 == keys[0].1) {
                None
            } else {
                Some(keys.into())
            };
        }
        if mb.colors.len() == mb.times.len() && mb.colors.iter().any(|c| *c != mb.colors[0]) {
            let keys: Arc<[(f64, Rgb)]> = mb.times.iter().copied().zip(mb.colors).collect();
            let a = self.attrs_mut();
            if mb.color_kind {
                a.color_keys = Some(keys);
            } else {
                a.opacity_keys = Some(keys);
            }
        }
        if mb.surfaces.len() == mb.times.len() {
            let keys: Vec<(Vec<u8>, Option<Surface>)> =
                mb.surfaces.into_iter().map(|(n, s)| (n, Some(s))).collect();
            if let Some(keys) = self.shader_keys("Surface", &mb.times, keys, mb.span) {
                self.attrs_mut().surface_keys = Some(keys);
            }
        }
        if mb.atmospheres.len() == mb.times.len() {
            if let Some(keys) = self.shader_keys("Atmosphere", &mb.times, mb.atmospheres, mb.span) {
                self.attrs_mut().atmosphere_keys = Some(keys);
            }
        }
        if mb.lights.len() == mb.times.len() {
            self.light_motion(&mb.times, mb.lights, mb.span);
        }
        let mut shapes = mb.shapes.into_iter();
        let Some(first) = shapes.next() else {
            return;
        };
        let rest: Vec<Vec<(Maker, Vars)>> = shapes.collect();
        if self.recording.is_some() || rest.iter().any(|k| k.len() != first.len()) {
            self.warn(
                "motion keys",
                mb.span,
                if self.recording.is_some() {
                    "a deforming primitive inside ObjectBegin is not blurred: its first key is used"
                } else {
                    "the keys of a deforming primitive make different numbers of pieces: its first key is used"
                },
            );
            for (make, vars) in first {
                self.add(make, vars);
            }
            return;
        }
        let xforms = self.xform_keys();
        let attrs = self.attrs.clone();
        for (j, (make, vars)) in first.into_iter().enumerate() {
            let mut keys = vec![(mb.times[0], make)];
            for (k, key) in rest.iter().enumerate() {
                keys.push((mb.times[k + 1], key[j].0.clone()));
            }
            self.push_prim(&keys, &xforms, attrs.clone(), vars);
        }
    }

    /// The keys of a shader given in a motion block, when they move: every key must name the same shader
    /// (graphics-state.txt "Motion": only numerical values may be interpolated), else one warning and None
    /// (the first key, already current, stays; the validator reports such a block as E0018, which stops a
    /// `Renderer` before this, so this is the state's own fallback). None too when the keys are all equal or
    /// the shader is not built in.
    fn shader_keys<T: Clone + PartialEq>(
        &mut self,
        kind: &str,
        times: &[f64],
        keys: Vec<(Vec<u8>, Option<T>)>,
        span: Span,
    ) -> Option<Arc<[(f64, T)]>> {
        let first = keys.first()?;
        if let Some(other) = keys.iter().find(|k| k.0 != first.0) {
            let (a, b) = (
                String::from_utf8_lossy(&first.0).into_owned(),
                String::from_utf8_lossy(&other.0).into_owned(),
            );
            self.warn(
                &format!("motion {kind} names"),
                span,
                format!(
                    "the keys of {kind} in a motion block name different shaders (\"{a}\", \"{b}\"); they \
                     must name the same one: its first key is used"
                ),
            );
            return None;
        }
        let values: Option<Vec<T>> = keys.into_iter().map(|k| k.1).collect();
        let values = values?;
        if values.iter().all(|s| *s == values[0]) {
            return None;
        }
        Some(times.iter().copied().zip(values).collect())
    }

    /// The keys of a LightSource given in a motion block, when they move: the light its first key made gets
    /// them, and its entry in `lights` becomes the light at shutter open. Every key must name the same shader
    /// and the same handle (the validator's E0018 otherwise, which stops a `Renderer` before this): else one
    /// warning, and the first key stays a still light. Keys all equal leave it still too.
    fn light_motion(
        &mut self,
        times: &[f64],
        keys: Vec<(Vec<u8>, Handle, Option<LightParams>)>,
        span: Span,
    ) {
        let Some(handle) = keys.first().map(|k| k.1.clone()) else {
            return;
        };
        if keys.iter().any(|k| k.1 != handle) {
            self.warn(
                "motion LightSource handles",
                span,
                "the keys of LightSource in a motion block give different light handles; they must give the \
                 same one: its first key is used",
            );
            return;
        }
        let named = keys.into_iter().map(|(n, _, p)| (n, p)).collect();
        let Some(keys) = self.shader_keys("LightSource", times, named, span) else {
            return;
        };
        let Some(&index) = self.light_handles.get(&handle) else {
            return;
        };
        let lk = LightKeys {
            keys,
            to_camera: self.light_space(),
        };
        self.lights[index] = lk.at(self.options.shutter.0);
        self.light_keys[index] = Some(Arc::new(lk));
        self.moving_lights = true;
        self.light_cache = None;
    }

    /// Forgets the moving lights (a new world).
    fn clear_light_keys(&mut self) {
        self.light_keys.clear();
        self.moving_lights = false;
        self.light_cache = None;
    }

    /// Whether a primitive with these attributes is lit by a moving light: one of its lights on moves and
    /// its surface reads lights. False at once in a world without a moving light.
    pub(super) fn lit_by_moving(&self, a: &Attributes) -> bool {
        self.moving_lights
            && a.surface.uses_lights()
            && a.lights
                .iter()
                .any(|&i| matches!(self.light_keys.get(i), Some(Some(_))))
    }

    /// The lights `on` at each of `times` (every light on, the moving ones at that time, in the order of
    /// `on`), or None when they are the same at every time. Consecutive primitives with the same lights and
    /// times share one list.
    fn lights_over(&mut self, on: &Arc<[usize]>, times: &[f64]) -> Option<Arc<[Vec<Light>]>> {
        if let Some((l, t, v)) = &self.light_cache {
            if (Arc::ptr_eq(l, on) || **l == **on) && t == times {
                return v.clone();
            }
        }
        let at: Vec<Vec<Light>> = times
            .iter()
            .map(|&t| {
                on.iter()
                    .filter_map(|&i| match self.light_keys.get(i) {
                        Some(Some(k)) => Some(k.at(t)),
                        _ => self.lights.get(i).cloned(),
                    })
                    .collect()
            })
            .collect();
        let v = at.iter().any(|l| *l != at[0]).then(|| Arc::from(at));
        self.light_cache = Some((on.clone(), times.to_vec(), v.clone()));
        v
    }

    /// The current transformation as keys (one when static).
    pub(super) fn xform_keys(&self) -> Vec<(f64, M4)> {
        match &self.ctm_keys {
            Some(k) => k.to_vec(),
            None => vec![(0.0, self.ctm)],
        }
    }

    /// A primitive from its surface keys and transformation keys (one each when static), resampled to the
    /// shutter: a primitive that does not move over the shutter takes the static path (RENDER-NOTES §1.12);
    /// Shutter open == close renders the keys at the shutter time, which is t0 when they start there
    /// (RENDER-NOTES §4.24).
    pub(super) fn push_prim(
        &mut self,
        shapes: &[(f64, Maker)],
        xforms: &[(f64, M4)],
        attrs: Arc<Attributes>,
        vars: Vars,
    ) {
        let (open, close) = self.options.shutter;
        let stimes: Vec<f64> = shapes.iter().map(|k| k.0).collect();
        let shape_at = |t: f64| -> Box<dyn shapes::Shape> {
            let (i, j, w) = crate::math::bracket(&stimes, t);
            if i == j || w == 0.0 {
                (shapes[i].1)()
            } else {
                Box::new(crate::dice::Blend {
                    a: (shapes[i].1)(),
                    b: (shapes[j].1)(),
                    w,
                })
            }
        };
        let deforms = shapes.len() > 1;
        // Moving Color and Opacity, unless the primitive gives its own Cs or Os; moving shaders.
        let ck = attrs.color_keys.clone().filter(|_| vars.cs.is_none());
        let ok = attrs.opacity_keys.clone().filter(|_| vars.os.is_none());
        let sk = attrs.surface_keys.clone();
        let vk = attrs.atmosphere_keys.clone();
        // Moving lights among its lights on (the scene's lights are those at shutter open).
        let lit = self.lit_by_moving(&attrs);
        // Shaded at shutter open: the attributes carry the colours and shaders there (a copy of them only then).
        let mut attrs = attrs;
        let keyed = ck.is_some() || ok.is_some() || sk.is_some() || vk.is_some();
        if keyed {
            let a = Arc::make_mut(&mut attrs);
            if let Some(k) = &ck {
                a.color = value_at(k, open, lerp_rgb);
            }
            if let Some(k) = &ok {
                a.opacity = value_at(k, open, lerp_rgb);
            }
            if let Some(k) = &sk {
                a.surface = value_at(k, open, Surface::lerp);
            }
            if let Some(k) = &vk {
                a.atmosphere = Some(value_at(k, open, Volume::lerp));
            }
        }
        let shading = keyed || lit;
        if close <= open || (!deforms && !shading && xforms.len() <= 1) {
            let m = keys_at(xforms, open);
            self.prims
                .push(Primitive::new(shape_at(open), Arc::new(m), attrs, vars));
            return;
        }
        let mut times = vec![open, close];
        let rgb_times = ck
            .iter()
            .chain(ok.iter())
            .flat_map(|k| k.iter().map(|k| k.0));
        let shader_times = sk.iter().flat_map(|k| k.iter().map(|k| k.0));
        let volume_times = vk.iter().flat_map(|k| k.iter().map(|k| k.0));
        let light_times: Vec<f64> = if lit {
            let keys = attrs
                .lights
                .iter()
                .filter_map(|&i| self.light_keys.get(i)?.as_ref());
            keys.flat_map(|k| k.keys.iter().map(|k| k.0)).collect()
        } else {
            Vec::new()
        };
        times.extend(
            stimes
                .iter()
                .copied()
                .chain(xforms.iter().map(|k| k.0))
                .chain(rgb_times)
                .chain(shader_times)
                .chain(volume_times)
                .chain(light_times)
                .filter(|&t| t > open && t < close),
        );
        times.sort_by(f64::total_cmp);
        times.dedup();
        let to_camera: Vec<M4> = times.iter().map(|&t| keys_at(xforms, t)).collect();
        // Values at every key time; those that do not change over the shutter (keys all outside it) are
        // shaded once, as static ones (RENDER-NOTES §1.12).
        fn over<T: Clone + PartialEq>(
            keys: Option<Arc<[(f64, T)]>>,
            times: &[f64],
            lerp: impl Fn(&T, &T, f64) -> T + Copy,
        ) -> Option<Vec<T>> {
            let k = keys?;
            let v: Vec<T> = times.iter().map(|&t| value_at(&k, t, lerp)).collect();
            v.iter().any(|x| *x != v[0]).then_some(v)
        }
        let cs = over(ck, &times, lerp_rgb);
        let os = over(ok, &times, lerp_rgb);
        let surfaces = over(sk, &times, Surface::lerp);
        let atmospheres = over(vk, &times, Volume::lerp);
        let lights = if lit {
            let on = attrs.lights.clone();
            self.lights_over(&on, &times)
        } else {
            None
        };
        let shading = cs.is_some()
            || os.is_some()
            || surfaces.is_some()
            || atmospheres.is_some()
            || lights.is_some();
        let moves = deforms || shading || to_camera.iter().any(|m| *m != to_camera[0]);
        let mut p = Primitive::new(shape_at(open), Arc::new(to_camera[0]), attrs, vars);
        if moves {
            p.motion = Some(Box::new(crate::dice::Motion {
                shapes: deforms.then(|| times.iter().map(|&t| shape_at(t)).collect()),
                cs,
                os,
                surfaces,
                atmospheres,
                lights,
                times,
                to_camera,
            }));
        }
        self.prims.push(p);
    }

    fn request_now(&mut self, r: &Request, span: Span, v: &Validator) -> Option<Scene> {
        match r {
            Request::Version(_) | Request::Declare(_) | Request::ArchiveRecord(_) => {}
            Request::FrameBegin(fb) => {
                self.frame = Some(fb.frame);
                self.frame_options.push(self.options.clone());
                self.push(true);
            }
            Request::FrameEnd(_) => {
                if let Some(o) = self.frame_options.pop() {
                    self.options = o;
                }
                self.pop();
                self.frame = None;
            }
            Request::WorldBegin(_) => {
                self.worlds += 1;
                self.in_world = true;
                self.world_to_camera = self.ctm;
                self.world_keys = self.ctm_keys.clone();
                self.coordsys
                    .insert(b"world".to_vec(), (self.ctm, self.ctm_keys.clone()));
                self.push(true);
                let number = self.frame.unwrap_or(self.worlds);
                self.active = self.frame_filter.is_none_or(|n| n == number);
                self.prims.clear();
                self.lights.clear();
                self.clear_light_keys();
                self.light_handles.clear();
            }
            Request::WorldEnd(_) => {
                self.in_world = false;
                self.pop();
                let prims = std::mem::take(&mut self.prims);
                let lights = std::mem::take(&mut self.lights);
                self.clear_light_keys();
                self.objects.clear();
                if self.active {
                    return Some(self.scene(prims, lights));
                }
            }
            Request::Format(x) => {
                if self.overrides.res.is_none() {
                    self.options.xres = x.xresolution.max(0) as u32;
                    self.options.yres = x.yresolution.max(0) as u32;
                }
                self.options.pixel_aspect = if x.pixelaspectratio > 0.0 {
                    f(x.pixelaspectratio)
                } else {
                    1.0
                };
            }
            Request::FrameAspectRatio(x) => self.options.frame_aspect = Some(f(x.frameratio)),
            Request::ScreenWindow(x) => {
                self.options.screen = Some([f(x.left), f(x.right), f(x.bottom), f(x.top)])
            }
            Request::CropWindow(x) => {
                self.options.crop =
                    [f(x.xmin), f(x.xmax), f(x.ymin), f(x.ymax)].map(|c| c.clamp(0.0, 1.0))
            }
            Request::Projection(x) => {
                match x.name.as_bytes() {
                    b"perspective" => {
                        let fov = x
                            .params
                            .get("fov")
                            .and_then(|p| p.value.to_floats())
                            .and_then(|v| v.first().copied())
                            .unwrap_or(90.0);
                        self.options.projection = Projection::Perspective { fov: f(fov) };
                    }
                    b"orthographic" => self.options.projection = Projection::Orthographic,
                    other => {
                        let name = String::from_utf8_lossy(other).into_owned();
                        self.warn(
                            &format!("projection {name}"),
                            span,
                            format!("Projection \"{name}\" is not supported: orthographic is used"),
                        );
                        self.options.projection = Projection::Orthographic;
                    }
                }
                // The current transformation is the camera transformation from here on (PRMan and Aqsis).
                self.ctm = M4::IDENTITY;
                self.ctm_keys = None;
            }
            Request::Clipping(x) => {
                self.options.near = f(x.near).max(1e-10);
                self.options.far = f(x.far).max(self.options.near);
            }
            Request::PixelSamples(x) => {
                if self.overrides.samples.is_none() {
                    // Values below 1 clamp to 1 (RENDER-NOTES §1.3).
                    let (sx, sy) = (x.xsamples.max(1.0), x.ysamples.max(1.0));
                    // More than 64 × 64 samples a pixel would only exhaust memory (our cap).
                    if sx > MAX_SAMPLES as f32 || sy > MAX_SAMPLES as f32 {
                        self.warn(
                            "pixelsamples",
                            span,
                            format!("PixelSamples {sx} {sy}: at most {MAX_SAMPLES} a direction are taken"),
                        );
                    }
                    self.options.samples = (
                        sx.min(MAX_SAMPLES as f32) as u32,
                        sy.min(MAX_SAMPLES as f32) as u32,
                    );
                }
            }
            Request::PixelFilter(x) => {
                let name = x.filter.to_string_lossy().into_owned();
                let kind = Kind::from_name(&name).unwrap_or_else(|| {
                    self.warn(
                        &format!("filter {name}"),
                        span,
                        format!("PixelFilter \"{name}\" is not known: the gaussian filter is used"),
                    );
                    Kind::Gaussian
                });
                self.options.filter = Filter {
                    kind,
                    xwidth: f(x.xwidth).max(1e-3),
                    ywidth: f(x.ywidth).max(1e-3),
                };
            }
            Request::Exposure(x) => {
                let mut gamma = f(x.gamma);
                if gamma <= 0.0 || !gamma.is_finite() {
                    self.warn(
                        "exposure gamma",
                        span,
                        format!("Exposure gamma {gamma} is not positive: 1 is used"),
                    );
                    gamma = 1.0;
                }
                self.options.film.exposure = Exposure {
                    gain: f(x.gain),
                    gamma,
                };
            }
            Request::Quantize(x) => {
                let q = Quantize {
                    one: x.one as f64,
                    min: x.min as f64,
                    max: x.max as f64,
                    dither: f(x.ditheramplitude),
                };
                match x.type_.as_bytes() {
                    b"rgba" | b"rgb" => self.options.film.quantize = q,
                    b"z" => {
                        if q.one != 0.0 {
                            self.warn(
                                "quantize z",
                                span,
                                "Quantize \"z\" is not supported: depth is written as floats",
                            );
                        }
                    }
                    other => {
                        let t = String::from_utf8_lossy(other).into_owned();
                        self.warn(
                            &format!("quantize {t}"),
                            span,
                            format!("Quantize \"{t}\" is not supported"),
                        );
                    }
                }
            }
            Request::Display(x) => self.display(x, span),
            Request::Imager(x) => {
                let name = x.name.to_string_lossy().into_owned();
                if name == "background" {
                    // RIB-FACTS §6.2: Aqsis calls the colour "bgcolor" (RISpec's name UNCONFIRMED); "color"
                    // and "background" are read too, first found wins; white when none is given.
                    let res = Resolved {
                        params: &x.params,
                        nrgb: self.nrgb(),
                    };
                    let c = ["bgcolor", "color", "background"]
                        .iter()
                        .find_map(|n| res.color(n));
                    self.options.film.background = Some(c.unwrap_or([1.0; 3]));
                } else if name == "null" || name.is_empty() {
                    self.options.film.background = None;
                } else {
                    self.warn(
                        &format!("imager {name}"),
                        span,
                        format!("imager shader \"{name}\" is not built in: ignored"),
                    );
                }
            }
            Request::Hider(x) => {
                if let Some(j) = x.params.get("jitter").and_then(|p| p.value.to_floats()) {
                    self.options.jitter = j.first().is_none_or(|&j| j != 0.0);
                }
                let t = x.type_.to_string_lossy().into_owned();
                if t != "hidden" && t != "stochastic" && t != "raytrace" {
                    self.warn(
                        &format!("hider {t}"),
                        span,
                        format!("Hider \"{t}\" is not supported: hidden is used"),
                    );
                }
            }
            Request::ColorSamples(x) => {
                let n = v.color_samples() as usize;
                if n == 3
                    && x.nrgb.len() == 9
                    && x.nrgb
                        .iter()
                        .enumerate()
                        .all(|(i, &c)| c == if i % 4 == 0 { 1.0 } else { 0.0 })
                {
                    self.options.nrgb = None;
                } else if x.nrgb.len() == n * 3 {
                    self.options.nrgb = Some(x.nrgb.iter().map(|&c| c as f64).collect());
                }
            }
            Request::RiOption(x) => {
                let name = x.name.to_string_lossy().into_owned();
                let mut used = false;
                if name == "limits" {
                    if let Some(e) = x.params.get("eyesplits").and_then(|p| p.value.to_floats()) {
                        if let Some(&e) = e.first() {
                            self.options.eyesplits = e.max(0.0) as u32;
                            used = true;
                        }
                    }
                }
                if name == "mini-render" {
                    if let Some(h) = x.params.get("lenshalf").and_then(|p| p.value.to_floats()) {
                        self.options.lens_half = h.first().is_some_and(|&h| h != 0.0);
                        used = true;
                    }
                }
                if !used {
                    self.warn(
                        &format!("option {name}"),
                        span,
                        format!("Option \"{name}\" is ignored"),
                    );
                }
            }
            Request::DepthOfField(x) => self.options.lens = self.depth_of_field(x, span),
            Request::Shutter(x) => {
                let (a, b) = (f(x.opentime), f(x.closetime));
                self.options.shutter = if a.is_finite() && b.is_finite() {
                    (a.min(b), a.max(b))
                } else {
                    (0.0, 0.0)
                };
            }
            Request::MotionBegin(x) => {
                self.motion = Some(MotionBlock {
                    times: x.times.iter().map(|&t| t as f64).collect(),
                    next: 0,
                    base: self.xform_keys(),
                    xforms: Vec::new(),
                    shapes: Vec::new(),
                    colors: Vec::new(),
                    color_kind: true,
                    surfaces: Vec::new(),
                    atmospheres: Vec::new(),
                    lights: Vec::new(),
                    span,
                });
            }
            Request::MotionEnd(_) => self.motion_end(),

            // Attributes.
            Request::AttributeBegin(_) => self.push(true),
            Request::AttributeEnd(_) => self.pop(),
            Request::TransformBegin(_) => self.push(false),
            Request::TransformEnd(_) => self.pop(),
            Request::Color(x) => {
                if let Some(c) = to_rgb(&x.color, self.nrgb()) {
                    let a = self.attrs_mut();
                    a.color = c;
                    a.color_keys = None;
                }
            }
            Request::Opacity(x) => {
                if let Some(c) = to_rgb(&x.color, self.nrgb()) {
                    let a = self.attrs_mut();
                    a.opacity = c;
                    a.opacity_keys = None;
                }
            }
            Request::TextureCoordinates(x) => {
                self.attrs_mut().st = [
                    [f(x.s1), f(x.t1)],
                    [f(x.s2), f(x.t2)],
                    [f(x.s3), f(x.t3)],
                    [f(x.s4), f(x.t4)],
                ]
            }
            Request::Surface(x) => {
                let s = self.surface_shader(x, span);
                let a = self.attrs_mut();
                a.surface = s;
                a.surface_keys = None;
            }
            Request::LightSource(x) => self.light(&x.name, &x.handle, &x.params, span),
            Request::AreaLightSource(x) => {
                self.warn(
                    "arealight",
                    span,
                    "AreaLightSource is not supported: the light is ignored",
                );
                let _ = x;
            }
            Request::Illuminate(x) => {
                if let Some(&i) = self.light_handles.get(&x.light) {
                    let a = self.attrs_mut();
                    let mut l: Vec<usize> = a.lights.iter().copied().filter(|&l| l != i).collect();
                    if x.onoff != 0 {
                        l.push(i);
                        l.sort_unstable();
                    }
                    a.lights = l.into();
                }
            }
            Request::ShadingRate(x) => {
                if self.overrides.shading_rate.is_none() {
                    self.attrs_mut().shading_rate = f(x.size).max(1e-4);
                }
            }
            Request::ShadingInterpolation(x) => {
                self.attrs_mut().smooth = x.type_.as_bytes() == b"smooth"
            }
            Request::Matte(x) => self.attrs_mut().matte = x.onoff != 0,
            Request::Sides(x) => self.attrs_mut().sides = if x.nsides == 1 { 1 } else { 2 },
            Request::Orientation(x) => {
                let o = x.orientation.as_bytes();
                // "outside" and "lh" are the default; "inside" and "rh" the reverse (RENDER-NOTES §4.19).
                let outside = match o {
                    b"outside" => true,
                    b"inside" => false,
                    b"lh" => true,
                    b"rh" => false,
                    _ => self.attrs.outside,
                };
                // outside/inside are relative to the current handedness, lh/rh absolute.
                let lh = self.ctm.det3() >= 0.0;
                let outside = if matches!(o, b"lh" | b"rh") {
                    outside == lh
                } else {
                    outside
                };
                self.attrs_mut().outside = outside;
            }
            Request::ReverseOrientation(_) => {
                let a = self.attrs_mut();
                a.outside = !a.outside;
            }
            Request::Atmosphere(x) => {
                let v = self.atmosphere_shader(x, span);
                let a = self.attrs_mut();
                a.atmosphere = v;
                a.atmosphere_keys = None;
            }
            Request::Displacement(rib_ast::Displacement { name, .. })
            | Request::Interior(rib_ast::Interior { name, .. })
            | Request::Exterior(rib_ast::Exterior { name, .. }) => {
                let name = name.to_string_lossy().into_owned();
                let kind = String::from_utf8_lossy(r.name()).into_owned();
                self.warn(
                    &format!("{kind} {name}"),
                    span,
                    format!("{kind} shader \"{name}\" is not supported: ignored"),
                );
            }
            Request::RiAttribute(x) => {
                let name = x.name.to_string_lossy().into_owned();
                self.warn(
                    &format!("attribute {name}"),
                    span,
                    format!("Attribute \"{name}\" is ignored"),
                );
            }

            // Transforms (graphics-state.txt "Transformations": a concatenation applies before the CTM).
            Request::Identity(_) => {
                (self.ctm, self.ctm_keys) = if self.in_world {
                    (self.world_to_camera, self.world_keys.clone())
                } else {
                    (M4::IDENTITY, None)
                }
            }
            Request::Transform(x) => {
                let m = M4::from_rib(&x.transform);
                (self.ctm, self.ctm_keys) = if self.in_world {
                    (
                        m.mul(&self.world_to_camera),
                        self.world_keys
                            .as_ref()
                            .map(|k| k.iter().map(|(t, w)| (*t, m.mul(w))).collect()),
                    )
                } else {
                    (m, None)
                };
            }
            Request::ConcatTransform(x) => self.concat(M4::from_rib(&x.transform)),
            Request::Perspective(x) => self.concat(M4::perspective(f(x.fov))),
            Request::Translate(x) => self.concat(M4::translate(v3(f(x.dx), f(x.dy), f(x.dz)))),
            Request::Rotate(x) => {
                if let Some(m) = M4::rotate(f(x.angle), v3(f(x.dx), f(x.dy), f(x.dz))) {
                    self.concat(m);
                }
            }
            Request::Scale(x) => self.concat(M4::scale(v3(f(x.sx), f(x.sy), f(x.sz)))),
            Request::Skew(x) => {
                let d1 = v3(f(x.dx1), f(x.dy1), f(x.dz1));
                let d2 = v3(f(x.dx2), f(x.dy2), f(x.dz2));
                match M4::skew(f(x.angle), d1, d2) {
                    Some(m) => self.concat(m),
                    None => self.warn(
                        "skew",
                        span,
                        "Skew with parallel axes or an angle out of range: ignored",
                    ),
                }
            }
            Request::CoordinateSystem(x) => {
                self.coordsys
                    .insert(x.space.to_vec(), (self.ctm, self.ctm_keys.clone()));
            }
            Request::ScopedCoordinateSystem(x) => {
                self.coordsys
                    .insert(x.space.to_vec(), (self.ctm, self.ctm_keys.clone()));
            }
            Request::CoordSysTransform(x) => {
                let m = match x.space.as_bytes() {
                    b"camera" => Some((M4::IDENTITY, None)),
                    name => self.coordsys.get(name).cloned(),
                };
                match m {
                    Some((m, k)) => (self.ctm, self.ctm_keys) = (m, k),
                    None => {
                        let n = x.space.to_string_lossy().into_owned();
                        self.warn(
                            &format!("coordsys {n}"),
                            span,
                            format!("coordinate system \"{n}\" is not known"),
                        );
                    }
                }
            }

            // Objects.
            Request::ObjectBegin(x) => {
                self.push(true);
                self.recording = Some((x.handle.clone(), Object::default(), self.ctm));
            }
            Request::ObjectEnd(_) => {
                if let Some((h, o, _)) = self.recording.take() {
                    self.objects.insert(h, Arc::new(o));
                }
                self.pop();
            }
            Request::ObjectInstance(x) => {
                if let Some(o) = self.objects.get(&x.handle).cloned() {
                    if self.active {
                        for (make, rel, attrs, vars) in &o.prims {
                            let moving = attrs.moving_shading() || self.lit_by_moving(attrs);
                            if moving && self.ctm_keys.is_none() {
                                let xf = [(0.0, rel.mul(&self.ctm))];
                                let shapes = [(0.0, make.clone())];
                                self.push_prim(&shapes, &xf, attrs.clone(), vars.clone());
                                continue;
                            }
                            if let Some(keys) = &self.ctm_keys {
                                // An instance under a moving transformation moves with it.
                                let xf: Vec<(f64, M4)> =
                                    keys.iter().map(|(t, c)| (*t, rel.mul(c))).collect();
                                let shapes = [(0.0, make.clone())];
                                self.push_prim(&shapes, &xf, attrs.clone(), vars.clone());
                                continue;
                            }
                            let m = rel.mul(&self.ctm);
                            self.prims.push(Primitive::new(
                                make(),
                                Arc::new(m),
                                attrs.clone(),
                                vars.clone(),
                            ));
                        }
                    }
                }
            }

            // Geometry.
            Request::Sphere(x) => {
                let (r, z0, z1, t) = (f(x.radius), f(x.zmin), f(x.zmax), f(x.thetamax));
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Sphere::new(r, z0, z1, t))
                });
            }
            Request::Disk(x) => {
                let (height, r, thetamax) = (f(x.height), f(x.radius), f(x.thetamax));
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Disk {
                        height,
                        r,
                        thetamax,
                    })
                });
            }
            Request::Cylinder(x) => {
                let (r, zmin, zmax, thetamax) = (f(x.radius), f(x.zmin), f(x.zmax), f(x.thetamax));
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Cylinder {
                        r,
                        zmin,
                        zmax,
                        thetamax,
                    })
                });
            }
            Request::Cone(x) => {
                let (height, r, thetamax) = (f(x.height), f(x.radius), f(x.thetamax));
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Cone {
                        height,
                        r,
                        thetamax,
                    })
                });
            }
            Request::Paraboloid(x) => {
                let (rmax, zmin, zmax, thetamax) = (f(x.rmax), f(x.zmin), f(x.zmax), f(x.thetamax));
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Paraboloid {
                        rmax,
                        zmin,
                        zmax,
                        thetamax,
                    })
                });
            }
            Request::Hyperboloid(x) => {
                let p1 = v3(f(x.x1), f(x.y1), f(x.z1));
                let p2 = v3(f(x.x2), f(x.y2), f(x.z2));
                let thetamax = f(x.thetamax);
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Hyperboloid { p1, p2, thetamax })
                });
            }
            Request::Torus(x) => {
                let (major, minor, phimin, phimax, thetamax) = (
                    f(x.majorradius),
                    f(x.minorradius),
                    f(x.phimin),
                    f(x.phimax),
                    f(x.thetamax),
                );
                self.quadric(&x.params, v, move || {
                    Box::new(shapes::Torus {
                        major,
                        minor,
                        phimin,
                        phimax,
                        thetamax,
                    })
                });
            }
            Request::Basis(x) => {
                let mut get = |b: &BasisValue| match b {
                    BasisValue::Matrix(m) => {
                        let mut r = [[0.0; 4]; 4];
                        for (i, row) in r.iter_mut().enumerate() {
                            for (j, c) in row.iter_mut().enumerate() {
                                *c = m[i * 4 + j] as f64;
                            }
                        }
                        r
                    }
                    BasisValue::Name(n) => {
                        let name = n.to_string_lossy().to_ascii_lowercase();
                        let b = patch::basis_named(&name);
                        if b.is_none() {
                            self.warn(
                                &format!("basis {name}"),
                                span,
                                format!("basis \"{name}\" is not known: bezier is used"),
                            );
                        }
                        b.unwrap_or(patch::BEZIER)
                    }
                };
                let (u, w) = (get(&x.ubasis), get(&x.vbasis));
                self.attrs_mut().basis = Arc::new([u, w]);
            }
            Request::Polygon(x) => {
                let src = self.source(&x.params, v);
                let n = src.p.len();
                self.polygons(&src, vec![vec![(0..n).collect()]], span);
            }
            Request::GeneralPolygon(x) => {
                let src = self.source(&x.params, v);
                let mut loops = Vec::new();
                let mut k = 0;
                for &n in &x.nvertices {
                    let n = n.max(0) as usize;
                    loops.push((k..k + n).collect());
                    k += n;
                }
                self.polygons(&src, vec![loops], span);
            }
            Request::PointsPolygons(x) => {
                let src = self.source(&x.params, v);
                let mut faces = Vec::new();
                let mut k = 0;
                for &n in &x.nvertices {
                    let n = n.max(0) as usize;
                    let idx = x
                        .vertices
                        .get(k..k + n)
                        .unwrap_or(&[])
                        .iter()
                        .map(|&i| i.max(0) as usize)
                        .collect();
                    faces.push(vec![idx]);
                    k += n;
                }
                self.polygons(&src, faces, span);
            }
            Request::PointsGeneralPolygons(x) => {
                let src = self.source(&x.params, v);
                let mut faces = Vec::new();
                let (mut l, mut k) = (0, 0);
                for &nl in &x.nloops {
                    let nl = nl.max(0) as usize;
                    let mut loops = Vec::new();
                    for &n in x.nvertices.get(l..l + nl).unwrap_or(&[]) {
                        let n = n.max(0) as usize;
                        loops.push(
                            x.vertices
                                .get(k..k + n)
                                .unwrap_or(&[])
                                .iter()
                                .map(|&i| i.max(0) as usize)
                                .collect(),
                        );
                        k += n;
                    }
                    l += nl;
                    faces.push(loops);
                }
                self.polygons(&src, faces, span);
            }
            Request::Patch(x) => {
                let src = self.source(&x.params, v);
                let bilinear = x.type_.as_bytes() == b"bilinear";
                let (kind, n) = if bilinear {
                    (patch::Kind::Bilinear, 2)
                } else {
                    (patch::Kind::Bicubic, 4)
                };
                self.mesh(&src, kind, (n, false), (n, false), v, span);
            }
            Request::PatchMesh(x) => {
                let src = self.source(&x.params, v);
                let kind = if x.type_.as_bytes() == b"bilinear" {
                    patch::Kind::Bilinear
                } else {
                    patch::Kind::Bicubic
                };
                let nu = x.nu.max(0) as usize;
                let nv = x.nv.max(0) as usize;
                let uw = x.uwrap.as_bytes() == b"periodic";
                let vw = x.vwrap.as_bytes() == b"periodic";
                self.mesh(&src, kind, (nu, uw), (nv, vw), v, span);
            }
            // Issue 8's primitives (state/more.rs, geometry from rib-geom).
            Request::NuPatch(x) => self.nupatch(x, v, span),
            Request::TrimCurve(x) => self.trim_curve(x, span),
            Request::SubdivisionMesh(x) => self.subdivision_mesh(x, v, span),
            Request::HierarchicalSubdivisionMesh(x) => {
                self.hierarchical_subdivision_mesh(x, v, span)
            }
            Request::Curves(x) => self.curves(x, v, span),
            Request::Points(x) => self.points(x, v, span),
            Request::Blobby(x) => self.blobby(x, v, span),
            Request::Geometry(x) => self.geometry(x, v, span),
            Request::Procedural(x) => self.procedural(x, span),
            Request::ReadArchive(x) => {
                if !self.follow_archives {
                    let n = x.filename.to_string_lossy().into_owned();
                    self.warn(
                        &format!("archive {n}"),
                        span,
                        format!("ReadArchive \"{n}\" is not followed here (no input layer reads archives): skipped"),
                    );
                }
            }
            other => {
                let name = String::from_utf8_lossy(other.name()).into_owned();
                let what = if other.spec().is_some_and(|s| s.is_primitive()) {
                    "is not supported yet: skipped"
                } else {
                    "is ignored by the renderer"
                };
                self.warn(&name, span, format!("{name} {what}"));
            }
        }
        None
    }

    /// The surface shader of a Surface call (unknown: defaultsurface, with a warning).
    fn surface_shader(&mut self, x: &rib_ast::Surface, span: Span) -> Surface {
        let name = x.name.to_string_lossy().into_owned();
        let nrgb = self.options.nrgb.clone();
        let res = Resolved {
            params: &x.params,
            nrgb: nrgb.as_deref(),
        };
        let s = Surface::from_name(&name, &res);
        if ["texturename", "texname"].iter().any(|t| {
            x.params.get(t).is_some_and(|p| matches!(&p.value, rib_ast::Value::Str(s) if !s.is_empty())
                || matches!(&p.value, rib_ast::Value::Strs(v) if v.iter().any(|s| !s.is_empty())))
        }) {
            self.warn("textures", span, "textures are not supported: texture maps are ignored");
        }
        s.unwrap_or_else(|| {
            self.warn(
                &format!("surface {name}"),
                span,
                format!(
                    "surface shader \"{name}\" is not built in: defaultsurface is used instead"
                ),
            );
            Surface::Default
        })
    }

    /// The volume shader of an Atmosphere call (None for "null", none, or one not built in, with a warning).
    fn atmosphere_shader(&mut self, x: &rib_ast::Atmosphere, span: Span) -> Option<Volume> {
        let name = x.name.to_string_lossy().into_owned();
        let nrgb = self.options.nrgb.clone();
        let res = Resolved {
            params: &x.params,
            nrgb: nrgb.as_deref(),
        };
        let v = Volume::from_name(&name, &res);
        if v.is_none() && !(name.is_empty() || name == "null") {
            self.warn(
                &format!("atmosphere {name}"),
                span,
                format!("Atmosphere shader \"{name}\" is not built in: ignored"),
            );
        }
        v
    }

    /// Saves the current transformation (and the attributes when `attrs`).
    fn push(&mut self, attrs: bool) {
        self.stack.push((
            attrs.then(|| self.attrs.clone()),
            self.ctm,
            self.ctm_keys.clone(),
        ));
    }

    fn pop(&mut self) {
        if let Some((a, m, k)) = self.stack.pop() {
            if let Some(a) = a {
                self.attrs = a;
            }
            self.ctm = m;
            self.ctm_keys = k;
        }
    }

    /// graphics-state.txt "Transformations": a concatenation applies before the CTM, at every key of a
    /// moving one.
    fn concat(&mut self, m: M4) {
        self.ctm = m.mul(&self.ctm);
        if let Some(k) = &self.ctm_keys {
            self.ctm_keys = Some(k.iter().map(|(t, c)| (*t, m.mul(c))).collect());
        }
    }

    /// DepthOfField's lens (RENDER-NOTES §1.11, §4.25): None for the pinhole (no fstop, an infinite one, or
    /// values the circle of confusion cannot take, each with a warning).
    fn depth_of_field(&mut self, x: &rib_ast::DepthOfField, span: Span) -> Option<Lens> {
        let fstop = f(x.fstop?);
        // RI_INFINITY is 1e38; anything from 1e30 up is taken as infinite.
        if !fstop.is_finite() || fstop >= 1e30 {
            return None;
        }
        let (fl, d) = (f(x.focallength?), f(x.focaldistance?));
        let bad = if !(fstop > 0.0 && fl > 0.0 && d > 0.0 && fl.is_finite() && d.is_finite()) {
            Some("fstop, focallength and focaldistance must be positive")
        } else if d <= fl {
            // RENDER-NOTES §4.25: the RISpec multiplier f·D/(D − f) is infinite or negative.
            Some("focaldistance must exceed focallength (the circle of confusion is infinite or negative)")
        } else {
            None
        };
        if let Some(why) = bad {
            self.warn(
                "depth of field",
                span,
                format!("DepthOfField {fstop} {fl} {d}: {why}; the camera is a pinhole"),
            );
            return None;
        }
        Some(Lens {
            radius: 0.5 * fl / fstop,
            inv_focus: 1.0 / d,
        })
    }

    fn display(&mut self, x: &rib_ast::Display, span: Span) {
        let name = x.name.to_string_lossy().into_owned();
        let ty = x.type_.to_string_lossy().into_owned();
        let mode = x.mode.to_string_lossy().into_owned();
        let channels = Channels::from_mode(&mode).unwrap_or_else(|| {
            self.warn(
                &format!("mode {mode}"),
                span,
                format!("Display mode \"{mode}\" is not supported: rgba is written"),
            );
            Channels {
                rgb: true,
                a: true,
                z: false,
            }
        });
        let (plus, name) = match name.strip_prefix('+') {
            Some(n) => (true, n.to_string()),
            None => (false, name),
        };
        if !plus {
            self.options.displays.clear();
        }
        let floats = |n: &str| x.params.get(n).and_then(|p| p.value.to_floats());
        let mut quantize = None;
        if let Some(q) = floats("quantize").filter(|q| q.len() == 4) {
            if q[0] != 0.0 {
                self.warn(
                    "display zero",
                    span,
                    "Display \"quantize\" with a nonzero zero level: the zero level is taken as 0",
                );
            }
            quantize = Some(Quantize {
                one: f(q[1]),
                min: f(q[2]),
                max: f(q[3]),
                dither: self.options.film.quantize.dither,
            });
        }
        if let Some(d) = floats("dither").and_then(|d| d.first().copied()) {
            quantize = Some(Quantize {
                dither: f(d),
                ..quantize.unwrap_or(self.options.film.quantize)
            });
        }
        self.options.displays.push(Display {
            name,
            ty,
            channels,
            quantize,
            span,
        });
    }

    /// A LightSource outside a motion block (or the first key of one): the light, on from here.
    fn light(&mut self, name: &rib_ast::RString, handle: &Handle, params: &ParamList, span: Span) {
        if let Some(p) = self.light_params(name, params, span) {
            self.add_light(handle, &p);
        }
    }

    /// A light made from its parameters in the current coordinate system, on from here.
    fn add_light(&mut self, handle: &Handle, p: &LightParams) {
        let light = p.light(&self.light_space());
        let index = self.lights.len();
        self.lights.push(light);
        self.light_keys.push(None);
        self.light_handles.insert(handle.clone(), index);
        let a = self.attrs_mut();
        let mut l = a.lights.to_vec();
        l.push(index);
        l.sort_unstable();
        a.lights = l.into();
    }

    /// The transformation of a light's `from` and `to` to camera space: the current one. A light in a moving
    /// coordinate system lights the scene as it is at shutter open, where the scene is shaded (RENDER-NOTES
    /// §1.10).
    fn light_space(&self) -> M4 {
        match &self.ctm_keys {
            Some(k) => keys_at(k, self.options.shutter.0),
            None => self.ctm,
        }
    }

    /// A LightSource's parameters (RISpec Appendix A defaults); None for a light that casts nothing (a name
    /// not built in and not like one), with one warning a name.
    fn light_params(
        &mut self,
        name: &rib_ast::RString,
        params: &ParamList,
        span: Span,
    ) -> Option<LightParams> {
        let n = name.to_string_lossy().into_owned();
        let nrgb = self.options.nrgb.clone();
        let res = Resolved {
            params,
            nrgb: nrgb.as_deref(),
        };
        let point = |p: &str, d: V3| {
            params
                .get(p)
                .and_then(|p| p.value.to_floats())
                .filter(|v| v.len() >= 3)
                .map_or(d, |v| v3(f(v[0]), f(v[1]), f(v[2])))
        };
        // Names we do not know: a documented guess from the name, with one warning.
        let base = match n.as_str() {
            "ambientlight" | "distantlight" | "pointlight" | "spotlight" => n.as_str(),
            s if s.contains("spot") => "spotlight",
            s if s.contains("distant") || s.contains("sun") => "distantlight",
            s if s.contains("ambient") => "ambientlight",
            s if s.contains("point") => "pointlight",
            _ => "",
        };
        if base != n {
            let msg = if base.is_empty() {
                format!("light shader \"{n}\" is not built in: it casts no light")
            } else {
                format!(
                    "light shader \"{n}\" is not built in: rendered as {base} with its parameters"
                )
            };
            self.warn(&format!("light {n}"), span, msg);
        }
        let base = match base {
            "ambientlight" => Base::Ambient,
            "distantlight" => Base::Distant,
            "pointlight" => Base::Point,
            "spotlight" => Base::Spot,
            _ => return None,
        };
        Some(LightParams {
            base,
            intensity: res.float("intensity").unwrap_or(1.0),
            lightcolor: res.color("lightcolor").unwrap_or([1.0; 3]),
            from: point("from", v3(0.0, 0.0, 0.0)),
            to: point("to", v3(0.0, 0.0, 1.0)),
            coneangle: res.float("coneangle").unwrap_or(30f64.to_radians()),
            conedeltaangle: res.float("conedeltaangle").unwrap_or(5f64.to_radians()),
            beamdistribution: res.float("beamdistribution").unwrap_or(2.0),
        })
    }

    fn scene(&mut self, prims: Vec<Primitive>, lights: Vec<Light>) -> Scene {
        let o = self.options.clone();
        let mut camera = self.current_camera();
        if o.lens.is_some() && !camera.is_perspective() {
            self.warn(
                "depth of field ortho",
                Span::default(),
                "DepthOfField with an orthographic projection (no lens model for it): the camera is a pinhole",
            );
        } else {
            camera.lens = o.lens;
        }
        Scene {
            frame: self.frame,
            options: o,
            camera,
            prims,
            lights,
        }
    }
}

/// `ctm · base⁻¹`, for an object recorded under `base`; the identity when `base` is singular.
fn relative(ctm: &M4, base: &M4) -> M4 {
    match invert(base) {
        Some(inv) => ctm.mul(&inv),
        None => M4::IDENTITY,
    }
}

/// General 4x4 inverse by Gauss-Jordan with partial pivoting; None when singular.
pub fn invert(m: &M4) -> Option<M4> {
    let mut a = m.0;
    let mut r = M4::IDENTITY.0;
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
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
