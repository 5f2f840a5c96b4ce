//! `--rename KIND:OLD=NEW`: a shader of a kind, or a texture, renamed wherever the stream names it.

use crate::filter::Filter;
use rib_ast::{Item, RString, Request, Value};

/// What a rename applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RenameKind {
    Surface,
    Displacement,
    Atmosphere,
    Interior,
    Exterior,
    Imager,
    Deformation,
    /// LightSource and AreaLightSource.
    Light,
    /// Every shader request (the RenderMan 21+ ones too): Shader, Bxdf, Pattern, Light, ...
    Shader,
    Bxdf,
    Pattern,
    Integrator,
    /// A texture or map file: any string parameter with that value, and the file a Make* request writes.
    Texture,
}

impl RenameKind {
    pub fn parse(s: &str) -> Option<RenameKind> {
        Some(match s {
            "surface" => RenameKind::Surface,
            "displacement" => RenameKind::Displacement,
            "atmosphere" => RenameKind::Atmosphere,
            "interior" => RenameKind::Interior,
            "exterior" => RenameKind::Exterior,
            "imager" => RenameKind::Imager,
            "deformation" => RenameKind::Deformation,
            "light" => RenameKind::Light,
            "shader" => RenameKind::Shader,
            "bxdf" => RenameKind::Bxdf,
            "pattern" => RenameKind::Pattern,
            "integrator" => RenameKind::Integrator,
            "texture" => RenameKind::Texture,
            _ => return None,
        })
    }
}

/// Renames one shader or texture.
#[derive(Clone, Debug)]
pub struct Rename {
    pub kind: RenameKind,
    pub from: RString,
    pub to: RString,
}

impl Rename {
    /// `KIND:OLD=NEW`, e.g. `surface:plastic=myplastic`, `texture:wood.tx=wood_v2.tx`.
    pub fn parse(spec: &str) -> Result<Rename, String> {
        let (kind, rest) = spec
            .split_once(':')
            .ok_or_else(|| format!("`{spec}`: expected KIND:OLD=NEW"))?;
        let kind = RenameKind::parse(kind).ok_or_else(|| {
            format!(
                "`{kind}` is not a kind to rename (surface, displacement, atmosphere, interior, exterior, \
                 imager, deformation, light, shader, bxdf, pattern, integrator, texture)"
            )
        })?;
        let (from, to) = rest
            .split_once('=')
            .ok_or_else(|| format!("`{spec}`: expected KIND:OLD=NEW"))?;
        if from.is_empty() {
            return Err(format!("`{spec}`: the name to rename is empty"));
        }
        Ok(Rename {
            kind,
            from: RString::new(from.as_bytes()),
            to: RString::new(to.as_bytes()),
        })
    }

    fn swap(&self, name: &mut RString) {
        if *name == self.from {
            *name = self.to.clone();
        }
    }

    /// The shader name `r` gives, when it is of this rename's kind.
    fn shader_name<'a>(&self, r: &'a mut Request) -> Option<&'a mut RString> {
        use RenameKind as K;
        let (kind, name) = match r {
            Request::Surface(x) => (K::Surface, &mut x.name),
            Request::Displacement(x) => (K::Displacement, &mut x.name),
            Request::Atmosphere(x) => (K::Atmosphere, &mut x.name),
            Request::Interior(x) => (K::Interior, &mut x.name),
            Request::Exterior(x) => (K::Exterior, &mut x.name),
            Request::Imager(x) => (K::Imager, &mut x.name),
            Request::Deformation(x) => (K::Deformation, &mut x.name),
            Request::LightSource(x) => (K::Light, &mut x.name),
            Request::AreaLightSource(x) => (K::Light, &mut x.name),
            Request::Bxdf(x) => (K::Bxdf, &mut x.name),
            Request::Pattern(x) => (K::Pattern, &mut x.name),
            Request::Integrator(x) => (K::Integrator, &mut x.name),
            Request::Shader(x) => (K::Shader, &mut x.name),
            Request::Light(x) => (K::Shader, &mut x.name),
            Request::LightFilter(x) => (K::Shader, &mut x.name),
            Request::Displace(x) => (K::Shader, &mut x.name),
            Request::DisplayFilter(x) => (K::Shader, &mut x.name),
            Request::SampleFilter(x) => (K::Shader, &mut x.name),
            Request::VPSurface(x) => (K::Shader, &mut x.name),
            Request::VPInterior(x) => (K::Shader, &mut x.name),
            Request::VPAtmosphere(x) => (K::Shader, &mut x.name),
            Request::ShaderLayer(x) => (K::Shader, &mut x.name),
            _ => return None,
        };
        (self.kind == kind || self.kind == K::Shader).then_some(name)
    }

    fn texture(&self, r: &mut Request) {
        match r {
            Request::MakeTexture(m) => self.swap(&mut m.texturename),
            Request::MakeBump(m) => self.swap(&mut m.texturename),
            Request::MakeLatLongEnvironment(m) => self.swap(&mut m.texturename),
            Request::MakeCubeFaceEnvironment(m) => self.swap(&mut m.texturename),
            Request::MakeShadow(m) => self.swap(&mut m.texturename),
            Request::MakeOcclusion(m) => self.swap(&mut m.shadowname),
            Request::MakeBrickMap(m) => self.swap(&mut m.bkmname),
            _ => {}
        }
        if let Some(params) = r.params_mut() {
            for p in params.0.iter_mut() {
                match &mut p.value {
                    Value::Str(s) => self.swap(s),
                    Value::Strs(v) => v.iter_mut().for_each(|s| self.swap(s)),
                    _ => {}
                }
            }
        }
    }
}

impl Filter for Rename {
    fn item(&mut self, mut item: Item, out: &mut Vec<Item>) {
        if let Ok(r) = &mut item {
            if self.kind == RenameKind::Texture {
                self.texture(&mut r.value);
            } else if let Some(name) = self.shader_name(&mut r.value) {
                if *name == self.from {
                    *name = self.to.clone();
                }
            }
        }
        out.push(item);
    }
}
