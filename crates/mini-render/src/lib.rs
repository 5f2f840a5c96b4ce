//! A bucketed REYES-style micro-renderer for validated RIB streams (issue 6).
//!
//! Data flow: items from `rib_lexer::Parser` → [`ri_validate::Validator`] (errors stop rendering) →
//! [`state::State`] (options, attributes, transforms, shaders, lights; declarations and color samples come
//! from the validator) → at WorldEnd a [`state::Scene`] → [`render::render`] (split, bin, buckets in parallel:
//! dice, shade, sample, filter) → an [`film::Image`] → [`film::write`] (exposure, quantize, PNG/TIFF/EXR).
//!
//! Invariant: the image depends only on the scene, never on the bucket size or the thread count; memory
//! beyond the scene description is bounded by a bucket.
//!
//! Choices where the spec leaves one (each documented where it is made):
//! * specular() exponent 8/roughness (PRMan-like, as Aqsis); no Surface or an unknown one: `defaultsurface`,
//!   Ci = Os·Cs·(0.2 + 0.8·|N·I|); an unknown light shader is read by its name (…spot…, …distant…) or casts
//!   nothing, with one warning either way (`shaders`, `state`).
//! * Filters are separable and normalised by Σw; triangle, catmull-rom and sinc follow their width (the RISpec
//!   forms do not); a support with no sample takes the nearest one (`filter`, `render`).
//! * Dicing: the nearest whole number of micropolygons of edge √ShadingRate, at most 256 a grid; split pieces
//!   dice at powers of two and are stitched to coarser neighbours; eye splits stop at 10 (`Option "limits"
//!   "eyesplits"`) with one warning (`dice`).
//! * ShadingInterpolation "constant" colours a micropolygon with the mean of its corners; "smooth"
//!   interpolates (`hider`). Depth is the nearest opaque surface's camera z (`film`).
//! * Projection resets the current transformation to identity (PRMan, Aqsis); ColorSamples colours reach
//!   RGB through their nRGB matrix (`state`).
//! * Motion blur (RENDER-NOTES §1.10): moving transformations (the camera's too) and deforming primitives
//!   are keys resampled to the shutter; a grid is diced with one lattice at every key, shaded once at
//!   shutter open, and each sample (its own stratified, jittered time) tests the micropolygon with raster
//!   x, y and camera z linearly between the bracketing projected keys. Color, Opacity, Surface,
//!   Atmosphere and LightSource keys (a shader's parameters interpolated; every key must name the same
//!   shader, a light the same handle, else the first key and one warning) are shaded at each key (at
//!   shutter open; a primitive lit by a moving light at that light's key times too, with every light as it
//!   is then) and the colours interpolated per sample: exact for what a shader is linear in (Ka, Kd, Ks,
//!   colours, intensity, lightcolor), a chord between the keys for the rest (roughness, fog distance, a
//!   light's position, direction and cone). A light's `from` and `to` interpolate in the coordinate system
//!   current at the LightSource; a light in a moving coordinate system stays where it is at shutter open.
//!   Other requests in a motion block (Projection) take their first key, with one warning (`state`,
//!   `hider`).
//! * Depth of field (RENDER-NOTES §1.11): a thin lens of radius 0.5·focallength/fstop; each sample's lens
//!   position (stratified, its own hash dimensions) shifts a vertex by a·(1/D − 1/z), signed (`camera`).
//! * Only what the scene calls for (RENDER-NOTES §1.12): a primitive that does not move over the shutter is
//!   static (no keys, no sample times); no lens samples without a finite fstop (`dice`, `hider`).

// Index loops over parallel per-vertex and per-sample arrays read more plainly than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod camera;
pub mod dice;
pub mod film;
pub mod filter;
pub mod hider;
pub mod lights;
pub mod math;
pub mod primvars;
pub mod render;
pub mod shaders;
pub mod shapes;
pub mod state;

pub use png;
pub use render::{Progress, RunSettings, Stats};
use ri_validate::{Diagnostic, Options, Validator};
use rib_ast::Item;
pub use state::{Display, Overrides, Warning};

/// How to render: command-line overrides, which frame, threads and buckets.
#[derive(Clone, Debug, Default)]
pub struct Settings {
    pub overrides: Overrides,
    /// Render only the frame with this number (FrameBegin's, or the ordinal of a world block without one).
    pub frame: Option<i32>,
    pub run: RunSettings,
    /// The items come through `rib_input::Stream`, which follows ReadArchive in place (the validator is
    /// told so); without it a ReadArchive is one warning and its archive is not read.
    pub follow_archives: bool,
    /// The sampling seed: 0 (the default) for the usual pattern, another value for an independent one
    /// (`rib render --sweep` renders its second reference so, to estimate the reference's own noise).
    pub seed: u64,
    /// Procedural "RunProgram" may run its program (`rib render --allow-procedurals`); without it each is
    /// skipped with one warning that says how to allow it.
    pub allow_procedurals: bool,
    /// Folders a DelayedReadArchive's file is looked for in (the top file's first), before the name as given.
    pub archive_dirs: Vec<std::path::PathBuf>,
}

/// A rendered frame and where it goes.
#[derive(Debug)]
pub struct Frame {
    pub number: Option<i32>,
    pub image: film::Image,
    pub film: film::Film,
    pub displays: Vec<Display>,
    pub stats: Stats,
}

/// What the renderer has to say, in stream order.
#[derive(Debug)]
pub enum Event {
    /// From the validator (errors stop rendering; warnings do not).
    Diagnostic(Diagnostic),
    /// Something the renderer does not support, once per kind.
    Warning(Warning),
    Frame(Box<Frame>),
}

/// The streaming renderer: feed it the parser's items.
pub struct Renderer {
    validator: Validator,
    state: state::State,
    settings: Settings,
    diags: Vec<Diagnostic>,
    errors: bool,
    /// RunProgram's programs, started once per command.
    programs: rib_input::procedural::Programs,
    /// Nesting of procedural expansions and inline-archive replays (capped at MAX_EXPANSION_DEPTH).
    depth: usize,
    /// Inline archives (ArchiveBegin "name" … ArchiveEnd): their items, replayed by ReadArchive "name".
    inline: std::collections::HashMap<Vec<u8>, std::sync::Arc<Vec<Item>>>,
    /// The inline archive being recorded: its name, items so far and the ArchiveBegin blocks open inside it.
    recording: Option<(Vec<u8>, Vec<Item>, u32)>,
}

/// Procedural expansions and inline-archive replays nested deeper than this are skipped with a warning.
const MAX_EXPANSION_DEPTH: usize = 16;

impl Renderer {
    pub fn new(settings: Settings) -> Renderer {
        Renderer {
            validator: Validator::new(Options::default()),
            state: state::State::new(
                settings.overrides.clone(),
                settings.frame,
                settings.follow_archives,
            ),
            settings,
            diags: Vec::new(),
            errors: false,
            programs: rib_input::procedural::Programs::new(),
            depth: 0,
            inline: std::collections::HashMap::new(),
            recording: None,
        }
    }

    /// Whether the validator reported an error (nothing is rendered from then on).
    pub fn had_errors(&self) -> bool {
        self.errors
    }

    pub fn item(&mut self, item: &Item, out: &mut Vec<Event>) {
        // Inline archives (ArchiveBegin/ArchiveEnd) are recorded, not drawn; the validator sees them as
        // recorded requests.
        if let Some(rec) = self.recording.as_mut() {
            match item.as_ref().map(|r| &r.value) {
                Ok(rib_ast::Request::ArchiveBegin(_)) => rec.2 += 1,
                Ok(rib_ast::Request::ArchiveEnd(_)) if rec.2 == 0 => {
                    let (name, items, _) = self.recording.take().expect("recording");
                    self.inline.insert(name, std::sync::Arc::new(items));
                    self.validator.item(item, &mut self.diags);
                    self.flush(out);
                    return;
                }
                Ok(rib_ast::Request::ArchiveEnd(_)) => rec.2 -= 1,
                _ => {}
            }
            rec.1.push(item.clone());
            self.validator.item(item, &mut self.diags);
            self.flush(out);
            return;
        }
        self.validator.item(item, &mut self.diags);
        self.flush(out);
        if self.errors {
            return;
        }
        let Ok(r) = item else { return };
        match &r.value {
            rib_ast::Request::ArchiveBegin(a) => {
                self.recording = Some((a.name.as_bytes().to_vec(), Vec::new(), 0));
                return;
            }
            rib_ast::Request::ReadArchive(a) => {
                if let Some(items) = self.inline.get(a.filename.as_bytes()).cloned() {
                    self.nested(r.span, out, |me, out| {
                        for it in items.iter() {
                            me.item(it, out);
                        }
                    });
                    return;
                }
            }
            _ => {}
        }
        let scene = self.state.request(&r.value, r.span, &self.validator);
        self.flush_warnings(out);
        let expansions: Vec<state::more::Expansion> = self.state.expansions.drain(..).collect();
        for e in expansions {
            self.expand(e, out);
        }
        if let Some(mut scene) = scene {
            scene.options.seed = self.settings.seed;
            let (image, stats) = render::render(&scene, &self.settings.run);
            if stats.eye_dropped > 0 {
                self.state.warn(
                    "eyesplits",
                    rib_ast::Span::default(),
                    format!(
                        "{} pieces crossing the eye plane were dropped after {} eye splits",
                        stats.eye_dropped, scene.options.eyesplits
                    ),
                );
            }
            if stats.depth_capped > 0 {
                self.state.warn(
                    "split depth",
                    rib_ast::Span::default(),
                    format!(
                        "{} pieces reached the split-depth cap and were diced coarsely",
                        stats.depth_capped
                    ),
                );
            }
            self.flush_warnings(out);
            out.push(Event::Frame(Box::new(Frame {
                number: scene.frame,
                image,
                film: scene.options.film,
                displays: scene.options.displays.clone(),
                stats,
            })));
        }
    }

    /// Runs `f` one expansion level deeper, unless that passes MAX_EXPANSION_DEPTH (one warning).
    fn nested(
        &mut self,
        span: rib_ast::Span,
        out: &mut Vec<Event>,
        f: impl FnOnce(&mut Renderer, &mut Vec<Event>),
    ) {
        if self.depth >= MAX_EXPANSION_DEPTH {
            self.state.warn(
                "expansion depth",
                span,
                format!("procedurals and inline archives nested more than {MAX_EXPANSION_DEPTH} deep: skipped"),
            );
            self.flush_warnings(out);
            return;
        }
        self.depth += 1;
        f(self, out);
        self.depth -= 1;
    }

    /// One procedural, in place (RIB-FACTS §3 Procedural notes).
    fn expand(&mut self, e: state::more::Expansion, out: &mut Vec<Event>) {
        use state::more::Expansion;
        match e {
            Expansion::Archive { file, span } => {
                // The input layer's search order: the top file's folder (archive_dirs), then the current one.
                let mut dirs: Vec<&std::path::Path> = self
                    .settings
                    .archive_dirs
                    .iter()
                    .map(|d| d.as_path())
                    .collect();
                dirs.push(std::path::Path::new("."));
                let found = rib_input::archive::candidates(std::path::Path::new(&file), &dirs)
                    .into_iter()
                    .find(|p| p.is_file());
                let Some(found) = found else {
                    self.state.warn(
                        &format!("DelayedReadArchive {file}"),
                        span,
                        format!("Procedural \"DelayedReadArchive\" \"{file}\": archive not found: skipped"),
                    );
                    self.flush_warnings(out);
                    return;
                };
                let source = match rib_input::Source::open(&found) {
                    Ok(s) => s,
                    Err(e) => {
                        self.state.warn(
                            &format!("DelayedReadArchive {file}"),
                            span,
                            format!("Procedural \"DelayedReadArchive\" \"{file}\": {e}: skipped"),
                        );
                        self.flush_warnings(out);
                        return;
                    }
                };
                let dir = found.parent().map(|d| d.to_path_buf()).unwrap_or_default();
                let extra = self.settings.archive_dirs.clone();
                let name = found.display().to_string();
                self.nested(span, out, move |me, out| {
                    let options = rib_input::Options {
                        archives: true,
                        archive_path: extra,
                        ..rib_input::Options::default()
                    };
                    let mut items = rib_input::Stream::new(source, &name, dir, options);
                    while let Some(it) = items.next(&mut rib_ast::NeverExpand) {
                        me.item(&it, out);
                    }
                });
            }
            Expansion::Program {
                command,
                data,
                detail,
                span,
            } => {
                if !self.settings.allow_procedurals {
                    self.state.warn(
                        "RunProgram not allowed",
                        span,
                        format!("Procedural \"RunProgram\" \"{command}\" is not run: pass --allow-procedurals to run programs a file names"),
                    );
                    self.flush_warnings(out);
                    return;
                }
                match self.programs.expand(&command, &data, detail, span) {
                    Ok(items) => self.nested(span, out, move |me, out| {
                        for it in &items {
                            me.item(it, out);
                        }
                    }),
                    Err(e) => {
                        self.state.warn(
                            &format!("RunProgram {command}"),
                            span,
                            format!("Procedural \"RunProgram\": {e}: skipped"),
                        );
                        self.flush_warnings(out);
                    }
                }
            }
        }
    }

    fn flush_warnings(&mut self, out: &mut Vec<Event>) {
        for w in self.state.warnings.drain(..) {
            out.push(Event::Warning(w));
        }
    }

    pub fn finish(&mut self, out: &mut Vec<Event>) {
        self.validator.finish(&mut self.diags);
        self.flush(out);
    }

    fn flush(&mut self, out: &mut Vec<Event>) {
        for d in self.diags.drain(..) {
            if d.is_error() {
                self.errors = true;
            }
            out.push(Event::Diagnostic(d));
        }
    }
}

/// Renders a whole buffer: the frames, or the messages of the validator's errors (tests, small inputs).
pub fn render_bytes(bytes: &[u8], settings: Settings) -> Result<Vec<Frame>, Vec<String>> {
    let mut r = Renderer::new(settings);
    let mut events = Vec::new();
    for item in rib_lexer::Parser::from_bytes(bytes) {
        r.item(&item, &mut events);
    }
    r.finish(&mut events);
    if r.had_errors() {
        return Err(events
            .iter()
            .filter_map(|e| match e {
                Event::Diagnostic(d) if d.is_error() => {
                    Some(format!("{}: {}", d.code.code, d.message))
                }
                _ => None,
            })
            .collect());
    }
    Ok(events
        .into_iter()
        .filter_map(|e| match e {
            Event::Frame(f) => Some(*f),
            _ => None,
        })
        .collect())
}
