//! `rib render`: the parser's stream through the validator into `mini_render`, each frame written to its
//! Display outputs (format by the name's extension; see `mini_render::film`).

use crate::input;
use crate::ExitStatus;
use mini_render::film::{self, Channels};
use mini_render::{
    Display, Event, Frame, Overrides, Progress, Renderer, RunSettings, Settings, Warning,
};
use ri_validate::{position, Severity};
use rib_ast::{ExpandProcedural, Item, Request, Span};
use rib_lexer::{Expander, Parser};
use std::collections::{HashMap, HashSet};
use std::io::IsTerminal;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Procedural expansions and inline-archive replays nested deeper than this are skipped with a warning.
const MAX_EXPANSION_DEPTH: usize = 16;

/// What the renderer expanded itself before issue 13, until the rib-input crate takes it over (the
/// integrator replaces this with `rib_input`): after each item, an inline archive (ArchiveBegin "name" …
/// ArchiveEnd) is recorded and replayed at each ReadArchive "name", and a Procedural "DelayedReadArchive" or
/// "RunProgram" is expanded in place when the renderer answers `ExpandProcedural::detail` (RunProgram only
/// when allowed). Its warnings are the renderer's old ones, once a kind.
pub(crate) struct Expanding {
    programs: rib_lexer::procedural::Programs,
    /// Folders a DelayedReadArchive's file is looked for in (the top file's first), before the current one.
    archive_dirs: Vec<PathBuf>,
    allow_procedurals: bool,
    inline: HashMap<Vec<u8>, Arc<Vec<Item>>>,
    /// The inline archive being recorded: its name, items so far and the ArchiveBegin blocks open inside it.
    recording: Option<(Vec<u8>, Vec<Item>, u32)>,
    depth: usize,
    warned: HashSet<String>,
}

impl Expanding {
    pub(crate) fn new(archive_dirs: Vec<PathBuf>, allow_procedurals: bool) -> Expanding {
        Expanding {
            programs: rib_lexer::procedural::Programs::new(),
            archive_dirs,
            allow_procedurals,
            inline: HashMap::new(),
            recording: None,
            depth: 0,
            warned: HashSet::new(),
        }
    }

    /// One item for the renderer, then what it expands to.
    pub(crate) fn item(&mut self, r: &mut Renderer, item: &Item, out: &mut Vec<Event>) {
        if let Some(rec) = self.recording.as_mut() {
            match item.as_ref().map(|r| &r.value) {
                Ok(Request::ArchiveBegin(_)) => rec.2 += 1,
                Ok(Request::ArchiveEnd(_)) if rec.2 == 0 => {
                    let (name, items, _) = self.recording.take().expect("recording");
                    self.inline.insert(name, Arc::new(items));
                    r.item(item, out);
                    return;
                }
                Ok(Request::ArchiveEnd(_)) => rec.2 -= 1,
                _ => {}
            }
            rec.1.push(item.clone());
            r.item(item, out);
            return;
        }
        r.item(item, out);
        if r.had_errors() {
            return;
        }
        let Ok(req) = item else { return };
        match &req.value {
            Request::ArchiveBegin(a) => {
                self.recording = Some((a.name.as_bytes().to_vec(), Vec::new(), 0));
            }
            Request::ReadArchive(a) => {
                if let Some(items) = self.inline.get(a.filename.as_bytes()).cloned() {
                    self.nested(req.span, out, |me, out| {
                        for it in items.iter() {
                            me.item(r, it, out);
                        }
                    });
                }
            }
            Request::Procedural(p) => {
                if let Some(detail) = r.detail(p, req.span) {
                    self.expand(r, p, detail, req.span, out);
                }
            }
            _ => {}
        }
    }

    fn warn(&mut self, kind: &str, span: Span, message: String, out: &mut Vec<Event>) {
        if self.warned.insert(kind.to_string()) {
            out.push(Event::Warning(Warning { span, message }));
        }
    }

    /// Runs `f` one expansion level deeper, unless that passes MAX_EXPANSION_DEPTH (one warning).
    fn nested(
        &mut self,
        span: Span,
        out: &mut Vec<Event>,
        f: impl FnOnce(&mut Expanding, &mut Vec<Event>),
    ) {
        if self.depth >= MAX_EXPANSION_DEPTH {
            let message = format!(
                "procedurals and inline archives nested more than {MAX_EXPANSION_DEPTH} deep: skipped"
            );
            self.warn("expansion depth", span, message, out);
            return;
        }
        self.depth += 1;
        f(self, out);
        self.depth -= 1;
    }

    /// One procedural, in place (RISpec 3.2 §5.7).
    fn expand(
        &mut self,
        r: &mut Renderer,
        p: &rib_ast::Procedural,
        detail: f64,
        span: Span,
        out: &mut Vec<Event>,
    ) {
        let arg = |i: usize| p.args.get(i).map(|s| s.to_string_lossy().into_owned());
        match p.subdivfunc.as_bytes() {
            b"DelayedReadArchive" => {
                let file = arg(0).unwrap_or_default();
                // The search order: the top file's folder (archive_dirs), then the current one.
                let mut dirs: Vec<&Path> = self.archive_dirs.iter().map(|d| d.as_path()).collect();
                dirs.push(Path::new("."));
                let found = rib_lexer::archive::candidates(Path::new(&file), &dirs)
                    .into_iter()
                    .find(|p| p.is_file());
                let kind = format!("DelayedReadArchive {file}");
                let Some(found) = found else {
                    let message = format!(
                        "Procedural \"DelayedReadArchive\" \"{file}\": archive not found: skipped"
                    );
                    return self.warn(&kind, span, message, out);
                };
                let source = match rib_lexer::Source::open(&found) {
                    Ok(s) => s,
                    Err(e) => {
                        let message =
                            format!("Procedural \"DelayedReadArchive\" \"{file}\": {e}: skipped");
                        return self.warn(&kind, span, message, out);
                    }
                };
                let dir = found.parent().map(|d| d.to_path_buf()).unwrap_or_default();
                let extra = self.archive_dirs.clone();
                let name = found.display().to_string();
                self.nested(span, out, move |me, out| {
                    let items = Expander::new(Parser::new(source), &name, dir, extra);
                    for it in items {
                        me.item(r, &it, out);
                    }
                });
            }
            b"RunProgram" => {
                let (command, data) = (arg(0).unwrap_or_default(), arg(1).unwrap_or_default());
                if !self.allow_procedurals {
                    let message = format!(
                        "Procedural \"RunProgram\" \"{command}\" is not run: pass --allow-procedurals to run programs a file names"
                    );
                    return self.warn("RunProgram not allowed", span, message, out);
                }
                match self.programs.expand(&command, &data, detail, span) {
                    Ok(items) => self.nested(span, out, move |me, out| {
                        for it in &items {
                            me.item(r, it, out);
                        }
                    }),
                    Err(e) => {
                        let message = format!("Procedural \"RunProgram\": {e}: skipped");
                        self.warn(&format!("RunProgram {command}"), span, message, out);
                    }
                }
            }
            b"DynamicLoad" => self.warn(
                "DynamicLoad",
                span,
                "Procedural \"DynamicLoad\" is not supported (a DSO needs RenderMan's C interface): skipped"
                    .to_string(),
                out,
            ),
            other => {
                let name = String::from_utf8_lossy(other).into_owned();
                let message = format!("Procedural \"{name}\" is not a known procedural: skipped");
                self.warn(&format!("procedural {name}"), span, message, out);
            }
        }
    }
}

/// The arguments of `rib render`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The RIB file to render; `-` reads standard input.
    #[arg(value_name = "FILE")]
    pub file: String,
    /// Output file for the first Display of each frame (a second and later frame get their number before
    /// the extension). The format follows the extension: .png, .tif/.tiff, .exr (TIFF otherwise).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Render only the frame with this number.
    #[arg(long, value_name = "N")]
    pub frame: Option<i32>,
    /// Worker threads (default: one a core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// PixelSamples N N, over the file's.
    #[arg(long, value_name = "N")]
    pub samples: Option<u32>,
    /// ShadingRate R for every primitive, over the file's.
    #[arg(long, value_name = "R")]
    pub shading_rate: Option<f64>,
    /// Resolution, over the file's Format.
    #[arg(long, num_args = 2, value_names = ["W", "H"])]
    pub res: Option<Vec<u32>>,
    /// Bucket edge in pixels (the image does not depend on it).
    #[arg(long, value_name = "PIXELS", default_value_t = 64)]
    pub bucket_size: u32,
    /// Print the time of each stage, the counts of pieces, grids, micropolygons and samples, and peak memory.
    #[arg(long)]
    pub stats: bool,
    /// What quality costs: render a reference and the scene's first frame over a grid of PixelSamples and
    /// ShadingRate, and print a table of wall time, micropolygons, samples, RMSE and PSNR against the
    /// reference (whose own noise is estimated from a second reference with another seed). Writes no image.
    #[arg(long)]
    pub sweep: bool,
    /// With --sweep: the PixelSamples (per axis) to try.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_values_t = [1u32, 2, 4, 8])]
    pub sweep_samples: Vec<u32>,
    /// With --sweep: the ShadingRates to try.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_values_t = [4.0f64, 1.0, 0.25])]
    pub sweep_rates: Vec<f64>,
    /// With --sweep: the reference's PixelSamples (per axis).
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub reference_samples: u32,
    /// With --sweep: the reference's ShadingRate.
    #[arg(long, value_name = "R", default_value_t = 0.1)]
    pub reference_rate: f64,
    /// With --sweep: also draw error against time for each ShadingRate into this SVG file.
    #[arg(long, value_name = "SVG")]
    pub plot: Option<PathBuf>,
    /// With --sweep: print the results as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Let Procedural "RunProgram" run the programs the file names (RIB on their standard output). Without
    /// it each RunProgram is skipped with one warning.
    #[arg(long)]
    pub allow_procedurals: bool,
}

/// `rib render --sweep`: the table (or JSON) on standard output, the plot where asked.
fn sweep(args: &Args, out: &mut dyn Write, err: &mut dyn Write) -> ExitStatus {
    let bytes = if args.file == "-" {
        let mut b = Vec::new();
        if let Err(e) = std::io::Read::read_to_end(&mut std::io::stdin(), &mut b) {
            let _ = writeln!(err, "rib: <stdin>: {e}");
            return ExitStatus::Trouble;
        }
        b
    } else {
        let mut b = Vec::new();
        let opened = rib_lexer::Source::open(std::path::Path::new(&args.file))
            .and_then(|mut s| std::io::Read::read_to_end(&mut s, &mut b));
        if let Err(e) = opened {
            let _ = writeln!(err, "rib: {}: {e}", args.file);
            return ExitStatus::Trouble;
        }
        b
    };
    let dir = std::path::Path::new(&args.file)
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let grid = crate::sweep::Grid {
        samples: args.sweep_samples.clone(),
        rates: args.sweep_rates.clone(),
        reference: (args.reference_samples, args.reference_rate),
    };
    let report = crate::sweep::run(&grid, &mut |s| {
        crate::sweep::render_setting(&bytes, &dir, s, args.threads)
    });
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "rib render --sweep: {}: {e}", args.file);
            return ExitStatus::Errors;
        }
    };
    let text = if args.json {
        crate::sweep::json(&report)
    } else {
        crate::sweep::table(&report)
    };
    if out
        .write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .is_err()
    {
        return ExitStatus::Trouble;
    }
    if let Some(plot) = &args.plot {
        let svg = crate::sweep::svg(&report, &format!("rib render --sweep {}", args.file));
        if let Err(e) = write_atomically(plot, svg.as_bytes()) {
            let _ = writeln!(err, "rib render --sweep: {}: {e}", plot.display());
            return ExitStatus::Trouble;
        }
    }
    ExitStatus::Clean
}

/// Writes a file through a temporary file beside it and a rename: complete, or not there at all.
fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// The name a display is written to: `-o` for the first, the frame number before the extension from the
/// second rendered frame on; a "framebuffer" without a known extension gets ".tif".
fn output_path(
    args: &Args,
    frame: &Frame,
    displays: &[Display],
    index: usize,
    rendered: usize,
) -> PathBuf {
    let d = &displays[index];
    let mut p = match (&args.output, index) {
        (Some(o), 0) => o.clone(),
        _ => PathBuf::from(&d.name),
    };
    if d.ty == "framebuffer" && (args.output.is_none() || index > 0) {
        let known = p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
            matches!(
                e.to_ascii_lowercase().as_str(),
                "png" | "tif" | "tiff" | "exr"
            )
        });
        if !known {
            p.set_extension("tif");
        }
    }
    if index == 0 && args.output.is_some() && rendered > 0 {
        let n = frame.number.unwrap_or(rendered as i32 + 1);
        let stem = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let name = match p.extension() {
            Some(e) => format!("{stem}.{n:04}.{}", e.to_string_lossy()),
            None => format!("{stem}.{n:04}"),
        };
        p.set_file_name(name);
    }
    p
}

/// Runs `rib render`: exit status 0 when every frame was written, 1 when the input has errors (nothing more
/// is rendered after the first), 2 when the input cannot be opened or an output cannot be written.
pub fn run(args: &Args, out: &mut dyn Write, err: &mut dyn Write) -> ExitStatus {
    if args.sweep {
        return sweep(args, out, err);
    }
    let inp = match input::open(&args.file) {
        Ok(i) => i,
        Err(e) => {
            let _ = writeln!(err, "rib: {e}");
            return ExitStatus::Trouble;
        }
    };
    let settings = Settings {
        overrides: Overrides {
            samples: args.samples,
            shading_rate: args.shading_rate,
            res: args.res.as_ref().map(|r| (r[0].max(1), r[1].max(1))),
        },
        frame: args.frame,
        seed: 0,
        run: RunSettings {
            threads: args.threads,
            bucket_size: args.bucket_size.max(1),
            // A progress bar on standard error when it is a terminal (indicatif), cleared when a frame is done.
            progress: std::io::stderr().is_terminal().then(|| {
                let bar = indicatif::ProgressBar::new(0);
                bar.set_style(
                    indicatif::ProgressStyle::with_template(
                        "rendering {bar:40} {percent:>3}% ({pos}/{len} buckets, {elapsed})",
                    )
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                let p: Progress = Arc::new(move |done, total| {
                    bar.set_length(total as u64);
                    bar.set_position(done as u64);
                    if done == total {
                        bar.finish_and_clear();
                        bar.reset();
                    }
                });
                p
            }),
        },
    };
    let main_name = inp.name.clone();
    let mut r = Renderer::new(settings);
    let archive_dirs = match args.file.as_str() {
        "-" => Vec::new(),
        f => Path::new(f)
            .parent()
            .map(|d| vec![d.to_path_buf()])
            .unwrap_or_default(),
    };
    let mut expanding = Expanding::new(archive_dirs, args.allow_procedurals);
    // ReadArchive is followed in place by the input layer (beside the including file first).
    let dir = match inp.name.as_str() {
        "<stdin>" => PathBuf::from("."),
        n => std::path::Path::new(n)
            .parent()
            .map(|p| p.to_path_buf())
            .unwrap_or_default(),
    };
    let mut parser = Expander::new(Parser::new(inp.reader), &inp.name, dir, Vec::new());
    let mut events = Vec::new();
    let mut status = ExitStatus::Clean;
    let mut rendered = 0usize;
    let mut since = Instant::now();
    let mut done = false;
    while !done {
        if !parser.next_with(|item| expanding.item(&mut r, item, &mut events)) {
            r.finish(&mut events);
            done = true;
        }
        for e in events.drain(..) {
            let file_of = |s: &rib_ast::Span| {
                parser
                    .files()
                    .get(s.file as usize)
                    .map_or(main_name.clone(), |f| f.name.clone())
            };
            match e {
                Event::Diagnostic(d) => {
                    let name = file_of(&d.span);
                    let level = match d.severity {
                        Severity::Error => "error",
                        Severity::Warning => "warning",
                    };
                    let _ = writeln!(
                        err,
                        "{name}:{}: {level}[{}]: {}",
                        position(&d.span),
                        d.code.code,
                        d.message
                    );
                }
                Event::Warning(w) => {
                    let name = file_of(&w.span);
                    let at = if w.span == rib_ast::Span::default() {
                        name.clone()
                    } else {
                        format!("{name}:{}", position(&w.span))
                    };
                    let _ = writeln!(err, "{at}: warning: {}", w.message);
                }
                Event::Frame(f) => {
                    let read = since
                        .elapsed()
                        .saturating_sub(f.stats.split + f.stats.sample);
                    if write_frame(args, &f, rendered, read, err).is_err() {
                        status = ExitStatus::Trouble;
                    }
                    rendered += 1;
                    since = Instant::now();
                }
            }
        }
    }
    let name = main_name;
    if r.had_errors() {
        let _ = writeln!(err, "{name}: not rendered further: the input has errors");
        return status.max(ExitStatus::Errors);
    }
    if rendered == 0 {
        let what = match args.frame {
            Some(n) => format!("no frame numbered {n}"),
            None => "no WorldBegin/WorldEnd block".to_string(),
        };
        let _ = writeln!(err, "{name}: nothing rendered: {what}");
        return status.max(ExitStatus::Errors);
    }
    status
}

/// Writes a frame's outputs; `read` is the time spent reading and building its scene (for --stats).
fn write_frame(
    args: &Args,
    frame: &Frame,
    rendered: usize,
    read: Duration,
    err: &mut dyn Write,
) -> Result<(), ()> {
    let t0 = Instant::now();
    let mut displays = frame.displays.clone();
    if displays.is_empty() {
        // No Display: "ri.tif", as Aqsis does.
        displays.push(Display {
            name: "ri.tif".into(),
            ty: "file".into(),
            channels: Channels {
                rgb: true,
                a: true,
                z: false,
            },
            quantize: None,
            span: Default::default(),
        });
    }
    let mut ok = true;
    let mut written: Vec<PathBuf> = Vec::new();
    for (i, d) in displays.iter().enumerate() {
        let mut path = output_path(args, frame, &displays, i, rendered);
        // A framebuffer named like another output of the frame (Aqsis' `+x.tif` "framebuffer" beside `x.tif`)
        // goes to `x.framebuffer.tif` rather than over it.
        if d.ty == "framebuffer" && written.contains(&path) {
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let ext = path
                .extension()
                .map(|e| e.to_string_lossy().into_owned())
                .unwrap_or_default();
            path.set_file_name(format!("{stem}.framebuffer.{ext}"));
        }
        written.push(path.clone());
        let format = film::format_for(&path, &d.ty);
        let film = film::Film {
            quantize: d.quantize.unwrap_or(frame.film.quantize),
            ..frame.film
        };
        let written = film::encode(&frame.image, &film, format, d.channels)
            .and_then(|bytes| write_atomically(&path, &bytes));
        if let Err(e) = written {
            let _ = writeln!(err, "rib: {}: {e}", path.display());
            ok = false;
        }
    }
    if args.stats {
        let s = &frame.stats;
        let _ = writeln!(
            err,
            "frame {}: read and build {:.3} s, split {:.3} s, buckets {:.3} s, output {:.3} s; {} pieces, {} grids, \
             {} micropolygons, {} samples, {} sample tests",
            frame.number.map_or("-".to_string(), |n| n.to_string()),
            read.as_secs_f64(),
            s.split.as_secs_f64(),
            s.sample.as_secs_f64(),
            t0.elapsed().as_secs_f64(),
            s.pieces,
            s.grids,
            s.micropolygons,
            s.samples,
            s.sample_tests
        );
        if let Some(kb) = peak_rss_kb() {
            let _ = writeln!(err, "peak memory (RSS): {:.1} MB", kb as f64 / 1024.0);
        }
    }
    if ok {
        Ok(())
    } else {
        Err(())
    }
}

/// Peak resident set size of this process in KiB (Linux `VmHWM`); None elsewhere.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
