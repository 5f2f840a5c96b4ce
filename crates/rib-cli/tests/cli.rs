//! The `rib` binary as a user runs it: exit status, standard output and standard error.

mod common;
use common::{rib, text};

#[test]
fn json_reads_standard_input_and_exits_0_when_clean() {
    let out = rib(&["json", "-"], b"WorldBegin\nSphere 1 -1 1 360\n");
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        text(&out.stdout),
        concat!(
            r#"{"request":"WorldBegin","args":{},"span":{"offset":0,"length":10,"line":1,"column":1}}"#,
            "\n",
            r#"{"request":"Sphere","args":{"radius":1.0,"zmin":-1.0,"zmax":1.0,"thetamax":360.0},"params":[],"span":{"offset":11,"length":17,"line":2,"column":1}}"#,
            "\n"
        )
    );
    assert_eq!(text(&out.stderr), "");
}

#[test]
fn errors_exit_1_and_name_file_line_and_column() {
    let out = rib(&["json", "-"], b"Sphere 1 2 3\nDisk 0 1 360\n");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "<stdin>:2:1: error[E0040]: Sphere expects 4 numbers (radius zmin zmax thetamax), found 3 before Disk\n"
    );
    // The request after the error is still there.
    assert!(text(&out.stdout).starts_with(r#"{"request":"Disk""#));
}

#[test]
fn warnings_alone_exit_0() {
    let out = rib(&["json", "-"], b"Translate [0 0 5]\n");
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stderr)
        .starts_with("<stdin>:1:11: warning[W0006]: brackets around dx dy dz of Translate"));
}

#[test]
fn missing_file_exits_2_with_its_name() {
    let out = rib(&["stats", "/nonexistent/x.rib"], b"");
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).starts_with("rib: /nonexistent/x.rib: "),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(rib(&["json"], b"").status.code(), Some(2));
    assert_eq!(rib(&["frobnicate"], b"").status.code(), Some(2));
}

#[test]
fn stats_json_counts_what_it_read() {
    let input = b"FrameBegin 1\nWorldBegin\nSphere 1 -1 1 360 \"Cs\" [1 0 0]\nPolygon \"P\" [0 0 0 1 0 0 1 1 0]\nWorldEnd\nFrameEnd\nFoo 1\n";
    let out = rib(&["stats", "--json", "-"], input);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = &v[0];
    assert_eq!(f["file"], "<stdin>");
    assert_eq!(f["bytes"], input.len());
    assert_eq!(f["requests"], 7);
    assert_eq!(f["frames"], 1);
    assert_eq!(f["primitives"], 2);
    // 1 (frame) + 4 + 3 (Cs) + 9 (P) + 1 (Foo's argument).
    assert_eq!(f["values"], 18);
    assert_eq!(f["by_request"]["Foo (unknown)"], 1);
    assert_eq!(f["by_request"]["Sphere"], 1);
}

#[test]
fn stats_shows_a_long_unknown_name_by_a_prefix_and_its_length() {
    // 65,526 bytes: padding the column to it panicked ("Formatting argument out of range"), exit 101.
    let mut input = "A".repeat(65_526).into_bytes();
    input.extend_from_slice(b"\nWorldBegin\nWorldEnd\n");
    let out = rib(&["stats", "-"], &input);
    assert_eq!(text(&out.stderr), "");
    assert_eq!(out.status.code(), Some(0));
    let a = "A".repeat(32);
    assert_eq!(
        text(&out.stdout),
        format!(
            "<stdin>\n  bytes              65547\n  requests               3\n  frames                 0\n  \
             primitives             0\n  values                 0\n  errors                 0\n  \
             warnings               0\n    {a}... (65526 bytes) (unknown)  {one}\n    \
             {wb:<59}  {one}\n    {we:<59}  {one}\n",
            one = "         1",
            wb = "WorldBegin",
            we = "WorldEnd",
        )
    );
    // The JSON keeps the name whole: it is data.
    let out = rib(&["stats", "--json", "-"], &input);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v[0]["by_request"][format!("{} (unknown)", "A".repeat(65_526))],
        1
    );
}

#[test]
fn stats_of_several_files_keeps_going_after_a_missing_one() {
    let dir = std::env::temp_dir().join(format!("rib-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.rib");
    std::fs::write(&good, "WorldBegin\nWorldEnd\n").unwrap();
    let out = rib(
        &[
            "stats",
            "--json",
            "/nonexistent.rib",
            good.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[0]["requests"], 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn completions_for_every_shell_and_the_manual_page_come_from_the_commands() {
    for shell in ["bash", "zsh", "fish", "powershell", "elvish"] {
        let o = rib(&["completions", shell], b"");
        assert_eq!(o.status.code(), Some(0), "{shell}");
        let script = text(&o.stdout);
        // Every command and a command's own flag are in each script.
        for word in ["lint", "render", "fmt", "frames", "archive-path"] {
            assert!(script.contains(word), "{shell} completions without {word}");
        }
    }
    let o = rib(&["completions", "tcsh"], b"");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("invalid value 'tcsh'"));

    let o = rib(&["man"], b"");
    assert_eq!(o.status.code(), Some(0));
    let page = text(&o.stdout);
    assert!(page.starts_with(".ie \\n(.g .ds Aq"), "{page}");
    assert!(
        page.contains(".TH rib 1") && page.contains("rib\\-render"),
        "{page}"
    );

    let o = rib(&["--version"], b"");
    assert_eq!(o.status.code(), Some(0));
    let v = text(&o.stdout);
    assert!(
        v.starts_with(&format!("rib {}\n", env!("CARGO_PKG_VERSION"))),
        "{v}"
    );
    assert!(
        v.contains("PNG, TIFF and OpenEXR") && v.contains("gzip"),
        "{v}"
    );
}
