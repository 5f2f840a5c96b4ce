//! `rib filter` as a user runs it: the chain in the order given, the output, `-o`, and exit codes.

mod common;
use common::{rib, rib_in, text};

const SCENE: &str = "Format 640 480 1\nPixelSamples 4 4\n\nFrameBegin 1\nWorldBegin\nSurface \"plastic\"\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\nFrameBegin 2\nWorldBegin\nSurface \"plastic\"\nWorldEnd\nFrameEnd\n";

#[test]
fn no_filter_writes_what_rib_fmt_writes() {
    let a = rib(&["filter"], SCENE.as_bytes());
    let b = rib(&["fmt"], SCENE.as_bytes());
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(text(&a.stdout), text(&b.stdout));
}

#[test]
fn filters_compose_in_the_order_given() {
    let out = rib(
        &[
            "filter",
            "--frames",
            "2",
            "--rename",
            "surface:plastic=a",
            "--rename",
            "surface:a=b",
            "--preview",
            "0.5",
            "--set",
            "Option \"limits\" \"bucketsize\" [32 32]",
        ],
        SCENE.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        "Format 320 240 1\nPixelSamples 2 2\n\nFrameBegin 2\n  Option \"limits\" \"bucketsize\" [32 32]\n  \
         WorldBegin\n    Surface \"b\"\n  WorldEnd\nFrameEnd\n"
    );
    let out = rib(
        &[
            "filter",
            "--rename",
            "surface:a=b",
            "--rename",
            "surface:plastic=a",
        ],
        SCENE.as_bytes(),
    );
    assert!(text(&out.stdout).contains("Surface \"a\""));
}

#[test]
fn bounds_only_and_drop() {
    let out = rib(
        &[
            "filter",
            "--bounds-only",
            "--drop",
            "Surface",
            "--frames",
            "1",
        ],
        SCENE.as_bytes(),
    );
    let s = text(&out.stdout);
    assert!(s.contains("    PointsPolygons [4 4 4 4 4 4]"), "{s}");
    assert!(!s.contains("Surface") && !s.contains("Sphere"), "{s}");
}

#[test]
fn inline_archives_reads_them_in_place() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("part.rib"), "Sphere 1 -1 1 360\n").unwrap();
    std::fs::write(
        d.path().join("a.rib"),
        "WorldBegin\nReadArchive \"part.rib\"\nWorldEnd\n",
    )
    .unwrap();
    let out = rib_in(d.path(), &["filter", "--inline-archives", "a.rib"], b"");
    assert_eq!(
        text(&out.stdout),
        "WorldBegin\n  Sphere 1 -1 1 360\nWorldEnd\n"
    );
    let out = rib_in(d.path(), &["filter", "a.rib"], b"");
    assert!(text(&out.stdout).contains("ReadArchive"));
}

#[test]
fn output_file_is_written_whole_or_not_at_all() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("ok.rib"), SCENE).unwrap();
    std::fs::write(d.path().join("bad.rib"), "Sphere 1 [\nSphere 1 -1 1 360\n").unwrap();
    let out = rib_in(
        d.path(),
        &["filter", "ok.rib", "-o", "out.rib.gz", "--preview", "0.5"],
        b"",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let back = rib_in(d.path(), &["fmt", "out.rib.gz"], b"");
    assert!(text(&back.stdout).starts_with("Format 320 240 1\n"));
    let out = rib_in(d.path(), &["filter", "bad.rib", "-o", "bad-out.rib"], b"");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("bad.rib:1:8"),
        "{}",
        text(&out.stderr)
    );
    assert!(text(&out.stderr).contains("bad-out.rib: not written (errors above)"));
    assert!(!d.path().join("bad-out.rib").exists());
}

#[test]
fn bad_operations_are_usage_errors() {
    for args in [
        &["filter", "--set", "Sphere 1 -1 1 360"][..],
        &["filter", "--set", "Option \"a\" ["],
        &["filter", "--drop", "Sphear"],
        &["filter", "--rename", "colour:a=b"],
        &["filter", "--preview", "0"],
        &["filter", "--frames", "5..3"],
    ] {
        let out = rib(args, SCENE.as_bytes());
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(text(&out.stdout).is_empty());
    }
    let out = rib(&["filter", "--set", "Sphere 1 -1 1 360"], b"");
    assert!(text(&out.stderr).contains("only an option or an attribute can be set"));
}

#[test]
fn binary_output_reads_back_the_same() {
    let out = rib(
        &["filter", "--encoding", "binary", "--drop", "PixelSamples"],
        SCENE.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(0));
    let back = rib(&["fmt"], &out.stdout);
    let want = rib(&["filter", "--drop", "PixelSamples"], SCENE.as_bytes());
    // Binary carries no blank lines.
    assert_eq!(
        text(&back.stdout),
        text(&want.stdout).replacen("\n\n", "\n", 1)
    );
}
