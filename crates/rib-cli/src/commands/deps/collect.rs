//! The pipeline sink of `rib deps`: every file the stream names, as the items go by. Archives are what the
//! input layer followed (settled after the run from its file table, [`Collect::finish_with`]); the rest are
//! resolved here on the search paths as they stand where they are named.

use super::resolve::{self, Searched};
use crate::pipeline::{Out, Sink};
use rib_ast::{ErrorKind, Item, Procedural, Request, Span, Value};
use rib_input::ArchiveFile;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::io;
use std::path::{Path, PathBuf};

/// What a dependency is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    Archive,
    Shader,
    Texture,
    Output,
    Program,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Archive => "archive",
            Kind::Shader => "shader",
            Kind::Texture => "texture",
            Kind::Output => "output",
            Kind::Program => "program",
        }
    }
}

/// What was found for a dependency.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// On disk, at the path.
    Found(PathBuf),
    /// Nowhere it was looked for.
    Missing,
    /// The renderer's own (a standard shader, a `Pxr` plugin) and not found on the search path.
    Renderer,
    /// Written earlier in the stream (a MakeTexture's output read by a shader).
    Made,
    /// An output: whether the file is there already, and whether its folder is.
    Writes { exists: bool, folder: bool },
    /// An archive the input layer found but did not read (a cycle, too deep), with its words.
    NotRead(String),
}

impl Status {
    /// Whether a render would fail for want of it (`--missing`).
    pub fn missing(&self) -> bool {
        matches!(self, Status::Missing | Status::Writes { folder: false, .. })
    }
    pub fn word(&self) -> &'static str {
        match self {
            Status::Found(_) => "found",
            Status::Missing => "missing",
            Status::Renderer => "renderer",
            Status::Made => "made",
            Status::Writes { folder: false, .. } => "no-folder",
            Status::Writes { exists: true, .. } => "replaces",
            Status::Writes { .. } => "writes",
            Status::NotRead(_) => "not-read",
        }
    }
    pub fn exists(&self) -> bool {
        matches!(
            self,
            Status::Found(_) | Status::NotRead(_) | Status::Writes { exists: true, .. }
        )
    }
}

/// One dependency: the name as written, what was found, the first request that names it, how many do, and
/// the frames that need it.
#[derive(Clone, Debug)]
pub struct Dep {
    pub kind: Kind,
    pub name: String,
    pub status: Status,
    pub request: &'static str,
    pub span: Span,
    pub uses: usize,
    /// Frames (FrameBegin numbers) that name it.
    pub frames: BTreeSet<i32>,
    /// Named outside any frame: every frame needs it.
    pub every_frame: bool,
}

/// A ReadArchive or DelayedReadArchive, settled once the input layer's file table is known.
struct ArchiveRef {
    name: String,
    request: &'static str,
    span: Span,
    frame: Option<i32>,
    /// The input layer's warning, when it did not read it.
    not_read: Option<String>,
}

/// The search paths a dependency is looked for on.
struct Paths {
    shader: Searched,
    texture: Searched,
    procedural: Searched,
    rixplugin: Searched,
}

/// What `rib deps` gives besides the files.
#[derive(Clone, Debug, Default)]
pub struct Folders {
    pub shader: Vec<PathBuf>,
    pub texture: Vec<PathBuf>,
    pub procedural: Vec<PathBuf>,
}

pub struct Collect {
    top_dir: PathBuf,
    paths: Paths,
    deps: Vec<Dep>,
    /// Index of a dependency by kind and where it was found (or its name when not found).
    index: HashMap<(Kind, String), usize>,
    /// Lookups done, by kind, name and search path generation.
    cache: HashMap<(Kind, String, u32), Status>,
    archives: Vec<ArchiveRef>,
    /// The archive reference the next item may say was not read.
    last_archive: Option<usize>,
    /// Inline archive names: a ReadArchive of one is no file.
    inline: HashSet<Vec<u8>>,
    /// ArchiveBegin blocks open, by file: their requests count where they are replayed.
    defining: HashMap<u32, u32>,
    frame: Option<i32>,
    /// Files the stream writes (Make* outputs, Displays), by name as written.
    made: HashSet<String>,
    /// The FrameBegin numbers seen.
    pub frames_seen: BTreeSet<i32>,
}

impl Collect {
    pub fn new(top_dir: PathBuf, folders: &Folders) -> Self {
        let paths = Paths {
            shader: Searched::new(&folders.shader, &top_dir),
            texture: Searched::new(&folders.texture, &top_dir),
            procedural: Searched::new(&folders.procedural, &top_dir),
            rixplugin: Searched::new(&folders.shader, &top_dir),
        };
        Collect {
            top_dir,
            paths,
            deps: Vec::new(),
            index: HashMap::new(),
            cache: HashMap::new(),
            archives: Vec::new(),
            last_archive: None,
            inline: HashSet::new(),
            defining: HashMap::new(),
            frame: None,
            made: HashSet::new(),
            frames_seen: BTreeSet::new(),
        }
    }

    /// The dependencies, archives settled against the input layer's file table: kinds in order, each in
    /// the order first named.
    pub fn finish_with(&mut self, files: &[ArchiveFile]) -> Vec<Dep> {
        let read: HashMap<Span, &ArchiveFile> = files
            .iter()
            .filter_map(|f| f.from.map(|from| (from, f)))
            .collect();
        for a in std::mem::take(&mut self.archives) {
            let status = match (&a.not_read, read.get(&a.span)) {
                (_, Some(f)) => Status::Found(PathBuf::from(&f.name)),
                (Some(m), None) if m.contains("not found") => Status::Missing,
                (Some(m), None) => Status::NotRead(m.clone()),
                // Read, but nothing came of it that the table shows (cannot happen: a read archive is a file).
                (None, None) => Status::Missing,
            };
            let key = match &status {
                Status::Found(p) => p.display().to_string(),
                _ => a.name.clone(),
            };
            self.add(
                Kind::Archive,
                a.name,
                key,
                status,
                a.request,
                a.span,
                a.frame,
            );
        }
        let mut deps = std::mem::take(&mut self.deps);
        // A stable sort: by kind, the order named within each.
        deps.sort_by_key(|d| d.kind);
        deps
    }

    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        kind: Kind,
        name: String,
        key: String,
        status: Status,
        request: &'static str,
        span: Span,
        frame: Option<i32>,
    ) {
        let i = *self.index.entry((kind, key)).or_insert_with(|| {
            self.deps.push(Dep {
                kind,
                name,
                status,
                request,
                span,
                uses: 0,
                frames: BTreeSet::new(),
                every_frame: false,
            });
            self.deps.len() - 1
        });
        let d = &mut self.deps[i];
        d.uses += 1;
        match frame {
            Some(f) => {
                d.frames.insert(f);
            }
            None => d.every_frame = true,
        }
    }

    /// A dependency named by `request` at `span`, looked up once per search path state.
    fn named(&mut self, kind: Kind, name: &str, request: &'static str, span: Span, rich: bool) {
        if name.is_empty() {
            return;
        }
        let generation = match kind {
            Kind::Shader if rich => {
                self.paths.rixplugin.generation * 65536 + self.paths.shader.generation
            }
            Kind::Shader => self.paths.shader.generation,
            Kind::Texture => self.paths.texture.generation,
            Kind::Program => self.paths.procedural.generation,
            Kind::Output | Kind::Archive => 0,
        };
        let made = kind == Kind::Texture && self.made.contains(name);
        let cache_key = (
            kind,
            format!("{}{name}", if rich { "ris:" } else { "" }),
            generation,
        );
        let status = match self.cache.get(&cache_key) {
            Some(s) if !made => s.clone(),
            _ => {
                let s = if made {
                    Status::Made
                } else {
                    self.look_up(kind, name, rich)
                };
                self.cache.insert(cache_key, s.clone());
                s
            }
        };
        let key = match &status {
            Status::Found(p) => p.display().to_string(),
            _ => name.to_string(),
        };
        if kind == Kind::Output {
            self.made.insert(name.to_string());
        }
        self.add(
            kind,
            name.to_string(),
            key,
            status,
            request,
            span,
            self.frame,
        );
    }

    fn look_up(&self, kind: Kind, name: &str, rich: bool) -> Status {
        let found = |p: Option<PathBuf>| p.map_or(Status::Missing, Status::Found);
        match kind {
            Kind::Shader => {
                let mut hit = None;
                if rich {
                    // A RIS plugin: NAME.so on the rixplugin path (PRMan docs, `Option "searchpath"
                    // "rixplugin"`), or an OSL shader on the shader path.
                    hit = resolve::find(
                        self.paths.rixplugin.dirs(),
                        &resolve::shader_names(name, &["so"]),
                    );
                }
                let hit = hit.or_else(|| {
                    resolve::find(self.paths.shader.dirs(), &resolve::shader_names(name, &[]))
                });
                match hit {
                    Some(p) => Status::Found(p),
                    None if resolve::STANDARD_SHADERS.contains(&name)
                        || resolve::renderer_plugin(name) =>
                    {
                        Status::Renderer
                    }
                    None => Status::Missing,
                }
            }
            Kind::Texture => found(resolve::find(
                self.paths.texture.dirs(),
                &[name.to_string()],
            )),
            Kind::Program => found(resolve::find_program(name, self.paths.procedural.dirs())),
            Kind::Output => {
                let p = self.top_dir.join(name);
                let folder = p
                    .parent()
                    .is_none_or(|d| d.as_os_str().is_empty() || d.is_dir());
                Status::Writes {
                    exists: p.is_file(),
                    folder,
                }
            }
            Kind::Archive => Status::Missing,
        }
    }

    /// The texture and map parameters of a shader request.
    fn params(&mut self, request: &'static str, params: &rib_ast::ParamList, span: Span) {
        for p in params.iter() {
            let values: Vec<String> = match &p.value {
                Value::Str(s) => vec![s.to_string_lossy().into_owned()],
                Value::Strs(v) => v.iter().map(|s| s.to_string_lossy().into_owned()).collect(),
                _ => continue,
            };
            for v in values {
                if resolve::names_texture(p.name(), &v) {
                    self.named(Kind::Texture, &v, request, span, false);
                }
            }
        }
    }

    fn shader(
        &mut self,
        request: &'static str,
        name: &rib_ast::RString,
        params: &rib_ast::ParamList,
        span: Span,
        ris: bool,
    ) {
        self.named(Kind::Shader, &name.to_string_lossy(), request, span, ris);
        self.params(request, params, span);
    }

    fn request(&mut self, r: &Request, span: Span) {
        let Some(name) = r.id().map(rib_ast::RequestId::name) else {
            return;
        };
        let s = |x: &rib_ast::RString| x.to_string_lossy().into_owned();
        match r {
            Request::FrameBegin(f) => {
                self.frame = Some(f.frame);
                self.frames_seen.insert(f.frame);
            }
            Request::FrameEnd(_) => self.frame = None,
            Request::RiOption(o) if o.name.as_bytes() == b"searchpath" => {
                for p in o.params.iter() {
                    let value = match &p.value {
                        Value::Str(v) => v.to_string_lossy().into_owned(),
                        Value::Strs(v) if !v.is_empty() => v[0].to_string_lossy().into_owned(),
                        _ => continue,
                    };
                    let top = self.top_dir.clone();
                    match p.name() {
                        b"shader" => self.paths.shader.set(&value, &top),
                        b"texture" => self.paths.texture.set(&value, &top),
                        b"procedural" => self.paths.procedural.set(&value, &top),
                        b"rixplugin" => self.paths.rixplugin.set(&value, &top),
                        _ => {}
                    }
                }
            }
            Request::ReadArchive(a) if !self.inline.contains(a.filename.as_bytes()) => {
                self.archive(s(&a.filename), name, span);
            }
            Request::Procedural(p) => self.procedural(p, span),
            Request::Surface(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Displacement(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Atmosphere(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Interior(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Exterior(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Imager(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Deformation(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::VPSurface(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::VPInterior(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::VPAtmosphere(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::LightSource(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::AreaLightSource(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Shader(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::ShaderLayer(x) => self.shader(name, &x.name, &x.params, span, false),
            Request::Bxdf(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::Pattern(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::Light(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::LightFilter(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::Displace(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::Integrator(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::DisplayFilter(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::SampleFilter(x) => self.shader(name, &x.name, &x.params, span, true),
            Request::Display(d) => {
                let file = s(&d.name);
                let file = file.strip_prefix('+').unwrap_or(&file);
                // The "framebuffer" display type shows the image rather than writing a file (RISpec 3.2,
                // Display), as PRMan's "it" and X11 windows do.
                let ty = d.type_.as_bytes();
                if !matches!(ty, b"framebuffer" | b"it" | b"x11") {
                    self.named(Kind::Output, file, name, span, false);
                }
            }
            Request::MakeTexture(m) => self.make(name, &[&m.picturename], &m.texturename, span),
            Request::MakeBump(m) => self.make(name, &[&m.picturename], &m.texturename, span),
            Request::MakeLatLongEnvironment(m) => {
                self.make(name, &[&m.picturename], &m.texturename, span)
            }
            Request::MakeCubeFaceEnvironment(m) => self.make(
                name,
                &[&m.px, &m.nx, &m.py, &m.ny, &m.pz, &m.nz],
                &m.texturename,
                span,
            ),
            Request::MakeShadow(m) => self.make(name, &[&m.picturename], &m.texturename, span),
            Request::MakeOcclusion(m) => {
                let inputs: Vec<&rib_ast::RString> = m.picturenames.iter().collect();
                self.make(name, &inputs, &m.shadowname, span)
            }
            Request::MakeBrickMap(m) => {
                let inputs: Vec<&rib_ast::RString> = m.ptcnames.iter().collect();
                self.make(name, &inputs, &m.bkmname, span)
            }
            Request::System(c) => {
                let cmd = s(&c.command);
                self.named(Kind::Program, resolve::program_of(&cmd), name, span, false);
            }
            _ => {}
        }
    }

    /// A Make* request: its inputs read (from the top file's folder, where the renderer runs), its output
    /// written.
    fn make(
        &mut self,
        request: &'static str,
        inputs: &[&rib_ast::RString],
        output: &rib_ast::RString,
        span: Span,
    ) {
        for i in inputs {
            let name = i.to_string_lossy().into_owned();
            // An input the stream made (a MakeShadow of a depth map it rendered) is there by then.
            let status = if self.made.contains(&name) {
                Status::Made
            } else {
                let p = if Path::new(&name).is_absolute() {
                    PathBuf::from(&name)
                } else {
                    self.top_dir.join(&name)
                };
                if p.is_file() {
                    Status::Found(p)
                } else {
                    Status::Missing
                }
            };
            let key = match &status {
                Status::Found(p) => p.display().to_string(),
                _ => name.clone(),
            };
            self.add(Kind::Texture, name, key, status, request, span, self.frame);
        }
        self.named(
            Kind::Output,
            &output.to_string_lossy(),
            request,
            span,
            false,
        );
    }

    fn archive(&mut self, name: String, request: &'static str, span: Span) {
        self.archives.push(ArchiveRef {
            name,
            request,
            span,
            frame: self.frame,
            not_read: None,
        });
        self.last_archive = Some(self.archives.len() - 1);
    }

    fn procedural(&mut self, p: &Procedural, span: Span) {
        let arg = |i: usize| p.args.get(i).map(|s| s.to_string_lossy().into_owned());
        match p.subdivfunc.as_bytes() {
            b"DelayedReadArchive" => {
                if let Some(file) = arg(0) {
                    self.archive(file, "Procedural \"DelayedReadArchive\"", span);
                }
            }
            b"RunProgram" => {
                if let Some(cmd) = arg(0) {
                    self.named(
                        Kind::Program,
                        resolve::program_of(&cmd),
                        "Procedural \"RunProgram\"",
                        span,
                        false,
                    );
                }
            }
            b"DynamicLoad" => {
                if let Some(dso) = arg(0) {
                    self.named(
                        Kind::Program,
                        &dso,
                        "Procedural \"DynamicLoad\"",
                        span,
                        false,
                    );
                }
            }
            _ => {}
        }
    }

    /// Whether `item` is inside an inline archive's definition (counted where it is replayed), keeping
    /// count of the definitions as they open and close.
    fn in_definition(&mut self, r: &Request, file: u32) -> bool {
        let depth = self.defining.entry(file).or_insert(0);
        match r {
            Request::ArchiveBegin(a) => {
                self.inline.insert(a.name.as_bytes().to_vec());
                *depth += 1;
                true
            }
            Request::ArchiveEnd(_) if *depth > 0 => {
                *depth -= 1;
                true
            }
            _ => *depth > 0,
        }
    }
}

impl Sink for Collect {
    fn item(&mut self, item: &Item, _out: &mut Out) -> io::Result<()> {
        let last = self.last_archive.take();
        match item {
            Ok(r) => {
                if !self.in_definition(&r.value, r.span.file) {
                    self.request(&r.value, r.span);
                }
            }
            Err(e)
                if matches!(
                    e.kind,
                    ErrorKind::ArchiveNotRead | ErrorKind::ProceduralNotExpanded
                ) =>
            {
                if let Some(a) = last.and_then(|i| self.archives.get_mut(i)) {
                    if a.span == e.span {
                        a.not_read = Some(e.message.clone());
                    }
                }
            }
            Err(_) => {}
        }
        Ok(())
    }
    fn finish(&mut self, _out: &mut Out) -> io::Result<()> {
        Ok(())
    }
    /// Every DelayedReadArchive is read (any of them could be drawn); nothing is run.
    fn expand(&mut self, p: &Procedural, _span: Span) -> Option<Option<f64>> {
        Some((p.subdivfunc.as_bytes() == b"DelayedReadArchive").then_some(f64::INFINITY))
    }
}
