//! Motion blur and depth of field checked against analytic truth (scenes in corpus/motion-*.rib, varied by
//! replacing a line): RENDER-NOTES §1.10, §1.11, §1.12, §4.24, §4.25.

mod common;
use common::{corpus, with_line as with};
use mini_render::{render_bytes, Event, Frame, Renderer, Settings};
use std::path::PathBuf;

/// Renders one frame; every image is checked for NaN and infinite colours (depth is +∞ only where nothing
/// was hit).
fn render(scene: &str) -> Frame {
    let mut frames = render_bytes(scene.as_bytes(), Settings::default()).expect("renders");
    assert_eq!(frames.len(), 1);
    let f = frames.pop().unwrap();
    for (p, z) in f.image.rgba.iter().zip(&f.image.z) {
        assert!(p.iter().all(|c| c.is_finite()), "colour {p:?}");
        assert!(!z.is_nan());
    }
    f
}

/// The renderer's warnings for a scene.
fn warnings(scene: &str) -> Vec<String> {
    let mut r = Renderer::new(Settings::default());
    let mut events = Vec::new();
    for item in rib_lexer::Parser::from_bytes(scene.as_bytes()) {
        r.item(&item, &mut events);
    }
    r.finish(&mut events);
    events
        .into_iter()
        .filter_map(|e| match e {
            Event::Warning(w) => Some(w.message),
            _ => None,
        })
        .collect()
}

fn alpha(f: &Frame, x: u32, y: u32) -> f64 {
    f.image.rgba[(y * f.image.width + x) as usize][3] as f64
}

/// The analytic coverage of pixel column `px` by the square x ∈ [−1, 1] of the motion scenes (8 pixels a
/// unit, x = −4 at the left edge) whose offset at time t ∈ [0, 1] is `offset(t)`: the fraction of (x, t)
/// over the pixel and the shutter inside the square (a box filter of one pixel), by a fine midpoint rule.
fn profile(px: u32, offset: &dyn Fn(f64) -> f64) -> f64 {
    let (nx, nt) = (100, 1000);
    let mut inside = 0usize;
    for i in 0..nx {
        let x = -4.0 + (px as f64 + (i as f64 + 0.5) / nx as f64) / 8.0;
        for k in 0..nt {
            let o = offset((k as f64 + 0.5) / nt as f64);
            if x >= -1.0 + o && x <= 1.0 + o {
                inside += 1;
            }
        }
    }
    inside as f64 / (nx * nt) as f64
}

/// Every row of a motion scene against the analytic profile, within 2% of full coverage.
fn assert_profile(f: &Frame, offset: &dyn Fn(f64) -> f64) {
    assert_eq!((f.image.width, f.image.height), (64, 8));
    let mut worst: f64 = 0.0;
    let want: Vec<f64> = (0..64).map(|x| profile(x, offset)).collect();
    for y in 0..8 {
        for x in 0..64 {
            let want = want[x as usize];
            let got = alpha(f, x, y);
            worst = worst.max((got - want).abs());
            assert!(
                (got - want).abs() <= 0.02,
                "pixel ({x}, {y}): coverage {got} vs analytic {want}"
            );
        }
    }
    eprintln!("worst coverage error {worst:.4}");
    assert!(worst < 0.02, "worst {worst}");
}

#[test]
fn transformation_blur_is_the_box_blurred_profile() {
    let f = render(&corpus("motion-translate.rib"));
    assert_profile(&f, &|t| t);
    // The blur is really there: a ramp 8 pixels wide on each side.
    assert!(alpha(&f, 24, 4) > 0.03 && alpha(&f, 24, 4) < 0.15);
}

#[test]
fn deformation_blur_of_two_polygon_keys_is_the_same_profile() {
    let f = render(&corpus("motion-deform.rib"));
    assert_profile(&f, &|t| t);
}

#[test]
fn three_keys_interpolate_piecewise() {
    // Any number of keys: 0 → 1 in the first half of the shutter, then at rest.
    let s = with(
        &corpus("motion-translate.rib"),
        "MotionBegin",
        "MotionBegin [0 0.5 1]",
    );
    let s = with(&s, "Translate 1 0 0", "Translate 1 0 0 Translate 1 0 0");
    let f = render(&s);
    assert_profile(&f, &|t| (2.0 * t).min(1.0));
}

#[test]
fn keys_outside_the_shutter_clamp() {
    // Keys at 0 and 2 with the shutter over [0, 1]: the square moves half a unit, linearly.
    let s = with(
        &corpus("motion-translate.rib"),
        "MotionBegin",
        "MotionBegin [0 2]",
    );
    let f = render(&s);
    assert_profile(&f, &|t| t * 0.5);
    // A shutter beyond the last key sees the last key only: a sharp square at 1.
    let s = with(&corpus("motion-translate.rib"), "Shutter", "Shutter 2 3");
    let f = render(&s);
    assert_profile(&f, &|_| 1.0);
}

#[test]
fn camera_motion_blurs_a_static_object_like_the_opposite_object_motion() {
    // The camera transformation gains Translate -1 0 0 over the shutter: the world moves by -1 in camera
    // space, as the square would moving by -1.
    let cam = render(&corpus("motion-camera.rib"));
    let obj = render(&with(
        &corpus("motion-translate.rib"),
        "Translate 1 0 0",
        "Translate -1 0 0",
    ));
    let d = cam
        .image
        .rgba
        .iter()
        .zip(&obj.image.rgba)
        .map(|(a, b)| (a[3] - b[3]).abs())
        .fold(0.0f32, f32::max);
    assert!(d < 1e-6, "camera and object motion differ by {d}");
    assert_profile(&cam, &|t| -t);
}

#[test]
fn shutter_open_equal_to_close_takes_the_static_path() {
    let moving = with(&corpus("motion-translate.rib"), "Shutter", "Shutter 0 0");
    let s = corpus("motion-translate.rib");
    let s = with(&s, "Shutter", "");
    let s = with(&s, "MotionBegin", "");
    let s = with(&s, "Translate 0 0 0", "");
    let s = with(&s, "Translate 1 0 0", "");
    let s = with(&s, "MotionEnd", "");
    assert!(render(&moving).image == render(&s).image);
    assert!(warnings(&moving).is_empty(), "{:?}", warnings(&moving));
}

#[test]
fn a_static_scene_is_bit_identical_with_an_unrelated_moving_object_off_screen() {
    let s = corpus("motion-static.rib");
    let moving = with(
        &s,
        "WorldEnd",
        "AttributeBegin MotionBegin [0 1] Translate 40 0 0 Translate 41 0 0 MotionEnd \
         Sphere 1 -1 1 360 AttributeEnd WorldEnd",
    );
    let a = render(&s);
    let b = render(&moving);
    assert!(a.image == b.image);
    assert!(alpha(&a, 30, 36) > 0.99, "the scene draws something");
    assert!(warnings(&moving).is_empty(), "{:?}", warnings(&moving));
}

#[test]
fn depth_of_field_absent_and_with_an_infinite_fstop_are_bit_identical() {
    let s = with(&corpus("motion-static.rib"), "Format", "Format 48 36 1");
    let a = render(&s);
    let b = render(&with(&s, "WorldBegin", "DepthOfField 1e38 1 1 WorldBegin"));
    let c = render(&with(&s, "WorldBegin", "DepthOfField WorldBegin"));
    assert!(a.image == b.image);
    assert!(a.image == c.image);
}

/// Σ alpha, the alpha-weighted centroid and mean squared distance from it, over pixel centres in rows
/// `rows`.
fn moments(f: &Frame, rows: std::ops::Range<u32>) -> (f64, [f64; 2], f64) {
    let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for y in rows.clone() {
        for x in 0..f.image.width {
            let a = alpha(f, x, y);
            s += a;
            sx += a * (x as f64 + 0.5);
            sy += a * (y as f64 + 0.5);
        }
    }
    let c = [sx / s, sy / s];
    let mut r2 = 0.0;
    for y in rows {
        for x in 0..f.image.width {
            let (dx, dy) = (x as f64 + 0.5 - c[0], y as f64 + 0.5 - c[1]);
            r2 += alpha(f, x, y) * (dx * dx + dy * dy);
        }
    }
    (s, c, r2 / s)
}

#[test]
fn an_object_out_of_focus_spreads_to_the_circle_of_confusion() {
    let s = corpus("motion-dof.rib");
    let blurred = render(&s);
    let sharp = render(&with(&s, "DepthOfField", ""));
    let (a0, c0, r0) = moments(&sharp, 0..64);
    let (a1, c1, r1) = moments(&blurred, 0..64);
    // Coverage is moved, not made: the same total, about the same centre.
    assert!((a1 - a0).abs() < 0.05 * a0, "coverage {a1} vs {a0}");
    assert!((c1[0] - c0[0]).abs() < 0.2 && (c1[1] - c0[1]).abs() < 0.2);
    // A uniform disk of radius R has mean squared radius R²/2, and convolution adds them: the blur disk's
    // radius is √(2·(r1 − r0)). The circle of confusion: 0.5·(f/N)·|1/z − 1/D| on the unit screen, 32
    // pixels a unit (see the scene).
    let want = 0.5 * (1.0 / 1.0) * (1.0f64 / 2.0 - 1.0 / 4.0).abs() * 32.0;
    let got = (2.0 * (r1 - r0)).sqrt();
    eprintln!(
        "blur radius {got:.3} px, circle of confusion {want:.3} px; coverage {a1:.3} vs {a0:.3}"
    );
    assert!((got - want).abs() < 1.0, "blur radius {got} vs {want}");
    assert!((got - want).abs() < 0.3, "blur radius {got} vs {want}");
    // The support ends at the blur disk plus the sphere's own radius (1.6 pixels), within a pixel.
    let mut extent: f64 = 0.0;
    for y in 0..64 {
        for x in 0..64 {
            if alpha(&blurred, x, y) > 0.0 {
                let (dx, dy) = (x as f64 + 0.5 - c1[0], y as f64 + 0.5 - c1[1]);
                extent = extent.max((dx * dx + dy * dy).sqrt());
            }
        }
    }
    assert!(
        (extent - (want + 1.6)).abs() < 1.0,
        "extent {extent} vs {}",
        want + 1.6
    );
}

#[test]
fn half_the_aperture_shifts_near_and_far_objects_in_opposite_directions() {
    let s = corpus("motion-parallax.rib");
    let half = render(&s);
    let pinhole = render(&with(&s, "DepthOfField", ""));
    let whole = render(&with(&s, "Option \"mini-render\"", ""));
    // Near sphere in the upper half (depth 2), far one in the lower half (depth 8), focal plane at 4.
    let shift = |f: &Frame, rows| moments(f, rows).1[0] - moments(&pinhole, 0..32).1[0];
    let (near, far) = (shift(&half, 0..32), {
        let p = moments(&pinhole, 32..64).1[0];
        moments(&half, 32..64).1[0] - p
    });
    // The mean lens x over the half disk is 4R/(3π); the screen shift a·(1/D − 1/z), 32 pixels a unit.
    let mean_a = 4.0 * 0.5 / (3.0 * std::f64::consts::PI);
    let want_near = mean_a * (0.25 - 0.5) * 32.0;
    let want_far = mean_a * (0.25 - 0.125) * 32.0;
    eprintln!("shifts: near {near:.3} (want {want_near:.3}), far {far:.3} (want {want_far:.3})");
    assert!(near < 0.0 && far > 0.0, "near {near}, far {far}");
    assert!((near - want_near).abs() < 0.3, "near {near} vs {want_near}");
    assert!((far - want_far).abs() < 0.3, "far {far} vs {want_far}");
    // The whole aperture keeps both centred.
    assert!(shift(&whole, 0..32).abs() < 0.2);
}

#[test]
fn degenerate_depth_of_field_warns_and_renders_a_pinhole() {
    let s = with(
        &corpus("motion-dof.rib"),
        "PixelSamples",
        "PixelSamples 2 2",
    );
    let pinhole = render(&with(&s, "DepthOfField", ""));
    for dof in [
        "DepthOfField 1 1 1",
        "DepthOfField 1 2 1",
        "DepthOfField 0 1 4",
        "DepthOfField 1 -1 4",
    ] {
        let v = with(&s, "DepthOfField", dof);
        let w = warnings(&v);
        assert!(w.iter().any(|m| m.contains("DepthOfField")), "{dof}: {w:?}");
        assert!(render(&v).image == pinhole.image, "{dof}");
    }
}

#[test]
fn moving_and_defocused_together_stay_finite_and_cover_the_same() {
    // Motion and lens at once, perspective: the coverage integral is kept.
    let s = with(
        &corpus("motion-dof.rib"),
        "PixelSamples",
        "PixelSamples 8 8",
    );
    let s = with(
        &s,
        "Translate 0 0 2",
        "MotionBegin [0 1] Translate 0 0 2 Translate 0.3 0 2 MotionEnd",
    );
    let s = with(&s, "DepthOfField", "DepthOfField 1 1 4 Shutter 0 1");
    let f = render(&s);
    let (a, c, _) = moments(&f, 0..64);
    let (a0, _, _) = moments(&render(&with(&s, "MotionBegin", "Translate 0 0 2")), 0..64);
    assert!((a - a0).abs() < 0.08 * a0, "coverage {a} vs {a0}");
    // Moved half of 0.3 at depth 2 on average: 0.075 of the screen, 2.4 pixels right of the centre.
    assert!((c[0] - 32.0 - 2.4).abs() < 0.3, "centre {c:?}");
}

#[test]
fn a_half_turn_between_two_keys_stays_finite_and_warns() {
    // RENDER-NOTES §4.24: Rotate 0 / Rotate 180 collapses the square at mid-shutter (linear keys).
    let s = with(
        &corpus("motion-translate.rib"),
        "Translate 0 0 0",
        "Rotate 0 0 0 1",
    );
    let s = with(&s, "Translate 1 0 0", "Rotate 180 0 0 1");
    let f = render(&s);
    // The keys interpolate to (1 − 2t)·I in x and y: the square [−s, s]² with s = |1 − 2t|, which covers
    // (x, y) for the fraction 1 − max(|x|, |y|) of the shutter. Every pixel against that, within 2%.
    for py in 0..8 {
        for px in 0..64 {
            let n = 40;
            let mut want = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let x = -4.0 + (px as f64 + (i as f64 + 0.5) / n as f64) / 8.0;
                    let y = 0.5 - (py as f64 + (j as f64 + 0.5) / n as f64) / 8.0;
                    want += (1.0 - x.abs().max(y.abs())).max(0.0);
                }
            }
            want /= (n * n) as f64;
            let got = alpha(&f, px, py);
            assert!(
                (got - want).abs() <= 0.02,
                "pixel ({px}, {py}): {got} vs {want}"
            );
        }
    }
    assert!(warnings(&s).iter().any(|w| w.contains("more keys")));
    // Three keys turning 90 degrees each: no warning.
    let s3 = with(&s, "MotionBegin", "MotionBegin [0 0.5 1]");
    let s3 = with(&s3, "Rotate 180 0 0 1", "Rotate 90 0 0 1 Rotate 180 0 0 1");
    assert!(!warnings(&s3).iter().any(|w| w.contains("more keys")));
}

#[test]
fn blurred_images_do_not_depend_on_buckets_threads_or_crop_tiling() {
    // Motion and lens together, perspective (the invariant of lib.rs).
    let s = with(
        &corpus("motion-dof.rib"),
        "PixelSamples",
        "PixelSamples 4 4",
    );
    let s = with(&s, "Format", "Format 40 30 1");
    let s = with(
        &s,
        "Translate 0 0 2",
        "MotionBegin [0 0.7 1] Translate -0.2 0 2 Translate 0.1 0.1 2.5 Translate 0.2 0 2 MotionEnd",
    );
    let s = with(&s, "DepthOfField", "DepthOfField 1 1 4 Shutter 0 1");
    let base = render(&s);
    for (threads, bucket) in [(1, 7), (2, 16), (3, 64)] {
        let settings = Settings {
            run: mini_render::RunSettings {
                threads: Some(threads),
                bucket_size: bucket,
                progress: None,
            },
            ..Settings::default()
        };
        let f = render_bytes(s.as_bytes(), settings)
            .expect("renders")
            .remove(0);
        assert!(f.image == base.image, "threads {threads}, bucket {bucket}");
    }
    // Two crop windows tile the full image.
    let left = render(&with(&s, "Format", "Format 40 30 1 CropWindow 0 0.45 0 1"));
    let right = render(&with(&s, "Format", "Format 40 30 1 CropWindow 0.45 1 0 1"));
    let w = left.image.width;
    assert_eq!(w + right.image.width, 40);
    for y in 0..30u32 {
        for x in 0..40u32 {
            let full = base.image.rgba[(y * 40 + x) as usize];
            let tile = if x < w {
                left.image.rgba[(y * w + x) as usize]
            } else {
                right.image.rgba[(y * right.image.width + x - w) as usize]
            };
            assert_eq!(full, tile, "pixel ({x}, {y})");
        }
    }
    assert!(alpha(&base, 20, 15) > 0.0 || alpha(&base, 22, 15) > 0.0);
}

#[test]
fn color_and_opacity_in_a_motion_block_interpolate_over_the_shutter() {
    // A static square whose Color goes from red to blue and whose Opacity from 1 to 0 over the shutter:
    // every covered pixel averages them (constant surface: Ci = Os·Cs premultiplied, alpha = Os).
    let s = with(
        &corpus("motion-translate.rib"),
        "Translate 1 0 0",
        "Translate 0 0 0",
    );
    let color = with(
        &s,
        "Surface",
        "Surface \"constant\" MotionBegin [0 1] Color [1 0 0] Color [0 0 1] MotionEnd",
    );
    let f = render(&color);
    let p = f.image.rgba[(4 * 64 + 32) as usize];
    assert!(
        (p[0] - 0.5).abs() < 0.02 && p[1].abs() < 1e-6 && (p[2] - 0.5).abs() < 0.02,
        "{p:?}"
    );
    assert!(warnings(&color).is_empty(), "{:?}", warnings(&color));
    let opacity = with(
        &s,
        "Surface",
        "Surface \"constant\" MotionBegin [0 1] Opacity [1 1 1] Opacity [0 0 0] MotionEnd",
    );
    let f = render(&opacity);
    for x in 26..38 {
        let a = alpha(&f, x, 4);
        assert!((a - 0.5).abs() < 0.02, "pixel {x}: alpha {a}");
    }
    // With Shutter 0 0 the first key, sharp and opaque.
    let f = render(&with(&opacity, "Shutter", "Shutter 0 0"));
    assert_eq!(alpha(&f, 32, 4), 1.0);
}

#[test]
fn shared_corpus_scenes_with_motion_or_depth_of_field_render_without_a_warning_about_them() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    let Ok(manifest) = std::fs::read_to_string(dir.join("MANIFEST.tsv")) else {
        return; // no shared corpus here
    };
    let mut lines = manifest.lines();
    let head: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (file, standalone) = (col("file"), col("renders_standalone"));
    let mut checked = 0;
    for l in lines {
        let c: Vec<&str> = l.split('\t').collect();
        if c.get(standalone) != Some(&"yes") {
            continue;
        }
        let bytes = std::fs::read(dir.join(c[file])).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        if !(text.contains("MotionBegin") || text.contains("DepthOfField")) {
            continue;
        }
        let settings = Settings {
            overrides: mini_render::Overrides {
                samples: Some(2),
                shading_rate: Some(16.0),
                res: Some((32, 24)),
            },
            ..Settings::default()
        };
        let mut r = Renderer::new(settings);
        let mut events = Vec::new();
        let src = rib_input::Source::new(std::io::Cursor::new(bytes)).unwrap();
        for item in rib_lexer::Parser::new(src) {
            r.item(&item, &mut events);
        }
        r.finish(&mut events);
        for e in &events {
            match e {
                Event::Warning(w) => {
                    let m = w.message.to_lowercase();
                    assert!(
                        !(m.contains("motion")
                            || m.contains("depthoffield")
                            || m.contains("shutter")),
                        "{}: {}",
                        c[file],
                        w.message
                    );
                }
                Event::Frame(f) => assert!(
                    f.image.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())),
                    "{}: NaN",
                    c[file]
                ),
                _ => {}
            }
        }
        checked += 1;
    }
    assert!(checked >= 1 || !dir.exists());
}

#[test]
fn perspective_motion_at_constant_depth_is_the_same_profile() {
    // fov 90 at depth 1 maps x to the same screen x as the orthographic scene: raster positions between
    // the projected keys are exact when the depth does not change.
    let s = with(
        &corpus("motion-translate.rib"),
        "Projection",
        "Projection \"perspective\" \"fov\" [90]",
    );
    let s = with(&s, "Translate 0 0 5", "Translate 0 0 1");
    assert_profile(&render(&s), &|t| t);
}

#[test]
fn an_instance_under_a_moving_transformation_moves() {
    let s = with(
        &corpus("motion-translate.rib"),
        "Surface",
        "Surface \"constant\" ObjectBegin 1 Polygon \"P\" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] ObjectEnd",
    );
    let s = with(&s, "Polygon", "ObjectInstance 1");
    assert_profile(&render(&s), &|t| t);
}

#[test]
fn a_sphere_flying_at_the_camera_stays_finite() {
    // Perspective and a lens, a sphere from depth 6 to 2.2 (its near side at 1.2): large circles of confusion
    // and bounds, no NaN.
    let near = "Format 32 24 1\nPixelSamples 4 4\nShutter 0 1\nProjection \"perspective\" \"fov\" [60]\n\
                DepthOfField 2 1 3\nWorldBegin\nMotionBegin [0 1]\nTranslate 0 0 6\nTranslate 0.2 0 2.2\n\
                MotionEnd\nSphere 1 -1 1 360\nWorldEnd\n";
    let f = render(near);
    assert!(f.image.rgba.iter().any(|p| p[3] > 0.0));
    // Through the eye plane: the pieces whose bound over the shutter crosses it are dropped at the eye-split
    // cap, with the eye-split warning (a limitation: moving pieces are not clipped in time).
    let through = near.replace("Translate 0.2 0 2.2", "Translate 0.2 0 -4");
    render(&through);
    assert!(warnings(&through).iter().any(|w| w.contains("eye plane")));
}

#[test]
fn deformation_keys_of_different_shapes_warn_and_take_the_first() {
    // A convex quad is one patch, a concave one (an arrowhead) two triangles: the keys do not pair up.
    let s = with(
        &corpus("motion-deform.rib"),
        "Polygon \"P\" [0 -1 0",
        "Polygon \"P\" [0 -1 0  2 0 0  0 1 0  0.5 0 0]",
    );
    let w = warnings(&s);
    assert!(w.iter().any(|m| m.contains("first key")), "{w:?}");
    assert_profile(&render(&s), &|_| 0.0);
}

#[test]
fn motion_inside_an_object_definition_warns() {
    let s = with(
        &corpus("motion-translate.rib"),
        "MotionBegin",
        "ObjectBegin 1 MotionBegin [0 1]",
    );
    let s = with(
        &s,
        "Polygon",
        "Polygon \"P\" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] ObjectEnd ObjectInstance 1",
    );
    let w = warnings(&s);
    assert!(w.iter().any(|m| m.contains("ObjectBegin")), "{w:?}");
    // The first key: the square at rest.
    assert_profile(&render(&s), &|_| 0.0);
}

/// The red channel of the pixels fully inside the square of the motion scenes (columns 25..39, every row):
/// their mean and their largest distance from `want`.
fn inside_red(f: &Frame, want: f64) -> (f64, f64) {
    let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0);
    for y in 0..8 {
        for x in 25..39 {
            let r = f.image.rgba[(y * f.image.width + x) as usize][0] as f64;
            sum += r;
            worst = worst.max((r - want).abs());
            n += 1;
        }
    }
    (sum / n as f64, worst)
}

/// motion-shader-params.rib with its motion block of Surface calls replaced by `surface` (one request or a
/// whole block).
fn shader_scene(surface: &str) -> String {
    let s = with(&corpus("motion-shader-params.rib"), "Surface", "");
    let s = with(&s, "MotionEnd", "");
    with(&s, "MotionBegin", surface)
}

#[test]
fn surface_parameters_in_a_motion_block_interpolate_over_the_shutter() {
    // graphics-state.txt "Motion": shader variables change linearly between knots. matte lit head-on by a
    // distant light of intensity 1 gives Ci = Kd, so with Kd going 0.2 → 0.8 over the shutter every covered
    // pixel is the mean of Kd over its samples' times: 0.5 up to the time stratification (256 samples a
    // pixel: within 0.01 a pixel, 0.002 over the 112 pixels inside the square).
    let s = corpus("motion-shader-params.rib");
    let f = render(&s);
    let still = render(&shader_scene("Surface \"matte\" \"Kd\" 0.5"));
    let (m0, w0) = inside_red(&still, 0.5);
    assert!(w0 < 1e-6, "static Kd 0.5: {m0} (worst {w0})");
    let (m, w) = inside_red(&f, 0.5);
    eprintln!("moving Kd: mean {m:.5}, worst pixel off by {w:.5}");
    assert!(w < 0.01, "worst pixel off by {w}");
    assert!((m - 0.5).abs() < 0.002, "mean {m}");
    assert!(warnings(&s).is_empty(), "{:?}", warnings(&s));
    // Half the shutter: Kd from 0.2 to 0.5, mean 0.35.
    let (m, w) = inside_red(&render(&with(&s, "Shutter", "Shutter 0 0.5")), 0.35);
    assert!(
        w < 0.01 && (m - 0.35).abs() < 0.002,
        "half shutter: mean {m}, worst {w}"
    );
    // Three keys, piecewise: 0.2 → 0.8 over [0, 0.5], then 0.8: mean 0.5·0.5 + 0.5·0.8 = 0.65.
    let three = shader_scene(
        "MotionBegin [0 0.5 1] Surface \"matte\" \"Kd\" 0.2 Surface \"matte\" \"Kd\" 0.8 \
         Surface \"matte\" \"Kd\" 0.8 MotionEnd",
    );
    let (m, w) = inside_red(&render(&three), 0.65);
    assert!(
        w < 0.01 && (m - 0.65).abs() < 0.002,
        "three keys: mean {m}, worst {w}"
    );
    // A still shutter (open == close) renders the first key exactly, as a static Kd 0.2 does.
    let shut = render(&with(&s, "Shutter", "Shutter 0 0"));
    let first = render(&with(
        &shader_scene("Surface \"matte\" \"Kd\" 0.2"),
        "Shutter",
        "Shutter 0 0",
    ));
    assert!(shut.image == first.image);
    assert!(
        inside_red(&shut, 0.2).1 < 1e-7,
        "first key: Kd 0.2 (as f32)"
    );
}

/// The renderer's graphics state driven past the validator's errors (what `Renderer` never does: an error
/// stops it): the warnings of the state and the image of the first frame.
fn past_errors(scene: &str) -> (Vec<String>, mini_render::film::Image) {
    let mut v = ri_validate::Validator::new(ri_validate::Options::default());
    let mut state = mini_render::state::State::new(Default::default(), None, false);
    let mut diags = Vec::new();
    let mut frame = None;
    for item in rib_lexer::Parser::from_bytes(scene.as_bytes()) {
        v.item(&item, &mut diags);
        let r = item.expect("parses");
        if let Some(scene) = state.request(&r.value, r.span, &v) {
            frame.get_or_insert(scene);
        }
    }
    let scene = frame.expect("a frame");
    let image = mini_render::render::render(&scene, &Default::default()).0;
    (
        state.warnings.into_iter().map(|w| w.message).collect(),
        image,
    )
}

#[test]
fn surface_keys_of_different_shaders_warn_and_take_the_first() {
    let s = shader_scene(
        "MotionBegin [0 1] Surface \"matte\" \"Kd\" 0.2 Surface \"plastic\" \"Kd\" 0.8 MotionEnd",
    );
    // The validator's error (E0018, motion-samples-differ): the renderer stops there.
    let mut r = Renderer::new(Settings::default());
    let mut events = Vec::new();
    for item in rib_lexer::Parser::from_bytes(s.as_bytes()) {
        r.item(&item, &mut events);
    }
    r.finish(&mut events);
    assert!(r.had_errors());
    assert!(!events.iter().any(|e| matches!(e, Event::Frame(_))));
    // The graphics state past it: one warning, and the first key.
    let (w, image) = past_errors(&s);
    assert!(
        w.iter()
            .any(|m| m.contains("different shaders") && m.contains("first key")),
        "{w:?}"
    );
    assert_eq!(w.len(), 1, "{w:?}");
    let first = render(&shader_scene("Surface \"matte\" \"Kd\" 0.2"));
    assert!(image == first.image);
}

#[test]
fn equal_surface_keys_take_the_static_path() {
    let s = shader_scene(
        "MotionBegin [0 1] Surface \"matte\" \"Kd\" 0.2 Surface \"matte\" \"Kd\" 0.2 MotionEnd",
    );
    let first = render(&shader_scene("Surface \"matte\" \"Kd\" 0.2"));
    assert!(render(&s).image == first.image);
    assert!(warnings(&s).is_empty(), "{:?}", warnings(&s));
}

#[test]
fn shaders_in_a_motion_block_are_not_reported_as_not_interpolated() {
    // The example of the issue: plastic whose Kd and roughness move, lit from the camera, on a sphere.
    let scene = |block: &str| {
        format!(
            "Format 32 32 1\nPixelSamples 8 8\nShutter 0 1\nProjection \"orthographic\"\n\
             ScreenWindow -1.2 1.2 -1.2 1.2\nTranslate 0 0 5\nWorldBegin\n\
             LightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [0 0 1]\n{block}\n\
             Sphere 1 -1 1 360\nWorldEnd\n"
        )
    };
    let (a, b) = (
        "Surface \"plastic\" \"Kd\" 0.2 \"roughness\" 0.1",
        "Surface \"plastic\" \"Kd\" 0.8 \"roughness\" 0.3",
    );
    let moving = scene(&format!("MotionBegin [0 1]\n{a}\n{b}\nMotionEnd"));
    let w = warnings(&moving);
    assert!(w.is_empty(), "{w:?}");
    // Ci rises with Kd and with roughness (N·H ≤ 1 to a smaller power) at every point, so each pixel lies
    // between the renders of the two keys, and the image is neither of them.
    let f = render(&moving);
    let (f0, f1) = (render(&scene(a)), render(&scene(b)));
    let (mut s, mut s0, mut s1) = (0.0, 0.0, 0.0);
    for ((p, p0), p1) in f.image.rgba.iter().zip(&f0.image.rgba).zip(&f1.image.rgba) {
        for c in 0..3 {
            assert!(
                p[c] >= p0[c] - 1e-5 && p[c] <= p1[c] + 1e-5,
                "{p:?} not in {p0:?}..{p1:?}"
            );
        }
        (s, s0, s1) = (s + p[0] as f64, s0 + p0[0] as f64, s1 + p1[0] as f64);
    }
    assert!(
        s > s0 + 0.2 * (s1 - s0) && s < s1 - 0.2 * (s1 - s0),
        "{s0} < {s} < {s1}"
    );
    // Atmosphere too, and Displacement (not supported) warns only that.
    for block in [
        "Surface \"constant\" MotionBegin [0 1] Atmosphere \"fog\" \"distance\" 1 \
         Atmosphere \"fog\" \"distance\" 2 MotionEnd",
        "MotionBegin [0 1] Displacement \"bumpy\" Displacement \"bumpy\" MotionEnd",
    ] {
        let w = warnings(&scene(block));
        assert!(
            !w.iter().any(|m| m.contains("not interpolated")),
            "{block}: {w:?}"
        );
    }
}

#[test]
fn atmosphere_parameters_in_a_motion_block_interpolate_over_the_shutter() {
    // fog mixes Ci toward its background by d = 1 − exp(−|I|/distance): linear in the background, so a
    // background going from black to white over the shutter averages to the fog of a grey 0.5 background
    // (within 0.01 a pixel, 0.002 over the square).
    let s = with(
        &corpus("motion-shader-params.rib"),
        "LightSource",
        "Surface \"constant\" Color [0 0 0]",
    );
    let s = with(&s, "Surface \"matte\" \"Kd\" 0.2", "");
    let s = with(&s, "Surface \"matte\" \"Kd\" 0.8", "");
    let fog = |bg: &str| format!("Atmosphere \"fog\" \"distance\" 5 \"background\" [{bg}]");
    let moving = with(
        &s,
        "MotionBegin",
        &format!("MotionBegin [0 1] {} {}", fog("0 0 0"), fog("1 1 1")),
    );
    let still = with(
        &with(&s, "MotionBegin", &fog("0.5 0.5 0.5")),
        "MotionEnd",
        "",
    );
    let want = inside_red(&render(&still), 0.0).0;
    // |I| = 5 in the orthographic camera: d = 1 − 1/e.
    assert!(
        (want - 0.5 * (1.0 - (-1.0f64).exp())).abs() < 1e-5,
        "{want}"
    );
    let (m, w) = inside_red(&render(&moving), want);
    assert!(
        w < 0.01 && (m - want).abs() < 0.002,
        "mean {m} vs {want}, worst {w}"
    );
    assert!(warnings(&moving).is_empty(), "{:?}", warnings(&moving));
    // Different volume shaders (the validator's error): past it, the first key, with one warning.
    let mixed = with(
        &s,
        "MotionBegin",
        &format!("MotionBegin [0 1] {} Atmosphere \"depthcue\"", fog("0 0 0")),
    );
    let (w, image) = past_errors(&mixed);
    assert!(w.iter().any(|m| m.contains("different shaders")), "{w:?}");
    let first = with(&with(&s, "MotionBegin", &fog("0 0 0")), "MotionEnd", "");
    assert!(image == render(&first).image);
}

/// Channel `c` of the pixels fully inside the square of the motion scenes (columns 25..39, every row): their
/// mean and their largest distance from `want`.
fn inside(f: &Frame, c: usize, want: f64) -> (f64, f64) {
    let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0);
    for y in 0..8 {
        for x in 25..39 {
            let v = f.image.rgba[(y * f.image.width + x) as usize][c] as f64;
            sum += v;
            worst = worst.max((v - want).abs());
            n += 1;
        }
    }
    (sum / n as f64, worst)
}

/// motion-light-params.rib with its motion block of LightSource calls replaced by `light` (one request or a
/// whole block).
fn light_scene(light: &str) -> String {
    let s = with(&corpus("motion-light-params.rib"), "LightSource", "");
    let s = with(&s, "MotionEnd", "");
    with(&s, "MotionBegin", light)
}

/// The head-on distant light of motion-light-params.rib with other parameters.
fn distant(params: &str) -> String {
    format!("LightSource \"distantlight\" 1 {params} \"from\" [0 0 0] \"to\" [0 0 1]")
}

/// A motion block [0 1] of two keys of the head-on distant light.
fn distant_keys(a: &str, b: &str) -> String {
    format!("MotionBegin [0 1] {} {} MotionEnd", distant(a), distant(b))
}

#[test]
fn light_intensity_in_a_motion_block_interpolates_over_the_shutter() {
    // graphics-state.txt "Motion": shader variables change linearly between knots. matte (Kd 1) lit head-on
    // by a distant light gives Ci = intensity, so with the intensity going 0 → 1 over the shutter every
    // covered pixel is the mean of the intensity over its samples' times: 0.5 up to the time stratification.
    // Ci is linear in the intensity and the intensity in time, and each of a pixel's 256 samples (a box of
    // one pixel) has its own 1/256 of the shutter, so a pixel is off by at most half a stratum, 1/512 < 0.002;
    // the mean over the 112 pixels inside the square within 1e-4.
    let s = corpus("motion-light-params.rib");
    let still = render(&light_scene(&distant("\"intensity\" 0.5")));
    let (m0, w0) = inside(&still, 0, 0.5);
    assert!(w0 < 1e-6, "still intensity 0.5: {m0} (worst {w0})");
    let f = render(&s);
    for c in 0..3 {
        let (m, w) = inside(&f, c, 0.5);
        eprintln!("moving intensity, channel {c}: mean {m:.7}, worst pixel off by {w:.6}");
        assert!(w < 0.002, "channel {c}: worst pixel off by {w}");
        assert!((m - 0.5).abs() < 1e-4, "channel {c}: mean {m}");
    }
    let w = warnings(&s);
    assert!(w.is_empty(), "{w:?}");
    // Half the shutter: intensity 0 → 0.5, mean 0.25.
    let (m, w) = inside(&render(&with(&s, "Shutter", "Shutter 0 0.5")), 0, 0.25);
    assert!(
        w < 0.002 && (m - 0.25).abs() < 1e-4,
        "half shutter: mean {m}, worst {w}"
    );
    // Three keys, piecewise: 0 → 1 over [0, 0.5], then 1: mean 0.25·0.5 + 0.5 = 0.75.
    let three = light_scene(&format!(
        "MotionBegin [0 0.5 1] {} {} {} MotionEnd",
        distant("\"intensity\" 0"),
        distant("\"intensity\" 1"),
        distant("\"intensity\" 1")
    ));
    let (m, w) = inside(&render(&three), 0, 0.75);
    assert!(
        w < 0.002 && (m - 0.75).abs() < 1e-4,
        "three keys: mean {m}, worst {w}"
    );
}

#[test]
fn light_colour_in_a_motion_block_averages_over_the_shutter() {
    // lightcolor red → blue at intensity 1: a sample at time t is (1 − t, 0, t), so every covered pixel
    // averages to (0.5, 0, 0.5) (the same bounds: 0.002 a pixel, 1e-4 over the square) and its red and blue
    // add up to 1 at every sample (within 1e-5, f32 rounding).
    let s = light_scene(&distant_keys(
        "\"lightcolor\" [1 0 0]",
        "\"lightcolor\" [0 0 1]",
    ));
    let f = render(&s);
    for (c, want) in [(0, 0.5), (1, 0.0), (2, 0.5)] {
        let (m, w) = inside(&f, c, want);
        eprintln!("moving lightcolor, channel {c}: mean {m:.7}, worst pixel off by {w:.6}");
        assert!(
            w < 0.002 && (m - want).abs() < 1e-4,
            "channel {c}: mean {m}, worst {w}"
        );
    }
    let (r, _) = inside(&f, 0, 0.0);
    let (b, _) = inside(&f, 2, 0.0);
    assert!((r + b - 1.0).abs() < 1e-5, "{r} + {b}");
    for y in 0..8 {
        for x in 25..39 {
            let p = f.image.rgba[(y * 64 + x) as usize];
            assert!((p[0] + p[2] - 1.0).abs() < 1e-5 && p[1] == 0.0, "{p:?}");
        }
    }
    assert!(warnings(&s).is_empty(), "{:?}", warnings(&s));
    // A still shutter (open == close) renders the first key exactly, as a still red light does.
    let shut = render(&with(&s, "Shutter", "Shutter 0 0"));
    let red = light_scene(&distant("\"lightcolor\" [1 0 0]"));
    assert!(shut.image == render(&with(&red, "Shutter", "Shutter 0 0")).image);
    assert!(inside(&shut, 0, 1.0).1 == 0.0 && inside(&shut, 2, 0.0).1 == 0.0);
    // The corpus scene too: intensity 0 at shutter open.
    let s = corpus("motion-light-params.rib");
    let shut = render(&with(&s, "Shutter", "Shutter 0 0"));
    assert!(inside(&shut, 0, 0.0).1 == 0.0);
    let first = light_scene(&distant("\"intensity\" 0"));
    assert!(shut.image == render(&with(&first, "Shutter", "Shutter 0 0")).image);
}

#[test]
fn light_parameters_interpolate_before_the_light_is_built() {
    // A still shutter half way through the keys renders the light of the parameters half way: intensity
    // 2 → 8 and lightcolor red → blue give intensity 5 and lightcolor (0.5, 0, 0.5), Cl = (2.5, 0, 2.5) — not
    // the mean of the keys' Cl, (1, 0, 4). Exactly as the still light (every number here is exact in f32).
    let keys = light_scene(&distant_keys(
        "\"intensity\" 2 \"lightcolor\" [1 0 0]",
        "\"intensity\" 8 \"lightcolor\" [0 0 1]",
    ));
    let mid = render(&with(&keys, "Shutter", "Shutter 0.5 0.5"));
    let still = light_scene(&distant("\"intensity\" 5 \"lightcolor\" [0.5 0 0.5]"));
    let still = render(&with(&still, "Shutter", "Shutter 0.5 0.5"));
    assert!(mid.image == still.image);
    assert!(inside(&mid, 0, 2.5).1 == 0.0 && inside(&mid, 2, 2.5).1 == 0.0);
    // A spot light's cone too: half way from 0.1 to 0.3 radians is a cone of 0.2.
    let spot = |cone: &str| {
        format!(
            "LightSource \"spotlight\" 1 \"from\" [0 0 -5] \"to\" [0 0 0] \"coneangle\" {cone} \
             \"conedeltaangle\" 0.05"
        )
    };
    let keys = light_scene(&format!(
        "MotionBegin [0 1] {} {} MotionEnd",
        spot("0.1"),
        spot("0.3")
    ));
    let mid = render(&with(&keys, "Shutter", "Shutter 0.5 0.5"));
    let still = render(&with(
        &light_scene(&spot("0.2")),
        "Shutter",
        "Shutter 0.5 0.5",
    ));
    for (p, q) in mid.image.rgba.iter().zip(&still.image.rgba) {
        for c in 0..4 {
            // 0.1 + (0.3 − 0.1)·0.5 in f64 from the f32 numbers: a rounding off 0.2 as f32.
            assert!((p[c] - q[c]).abs() < 1e-5, "{p:?} vs {q:?}");
        }
    }
}

#[test]
fn a_point_light_moving_toward_the_square_is_the_chord_between_its_keys() {
    // A point light moving along the axis toward the square: Cl = intensity / d², d going 4 → 2 over the
    // shutter. The square's centre pixels see d ≈ 4 − 2t, so its shaded colour runs from 1/16 to 1/4; the
    // renderer shades the two key times and interpolates between them, so a pixel is the mean of that chord,
    // (1/16 + 1/4)/2 (within 0.002: the falloff over the pixel, x up to 1/8, and the time strata).
    let pl = |z: f64| format!("LightSource \"pointlight\" 1 \"from\" [0 0 {z}]");
    let s = light_scene(&format!(
        "MotionBegin [0 1] {} {} MotionEnd",
        pl(-4.0),
        pl(-2.0)
    ));
    let f = render(&s);
    let want = (1.0 / 16.0 + 1.0 / 4.0) / 2.0;
    let centre = f.image.rgba[(4 * 64 + 32) as usize][0] as f64;
    assert!((centre - want).abs() < 0.002, "{centre} vs {want}");
    // Between the renders of its two keys at every pixel.
    let (k0, k1) = (
        render(&light_scene(&pl(-4.0))),
        render(&light_scene(&pl(-2.0))),
    );
    for ((p, p0), p1) in f.image.rgba.iter().zip(&k0.image.rgba).zip(&k1.image.rgba) {
        assert!(
            p[0] >= p0[0] - 1e-5 && p[0] <= p1[0] + 1e-5,
            "{p:?}: {p0:?}..{p1:?}"
        );
    }
    assert!(warnings(&s).is_empty(), "{:?}", warnings(&s));
}

#[test]
fn the_issues_moving_point_light_warns_nothing_and_lies_between_its_keys() {
    // The example of the issue (in front of the square, so that it lights it): intensity 2 → 8, from moving
    // toward the square, lightcolor red → blue. Between the keys the shaded colours interpolate, a chord for
    // what a light is not linear in (intensity · lightcolor together, 1/d²): each pixel lies between the
    // renders of the two keys, channel by channel, near their mean.
    let a = "LightSource \"pointlight\" 1 \"intensity\" 2 \"from\" [0 0 -3] \"lightcolor\" [1 0 0]";
    let b = "LightSource \"pointlight\" 1 \"intensity\" 8 \"from\" [0 0 -2] \"lightcolor\" [0 0 1]";
    let s = light_scene(&format!("MotionBegin [0 1]\n{a}\n{b}\nMotionEnd"));
    let w = warnings(&s);
    assert!(!w.iter().any(|m| m.contains("not interpolated")), "{w:?}");
    assert!(w.is_empty(), "{w:?}");
    let f = render(&s);
    let (f0, f1) = (render(&light_scene(a)), render(&light_scene(b)));
    let mut worst: f64 = 0.0;
    for ((p, p0), p1) in f.image.rgba.iter().zip(&f0.image.rgba).zip(&f1.image.rgba) {
        for c in 0..3 {
            let (lo, hi) = (p0[c].min(p1[c]), p0[c].max(p1[c]));
            assert!(
                p[c] >= lo - 1e-5 && p[c] <= hi + 1e-5,
                "{p:?} not in {p0:?}..{p1:?}"
            );
            if p[3] == 1.0 {
                worst = worst.max((p[c] as f64 - 0.5 * (p0[c] + p1[c]) as f64).abs());
            }
        }
    }
    eprintln!("issue example: worst covered pixel off the mean of its keys by {worst:.5}");
    assert!(worst < 0.01, "{worst}");
}

#[test]
fn a_spot_light_whose_cone_opens_blurs_between_its_keys() {
    // A spot light from the camera side whose cone opens from 0.05 to 0.2 radians (at distance 5 a radius
    // of about 0.25 → 1): the lit disk grows over the shutter, so its pixels lie between the renders of the
    // two keys, and a pixel inside the first cone stays lit throughout (within 0.01 of the still light).
    // The grid is shaded at the key times only, so a pixel that only the wider cone lights is the mean of the
    // keys (the chord, within 0.01), not the 42% of the shutter for which the interpolated cone reaches it.
    let spot = |cone: f64| {
        format!(
            "LightSource \"spotlight\" 1 \"from\" [0 0 -5] \"to\" [0 0 0] \"coneangle\" {cone} \
             \"conedeltaangle\" 0.01 \"intensity\" 25 \"beamdistribution\" 0"
        )
    };
    let s = light_scene(&format!(
        "MotionBegin [0 1] {} {} MotionEnd",
        spot(0.05),
        spot(0.2)
    ));
    let f = render(&s);
    let (k0, k1) = (
        render(&light_scene(&spot(0.05))),
        render(&light_scene(&spot(0.2))),
    );
    for ((p, p0), p1) in f.image.rgba.iter().zip(&k0.image.rgba).zip(&k1.image.rgba) {
        assert!(
            p[0] >= p0[0] - 1e-5 && p[0] <= p1[0] + 1e-5,
            "{p:?}: {p0:?}..{p1:?}"
        );
    }
    let px = |f: &Frame, x: u32| f.image.rgba[(3 * 64 + x) as usize][0] as f64;
    assert!((px(&f, 32) - px(&k0, 32)).abs() < 0.01);
    // A pixel lit only by the wider cone (x = 0.69, 0.137 radians off the axis).
    let (edge, e1) = (px(&f, 37), px(&k1, 37));
    assert!(
        px(&k0, 37) == 0.0 && e1 > 0.9 && (edge - 0.5 * e1).abs() < 0.01,
        "{edge} of {e1}"
    );
    assert!(warnings(&s).is_empty(), "{:?}", warnings(&s));
}

#[test]
fn light_keys_of_different_handles_or_shaders_warn_and_take_the_first() {
    for (b, what) in [
        (
            "LightSource \"distantlight\" 2 \"intensity\" 1 \"from\" [0 0 0] \"to\" [0 0 1]",
            "different light handles",
        ),
        (
            "LightSource \"pointlight\" 1 \"intensity\" 1 \"from\" [0 0 -1]",
            "different shaders",
        ),
    ] {
        let s = light_scene(&format!(
            "MotionBegin [0 1] {} {b} MotionEnd",
            distant("\"intensity\" 0.3")
        ));
        // The validator's error (E0018, motion-samples-differ): the renderer stops there.
        let mut r = Renderer::new(Settings::default());
        let mut events = Vec::new();
        for item in rib_lexer::Parser::from_bytes(s.as_bytes()) {
            r.item(&item, &mut events);
        }
        r.finish(&mut events);
        assert!(r.had_errors(), "{b}");
        assert!(!events.iter().any(|e| matches!(e, Event::Frame(_))));
        // The graphics state past it: one warning, and the first key, still.
        let (w, image) = past_errors(&s);
        assert!(
            w.iter()
                .any(|m| m.contains(what) && m.contains("first key")),
            "{w:?}"
        );
        assert_eq!(w.len(), 1, "{w:?}");
        let first = render(&light_scene(&distant("\"intensity\" 0.3")));
        assert!(image == first.image, "{b}");
    }
}

#[test]
fn still_light_keys_take_the_static_path() {
    let first = render(&light_scene(&distant("\"intensity\" 0.7")));
    // Equal keys.
    let equal = light_scene(&distant_keys("\"intensity\" 0.7", "\"intensity\" 0.7"));
    assert!(render(&equal).image == first.image);
    assert!(warnings(&equal).is_empty(), "{:?}", warnings(&equal));
    // Keys all after the shutter: the first key throughout.
    let late = light_scene(&format!(
        "MotionBegin [2 3] {} {} MotionEnd",
        distant("\"intensity\" 0.7"),
        distant("\"intensity\" 0.1")
    ));
    assert!(render(&late).image == first.image);
    // A surface that reads no light: the moving light does not make it move.
    let constant = |light: &str| with(&light_scene(light), "Surface", "Surface \"constant\"");
    let moving = render(&constant(&distant_keys(
        "\"intensity\" 0",
        "\"intensity\" 1",
    )));
    assert!(moving.image == render(&constant(&distant("\"intensity\" 0"))).image);
}

#[test]
fn a_static_scene_is_bit_identical_with_a_moving_light_that_lights_nothing_on_screen() {
    let s = corpus("motion-static.rib");
    let moving = with(
        &s,
        "WorldEnd",
        "AttributeBegin MotionBegin [0 1] LightSource \"pointlight\" 3 \"intensity\" 1 \
         LightSource \"pointlight\" 3 \"intensity\" 9 MotionEnd Translate 40 0 0 Sphere 1 -1 1 360 \
         AttributeEnd WorldEnd",
    );
    let a = render(&s);
    let b = render(&moving);
    assert!(a.image == b.image);
    assert!(alpha(&a, 30, 36) > 0.99, "the scene draws something");
    assert!(warnings(&moving).is_empty(), "{:?}", warnings(&moving));
    // Turned off for the spheres (Illuminate) after lighting nothing: the same.
    let off = with(
        &s,
        "Surface",
        "MotionBegin [0 1] LightSource \"pointlight\" 3 \"intensity\" 1 \
         LightSource \"pointlight\" 3 \"intensity\" 9 MotionEnd Illuminate 3 0 Surface \"plastic\"",
    );
    assert!(render(&off).image == a.image);
}

#[test]
fn an_instance_lit_by_a_moving_light_is_shaded_at_its_keys() {
    // An object defined after the moving light, so that its lights include it: the instance renders as the
    // square itself does (within 1e-6: its transformation is a product through the object's).
    let s = corpus("motion-light-params.rib");
    let inst = with(
        &s,
        "Polygon",
        "ObjectBegin 7 Polygon \"P\" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] ObjectEnd ObjectInstance 7",
    );
    let (a, b) = (render(&s), render(&inst));
    for (p, q) in a.image.rgba.iter().zip(&b.image.rgba) {
        for c in 0..4 {
            assert!((p[c] - q[c]).abs() < 1e-6, "{p:?} vs {q:?}");
        }
    }
    assert!((inside(&b, 0, 0.5).0 - 0.5).abs() < 0.002);
}
