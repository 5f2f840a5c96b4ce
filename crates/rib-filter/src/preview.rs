//! `--preview F`: a quick look: the resolution and the pixel samples scaled by F.

use crate::filter::Filter;
use rib_ast::{Item, Request};

/// Scales every Format's resolution (to at least 1 pixel) and every PixelSamples (to at least 1 sample a
/// pixel) by a factor; the pixel aspect ratio stays. A stream with no Format keeps the renderer's default.
#[derive(Clone, Copy, Debug)]
pub struct Preview {
    factor: f32,
}

impl Preview {
    /// A factor above 0 (1 changes nothing; 0.5 is a quarter of the pixels).
    pub fn new(factor: f32) -> Result<Preview, String> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(format!("--preview {factor}: the factor must be above 0"));
        }
        Ok(Preview { factor })
    }
}

impl Filter for Preview {
    fn item(&mut self, mut item: Item, out: &mut Vec<Item>) {
        if let Ok(r) = &mut item {
            let f = self.factor;
            match &mut r.value {
                Request::Format(x) => {
                    let scale = |n: i32| ((n as f32 * f).round() as i32).max(1);
                    // A resolution of 0 or less stands for the renderer's default: left as it is.
                    if x.xresolution > 0 && x.yresolution > 0 {
                        x.xresolution = scale(x.xresolution);
                        x.yresolution = scale(x.yresolution);
                    }
                }
                Request::PixelSamples(p) => {
                    p.xsamples = (p.xsamples * f).max(1.0);
                    p.ysamples = (p.ysamples * f).max(1.0);
                }
                _ => {}
            }
        }
        out.push(item);
    }
}
