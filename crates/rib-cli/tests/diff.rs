//! `rib diff` as a user runs it: what it prints and its exit status (0 the same, 1 different, 2 an input that
//! cannot be opened or read).

mod common;
use common::{rib, rib_in, text};
use std::io::Write;
use std::path::Path;

const SCENE: &str = r#"##RenderMan RIB
# a scene
Display "x.tif" "file" "rgb"
Format 64 48 1
WorldBegin
  AttributeBegin
    Color [1 0 0]
    Surface "plastic" "Kd" 0.5
    Sphere 1 -1 1 360
  AttributeEnd
WorldEnd
"#;

fn files(pairs: &[(&str, &[u8])]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in pairs {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    dir
}

fn diff_in(dir: &Path, args: &[&str], stdin: &[u8]) -> (i32, String, String) {
    let mut all = vec!["diff"];
    all.extend_from_slice(args);
    let o = rib_in(dir, &all, stdin);
    (o.status.code().unwrap(), text(&o.stdout), text(&o.stderr))
}

#[test]
fn the_same_stream_respelled_is_no_difference() {
    let respelled = SCENE
        .replace("[1 0 0]", "[1.0 0.0 0e3]")
        .replace("\"Kd\" 0.5", "\"Kd\" [.5]")
        .replace("# a scene", "# another comment")
        .replace("  ", "\t")
        .replace('\n', "\r\n");
    let dir = files(&[("a.rib", SCENE.as_bytes()), ("b.rib", respelled.as_bytes())]);
    assert_eq!(
        diff_in(dir.path(), &["a.rib", "b.rib"], b""),
        (0, String::new(), String::new())
    );
}

#[test]
fn one_changed_request_is_shown_with_each_sides_place() {
    let b = SCENE.replace("Sphere 1 -1 1 360", "Sphere 1 -1 1 180");
    let dir = files(&[("a.rib", SCENE.as_bytes()), ("b.rib", b.as_bytes())]);
    let (code, out, err) = diff_in(dir.path(), &["a.rib", "b.rib"], b"");
    assert_eq!(
        (code, out.as_str(), err.as_str()),
        (
            1,
            "--- a.rib\n+++ b.rib\n@@ WorldBegin > AttributeBegin @@\n\
             -a.rib:9: Sphere 1 -1 1 360\n+b.rib:9: Sphere 1 -1 1 180\n",
            ""
        )
    );
}

#[test]
fn an_inserted_attribute_block_is_one_insertion_printed_as_fmt_writes_it() {
    let b = SCENE.replace(
        "WorldBegin\n",
        "WorldBegin\nAttributeBegin\nColor [0 0 1] Disk 0 1 360\nAttributeEnd\n",
    );
    let dir = files(&[("a.rib", SCENE.as_bytes()), ("b.rib", b.as_bytes())]);
    let (code, out, _) = diff_in(dir.path(), &["a.rib", "b.rib"], b"");
    assert_eq!(code, 1);
    assert_eq!(
        out,
        "--- a.rib\n+++ b.rib\n@@ WorldBegin @@\n\
         +b.rib:6: AttributeBegin\n\
         +b.rib:7:   Color [0 0 1]\n\
         +b.rib:7:   Disk 0 1 360\n\
         +b.rib:8: AttributeEnd\n"
    );
}

#[test]
fn tolerance_and_comments_are_asked_for() {
    let b = SCENE
        .replace("Sphere 1 -1 1 360", "Sphere 1.00001 -1 1 360")
        .replace("# a scene", "# the scene");
    let dir = files(&[("a.rib", SCENE.as_bytes()), ("b.rib", b.as_bytes())]);
    let (code, out, _) = diff_in(dir.path(), &["a.rib", "b.rib"], b"");
    assert_eq!(code, 1);
    assert!(
        out.contains("-a.rib:9: Sphere 1 -1 1 360\n+b.rib:9: Sphere 1.00001 -1 1 360\n"),
        "{out}"
    );
    assert_eq!(
        diff_in(dir.path(), &["--tolerance", "1e-4", "a.rib", "b.rib"], b"").0,
        0
    );
    let (code, out, _) = diff_in(
        dir.path(),
        &["--tolerance=1e-4", "--comments", "a.rib", "b.rib"],
        b"",
    );
    assert_eq!(
        (code, out.as_str()),
        (
            1,
            "--- a.rib\n+++ b.rib\n@@ top level @@\n-a.rib:2: # a scene\n+b.rib:2: # the scene\n"
        )
    );
    let (code, _, err) = diff_in(dir.path(), &["--tolerance=-1", "a.rib", "b.rib"], b"");
    assert_eq!(code, 2);
    assert!(err.contains("not a number >= 0: -1"), "{err}");
}

#[test]
fn json_prints_one_object_a_change() {
    let b = SCENE.replace("Format 64 48 1\n", "");
    let dir = files(&[("a.rib", SCENE.as_bytes()), ("b.rib", b.as_bytes())]);
    let (code, out, err) = diff_in(dir.path(), &["--json", "a.rib", "b.rib"], b"");
    assert_eq!((code, err.as_str()), (1, ""));
    assert_eq!(
        out,
        "{\"op\":\"delete\",\"file\":\"a.rib\",\"at_a\":1,\"at_b\":1,\"path\":[],\"requests\":[\
         {\"request\":\"Format\",\"args\":{\"xresolution\":64,\"yresolution\":48,\"pixelaspectratio\":1.0},\
         \"span\":{\"offset\":55,\"length\":14,\"line\":4,\"column\":1}}]}\n"
    );
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["requests"][0]["request"], "Format");
}

#[test]
fn ascii_binary_and_gzip_of_one_stream_are_the_same() {
    let dir = files(&[("a.rib", SCENE.as_bytes())]);
    let bin = rib_in(
        dir.path(),
        &["fmt", "--encoding", "binary", "-o", "b.rib", "a.rib"],
        b"",
    );
    assert!(bin.status.success(), "{}", text(&bin.stderr));
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(SCENE.as_bytes()).unwrap();
    std::fs::write(dir.path().join("c.rib.gz"), gz.finish().unwrap()).unwrap();
    assert_eq!(diff_in(dir.path(), &["a.rib", "b.rib"], b"").0, 0);
    assert_eq!(diff_in(dir.path(), &["b.rib", "c.rib.gz"], b"").0, 0);
    // Standard input as either side.
    assert_eq!(
        diff_in(dir.path(), &["-", "c.rib.gz"], SCENE.as_bytes()).0,
        0
    );
    // A binary request is placed by its byte offset.
    let edited = SCENE.replace("Format 64 48 1", "Format 64 64 1");
    let (code, out, _) = diff_in(dir.path(), &["b.rib", "-"], edited.as_bytes());
    assert_eq!(code, 1);
    assert!(
        out.starts_with("--- b.rib\n+++ <stdin>\n@@ top level @@\n-b.rib: byte "),
        "{out}"
    );
    assert!(
        out.ends_with(": Format 64 48 1\n+<stdin>:4: Format 64 64 1\n"),
        "{out}"
    );
}

#[test]
fn a_file_that_does_not_parse_gets_its_diagnostics_and_exit_2() {
    let bad = SCENE.replace("Sphere 1 -1 1 360", "Sphere 1 -1 \"oops\"");
    let dir = files(&[("a.rib", SCENE.as_bytes()), ("bad.rib", bad.as_bytes())]);
    let (code, _, err) = diff_in(dir.path(), &["a.rib", "bad.rib"], b"");
    assert_eq!(code, 2);
    assert!(err.contains("E0041"), "{err}");
    assert!(err.contains("bad.rib:9:"), "the diagnostic's place: {err}");
    // Not even against itself.
    assert_eq!(diff_in(dir.path(), &["bad.rib", "bad.rib"], b"").0, 2);
}

#[test]
fn inputs_that_cannot_be_opened_exit_2() {
    let dir = files(&[("a.rib", SCENE.as_bytes())]);
    let (code, out, err) = diff_in(dir.path(), &["a.rib", "missing.rib"], b"");
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(err.starts_with("rib: missing.rib: "), "{err}");
    let o = rib(&["diff", "-", "-"], b"");
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        "rib diff: only one of A and B can be standard input (-)\n"
    );
}
