//! The stream's expansions beyond ReadArchive of files (tests/archive.rs): the searchpath option, inline
//! archives replayed, procedurals asked of the consumer, programs run only where allowed, the depth caps.

use rib_ast::{
    ErrorKind, ExpandProcedural, Item, NeverExpand, Procedural, Request, Severity, Span,
};
use rib_input::{Options, Stream};
use std::fs;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &[u8]) {
    let path = dir.join(name);
    fs::create_dir_all(path.parent().unwrap()).unwrap();
    fs::write(path, text).unwrap();
}

/// Expands every procedural at the detail given, and counts what it was asked.
struct Every(f64, Vec<String>);

impl ExpandProcedural for Every {
    fn detail(&mut self, p: &Procedural, _: Span) -> Option<f64> {
        self.1.push(p.subdivfunc.to_string_lossy().into_owned());
        Some(self.0)
    }
}

/// Every item, read with `next_with` (and, to check that both ways agree, again with `next`).
fn items(top: &[u8], dir: &Path, options: Options, expand: &mut dyn ExpandProcedural) -> Vec<Item> {
    let mut lent = Vec::new();
    let mut s = Stream::new(
        std::io::Cursor::new(top.to_vec()),
        "top.rib",
        dir.to_path_buf(),
        options.clone(),
    );
    while s.next_with(expand, |i| lent.push(i.clone())) {}
    let mut s = Stream::new(
        std::io::Cursor::new(top.to_vec()),
        "top.rib",
        dir.to_path_buf(),
        options,
    );
    let moved: Vec<Item> = std::iter::from_fn(|| s.next(&mut NeverExpand)).collect();
    if !lent
        .iter()
        .any(|i| matches!(i, Ok(r) if matches!(r.value, Request::Procedural(_))))
    {
        assert_eq!(lent, moved);
    }
    lent
}

/// `file:line Name` for requests, `file:line warning: message` for warnings; files by their index.
fn show(items: &[Item]) -> Vec<String> {
    items
        .iter()
        .map(|i| match i {
            Ok(r) => format!(
                "{}:{} {}",
                r.span.file,
                r.span.line,
                String::from_utf8_lossy(r.value.name())
            ),
            Err(e) => format!("{}:{} warning: {}", e.span.file, e.span.line, e.message),
        })
        .collect()
}

fn archives() -> Options {
    Options {
        archives: true,
        inline_archives: true,
        procedurals: true,
        ..Options::default()
    }
}

#[test]
fn searchpath_entries_are_searched_in_order_with_ampersand_and_at() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "one/a.rib", b"Sphere 1 -1 1 360\n");
    write(d.path(), "two/a.rib", b"Disk 0 1 360\n");
    write(d.path(), "two/c.rib", b"Cylinder 1 -1 1 360\n");
    write(d.path(), "lib/c.rib", b"Torus 1 0.5 0 360 360\n");
    // "one" (relative to the top file's folder); then "two" before the previous value ("&"); then the
    // default ("@": the archive path) before the previous value.
    let top = b"Option \"searchpath\" \"archive\" \"one\"\nReadArchive \"a.rib\"\n\
        Option \"searchpath\" \"string archive\" [\"two:&\"]\nReadArchive \"a.rib\"\nReadArchive \"c.rib\"\n\
        Option \"searchpath\" \"archive\" \"@:&\"\nReadArchive \"c.rib\"\nReadArchive \"none.rib\"\n";
    let mut options = archives();
    options.archive_path = vec![d.path().join("lib")];
    let got = show(&items(top, d.path(), options.clone(), &mut NeverExpand));
    assert_eq!(
        got[..9],
        [
            "0:1 Option",
            "0:2 ReadArchive",
            "1:1 Sphere",
            "0:3 Option",
            "0:4 ReadArchive",
            "2:1 Disk",
            // The searchpath comes before the archive path...
            "0:5 ReadArchive",
            "3:1 Cylinder",
            "0:6 Option",
        ]
    );
    // ... unless "@" puts the archive path first.
    assert_eq!(got[9..11], ["0:7 ReadArchive", "4:1 Torus"]);
    // The message names where it looked, in order.
    let lib = d.path().join("lib");
    let (two, one) = (d.path().join("two"), d.path().join("one"));
    let looked: Vec<String> = [d.path(), &lib, &two, &one]
        .iter()
        .map(|p| p.join("none.rib").display().to_string())
        .collect();
    assert_eq!(
        got[11..],
        [
            "0:8 ReadArchive".to_string(),
            format!(
                "0:8 warning: ReadArchive \"none.rib\": archive not found (looked in {})",
                looked.join(", ")
            )
        ]
    );
    // Without the archive path, "@" is empty.
    options.archive_path.clear();
    let got = show(&items(top, d.path(), options, &mut NeverExpand));
    assert_eq!(got[9..11], ["0:7 ReadArchive", "4:1 Cylinder"]);
}

#[test]
fn inline_archives_are_handed_on_as_defined_and_replayed_where_read() {
    let d = tempfile::tempdir().unwrap();
    let top =
        b"ArchiveBegin \"part\"\nColor [1 0 0]\nArchiveBegin \"inner\"\nDisk 0 1 360\nArchiveEnd\n\
        ArchiveEnd\nWorldBegin\nReadArchive \"part\"\nReadArchive \"inner\"\nWorldEnd\n";
    let mut s = Stream::new(
        std::io::Cursor::new(top.to_vec()),
        "top.rib",
        d.path().to_path_buf(),
        archives(),
    );
    let mut got = Vec::new();
    while s.next_with(&mut NeverExpand, |i| got.push(i.clone())) {}
    // The definition is handed on unchanged: the same items a plain parse gives, in its place.
    let plain = rib_lexer::parse_bytes(top);
    assert_eq!(got[..6], plain[..6]);
    assert_eq!(
        show(&got),
        [
            "0:1 ArchiveBegin",
            "0:2 Color",
            "0:3 ArchiveBegin",
            "0:4 Disk",
            "0:5 ArchiveEnd",
            "0:6 ArchiveEnd",
            "0:7 WorldBegin",
            "0:8 ReadArchive",
            // The replay: the recorded items with their definition's lines, in a file of their own. The
            // inner archive is defined as the replay passes its ArchiveBegin, then read at line 9.
            "1:2 Color",
            "1:3 ArchiveBegin",
            "1:4 Disk",
            "1:5 ArchiveEnd",
            "0:9 ReadArchive",
            "2:4 Disk",
            "0:10 WorldEnd",
        ]
    );
    // Each replay's span is the definition's span, file aside.
    let (Ok(def), Ok(again)) = (&got[1], &got[8]) else {
        panic!("{got:?}")
    };
    assert_eq!(def.value, again.value);
    assert_eq!(
        (def.span.offset, def.span.len),
        (again.span.offset, again.span.len)
    );
    let files = s.files();
    assert_eq!(files.len(), 3);
    assert_eq!(files[1].name, "inline archive \"part\" in top.rib");
    assert_eq!(files[1].source, 0);
    assert_eq!(files[1].from.map(|f| (f.file, f.line)), Some((0, 8)));
    // The inner one was defined inside the replay: its text is still in top.rib.
    assert_eq!(files[2].source, 0);
    assert_eq!(files[2].from.map(|f| (f.file, f.line)), Some((0, 9)));
    let Ok(disk) = &got[13] else { panic!() };
    let chain: Vec<(u32, u32)> = s
        .include_chain(&disk.span)
        .iter()
        .map(|f| (f.file, f.line))
        .collect();
    assert_eq!(chain, [(0, 9)]);
    assert_eq!(
        rib_input::archive::origin(files, &disk.span).file,
        0,
        "the source lines are top.rib's"
    );
}

#[test]
fn inline_archives_off_are_neither_replayed_nor_looked_for_on_disk() {
    let d = tempfile::tempdir().unwrap();
    // A file of the inline archive's name is there, and must not be read.
    write(d.path(), "part", b"Sphere 1 -1 1 360\n");
    let top = b"ArchiveBegin \"part\"\nDisk 0 1 360\nArchiveEnd\nReadArchive \"part\"\n";
    let options = Options {
        archives: true,
        ..Options::default()
    };
    let got = show(&items(top, d.path(), options, &mut NeverExpand));
    assert_eq!(
        got,
        [
            "0:1 ArchiveBegin",
            "0:2 Disk",
            "0:3 ArchiveEnd",
            "0:4 ReadArchive"
        ]
    );
}

#[test]
fn an_archive_block_left_open_in_an_archive_ends_with_it() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "a.rib", b"ArchiveBegin \"x\"\nDisk 0 1 360\n");
    write(d.path(), "b.rib", b"Sphere 1 -1 1 360\n");
    let top = b"ReadArchive \"a.rib\"\nReadArchive \"b.rib\"\nReadArchive \"x\"\n";
    let got = show(&items(top, d.path(), archives(), &mut NeverExpand));
    // b.rib is read (a.rib's open block does not swallow top.rib), and "x" was never completed.
    assert_eq!(
        got,
        [
            "0:1 ReadArchive",
            "1:1 ArchiveBegin",
            "1:2 Disk",
            "0:2 ReadArchive",
            "2:1 Sphere",
            "0:3 ReadArchive",
        ]
    );
}

#[test]
fn delayed_read_archive_is_read_only_when_the_consumer_says_so_with_the_same_search() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "sub/part.rib", b"Disk 0 1 360\n");
    let top = b"Option \"searchpath\" \"archive\" \"sub\"\n\
        Procedural \"DelayedReadArchive\" [\"part.rib\"] [-1 1 -1 1 -1 1]\n";
    // The consumer says no: nothing read, nothing said.
    let got = show(&items(top, d.path(), archives(), &mut NeverExpand));
    assert_eq!(got, ["0:1 Option", "0:2 Procedural"]);
    // Yes: read in place, found through the searchpath.
    let mut every = Every(f64::INFINITY, Vec::new());
    let got = show(&items(top, d.path(), archives(), &mut every));
    assert_eq!(got, ["0:1 Option", "0:2 Procedural", "1:1 Disk"]);
    assert_eq!(every.1, ["DelayedReadArchive"]);
    // Procedurals off: the consumer is not even asked.
    let mut every = Every(1.0, Vec::new());
    let options = Options {
        procedurals: false,
        ..archives()
    };
    let got = show(&items(top, d.path(), options, &mut every));
    assert_eq!(got, ["0:1 Option", "0:2 Procedural"]);
    assert!(every.1.is_empty());
    // Missing: the renderer's warning, kind and span.
    let top = b"Procedural \"DelayedReadArchive\" [\"nowhere.rib\"] [-1 1 -1 1 -1 1]\n";
    let got = items(top, d.path(), archives(), &mut Every(1.0, Vec::new()));
    match &got[1] {
        Err(e) => {
            assert_eq!(
                e.message,
                "Procedural \"DelayedReadArchive\" \"nowhere.rib\": archive not found: skipped"
            );
            assert_eq!(e.kind, ErrorKind::ProceduralNotExpanded);
            assert_eq!(e.severity, Severity::Warning);
            assert_eq!(e.request, Some(rib_ast::RequestId::Procedural));
            assert_eq!(Some(e.span), got[0].as_ref().ok().map(|r| r.span));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn dynamic_load_and_unknown_procedurals_are_warnings() {
    let d = tempfile::tempdir().unwrap();
    let top = b"Procedural \"DynamicLoad\" [\"sphere.so\" \"0.5\"] [-1 1 -1 1 -1 1]\n\
        Procedural \"Fractal\" [] [-1 1 -1 1 -1 1]\n";
    let got = show(&items(
        top,
        d.path(),
        archives(),
        &mut Every(1.0, Vec::new()),
    ));
    assert_eq!(
        got,
        [
            "0:1 Procedural",
            "0:1 warning: Procedural \"DynamicLoad\" is not supported (a DSO needs RenderMan's C \
             interface): skipped",
            "0:2 Procedural",
            "0:2 warning: Procedural \"Fractal\" is not a known procedural: skipped",
        ]
    );
}

#[test]
fn procedural_warnings_are_said_at_each_place_or_once_per_kind() {
    let d = tempfile::tempdir().unwrap();
    let top = b"Procedural \"DelayedReadArchive\" [\"gone.rib\"] [-1 1 -1 1 -1 1]\n\
        Procedural \"DynamicLoad\" [\"a.so\" \"\"] [-1 1 -1 1 -1 1]\n\
        Procedural \"DelayedReadArchive\" [\"gone.rib\"] [-1 1 -1 1 -1 1]\n\
        Procedural \"DelayedReadArchive\" [\"other.rib\"] [-1 1 -1 1 -1 1]\n\
        Procedural \"DynamicLoad\" [\"b.so\" \"\"] [-1 1 -1 1 -1 1]\n";
    let warned = |once: bool| -> Vec<u32> {
        let options = Options {
            procedural_warnings_once: once,
            ..archives()
        };
        items(top, d.path(), options, &mut Every(1.0, Vec::new()))
            .iter()
            .filter_map(|i| i.as_ref().err())
            .inspect(|e| assert_eq!(e.kind, ErrorKind::ProceduralNotExpanded))
            .map(|e| e.span.line)
            .collect()
    };
    // A linter says every place; a renderer each missing file and each kind once.
    assert_eq!(warned(false), [1, 2, 3, 4, 5]);
    assert_eq!(warned(true), [1, 2, 4]);
}

#[cfg(unix)]
#[test]
fn run_program_runs_only_when_allowed() {
    let d = tempfile::tempdir().unwrap();
    // A program that leaves a mark when it runs.
    let mark = d.path().join("ran");
    let script = d.path().join("prog");
    write(
        d.path(),
        "prog",
        format!(
            "#!/bin/sh\ntouch '{}'\nwhile read detail data; do printf 'Disk 0 %s 360\\n\\377' \"$data\"; done\n",
            mark.display()
        )
        .as_bytes(),
    );
    {
        use std::os::unix::fs::PermissionsExt;
        fs::set_permissions(&script, fs::Permissions::from_mode(0o755)).unwrap();
    }
    let top = format!(
        "Procedural \"RunProgram\" [\"{}\" \"2\"] [-1 1 -1 1 -1 1]\n",
        script.display()
    );
    let got = show(&items(
        top.as_bytes(),
        d.path(),
        archives(),
        &mut Every(1.0, Vec::new()),
    ));
    assert_eq!(
        got[1],
        format!(
            "0:1 warning: Procedural \"RunProgram\" \"{}\" is not run: pass --allow-procedurals to run \
             programs a file names",
            script.display()
        )
    );
    assert!(!mark.exists(), "the program ran");
    let allowed = Options {
        allow_programs: true,
        ..archives()
    };
    let got = items(
        top.as_bytes(),
        d.path(),
        allowed,
        &mut Every(7.5, Vec::new()),
    );
    assert!(mark.exists());
    assert_eq!(show(&got), ["0:1 Procedural", "1:1 Disk"]);
    match &got[1] {
        Ok(r) => assert!(matches!(&r.value, Request::Disk(x) if x.radius == 2.0)),
        other => panic!("{other:?}"),
    }
}

#[cfg(unix)]
#[test]
fn run_program_with_echo_and_one_that_cannot_start() {
    let d = tempfile::tempdir().unwrap();
    let allowed = Options {
        allow_programs: true,
        ..archives()
    };
    // echo answers without the 0377 byte: its output is the answer, with the protocol's warning.
    let top = b"Procedural \"RunProgram\" [\"echo Sphere 1 -1 1 360\" \"\"] [-1 1 -1 1 -1 1]\n";
    let mut s = Stream::new(
        std::io::Cursor::new(top.to_vec()),
        "top.rib",
        d.path().to_path_buf(),
        allowed.clone(),
    );
    let mut got = Vec::new();
    while s.next_with(&mut Every(1.0, Vec::new()), |i| got.push(i.clone())) {}
    let lines = show(&got);
    assert_eq!(lines[..2], ["0:1 Procedural", "1:1 Sphere"]);
    assert!(
        lines[2].starts_with("0:1 warning: RunProgram \"echo Sphere 1 -1 1 360\" ended its output")
    );
    assert_eq!(s.files()[1].name, "RunProgram \"echo Sphere 1 -1 1 360\"");
    let top = b"Procedural \"RunProgram\" [\"/nonexistent/procedural\" \"\"] [-1 1 -1 1 -1 1]\n";
    let got = items(top, d.path(), allowed, &mut Every(1.0, Vec::new()));
    match &got[1] {
        Err(e) => {
            assert!(e
                .message
                .starts_with("Procedural \"RunProgram\": RunProgram \"/nonexistent/procedural\""));
            assert!(e.message.ends_with(": skipped"), "{}", e.message);
            assert_eq!(e.kind, ErrorKind::ProceduralNotExpanded);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn inline_replays_and_procedurals_nest_at_most_sixteen_deep() {
    let d = tempfile::tempdir().unwrap();
    // An archive that reads itself.
    let top = b"ArchiveBegin \"loop\"\nSphere 1 -1 1 360\nReadArchive \"loop\"\nArchiveEnd\nReadArchive \"loop\"\n";
    let got = items(top, d.path(), archives(), &mut NeverExpand);
    let spheres = got
        .iter()
        .filter(|i| matches!(i, Ok(r) if matches!(r.value, Request::Sphere(_))))
        .count();
    // One in the definition, sixteen replays.
    assert_eq!(spheres, 17);
    let warnings: Vec<&rib_ast::ParseError> = got.iter().filter_map(|i| i.as_ref().err()).collect();
    assert_eq!(warnings.len(), 1);
    assert_eq!(
        warnings[0].message,
        "procedurals and inline archives nested more than 16 deep: skipped"
    );
    assert_eq!(warnings[0].kind, ErrorKind::ArchiveNotRead);
    // A DelayedReadArchive that reads itself: the same cap, as a procedural.
    write(
        d.path(),
        "self.rib",
        b"Procedural \"DelayedReadArchive\" [\"self.rib\"] [-1 1 -1 1 -1 1]\n",
    );
    let got = items(
        &fs::read(d.path().join("self.rib")).unwrap(),
        d.path(),
        archives(),
        &mut Every(1.0, Vec::new()),
    );
    let warnings: Vec<&rib_ast::ParseError> = got.iter().filter_map(|i| i.as_ref().err()).collect();
    assert_eq!(got.len(), 18, "{:?}", show(&got));
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].kind, ErrorKind::ProceduralNotExpanded);
    assert_eq!(warnings[0].span.file, 16);
}

#[test]
fn archives_nest_at_most_sixty_four_deep() {
    let d = tempfile::tempdir().unwrap();
    // a0.rib reads a1.rib ... reads a70.rib: 64 are read, the 65th ReadArchive is a warning.
    for i in 0..70 {
        write(
            d.path(),
            &format!("a{i}.rib"),
            format!("ReadArchive \"a{}.rib\"\n", i + 1).as_bytes(),
        );
    }
    let got = items(
        b"ReadArchive \"a0.rib\"\n",
        d.path(),
        archives(),
        &mut NeverExpand,
    );
    let warnings: Vec<&rib_ast::ParseError> = got.iter().filter_map(|i| i.as_ref().err()).collect();
    assert_eq!(warnings.len(), 1);
    assert_eq!(
        warnings[0].message,
        "ReadArchive \"a64.rib\": archives nest deeper than 64; not read"
    );
    assert_eq!(warnings[0].kind, ErrorKind::ArchiveNotRead);
    assert_eq!(got.len(), 66);
}

#[test]
fn open_names_standard_input_and_the_path_in_its_errors() {
    let e = match Stream::open("/nonexistent/top.rib", Options::default()) {
        Err(e) => e,
        Ok(_) => panic!("opened"),
    };
    assert!(e.to_string().starts_with("/nonexistent/top.rib: "), "{e}");
    let d = tempfile::tempdir().unwrap();
    let path = d.path().join("g.rib.gz");
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    std::io::Write::write_all(&mut gz, b"WorldBegin\nWorldEnd\n").unwrap();
    fs::write(&path, gz.finish().unwrap()).unwrap();
    let mut s = Stream::open(path.to_str().unwrap(), Options::default()).unwrap();
    assert_eq!(s.name(), path.to_str().unwrap());
    assert_eq!(s.files()[0].dir, d.path());
    let n = std::iter::from_fn(|| s.next(&mut NeverExpand)).count();
    assert_eq!(n, 2);
    let mut s = Stream::from_bytes("<bytes>", b"WorldBegin\nWorldEnd\n", Options::default());
    assert_eq!(std::iter::from_fn(|| s.next(&mut NeverExpand)).count(), 2);
}
