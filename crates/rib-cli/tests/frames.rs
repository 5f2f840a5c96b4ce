//! `rib frames` as a user runs it: the listing, and `--split` into standalone files that lint as the
//! original does.

mod common;
use common::{rib, text};
use std::path::{Path, PathBuf};

fn corpus(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../corpus")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn requests(bytes: &[u8]) -> Vec<String> {
    rib_lexer::parse_bytes(bytes)
        .into_iter()
        .map(|i| format!("{:?}", i.unwrap().value))
        .collect()
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn lists_frame_numbers_byte_ranges_and_request_counts() {
    let f = corpus("frames-three-and-shared.rib");
    let out = rib(&["frames", &f], b"");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        format!(
            "{f}: 3 frames\n  frame 3: bytes 285..424, 8 requests\n  frame 5: bytes 479..635, 9 requests\n  \
             frame 9: bytes 636..758, 7 requests\n"
        )
    );
    // The byte ranges are those of the file: each starts at its FrameBegin and ends after its FrameEnd.
    let bytes = std::fs::read(&f).unwrap();
    assert!(bytes[285..].starts_with(b"FrameBegin 3"));
    assert!(bytes[..424].ends_with(b"FrameEnd"));
    assert!(bytes[479..].starts_with(b"FrameBegin 5"));
    assert!(bytes[..758].ends_with(b"FrameEnd"));
}

#[test]
fn a_frame_without_frame_end_says_so() {
    let out = rib(
        &["frames", "-"],
        b"FrameBegin 1\nFrameEnd\nFrameBegin 2\nWorldBegin\n",
    );
    assert_eq!(
        text(&out.stdout),
        "<stdin>: 2 frames\n  frame 1: bytes 0..21, 2 requests\n  frame 2: bytes 22..45, 2 requests (no FrameEnd)\n"
    );
}

#[test]
fn json_lists_the_same_frames_for_each_file() {
    let f = corpus("frames-three-and-shared.rib");
    let out = rib(
        &["frames", "--json", &f, "-"],
        b"FrameBegin 1\nFrameEnd\nFrameBegin 2\n",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v,
        serde_json::json!([
            {"file": f, "frames": [
                {"number": 3, "start": 285, "end": 424, "requests": 8, "closed": true},
                {"number": 5, "start": 479, "end": 635, "requests": 9, "closed": true},
                {"number": 9, "start": 636, "end": 758, "requests": 7, "closed": true},
            ]},
            {"file": "<stdin>", "frames": [
                {"number": 1, "start": 0, "end": 21, "requests": 2, "closed": true},
                {"number": 2, "start": 22, "end": 34, "requests": 1, "closed": false},
            ]},
        ])
    );
    let out = rib(&["frames", "--json", "--split", "x", &f], b"");
    assert_eq!(out.status.code(), Some(2));
}

/// Each split file holds its frame and every request outside all frame blocks, in stream order.
fn check_split(original: &str, dir: &Path, names: &[String]) {
    let all = requests(&std::fs::read(original).unwrap());
    let mut frame = None;
    let mut expected: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    let mut ordinal = 0;
    for r in &all {
        if r.starts_with("FrameBegin(") && frame.is_none() {
            frame = Some(ordinal);
            ordinal += 1;
        }
        match frame {
            Some(k) => expected[k].push(r.clone()),
            None => expected.iter_mut().for_each(|e| e.push(r.clone())),
        }
        if r.starts_with("FrameEnd") {
            frame = None;
        }
    }
    for (k, n) in names.iter().enumerate() {
        let got = requests(&std::fs::read(dir.join(n)).unwrap());
        assert_eq!(got, expected[k], "{n}");
    }
}

#[test]
fn split_writes_one_standalone_file_per_frame() {
    let f = corpus("frames-three-and-shared.rib");
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("frames");
    let out = rib(&["frames", "--split", out_dir.to_str().unwrap(), &f], b"");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let names = [
        "frames-three-and-shared.0003.rib",
        "frames-three-and-shared.0005.rib",
        "frames-three-and-shared.0009.rib",
    ];
    assert_eq!(listing(&out_dir), names);
    let shown: Vec<String> = names
        .iter()
        .map(|n| out_dir.join(n).to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        text(&out.stdout),
        shown.iter().map(|s| format!("{s}\n")).collect::<String>()
    );
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    check_split(&f, &out_dir, &names);
    // The original lints clean, and so does every frame on its own.
    assert_eq!(rib(&["lint", &f], b"").status.code(), Some(0));
    for n in &shown {
        let lint = rib(&["lint", n], b"");
        assert_eq!(lint.status.code(), Some(0), "{n}: {}", text(&lint.stderr));
        assert_eq!(text(&lint.stderr), "", "{n}");
    }
}

#[test]
fn split_of_a_real_multi_frame_file_lints_as_the_original() {
    let vase = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/corpus/aqsis__aqsis/examples__scenes__vase__vase.rib");
    if !vase.exists() {
        println!("notice: ../shared/corpus is not here; case skipped");
        return;
    }
    let v = vase.to_string_lossy().into_owned();
    let dir = tempfile::tempdir().unwrap();
    let out = rib(
        &["frames", "--split", dir.path().to_str().unwrap(), &v],
        b"",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let names: Vec<String> = listing(dir.path());
    assert_eq!(names.len(), 3);
    check_split(&v, dir.path(), &names);
    let original = rib(&["lint", "--format", "json", &v], b"");
    let codes = |o: &std::process::Output| -> Vec<String> {
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        j.as_array()
            .unwrap()
            .iter()
            .map(|d| d["code"].to_string())
            .collect()
    };
    let want = codes(&original);
    for n in &names {
        let p: PathBuf = dir.path().join(n);
        let lint = rib(&["lint", "--format", "json", p.to_str().unwrap()], b"");
        assert_eq!(lint.status.code(), original.status.code(), "{n}");
        for c in codes(&lint) {
            assert!(
                want.contains(&c),
                "{n}: {c} is not in the original's diagnostics"
            );
        }
    }
}

#[test]
fn split_reads_standard_input_and_refuses_a_file_with_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let out = rib(
        &["frames", "--split", d, "-"],
        b"Format 1 1 1\nFrameBegin 7\nFrameEnd\n",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(listing(dir.path()), ["stdin.0007.rib"]);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("stdin.0007.rib")).unwrap(),
        "Format 1 1 1\nFrameBegin 7\nFrameEnd\n"
    );
    let bad = tempfile::tempdir().unwrap();
    let out = rib(
        &["frames", "--split", bad.path().to_str().unwrap(), "-"],
        b"FrameBegin 1\nSphere 1\nFrameEnd\n",
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("not split"),
        "{}",
        text(&out.stderr)
    );
    assert!(listing(bad.path()).is_empty());
}
