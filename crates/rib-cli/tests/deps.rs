//! `rib deps` as a user runs it: what it lists, where it looks, and its exit codes.

mod common;
use common::{rib, rib_in, text};
use std::fs;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) {
    let p = dir.join(name);
    fs::create_dir_all(p.parent().unwrap()).unwrap();
    fs::write(p, text).unwrap();
}

/// A scene folder: an archive, a compiled shader and a source on the search path the file sets, a texture
/// the stream makes, one it reads, a program, and two frames.
fn scene() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    write(
        d.path(),
        "scene.rib",
        r#"Option "searchpath" "shader" ["lib/shaders:&"]
MakeTexture "wood.tif" "wood.tx" "periodic" "periodic" "box" 1 1
FrameBegin 1
Display "out/one.exr" "openexr" "rgba"
WorldBegin
ReadArchive "parts/ball.rib"
Surface "wood" "string texturename" ["wood.tx"]
Procedural "RunProgram" ["bin/gen -n 3" ""] [-1 1 -1 1 -1 1]
WorldEnd
FrameEnd
FrameBegin 2
Display "missing-folder/two.exr" "openexr" "rgba"
WorldBegin
Surface "marble" "string mapname" "veins.tex"
Surface "plastic"
ReadArchive "parts/gone.rib"
WorldEnd
FrameEnd
"#,
    );
    write(d.path(), "parts/ball.rib", "Sphere 1 -1 1 360\n");
    write(d.path(), "lib/shaders/wood.slo", "compiled\n");
    write(d.path(), "marble.sl", "surface marble() {}\n");
    write(d.path(), "wood.tif", "picture\n");
    write(d.path(), "bin/gen", "#!/bin/sh\n");
    fs::create_dir(d.path().join("out")).unwrap();
    d
}

#[test]
fn lists_every_file_by_kind_with_where_it_was_found() {
    let d = scene();
    let out = rib_in(d.path(), &["deps", "scene.rib"], b"");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        "scene.rib: 12 dependencies (3 missing)
  archive  found      parts/ball.rib          ReadArchive at scene.rib:6:1, frame 1
  archive  missing    parts/gone.rib          ReadArchive at scene.rib:16:1, frame 2
  shader   found      wood                    -> lib/shaders/wood.slo  Surface at scene.rib:7:1, frame 1
  shader   found      marble                  -> marble.sl  Surface at scene.rib:14:1, frame 2
  shader   renderer   plastic                 Surface at scene.rib:15:1, frame 2
  texture  found      wood.tif                MakeTexture at scene.rib:2:1
  texture  made       wood.tx                 Surface at scene.rib:7:1, frame 1
  texture  missing    veins.tex               Surface at scene.rib:14:1, frame 2
  output   writes     wood.tx                 MakeTexture at scene.rib:2:1
  output   writes     out/one.exr             Display at scene.rib:4:1, frame 1
  output   no-folder  missing-folder/two.exr  Display at scene.rib:12:1, frame 2
  program  found      bin/gen                 Procedural \"RunProgram\" at scene.rib:8:1, frame 1
"
    );
    // The missing archive is also said where it stands, with the folders looked in.
    assert!(text(&out.stderr).contains("parts/gone.rib\": archive not found"));
}

#[test]
fn missing_exits_1_when_a_needed_file_is_absent() {
    let d = scene();
    let out = rib_in(d.path(), &["deps", "--missing", "scene.rib"], b"");
    assert_eq!(out.status.code(), Some(1));
    // Frame 1 needs only what is there.
    let out = rib_in(
        d.path(),
        &["deps", "--missing", "--frame", "1", "scene.rib"],
        b"",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert!(!text(&out.stdout).contains("gone.rib"));
    assert!(
        text(&out.stdout).contains("wood.tif"),
        "outside frames: every frame needs it"
    );
}

#[test]
fn a_frame_the_file_does_not_have_is_a_usage_error() {
    let d = scene();
    let out = rib_in(d.path(), &["deps", "--frame", "7", "scene.rib"], b"");
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).ends_with("\nrib deps: scene.rib: no FrameBegin 7\n"));
    assert_eq!(text(&out.stdout), "");
}

#[test]
fn json_names_each_dependency_with_its_request_span_and_frames() {
    let d = scene();
    let out = rib_in(d.path(), &["deps", "--json", "scene.rib"], b"");
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let deps = v[0]["dependencies"].as_array().unwrap();
    assert_eq!(v[0]["file"], "scene.rib");
    assert_eq!(deps.len(), 12);
    let wood = &deps[2];
    assert_eq!(wood["kind"], "shader");
    assert_eq!(wood["path"], "lib/shaders/wood.slo");
    assert_eq!(wood["exists"], true);
    assert_eq!(wood["request"], "Surface");
    assert_eq!(wood["at"]["line"], 7);
    assert_eq!(wood["at"]["file"], "scene.rib");
    assert_eq!(wood["frames"], serde_json::json!([1]));
    let made = &deps[5];
    assert_eq!(
        (made["name"].as_str(), made["frames"].is_null()),
        (Some("wood.tif"), true)
    );
    let no_folder = &deps[10];
    assert_eq!(no_folder["folder"], false);
}

#[test]
fn the_shader_path_flag_is_the_default_that_at_stands_for() {
    let d = tempfile::tempdir().unwrap();
    write(
        d.path(),
        "a.rib",
        "Option \"searchpath\" \"shader\" [\"nowhere:@\"]\nSurface \"glass\"\n",
    );
    write(d.path(), "site/glass.sdl", "compiled\n");
    let out = rib_in(d.path(), &["deps", "--missing", "a.rib"], b"");
    assert_eq!(out.status.code(), Some(1));
    let out = rib_in(
        d.path(),
        &["deps", "--missing", "--shader-path", "site", "a.rib"],
        b"",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert!(
        text(&out.stdout).contains("-> site/glass.sdl"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn inline_archives_are_no_files_and_their_contents_count_where_replayed() {
    let d = tempfile::tempdir().unwrap();
    write(
        d.path(),
        "a.rib",
        "ArchiveBegin \"part\"\nSurface \"rusty\"\nArchiveEnd\nArchiveBegin \"unused\"\nSurface \"never\"\nArchiveEnd\nReadArchive \"part\"\nReadArchive \"part\"\n",
    );
    let out = rib_in(d.path(), &["deps", "a.rib"], b"");
    assert_eq!(
        text(&out.stdout),
        "a.rib: 1 dependency (1 missing)\n  shader   missing    rusty  Surface at a.rib:2:1, 2 uses\n"
    );
}

#[test]
fn a_file_that_does_not_parse_gets_its_diagnostics_and_exit_1() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "bad.rib", "Surface \"matte\"\nSphere 1 [\n");
    let out = rib_in(d.path(), &["deps", "bad.rib"], b"");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("bad.rib:2:"),
        "{}",
        text(&out.stderr)
    );
    assert!(text(&out.stdout).contains("matte"));
    let out = rib_in(d.path(), &["deps", "nothere.rib"], b"");
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).starts_with("rib: nothere.rib: "));
}

#[test]
fn standard_input_is_read_as_a_file_in_the_current_folder() {
    let out = rib(&["deps", "-"], b"Surface \"plastic\"\n");
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        text(&out.stdout),
        "<stdin>: 1 dependency\n  shader   renderer   plastic  Surface at <stdin>:1:1\n"
    );
}
