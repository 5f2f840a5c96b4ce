//! Each filter on a few lines of RIB, and the property that filters hand on what they were not asked to
//! change: an empty chain (and a chain of filters that match nothing) reproduces the typed stream.

use proptest::prelude::*;
use rib_ast::{Item, Request};
use rib_filter::*;

fn parse(text: &str) -> Vec<Item> {
    rib_lexer::parse_bytes(text.as_bytes())
}

fn run(chain: &mut Chain, items: Vec<Item>) -> Vec<Item> {
    let mut out = Vec::new();
    for i in items {
        chain.item(i, &mut out);
    }
    chain.finish(&mut out);
    out
}

/// The requests as RIB text (the writer's form), to compare what users see.
fn text(items: &[Item]) -> String {
    let mut w = rib_writer::RibWriter::new(Vec::new(), &rib_writer::Format::default());
    for r in items.iter().flatten() {
        w.request(&r.value).unwrap();
    }
    String::from_utf8(w.finish().unwrap()).unwrap()
}

fn filtered(f: impl Filter + 'static, rib: &str) -> String {
    let mut c = Chain::new();
    c.push(f);
    text(&run(&mut c, parse(rib)))
}

#[test]
fn rename_a_surface_and_a_texture() {
    let rib = "Surface \"plastic\" \"string texturename\" \"a.tx\"\nDisplacement \"plastic\"\nMakeTexture \"a.tif\" \"a.tx\" \"black\" \"black\" \"box\" 1 1\n";
    assert_eq!(
        filtered(Rename::parse("surface:plastic=mine").unwrap(), rib),
        "Surface \"mine\" \"string texturename\" \"a.tx\"\nDisplacement \"plastic\"\nMakeTexture \"a.tif\" \"a.tx\" \"black\" \"black\" \"box\" 1 1\n"
    );
    assert_eq!(
        filtered(Rename::parse("texture:a.tx=b.tx").unwrap(), rib),
        "Surface \"plastic\" \"string texturename\" \"b.tx\"\nDisplacement \"plastic\"\nMakeTexture \"a.tif\" \"b.tx\" \"black\" \"black\" \"box\" 1 1\n"
    );
    assert!(Rename::parse("colour:a=b")
        .unwrap_err()
        .contains("not a kind"));
    assert!(Rename::parse("surface:a").is_err());
}

#[test]
fn drop_requests_named_requests_and_parameters() {
    let rib = "Attribute \"visibility\" \"int camera\" [0] \"int trace\" [1]\nAttribute \"dice\" \"int binary\" [1]\nSphere 1 -1 1 360 \"st\" [0 0 1 1]\n";
    assert_eq!(
        filtered(Drop::parse("Attribute:visibility").unwrap(), rib),
        "Attribute \"dice\" \"int binary\" [1]\nSphere 1 -1 1 360 \"st\" [0 0 1 1]\n"
    );
    assert_eq!(
        filtered(Drop::parse("Attribute:visibility:camera").unwrap(), rib),
        "Attribute \"visibility\" \"int trace\" [1]\nAttribute \"dice\" \"int binary\" [1]\nSphere 1 -1 1 360 \"st\" [0 0 1 1]\n"
    );
    assert_eq!(
        filtered(Drop::parse("Sphere:st").unwrap(), rib)
            .lines()
            .last(),
        Some("Sphere 1 -1 1 360")
    );
    assert_eq!(
        filtered(Drop::parse("Sphere").unwrap(), rib)
            .lines()
            .count(),
        2
    );
    assert!(Drop::parse("Sphear")
        .unwrap_err()
        .contains("not a RIB request"));
    assert!(Drop::parse("WorldBegin:x")
        .unwrap_err()
        .contains("no parameter list"));
}

fn set(text: &str) -> Set {
    Set::new(parse(text).remove(0).unwrap().value).unwrap()
}

#[test]
fn set_overrides_in_place_and_gives_what_is_missing_at_world_begin() {
    let rib = "Option \"limits\" \"bucketsize\" [16 16] \"gridsize\" [256]\nWorldBegin\nWorldEnd\nFrameBegin 2\nWorldBegin\nWorldEnd\nFrameEnd\n";
    assert_eq!(
        filtered(set("Option \"limits\" \"bucketsize\" [32 32]"), rib),
        "Option \"limits\" \"bucketsize\" [32 32] \"gridsize\" [256]\nWorldBegin\nWorldEnd\nFrameBegin 2\n  \
         Option \"limits\" \"bucketsize\" [32 32]\n  WorldBegin\n  WorldEnd\nFrameEnd\n"
    );
    assert_eq!(
        filtered(
            set("Attribute \"dice\" \"int binary\" [1]"),
            "WorldBegin\nAttribute \"dice\" \"int binary\" [0] \"float x\" [1]\nWorldEnd\n"
        ),
        "WorldBegin\n  Attribute \"dice\" \"int binary\" [1]\n  Attribute \"dice\" \"int binary\" [1] \"float x\" [1]\nWorldEnd\n"
    );
    assert_eq!(
        filtered(
            set("PixelSamples 1 1"),
            "Format 64 64 1\nWorldBegin\nWorldEnd\n"
        ),
        "Format 64 64 1\nPixelSamples 1 1\nWorldBegin\nWorldEnd\n"
    );
    assert!(Set::new(parse("Sphere 1 -1 1 360").remove(0).unwrap().value).is_err());
    assert!(Set::new(parse("WorldBegin").remove(0).unwrap().value).is_err());
}

#[test]
fn preview_scales_resolution_and_samples() {
    assert_eq!(
        filtered(
            Preview::new(0.25).unwrap(),
            "Format 640 481 1\nPixelSamples 3 8\nFormat 0 0 1\n"
        ),
        "Format 160 120 1\nPixelSamples 1 2\nFormat 0 0 1\n"
    );
    assert!(Preview::new(0.0).is_err());
}

#[test]
fn frames_keep_the_chosen_frames_and_what_is_outside_frames() {
    let rib = "Format 4 4 1\nFrameBegin 1\nSphere 1 -1 1 360\nFrameEnd\nFrameBegin 2\nDisk 0 1 360\nFrameEnd\n";
    let set = rib_writer::frames::FrameSet::parse("2").unwrap();
    assert_eq!(
        filtered(Frames::new(set), rib),
        "Format 4 4 1\nFrameBegin 2\n  Disk 0 1 360\nFrameEnd\n"
    );
}

#[test]
fn bounds_only_boxes_what_it_can_bound_and_keeps_the_rest() {
    let out = filtered(
        BoundsOnly,
        "Sphere 2 -1 1 360\nPoints \"P\" [0 0 0 1 1 1] \"constantwidth\" [0.5]\nBlobby 1 [1001 0] [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] [\"\"]\n",
    );
    assert!(out.starts_with("PointsPolygons [4 4 4 4 4 4]"), "{out}");
    assert!(out.contains("[-2.0 -2.0 -1.0 2.0 -2.0 -1.0"), "{out}");
    // The points widened by half their width.
    assert!(out.contains("[-0.25 -0.25 -0.25 1.25 -0.25 -0.25"), "{out}");
    assert!(
        out.lines().last().unwrap().starts_with("Blobby"),
        "kept: {out}"
    );
    assert_eq!(
        bounds::bound_of(&parse("Torus 2 0.5 0 360 360").remove(0).unwrap().value),
        Some([-2.5, 2.5, -2.5, 2.5, -0.5, 0.5])
    );
}

#[test]
fn filters_apply_in_the_order_given() {
    let rib = "Surface \"a\"\n";
    let mut c = Chain::new();
    c.push(Rename::parse("surface:a=b").unwrap());
    c.push(Rename::parse("surface:b=c").unwrap());
    assert_eq!(text(&run(&mut c, parse(rib))), "Surface \"c\"\n");
    let mut c = Chain::new();
    c.push(Rename::parse("surface:b=c").unwrap());
    c.push(Rename::parse("surface:a=b").unwrap());
    assert_eq!(text(&run(&mut c, parse(rib))), "Surface \"b\"\n");
}

/// Requests of many kinds, with errors among them, as text.
fn rib_text() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        Just("Sphere 1 -1 1 360 \"st\" [0 0 1 1]".to_string()),
        Just("Surface \"plastic\" \"Kd\" 0.5".to_string()),
        Just("Attribute \"visibility\" \"int camera\" [1]".to_string()),
        Just("Option \"limits\" \"bucketsize\" [16 16]".to_string()),
        Just("FrameBegin 3".to_string()),
        Just("FrameEnd".to_string()),
        Just("WorldBegin".to_string()),
        Just("WorldEnd".to_string()),
        Just("Format 64 48 1".to_string()),
        Just("Sphere 1 [".to_string()),
        Just("Polygon \"P\" [0 0 0 1 0 0 1 1 0]".to_string()),
        (-1000i32..1000, 0.0f32..10.0).prop_map(|(i, f)| format!("Translate {i} {f} 0")),
        "[a-z]{1,8}".prop_map(|s| format!("Surface \"{s}\"")),
        "[a-z]{1,8}".prop_map(|s| format!("Frob \"{s}\"")),
    ];
    proptest::collection::vec(line, 0..40).prop_map(|v| v.join("\n"))
}

fn is_sphere(i: &Item) -> bool {
    matches!(i, Ok(r) if matches!(r.value, Request::Sphere(_)))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
    #[test]
    fn an_empty_chain_and_filters_that_match_nothing_reproduce_the_stream(text in rib_text()) {
        let input = parse(&text);
        prop_assert_eq!(run(&mut Chain::new(), input.clone()), input.clone());
        let mut c = Chain::new();
        c.push(Rename::parse("surface:zzzzzzzzz=x").unwrap());
        c.push(Rename::parse("texture:zzzzzzzzz=x").unwrap());
        c.push(Drop::parse("Cone").unwrap());
        c.push(Drop::parse("Attribute:nothing").unwrap());
        c.push(Drop::parse("Sphere:nothing").unwrap());
        c.push(Preview::new(1.0).unwrap());
        prop_assert_eq!(run(&mut c, input.clone()), input);
    }

    #[test]
    fn filters_never_drop_a_request_they_were_not_asked_to_drop(text in rib_text()) {
        let input = parse(&text);
        let mut c = Chain::new();
        c.push(Drop::parse("Sphere").unwrap());
        c.push(BoundsOnly);
        let out = run(&mut c, input.clone());
        prop_assert_eq!(out.len(), input.iter().filter(|i| !is_sphere(i)).count());
        prop_assert!(!out.iter().any(is_sphere));
    }
}
