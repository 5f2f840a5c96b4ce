//! Renders checked against analytic truth (scenes in corpus/render-*.rib, varied by replacing a line).

mod common;
use common::{corpus, render_bytes, with_line as with, write_image};
use mini_render::{film, Frame, RunSettings, Settings};
use std::path::PathBuf;

fn render(scene: &str) -> Frame {
    render_with(scene, Settings::default())
}

fn render_with(scene: &str, s: Settings) -> Frame {
    let mut frames = render_bytes(scene.as_bytes(), s).expect("renders");
    assert_eq!(frames.len(), 1);
    frames.pop().unwrap()
}

fn alpha_sum(f: &Frame) -> f64 {
    f.image.rgba.iter().map(|p| p[3] as f64).sum()
}

#[test]
fn orthographic_sphere_covers_pi_r_squared_pixels() {
    let f = render(&corpus("render-ortho-sphere.rib"));
    assert_eq!((f.image.width, f.image.height), (64, 64));
    let want = std::f64::consts::PI * 16.0 * 16.0;
    let got = alpha_sum(&f);
    assert!(
        (got - want).abs() < 0.005 * want,
        "coverage {got} vs {want}"
    );
}

#[test]
fn disk_coverage_under_a_wide_gaussian_is_its_area_too() {
    // Filtering preserves the integral of coverage: a normalised filter moves coverage, it does not make it.
    let s = corpus("render-ortho-sphere.rib");
    let s = with(&s, "Sphere", "Disk 0 1.25 360");
    let s = with(&s, "PixelFilter", "PixelFilter \"gaussian\" 3 3");
    let f = render(&s);
    let want = std::f64::consts::PI * 20.0 * 20.0;
    let got = alpha_sum(&f);
    assert!(
        (got - want).abs() < 0.005 * want,
        "coverage {got} vs {want}"
    );
}

#[test]
fn a_constant_surface_has_exactly_its_colour_inside() {
    let f = render(&corpus("render-ortho-sphere.rib"));
    // Pixels wholly inside the silhouette (centre within r − 1 px of the sphere's centre at (32, 32)).
    let mut inside = 0;
    for y in 0..64u32 {
        for x in 0..64u32 {
            let (dx, dy) = (x as f64 + 0.5 - 32.0, y as f64 + 0.5 - 32.0);
            if (dx * dx + dy * dy).sqrt() < 15.0 {
                assert_eq!(f.image.pixel(x, y), [0.25, 0.5, 0.75, 1.0], "pixel {x} {y}");
                inside += 1;
            }
            if (dx * dx + dy * dy).sqrt() > 17.5 {
                assert_eq!(f.image.pixel(x, y), [0.0; 4], "pixel {x} {y}");
            }
        }
    }
    assert!(inside > 600);
}

#[test]
fn matte_under_a_distant_light_follows_lamberts_cosine_along_a_scanline() {
    let f = render(&corpus("render-matte-lit-from-camera.rib"));
    // 64 pixels over 2.667 units: r = 24 px, centre at 32.
    let r = 24.0;
    let y = 32; // the pixel row just below the centre line: centre y = 32.5
    let mut checked = 0;
    for x in 0..64u32 {
        let (dx, dy) = (x as f64 + 0.5 - 32.0, y as f64 + 0.5 - 32.0);
        let s2 = (dx * dx + dy * dy) / (r * r);
        if s2 > 0.81 {
            continue;
        }
        let want = (1.0 - s2).sqrt();
        let got = f.image.pixel(x, y)[0] as f64;
        assert!((got - want).abs() < 1.0 / 255.0, "x {x}: {got} vs {want}");
        checked += 1;
    }
    assert!(checked >= 40);
    // The centre pixel faces the light: 1 within 1/255.
    assert!((f.image.pixel(31, 31)[0] - 1.0).abs() < 1.0 / 255.0);
}

#[test]
fn a_constant_plane_keeps_its_value_under_every_filter_and_width() {
    let base = corpus("render-constant-plane.rib");
    for name in [
        "box",
        "triangle",
        "gaussian",
        "catmull-rom",
        "sinc",
        "mitchell",
    ] {
        for w in [1, 2, 3, 4, 6] {
            let s = with(
                &base,
                "PixelFilter",
                &format!("PixelFilter \"{name}\" {w} {w}"),
            );
            let f = render(&s);
            for p in &f.image.rgba {
                for (c, want) in p.iter().zip([0.125f32, 0.25, 0.5, 1.0]) {
                    assert!((c - want).abs() < 1e-6, "{name} {w}: {p:?}");
                }
            }
        }
    }
}

#[test]
fn exposure_and_quantize_are_exact_on_a_constant_plane_and_png_reads_back() {
    // (2 · 0.125)^(1/2) = 0.5 → 127.5 → 128; (2 · 0.25)^(1/2) = 0.7071 → 180.3 → 180; (2·0.5)^(1/2) = 1 → 255.
    let s = with(
        &corpus("render-constant-plane.rib"),
        "Quantize",
        "Quantize \"rgba\" 255 0 255 0\nExposure 2 2",
    );
    let f = render(&s);
    let dir = std::env::temp_dir().join(format!("mini-render-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("plane.png");
    let ch = film::Channels::from_mode("rgba").unwrap();
    write_image(&f.image, &f.film, &path, film::Format::Png, ch).unwrap();
    let dec = png::Decoder::new(std::fs::File::open(&path).unwrap());
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (24, 16));
    assert_eq!(info.color_type, png::ColorType::Rgba);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    for px in buf[..info.buffer_size()].chunks(4) {
        assert_eq!(px, [128, 180, 255, 255]);
    }
    // 16 bits: one = 65535.
    let s16 = with(
        &corpus("render-constant-plane.rib"),
        "Quantize",
        "Quantize \"rgba\" 65535 0 65535 0",
    );
    let f16 = render(&s16);
    write_image(&f16.image, &f16.film, &path, film::Format::Png, ch).unwrap();
    let mut r16 = png::Decoder::new(std::fs::File::open(&path).unwrap())
        .read_info()
        .unwrap();
    let mut b16 = vec![0; r16.output_buffer_size()];
    let i16 = r16.next_frame(&mut b16).unwrap();
    assert_eq!(i16.bit_depth, png::BitDepth::Sixteen);
    // 0.125 · 65535 = 8191.875 → 8192.
    assert_eq!(u16::from_be_bytes([b16[0], b16[1]]), 8192);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn images_are_identical_for_any_thread_count_and_bucket_size() {
    let s = corpus("scene-lit-spheres.rib");
    let s = with(&s, "Format", "Format 80 60 1");
    let mut first: Option<Frame> = None;
    for (threads, bucket) in [(1, 32), (2, 32), (4, 32), (2, 8), (2, 16), (1, 64), (3, 7)] {
        let f = render_with(
            &s,
            Settings {
                run: RunSettings {
                    threads: Some(threads),
                    bucket_size: bucket,
                    progress: None,
                },
                ..Settings::default()
            },
        );
        match &first {
            None => first = Some(f),
            Some(a) => assert!(
                a.image == f.image,
                "threads {threads} bucket {bucket} differ"
            ),
        }
    }
    let a = first.unwrap();
    assert!(a.image.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())));
    assert!(alpha_sum(&a) > 0.5 * 80.0 * 60.0);
}

#[test]
fn a_perspective_plane_has_no_pinholes_between_its_grids() {
    // A ground disk seen at a grazing angle dices at very different rates across its pieces.
    let s = corpus("render-constant-plane.rib");
    let s = with(&s, "Translate", "Translate 0 0 3\nRotate -70 1 0 0");
    let s = with(&s, "Disk", "Disk 0 100 360");
    let s = with(&s, "Format", "Format 96 64 1");
    let f = render(&s);
    // The disk fills the frame above the horizon (row 48); no sample there may see the background.
    let row = |y: u32| &f.image.rgba[(y * 96) as usize..((y + 1) * 96) as usize];
    let holes: usize = (0..44)
        .map(|y| row(y).iter().filter(|p| p[3] < 1.0).count())
        .sum();
    assert_eq!(holes, 0);
    assert!(
        row(60).iter().all(|p| p[3] == 0.0),
        "the horizon moved: the test no longer looks at the plane"
    );
}

#[test]
fn sides_1_keeps_the_silhouette_of_sides_2() {
    let s = corpus("render-ortho-sphere.rib");
    let two = render(&s);
    let one = render(&with(&s, "Surface", "Surface \"constant\"\nSides 1"));
    let a2: Vec<f32> = two.image.rgba.iter().map(|p| p[3]).collect();
    let a1: Vec<f32> = one.image.rgba.iter().map(|p| p[3]).collect();
    assert_eq!(a1, a2);
    // Seen from inside (ReverseOrientation), a Sides 1 sphere shows its far half: the same silhouette.
    let inside = render(&with(
        &s,
        "Surface",
        "Surface \"constant\"\nSides 1\nReverseOrientation",
    ));
    let ai: Vec<f32> = inside.image.rgba.iter().map(|p| p[3]).collect();
    assert_eq!(ai, a2);
    // A Sides 1 disk facing away from the camera is culled.
    let away = render(&with(
        &with(&s, "Sphere", "Disk 0 1 360"),
        "Surface",
        "Surface \"constant\"\nSides 1",
    ));
    let towards = render(&with(
        &with(&s, "Sphere", "Disk 0 1 360"),
        "Surface",
        "Surface \"constant\"\nSides 1\nReverseOrientation",
    ));
    assert!((alpha_sum(&away) == 0.0) != (alpha_sum(&towards) == 0.0));
}

#[test]
fn every_quadric_renders_with_its_limits() {
    let s = corpus("render-ortho-sphere.rib");
    // (primitive, expected alpha sum in pixels: 16 px a unit) for shapes whose silhouette area is known.
    let half = std::f64::consts::PI * 256.0 / 2.0;
    let cases = [
        ("Sphere 1 -1 1 180", Some(half)),
        ("Disk 0 1 180", Some(half)),
        ("Disk 0 1 90", Some(half / 2.0)),
        ("Rotate 90 1 0 0\nCylinder 1 -1 1 360", Some(4.0 * 256.0)),
        ("Cone 1 1 360", Some(2.0 * half)),
        ("Paraboloid 1 0 1 360", Some(2.0 * half)),
        ("Hyperboloid 1 0 0 0 0 1 360", Some(2.0 * half)),
        // The line (1,0,0)–(0,1,0) about z: an annulus from 1/√2 to 1.
        ("Hyperboloid 1 0 0 0 1 0 360", Some(half)),
        (
            "Torus 1 0.25 0 360 360",
            Some(std::f64::consts::PI * (1.25f64.powi(2) - 0.75f64.powi(2)) * 256.0),
        ),
        // A band |z| ≤ 0.5 seen along z: the ring between √0.75 and 1.
        ("Sphere 1 -0.5 0.5 360", Some(half / 2.0)),
    ];
    for (prim, area) in cases {
        // Seen along z: disk, cone, paraboloid and hyperboloid project to their base disks.
        let f = render(&with(&s, "Sphere", prim));
        let got = alpha_sum(&f);
        assert!(got > 10.0, "{prim}: nothing rendered");
        if let Some(a) = area {
            assert!((got - a).abs() < 0.01 * a, "{prim}: {got} vs {a}");
        }
        assert!(f.image.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())));
    }
}

#[test]
fn validation_errors_stop_the_render() {
    let e = render_bytes(
        b"WorldBegin\nAttributeBegin\nSphere 1 -1 1 360\nWorldEnd\n",
        Settings::default(),
    )
    .unwrap_err();
    assert!(!e.is_empty());
    assert!(
        render_bytes(
            b"Format 8 8 1\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n",
            Settings::default()
        )
        .unwrap()
        .len()
            == 1
    );
}

#[test]
fn rotate_90_four_times_renders_the_same_image() {
    let s = corpus("render-ortho-sphere.rib");
    let plain = render(&with(&s, "Sphere", "Disk 0 1 270"));
    let turned = render(&with(
        &s,
        "Sphere",
        "Rotate 90 0 0 1\nRotate 90 0 0 1\nRotate 90 0 0 1\nRotate 90 0 0 1\nDisk 0 1 270",
    ));
    assert!(plain.image == turned.image);
}

fn square() -> String {
    corpus("render-polygon-square.rib")
}

fn square_with(prim: &str) -> Frame {
    render(&with(&square(), "Polygon", prim))
}

#[test]
fn a_pixel_aligned_square_covers_its_exact_area_in_every_form() {
    let forms = [
        "Polygon \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0]",
        // Counter-clockwise: the other side faces the camera; Sides 2 shows it all the same.
        "Polygon \"P\" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]",
        "GeneralPolygon [4] \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0]",
        "PointsPolygons [3 3] [0 1 2  0 2 3] \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0]",
        "PointsGeneralPolygons [1] [4] [0 1 2 3] \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0]",
        "Patch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0]",
        "PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"P\" [-1 -1 0  0 -1 0  1 -1 0  -1 1 0  0 1 0  1 1 0]",
        // A flat bicubic Bezier patch on an even 4 x 4 lattice is the square.
        "Patch \"bicubic\" \"P\" [-1 -1 0 -0.3333333 -1 0 0.3333333 -1 0 1 -1 0  \
         -1 -0.3333333 0 -0.3333333 -0.3333333 0 0.3333333 -0.3333333 0 1 -0.3333333 0  \
         -1 0.3333333 0 -0.3333333 0.3333333 0 0.3333333 0.3333333 0 1 0.3333333 0  \
         -1 1 0 -0.3333333 1 0 0.3333333 1 0 1 1 0]",
        // A concave outline: an L of three unit cells plus the fourth cell as a second face.
        "PointsPolygons [6 4] [0 1 2 3 4 5  3 6 7 4] \"P\" [-1 -1 0  -1 1 0  0 1 0  0 0 0  1 0 0  1 -1 0  0 1 0  1 1 0]",
    ];
    for form in forms {
        let f = square_with(form);
        let got = alpha_sum(&f);
        assert!((got - 1024.0).abs() < 0.5, "{form}: {got}");
        for p in &f.image.rgba {
            assert!(p[3] <= 1.0 + 1e-6, "{form}: overlap {p:?}");
        }
        assert_eq!(f.image.pixel(20, 20), [1.0, 0.5, 0.25, 1.0], "{form}");
    }
}

#[test]
fn holes_are_cut_from_general_polygons() {
    let outer = "-1 -1 0  -1 1 0  1 1 0  1 -1 0";
    let hole = "-0.5 -0.5 0  0.5 -0.5 0  0.5 0.5 0  -0.5 0.5 0";
    let f = square_with(&format!("GeneralPolygon [4 4] \"P\" [{outer}  {hole}]"));
    assert!(
        (alpha_sum(&f) - (1024.0 - 256.0)).abs() < 0.5,
        "{}",
        alpha_sum(&f)
    );
    assert_eq!(f.image.pixel(32, 32)[3], 0.0);
    let g = square_with(&format!(
        "PointsGeneralPolygons [2] [4 4] [0 1 2 3 4 5 6 7] \"P\" [{outer}  {hole}]"
    ));
    assert!(f.image == g.image);
}

#[test]
fn a_square_rotated_by_90_degrees_renders_bit_identically() {
    let plain = square_with("Polygon \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0]");
    let turned = square_with("Rotate 90 0 0 1\nPolygon \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0]");
    assert!(plain.image == turned.image);
}

#[test]
fn vertex_colours_interpolate_across_a_polygon() {
    // Red on the left edge, blue on the right: the colour is linear in x.
    let f = render(&with(
        &with(&square(), "Polygon", "ShadingInterpolation \"smooth\"\nPolygon \"P\" [-1 -1 0  -1 1 0  1 1 0  1 -1 0] \"Cs\" [1 0 0  1 0 0  0 0 1  0 0 1]"),
        "PixelSamples",
        "PixelSamples 4 4",
    ));
    for x in 17..47u32 {
        let t = (x as f64 + 0.5 - 16.0) / 32.0;
        let p = f.image.pixel(x, 30);
        assert!((p[0] as f64 - (1.0 - t)).abs() < 0.02, "x {x}: {p:?}");
        assert!((p[2] as f64 - t).abs() < 0.02, "x {x}: {p:?}");
    }
    // Uniform Cs on PointsPolygons: one colour a face.
    let g = square_with("PointsPolygons [4 4] [0 1 4 3  1 2 5 4] \"P\" [-1 -1 0  0 -1 0  1 -1 0  -1 1 0  0 1 0  1 1 0] \"uniform color Cs\" [1 0 0  0 1 0]");
    assert_eq!(g.image.pixel(20, 32)[..3], [1.0, 0.0, 0.0]);
    assert_eq!(g.image.pixel(44, 32)[..3], [0.0, 1.0, 0.0]);
}

#[test]
fn bicubic_meshes_follow_their_basis() {
    // A b-spline mesh over control points at x, y = −2.5 … 2.5 (step 1) reproduces the plane over the
    // middle: from −1.5 to 1.5 in each direction, 3 × 3 units = 48 × 48 pixels.
    let mut p = String::new();
    for j in 0..6 {
        for i in 0..6 {
            p.push_str(&format!("{} {} 0 ", i as f64 - 2.5, j as f64 - 2.5));
        }
    }
    let mesh = format!("Basis \"b-spline\" 1 \"b-spline\" 1\nPatchMesh \"bicubic\" 6 \"nonperiodic\" 6 \"nonperiodic\" \"P\" [{p}]");
    let f = square_with(&mesh);
    assert!(
        (alpha_sum(&f) - 48.0 * 48.0).abs() < 1.0,
        "{}",
        alpha_sum(&f)
    );
    // Periodic in u and v: the whole plane of the lattice wraps onto itself as a torus-like sheet; flat, it
    // covers the lattice's extent.
    let per = format!("Basis \"catmull-rom\" 1 \"catmull-rom\" 1\nPatchMesh \"bicubic\" 6 \"nonperiodic\" 6 \"nonperiodic\" \"P\" [{p}]");
    let c = square_with(&per);
    // Catmull-Rom interpolates its inner control points: −1.5 … 1.5 again.
    assert!(
        (alpha_sum(&c) - 48.0 * 48.0).abs() < 1.0,
        "{}",
        alpha_sum(&c)
    );
}

#[test]
fn object_instances_render_where_they_are_instanced() {
    let one = square_with("Polygon \"P\" [-0.5 -0.5 0  -0.5 0.5 0  0.5 0.5 0  0.5 -0.5 0]");
    let two = square_with(
        "ObjectBegin 1\nPolygon \"P\" [-0.5 -0.5 0  -0.5 0.5 0  0.5 0.5 0  0.5 -0.5 0]\nObjectEnd\n\
         TransformBegin\nTranslate -1 0 0\nObjectInstance 1\nTransformEnd\nTranslate 1 0 0\nObjectInstance 1",
    );
    assert!((alpha_sum(&one) - 256.0).abs() < 0.5);
    assert!((alpha_sum(&two) - 512.0).abs() < 0.5, "{}", alpha_sum(&two));
    assert_eq!(two.image.pixel(32, 32)[3], 0.0);
    assert_eq!(two.image.pixel(16, 32)[3], 1.0);
}

#[test]
fn shared_corpus_scenes_that_render_standalone_render_without_nan() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    let Ok(manifest) = std::fs::read_to_string(dir.join("MANIFEST.tsv")) else {
        return; // no shared corpus here
    };
    let mut lines = manifest.lines();
    let head: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (file, standalone) = (col("file"), col("renders_standalone"));
    let mut rendered = 0;
    let mut unsupported = Vec::new();
    for l in lines {
        let c: Vec<&str> = l.split('\t').collect();
        if c.get(standalone) != Some(&"yes") {
            continue;
        }
        let path = dir.join(c[file]);
        let bytes = std::fs::read(&path).unwrap();
        let settings = Settings {
            overrides: mini_render::Overrides {
                samples: Some(1),
                shading_rate: Some(16.0),
                res: Some((32, 24)),
            },
            ..Settings::default()
        };
        let mut r = mini_render::Renderer::new(settings);
        let mut events = Vec::new();
        let src = rib_input::Source::new(std::io::Cursor::new(bytes)).unwrap();
        for item in rib_lexer::Parser::new(src) {
            r.item(&item, &mut events);
        }
        r.finish(&mut events);
        for e in &events {
            match e {
                mini_render::Event::Frame(f) => {
                    assert!(
                        f.image.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())),
                        "{}: NaN in the image",
                        path.display()
                    );
                    rendered += 1;
                }
                // Issue 8: every primitive of these files is rendered, none skipped as unsupported.
                mini_render::Event::Warning(w) if w.message.contains("not supported yet") => {
                    unsupported.push(format!("{}: {}", c[file], w.message))
                }
                _ => {}
            }
        }
    }
    assert!(rendered > 0);
    assert!(unsupported.is_empty(), "{unsupported:#?}");
}

/// The centre pixel of the ortho sphere scene with the surface line replaced.
fn sphere_centre(surface_and_lights: &str) -> [f32; 4] {
    let s = with(
        &corpus("render-ortho-sphere.rib"),
        "Surface",
        surface_and_lights,
    );
    render(&s).image.pixel(32, 32)
}

#[test]
fn plastic_metal_and_the_fallback_at_a_point_facing_a_light_behind_the_camera() {
    let light = "LightSource \"distantlight\" 1 \"from\" [0 0 -5] \"to\" [0 0 0]";
    // N·L = N·H = 1 at the centre: plastic = Kd·Cs + Ks = 0.5·Cs + 0.5; metal = Ks·Cs. (Roughness 1, exponent
    // 8: the pixel centre, 0.7 px off the sphere's axis, sees N·H⁸ = 0.992.)
    let p = sphere_centre(&format!("{light}\nSurface \"plastic\" \"roughness\" [1]"));
    for (got, cs) in p.iter().zip([0.25f32, 0.5, 0.75]) {
        assert!((got - (0.5 * cs + 0.5)).abs() < 0.01, "{p:?}");
    }
    let m = sphere_centre(&format!("{light}\nSurface \"metal\" \"roughness\" [1]"));
    for (got, cs) in m.iter().zip([0.25f32, 0.5, 0.75]) {
        assert!((got - cs).abs() < 0.01, "{m:?}");
    }
    // Ka scales ambient light; no light but ambient: matte = Ka·Cs·intensity.
    let a = sphere_centre(
        "LightSource \"ambientlight\" 1 \"intensity\" [0.5]\nSurface \"matte\" \"Ka\" [0.5]",
    );
    assert!((a[1] - 0.125).abs() < 1e-6, "{a:?}");
    // An unknown surface renders as defaultsurface: Cs·(0.2 + 0.8·|N·I|) = Cs facing the camera.
    let d = sphere_centre("Surface \"wood\"");
    for (got, cs) in d.iter().zip([0.25f32, 0.5, 0.75]) {
        assert!((got - cs).abs() < 0.01, "{d:?}");
    }
    // A light turned off by Illuminate casts nothing.
    let off = sphere_centre(&format!("{light}\nIlluminate 1 0\nSurface \"matte\""));
    assert_eq!(off[..3], [0.0, 0.0, 0.0]);
}

#[test]
fn a_spotlight_lights_its_cone_and_a_hard_edge_has_no_nan() {
    // A matte plane at z = 5 (16 px a unit) under a spotlight at the camera pointing along +z: the cone of
    // half-angle 0.2 rad meets the plane in a circle of radius 5·tan(0.2) = 1.0135 units = 16.2 px.
    let base = with(
        &corpus("render-ortho-sphere.rib"),
        "Sphere",
        "Disk 0 10 360",
    );
    for delta in [0.0, 0.05] {
        let s = with(
            &base,
            "Surface",
            &format!(
                "LightSource \"spotlight\" 1 \"from\" [0 0 -5] \"to\" [0 0 0] \"coneangle\" [0.2] \
                 \"conedeltaangle\" [{delta}] \"intensity\" [25]\nSurface \"matte\""
            ),
        );
        let f = render(&s);
        assert!(f.image.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())));
        // Centre: intensity / distance² = 1, beam cos^2 = 1, times Cs.
        let c = f.image.pixel(32, 32);
        assert!((c[1] - 0.5).abs() < 0.01, "{delta}: {c:?}");
        // Well outside the cone: dark; the cone edge lies between.
        assert_eq!(f.image.pixel(32, 54)[..3], [0.0, 0.0, 0.0]);
        assert!(f.image.pixel(32, 40)[1] > 0.3, "{delta}");
    }
}

#[test]
fn transparency_composites_in_depth_order_and_matte_holds_out() {
    let base = corpus("render-ortho-sphere.rib");
    let planes = |first: f64, second: f64| {
        format!(
            "Opacity [0.5 0.5 0.5]\nColor [1 0 0]\nDisk {first} 10 360\nColor [0 0 1]\nDisk {second} 10 360"
        )
    };
    let a = render(&with(&base, "Sphere", &planes(0.0, 1.0)));
    let b = render(&with(&base, "Sphere", &planes(1.0, 0.0)));
    // The red disk is nearer in a, the blue one in b; alpha is 1 − 0.5² either way.
    let (pa, pb) = (a.image.pixel(10, 10), b.image.pixel(10, 10));
    assert!((pa[3] - 0.75).abs() < 1e-6 && (pb[3] - 0.75).abs() < 1e-6);
    assert!(
        (pa[0] - 0.5).abs() < 1e-6 && (pa[2] - 0.25).abs() < 1e-6,
        "{pa:?}"
    );
    assert!(
        (pb[2] - 0.5).abs() < 1e-6 && (pb[0] - 0.25).abs() < 1e-6,
        "{pb:?}"
    );
    // A matte disk in front of the sphere: no colour, no alpha where it covers.
    let m = render(&with(
        &base,
        "Sphere",
        "Sphere 1 -1 1 360\nMatte 1\nDisk -2 0.5 360",
    ));
    assert_eq!(m.image.pixel(32, 32), [0.0; 4]);
    assert_eq!(m.image.pixel(32, 20)[3], 1.0);
}

#[test]
fn orientation_and_handedness_decide_what_sides_1_culls() {
    // A disk's normal is +z, away from the camera: culled with Sides 1, unless mirrored or reversed.
    let base = with(
        &corpus("render-ortho-sphere.rib"),
        "Surface",
        "Surface \"constant\"\nSides 1",
    );
    for mirror in [false, true] {
        for reverse in [false, true] {
            let mut prim = String::new();
            if mirror {
                prim.push_str("Scale 1 1 -1\n");
            }
            if reverse {
                prim.push_str("ReverseOrientation\n");
            }
            prim.push_str("Disk 0 1 360");
            let f = render(&with(&base, "Sphere", &prim));
            let seen = alpha_sum(&f) > 0.0;
            assert_eq!(seen, mirror != reverse, "mirror {mirror} reverse {reverse}");
        }
    }
    // Orientation "inside" is ReverseOrientation from the default.
    let f = render(&with(
        &base,
        "Sphere",
        "Orientation \"inside\"\nDisk 0 1 360",
    ));
    assert!(alpha_sum(&f) > 0.0);
}

#[test]
fn tiff_is_premultiplied_png_straight_and_exr_float() {
    let s = with(
        &with(
            &corpus("render-constant-plane.rib"),
            "Color",
            "Color [1 0.5 0.25]\nOpacity [0.5 0.5 0.5]",
        ),
        "Quantize",
        "Quantize \"rgba\" 255 0 255 0",
    );
    let f = render(&s);
    let dir = std::env::temp_dir().join(format!("mini-render-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ch = film::Channels::from_mode("rgba").unwrap();
    let tif = dir.join("a.tif");
    write_image(&f.image, &f.film, &tif, film::Format::Tiff, ch).unwrap();
    let mut dec = tiff::decoder::Decoder::new(std::fs::File::open(&tif).unwrap()).unwrap();
    assert_eq!(dec.dimensions().unwrap(), (24, 16));
    let extra = dec.get_tag_u32(tiff::tags::Tag::ExtraSamples).unwrap();
    assert_eq!(extra, 1, "associated alpha");
    match dec.read_image().unwrap() {
        tiff::decoder::DecodingResult::U8(v) => assert_eq!(&v[..4], &[128, 64, 32, 128]),
        other => panic!("{:?}", std::mem::discriminant(&other)),
    }
    let png_path = dir.join("a.png");
    write_image(&f.image, &f.film, &png_path, film::Format::Png, ch).unwrap();
    let mut r = png::Decoder::new(std::fs::File::open(&png_path).unwrap())
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    r.next_frame(&mut buf).unwrap();
    assert_eq!(&buf[..4], &[255, 128, 64, 128]);
    // Float TIFF with Quantize one = 0.
    let ff = render(&with(&s, "Quantize", "Quantize \"rgba\" 0 0 0 0"));
    write_image(&ff.image, &ff.film, &tif, film::Format::Tiff, ch).unwrap();
    let mut dec = tiff::decoder::Decoder::new(std::fs::File::open(&tif).unwrap()).unwrap();
    match dec.read_image().unwrap() {
        tiff::decoder::DecodingResult::F32(v) => assert_eq!(&v[..4], &[0.5, 0.25, 0.125, 0.5]),
        other => panic!("{:?}", std::mem::discriminant(&other)),
    }
    let exr_path = dir.join("a.exr");
    let chz = film::Channels::from_mode("rgbaz").unwrap();
    write_image(&f.image, &f.film, &exr_path, film::Format::Exr, chz).unwrap();
    let img = exr::prelude::read_all_flat_layers_from_file(&exr_path).unwrap();
    let layer = &img.layer_data[0];
    let get = |name: &str| {
        let c = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap();
        c.sample_data.values_as_f32().next().unwrap()
    };
    assert_eq!(
        (get("R"), get("G"), get("B"), get("A")),
        (0.5, 0.25, 0.125, 0.5)
    );
    // Depth is that of the nearest opaque surface: none here (Os 0.5), 3 for the opaque plane.
    assert_eq!(get("Z"), f32::INFINITY);
    let opaque = render(&corpus("render-constant-plane.rib"));
    write_image(
        &opaque.image,
        &opaque.film,
        &exr_path,
        film::Format::Exr,
        chz,
    )
    .unwrap();
    let img = exr::prelude::read_all_flat_layers_from_file(&exr_path).unwrap();
    let z = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "Z")
        .unwrap();
    assert!(z
        .sample_data
        .values_as_f32()
        .all(|z| (z - 3.0).abs() < 1e-5));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn crop_windows_tile_the_full_frame_bit_for_bit() {
    let s = with(&corpus("scene-lit-spheres.rib"), "Format", "Format 60 40 1");
    let full = render(&s);
    let mut stitched = vec![[0.0f32; 4]; 60 * 40];
    for (x0, x1, y0, y1) in [
        (0.0, 0.35, 0.0, 0.6),
        (0.35, 1.0, 0.0, 0.6),
        (0.0, 0.35, 0.6, 1.0),
        (0.35, 1.0, 0.6, 1.0),
    ] {
        let f = render(&with(
            &s,
            "Format",
            &format!("Format 60 40 1\nCropWindow {x0} {x1} {y0} {y1}"),
        ));
        let (ox, oy) = f.image.origin;
        for y in 0..f.image.height {
            for x in 0..f.image.width {
                stitched[((oy + y) * 60 + ox + x) as usize] = f.image.pixel(x, y);
            }
        }
    }
    assert!(stitched == full.image.rgba);
}

#[test]
fn numerical_hard_cases_stay_finite() {
    let persp = with(
        &corpus("render-constant-plane.rib"),
        "Disk",
        "Sphere 1 -1 1 360",
    );
    // The camera inside a sphere: every pixel covered (the sphere crosses the eye plane: eye splits).
    let inside = render(&with(&persp, "Translate", "Translate 0 0 0"));
    assert!(
        inside.image.rgba.iter().all(|p| p[3] == 1.0),
        "pixels left uncovered inside a sphere"
    );
    // A patch from z = −10 to z = 10 through the eye plane shows only its part in front of the camera.
    let through = render(&with(
        &persp,
        "Sphere",
        "Patch \"bilinear\" \"P\" [-1 -1 -10  1 -1 -10  -1 -1 10  1 -1 10]",
    ));
    assert!(through
        .image
        .rgba
        .iter()
        .all(|p| p.iter().all(|c| c.is_finite())));
    assert!(alpha_sum(&through) > 0.0);
    // Its part in front lies below the horizon only (y = −1 plane seen from above it): the top row is empty.
    assert!(through.image.rgba[..24].iter().all(|p| p[3] == 0.0));
    // Singular transforms: a flattened sphere is a disk (normals ±z, finite); Scale 0 renders nothing.
    let ortho = corpus("render-ortho-sphere.rib");
    let lit = "LightSource \"distantlight\" 1 \"from\" [0 0 -5] \"to\" [0 0 0]\nSurface \"matte\"";
    let flat = render(&with(
        &with(&ortho, "Surface", lit),
        "Sphere",
        "Scale 1 1 0\nSphere 1 -1 1 360",
    ));
    assert!(flat
        .image
        .rgba
        .iter()
        .all(|p| p.iter().all(|c| c.is_finite())));
    assert!(
        (flat.image.pixel(32, 32)[1] - 0.5).abs() < 1e-3,
        "{:?}",
        flat.image.pixel(32, 32)
    );
    let none = render(&with(&ortho, "Sphere", "Scale 0 0 0\nSphere 1 -1 1 360"));
    assert_eq!(alpha_sum(&none), 0.0);
    // A point light on the surface it lights, and degenerate polygons: finite.
    let touching = render(&with(
        &with(&ortho, "Surface", "LightSource \"pointlight\" 1 \"from\" [0 0 0]\nSurface \"matte\""),
        "Sphere",
        "Disk 0 1 360\nPolygon \"P\" [0 0 0  1 1 0  2 2 0]\nPolygon \"P\" [0 0 0  0 0 0  1 0 0  1 1 0]",
    ));
    assert!(touching
        .image
        .rgba
        .iter()
        .all(|p| p.iter().all(|c| c.is_finite())));
}

#[test]
fn vertex_colours_of_a_bicubic_patch_go_through_its_basis() {
    // Bezier control values 0 1 1 0 along u give 3u(1 − u): 0.75 in the middle (a lattice would give 1).
    let mut p = String::new();
    let mut cs = String::new();
    for j in 0..4 {
        for i in 0..4 {
            p.push_str(&format!(
                "{} {} 0 ",
                -1.0 + 2.0 * i as f64 / 3.0,
                -1.0 + 2.0 * j as f64 / 3.0
            ));
            let r = if i == 1 || i == 2 { 1 } else { 0 };
            cs.push_str(&format!("{r} 0 0 "));
        }
    }
    let f = render(&with(
        &with(
            &square(),
            "PixelSamples",
            "PixelSamples 4 4\nShadingRate 0.25\nShadingInterpolation \"smooth\"",
        ),
        "Polygon",
        &format!("Patch \"bicubic\" \"P\" [{p}] \"vertex color Cs\" [{cs}]"),
    ));
    for x in [18u32, 24, 31, 32, 40, 46] {
        let u = (x as f64 + 0.5 - 16.0) / 32.0;
        let got = f.image.pixel(x, 30)[0] as f64;
        assert!((got - 3.0 * u * (1.0 - u)).abs() < 0.02, "x {x}: {got}");
    }
}

#[test]
fn the_background_imager_fills_behind_after_exposure() {
    let s = with(
        &corpus("render-ortho-sphere.rib"),
        "PixelSamples",
        "PixelSamples 2 2\nImager \"background\" \"color bgcolor\" [0 1 0]\nExposure 1 2",
    );
    let f = render(&s);
    let ex = f.film.exposed(&f.image);
    // A corner is all background; the sphere's centre is the exposed surface colour, untouched.
    assert_eq!(ex[0], [0.0, 1.0, 0.0, 1.0]);
    let c = ex[32 * 64 + 32];
    assert!((c[0] - 0.5).abs() < 1e-6 && c[3] == 1.0, "{c:?}");
}

#[test]
fn fog_and_depthcue_mix_toward_their_background() {
    // Orthographic: I runs from the z = 0 plane to the point, so |I| = 4 at the sphere's front and the fog
    // factor is 1 − e^(−4/distance).
    let fog = sphere_centre(
        "Atmosphere \"fog\" \"distance\" [2] \"background\" [1 1 1]\nSurface \"constant\"",
    );
    let d = 1.0 - (-2.0f32).exp();
    for (got, cs) in fog.iter().zip([0.25f32, 0.5, 0.75]) {
        assert!((got - (cs + (1.0 - cs) * d)).abs() < 1e-3, "{fog:?}");
    }
    // depthcue over Clipping 1 9: the front of the sphere (z = 4) is at depth 3/8.
    let s = with(
        &with(
            &corpus("render-ortho-sphere.rib"),
            "Surface",
            "Atmosphere \"depthcue\"\nSurface \"constant\"",
        ),
        "PixelSamples",
        "PixelSamples 8 8\nClipping 1 9",
    );
    let c = render(&s).image.pixel(32, 32);
    let depth = (4.0 - 1.0) / 8.0;
    assert!((c[0] - 0.25 * (1.0 - depth)).abs() < 2e-3, "{c:?}");
}

#[test]
fn normals_go_through_the_inverse_transpose_under_non_uniform_scale() {
    // Scale 1 0.5 1 makes the ellipsoid x² + 4y² + z² = 1, whose normal is (x, 4y, z): lit from the camera,
    // N·L = √(1 − x² − 4y²) / √(1 + 12y²). Transforming normals like vectors would give another curve.
    let s = with(
        &corpus("render-matte-lit-from-camera.rib"),
        "Sphere",
        "Scale 1 0.5 1\nSphere 1 -1 1 360",
    );
    let f = render(&s);
    let r = 24.0;
    let x = 33u32;
    let mut checked = 0;
    for y in 0..64u32 {
        let (px, py) = ((x as f64 + 0.5 - 32.0) / r, (32.0 - (y as f64 + 0.5)) / r);
        let q = 1.0 - px * px - 4.0 * py * py;
        if q < 0.2 {
            continue;
        }
        let want = q.sqrt() / (1.0 + 12.0 * py * py).sqrt();
        let got = f.image.pixel(x, y)[0] as f64;
        assert!((got - want).abs() < 1.0 / 255.0, "y {y}: {got} vs {want}");
        checked += 1;
    }
    assert!(checked >= 15, "{checked}");
}

#[test]
fn a_light_made_before_world_begin_lights_the_world_and_ends_with_its_frame() {
    // A distant light along +z made in camera space before WorldBegin, and the same light made in the world
    // (the world is 5 units in front of the camera): the same image. Before, the first was dropped and the
    // sphere rendered black.
    let scene = |before: &str, inside: &str| {
        format!(
            "FrameBegin 1\nFormat 32 32 1\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n{before}\
             Translate 0 0 5\nWorldBegin\n{inside}Surface \"matte\"\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n"
        )
    };
    let light = |from: &str, to: &str| {
        format!("LightSource \"distantlight\" 1 \"from\" [{from}] \"to\" [{to}]\n")
    };
    let before = render(&scene(&light("0 0 0", "0 0 1"), ""));
    let inside = render(&scene("", &light("0 0 -5", "0 0 -4")));
    let centre = before.image.pixel(16, 16);
    assert!(centre[0] > 0.9, "{centre:?}");
    assert_eq!(before.image.rgba, inside.image.rgba);

    // Made before the first world of a frame, it lights the second too; the next frame has it no more.
    let two_worlds = format!(
        "FrameBegin 1\nFormat 8 8 1\nProjection \"orthographic\"\n{}Translate 0 0 5\n\
         WorldBegin\nSurface \"matte\"\nSphere 1 -1 1 360\nWorldEnd\n\
         WorldBegin\nSurface \"matte\"\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n\
         FrameBegin 2\nFormat 8 8 1\nProjection \"orthographic\"\nTranslate 0 0 5\n\
         WorldBegin\nSurface \"matte\"\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n",
        light("0 0 0", "0 0 1")
    );
    let frames = render_bytes(two_worlds.as_bytes(), Settings::default()).expect("renders");
    let lit: Vec<bool> = frames
        .iter()
        .map(|f| f.image.pixel(4, 4)[0] > 0.5)
        .collect();
    assert_eq!(lit, [true, true, false]);
}
