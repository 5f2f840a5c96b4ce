//! Moving appearance checked against analytic truth (scenes in corpus/motion-*.rib, varied by replacing a
//! line): Color, Opacity, Surface, Atmosphere and LightSource in motion blocks (RISpec 3.2 RiMotionBegin).

mod common;
use common::{alpha, corpus, render_finite as render, warnings, with_line as with};
use mini_render::{Event, Frame, Renderer, Settings};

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
    // RISpec 3.2 RiMotionBegin: shader variables change linearly between knots. matte lit head-on by a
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

#[test]
fn surface_keys_of_different_shaders_warn_and_take_the_first() {
    let s = shader_scene(
        "MotionBegin [0 1] Surface \"matte\" \"Kd\" 0.2 Surface \"plastic\" \"Kd\" 0.8 MotionEnd",
    );
    // The validator's error (E0018, motion-samples-differ): with strict the renderer stops there; without,
    // the key with the error is skipped and the frame rendered.
    for strict in [true, false] {
        let mut r = Renderer::new(Settings {
            strict,
            ..Settings::default()
        });
        let mut events = Vec::new();
        for item in rib_lexer::Parser::from_bytes(s.as_bytes()) {
            r.item(&item, &mut events);
        }
        r.finish(&mut events);
        assert!(r.had_errors());
        assert_eq!(events.iter().any(|e| matches!(e, Event::Frame(_))), !strict);
    }
    // The graphics state past it (one warning, and the first key): the unit test of the same name in
    // src/state/tests.rs.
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
    // Different volume shaders (the validator's error): past it, the first key, with one warning (the unit
    // test different_atmosphere_keys_warn_and_take_the_first in src/state/tests.rs).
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
    // RISpec 3.2 RiMotionBegin: shader variables change linearly between knots. matte (Kd 1) lit head-on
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
    // A key with another light handle, a key with another shader.
    for b in [
        "LightSource \"distantlight\" 2 \"intensity\" 1 \"from\" [0 0 0] \"to\" [0 0 1]",
        "LightSource \"pointlight\" 1 \"intensity\" 1 \"from\" [0 0 -1]",
    ] {
        let s = light_scene(&format!(
            "MotionBegin [0 1] {} {b} MotionEnd",
            distant("\"intensity\" 0.3")
        ));
        // The validator's error (E0018, motion-samples-differ): with strict the renderer stops there;
        // without, the key with the error is skipped and the frame rendered.
        for strict in [true, false] {
            let mut r = Renderer::new(Settings {
                strict,
                ..Settings::default()
            });
            let mut events = Vec::new();
            for item in rib_lexer::Parser::from_bytes(s.as_bytes()) {
                r.item(&item, &mut events);
            }
            r.finish(&mut events);
            assert!(r.had_errors(), "{b}");
            assert_eq!(
                events.iter().any(|e| matches!(e, Event::Frame(_))),
                !strict,
                "{b}"
            );
        }
        // The graphics state past it (one warning, and the first key, still): the unit test of the same name
        // in src/state/tests.rs.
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
