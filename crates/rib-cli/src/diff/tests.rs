use super::*;

fn reqs(text: &str) -> Vec<Req> {
    let mut s = rib_input::Stream::from_bytes("<t>", text.as_bytes(), Default::default());
    let mut v = Vec::new();
    while let Some(item) = s.next(&mut rib_ast::NeverExpand) {
        v.push(item.expect("parses"));
    }
    v
}

/// Each change as `-a3 b2 [Path > Path] Name Name ...`.
fn changes_in_windows(a: &str, b: &str, tol: f64, window: usize) -> Vec<String> {
    let mut v = Vec::new();
    let name = |r: &Req| String::from_utf8_lossy(r.value.name()).into_owned();
    let limits = Limits {
        window,
        ..Limits::default()
    };
    let summary = diff_with(
        reqs(a).into_iter(),
        reqs(b).into_iter(),
        Tolerance(tol),
        limits,
        &mut |c| {
            let sign = if c.op == Op::Delete { '-' } else { '+' };
            let path: Vec<String> = c.path.iter().map(|(x, _)| name(x)).collect();
            let names: Vec<String> = c.requests.iter().map(name).collect();
            v.push(format!(
                "{sign}a{} b{} [{}] {}",
                c.at_a,
                c.at_b,
                path.join(" > "),
                names.join(" ")
            ));
            Ok(())
        },
    )
    .expect("no output error");
    assert_eq!(summary.same(), v.is_empty());
    v
}

fn changes(a: &str, b: &str) -> Vec<String> {
    changes_in_windows(a, b, 0.0, WINDOW)
}

const SCENE: &str = r#"
Display "x.tif" "file" "rgb"
WorldBegin
  AttributeBegin
    Color [1 0 0]
    Sphere 1 -1 1 360
  AttributeEnd
  AttributeBegin
    Color [0 1 0]
    Cone 1 1 360
  AttributeEnd
WorldEnd
"#;

#[test]
fn a_stream_and_itself_or_its_respelling_are_the_same() {
    assert_eq!(changes(SCENE, SCENE), Vec::<String>::new());
    let respelled = SCENE
        .replace("[1 0 0]", "[1.0 0 0e0]")
        .replace("360", "360.0")
        .replace("  ", "\t");
    assert_eq!(changes(SCENE, &respelled), Vec::<String>::new());
}

#[test]
fn an_inserted_attribute_block_is_one_insertion() {
    let b = SCENE.replace(
        "WorldBegin\n",
        "WorldBegin\n  AttributeBegin\n    Color [0 0 1]\n    Disk 0 1 360\n  AttributeEnd\n",
    );
    assert_eq!(
        changes(SCENE, &b),
        ["+a2 b2 [WorldBegin] AttributeBegin Color Disk AttributeEnd"]
    );
    // And the other way, a deletion.
    assert_eq!(
        changes(&b, SCENE),
        ["-a2 b2 [WorldBegin] AttributeBegin Color Disk AttributeEnd"]
    );
}

#[test]
fn a_request_changed_inside_a_block_is_shown_inside_it() {
    let b = SCENE.replace("Cone 1 1 360", "Cone 1 2 360");
    assert_eq!(
        changes(SCENE, &b),
        [
            "-a8 b8 [WorldBegin > AttributeBegin] Cone",
            "+a9 b8 [WorldBegin > AttributeBegin] Cone"
        ]
    );
    // A block whose first request changed, and a request added after it: both shown where they are.
    let b = SCENE
        .replace("Color [1 0 0]", "Color [1 1 0]")
        .replace("WorldEnd", "Sphere 2 -2 2 360\nWorldEnd");
    assert_eq!(
        changes(SCENE, &b),
        [
            "-a3 b3 [WorldBegin > AttributeBegin] Color",
            "+a4 b3 [WorldBegin > AttributeBegin] Color",
            "+a10 b10 [WorldBegin] Sphere",
        ]
    );
}

#[test]
fn tolerance_makes_near_numbers_the_same() {
    let b = SCENE.replace("Cone 1 1 360", "Cone 1.0001 1 360");
    assert_eq!(changes_in_windows(SCENE, &b, 0.0, WINDOW).len(), 2);
    assert_eq!(
        changes_in_windows(SCENE, &b, 1e-3, WINDOW),
        Vec::<String>::new()
    );
}

#[test]
fn a_top_level_change_resynchronizes_at_the_next_matching_block() {
    let a = "Format 64 64 1\nFrameBegin 1\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n\
             FrameBegin 2\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n";
    let b = a.replace("Format 64 64 1", "Format 32 32 1");
    assert_eq!(changes(a, &b), ["-a0 b0 [] Format", "+a1 b0 [] Format"]);
    // A frame inserted before the others.
    let b = format!("FrameBegin 0\nWorldBegin\nWorldEnd\nFrameEnd\n{a}");
    assert_eq!(
        changes(a, &b),
        ["+a0 b0 [] FrameBegin WorldBegin WorldEnd FrameEnd"]
    );
}

#[test]
fn blocks_left_open_and_stray_ends() {
    // B's stream ends inside the world: its WorldEnd is missing.
    let b = SCENE.replace("WorldEnd\n", "");
    assert_eq!(changes(SCENE, &b), ["-a10 b10 [] WorldEnd"]);
    // A stray End is a request like any other.
    let b = SCENE.replace("WorldEnd\n", "WorldEnd\nAttributeEnd\n");
    assert_eq!(changes(SCENE, &b), ["+a11 b11 [] AttributeEnd"]);
    // A different kind of End does not close the block.
    let a = "AttributeBegin\nSphere 1 -1 1 360\nAttributeEnd\n";
    let b = "AttributeBegin\nSphere 1 -1 1 360\nTransformEnd\n";
    assert_eq!(
        changes(a, b),
        [
            "+a2 b2 [AttributeBegin] TransformEnd",
            "-a2 b3 [] AttributeEnd"
        ]
    );
}

#[test]
fn small_windows_give_the_same_kind_of_answer() {
    let a: String = (0..40).map(|i| format!("Translate {i} 0 0\n")).collect();
    let b = a
        .replace("Translate 3 0 0\n", "")
        .replace("Translate 30 ", "Translate 31 ");
    let want = [
        "-a3 b3 [] Translate",
        "-a30 b29 [] Translate",
        "+a31 b29 [] Translate",
    ];
    assert_eq!(changes_in_windows(&a, &b, 0.0, WINDOW), want);
    for window in [2, 3, 8] {
        let got = changes_in_windows(&a, &b, 0.0, window);
        assert_eq!(got, want, "window {window}");
    }
}
