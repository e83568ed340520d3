//! glTF's metallic-roughness materials, with KHR_texture_transform and
//! KHR_materials_emissive_strength, read from the document's JSON (gltf 1.4 exposes texture
//! transforms on base-colour-like textures only). Defaults are the specification's.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// How a material's alpha is used (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum AlphaMode {
    /// Alpha ignored.
    #[default]
    Opaque,
    /// Drawn where alpha ≥ the cutoff, discarded elsewhere.
    Mask(f32),
    /// Blended over what is behind (drawn after opaque meshes, far to near).
    Blend,
}

/// How texture coordinates outside [0, 1] wrap (glTF sampler `wrapS` / `wrapT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Wrap {
    /// The image repeats (glTF's default).
    #[default]
    Repeat,
    /// The edge pixels continue.
    Clamp,
    /// The image repeats mirrored.
    Mirror,
}

/// A glTF sampler: wrapping per axis and filtering.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Sampler {
    /// Along u (glTF `wrapS`).
    pub wrap_u: Wrap,
    /// Along v (glTF `wrapT`).
    pub wrap_v: Wrap,
    /// Magnification filters linearly (else nearest).
    pub mag_linear: bool,
    /// Minification filters linearly within a level (else nearest).
    pub min_linear: bool,
    /// Mipmaps are used, blended linearly between levels (`None`: no mipmaps, base level only).
    pub mipmaps: Option<bool>,
}

impl Default for Sampler {
    /// What glTF leaves to the viewer when a texture names no sampler or filter: repeat, trilinear.
    fn default() -> Self {
        Self { wrap_u: Wrap::Repeat, wrap_v: Wrap::Repeat, mag_linear: true, min_linear: true, mipmaps: Some(true) }
    }
}

/// A texture as a material uses it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TextureRef {
    /// Index into [`crate::Scene::textures`].
    pub texture: usize,
    /// KHR_texture_transform as the rows of a 2×3 matrix: uv′ = M · (u, v, 1) (identity without it).
    pub transform: [[f32; 3]; 2],
    /// How it is sampled.
    pub sampler: Sampler,
}

/// glTF sampler JSON → [`Sampler`] (WebGL enums: 9728 nearest, 9729 linear, 9984–9987 the mipmap
/// variants; 33071 clamp, 33648 mirrored repeat, 10497 repeat).
fn sampler(v: Option<&Value>) -> Sampler {
    let Some(v) = v else { return Sampler::default() };
    let wrap = |k: &str| match v.get(k).and_then(Value::as_u64) {
        Some(33071) => Wrap::Clamp,
        Some(33648) => Wrap::Mirror,
        _ => Wrap::Repeat,
    };
    let (min_linear, mipmaps) = match v.get("minFilter").and_then(Value::as_u64) {
        Some(9728) => (false, None),
        Some(9729) => (true, None),
        Some(9984) => (false, Some(false)),
        Some(9985) => (true, Some(false)),
        Some(9986) => (false, Some(true)),
        _ => (true, Some(true)), // 9987 or unset
    };
    Sampler {
        wrap_u: wrap("wrapS"),
        wrap_v: wrap("wrapT"),
        mag_linear: v.get("magFilter").and_then(Value::as_u64) != Some(9728),
        min_linear,
        mipmaps,
    }
}

impl TextureRef {
    /// The identity transform.
    pub const IDENTITY: [[f32; 3]; 2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
}

/// A metallic-roughness material. Colours are linear; textures holding colour (base, emissive) are
/// sRGB-encoded, the others linear, as glTF says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// RGBA base colour factor.
    pub base_color: [f32; 4],
    /// Base colour texture (sRGB), multiplied by the factor.
    pub base_color_texture: Option<TextureRef>,
    /// Metalness factor, 0..1.
    pub metallic: f32,
    /// Perceptual roughness factor, 0..1.
    pub roughness: f32,
    /// Roughness in G and metalness in B (linear), multiplied by the factors.
    pub metallic_roughness_texture: Option<TextureRef>,
    /// Tangent-space normal map (linear).
    pub normal_texture: Option<TextureRef>,
    /// Scale of the normal map's x and y.
    pub normal_scale: f32,
    /// Ambient occlusion in R (linear).
    pub occlusion_texture: Option<TextureRef>,
    /// How much of the occlusion applies, 0..1.
    pub occlusion_strength: f32,
    /// Emitted colour, linear (factor × KHR_materials_emissive_strength).
    pub emissive: [f32; 3],
    /// Emissive texture (sRGB), multiplied by `emissive`.
    pub emissive_texture: Option<TextureRef>,
    /// How alpha is used.
    pub alpha: AlphaMode,
    /// Both faces drawn (back faces with the normal flipped); otherwise back faces are culled.
    pub double_sided: bool,
    /// Material name from the file, if any.
    pub name: Option<String>,
}

impl Default for Material {
    /// Meshes without a material: a light grey dielectric (the glTF default, white metal, shows
    /// only reflections; physcam's scenes read better in grey).
    fn default() -> Self {
        Self {
            base_color: [0.8, 0.8, 0.8, 1.0],
            base_color_texture: None,
            metallic: 0.0,
            roughness: 0.8,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive: [0.0; 3],
            emissive_texture: None,
            alpha: AlphaMode::Opaque,
            double_sided: false,
            name: None,
        }
    }
}

fn number(v: &Value, default: f32) -> f32 {
    v.as_f64().map_or(default, |x| x as f32)
}

fn numbers<const N: usize>(v: &Value, default: [f32; N]) -> [f32; N] {
    match v.as_array() {
        Some(a) if a.len() == N && a.iter().all(Value::is_number) => std::array::from_fn(|i| number(&a[i], default[i])),
        _ => default,
    }
}

/// The texture extensions that name their own image, in the order they are preferred.
pub(crate) const IMAGE_EXTENSIONS: [&str; 2] = ["EXT_texture_avif", "EXT_texture_webp"];

/// glTF's texture-info object → a texture of the scene, with its transform. Textures whose image
/// did not decode, or that use a second set of coordinates, are named in `warnings`.
fn texture(info: &Value, doc: &Value, slots: &HashMap<usize, usize>, what: &str, warnings: &mut Vec<String>) -> Option<TextureRef> {
    let index = info.get("index")?.as_u64()? as usize;
    // EXT_texture_avif / EXT_texture_webp name their own image, which is used where it decoded
    // (a native build reads no AVIF); the core `source` is the file's fallback, if it has one.
    let own = IMAGE_EXTENSIONS.map(|e| doc.pointer(&format!("/textures/{index}/extensions/{e}/source")));
    let mut sources = own.into_iter().chain([doc.pointer(&format!("/textures/{index}/source"))]).flatten().filter_map(Value::as_u64);
    let sampler = sampler(
        doc.pointer(&format!("/textures/{index}/sampler")).and_then(Value::as_u64).and_then(|i| doc.pointer(&format!("/samplers/{i}"))),
    );
    let texture = sources.find_map(|s| slots.get(&(s as usize)).copied())?;
    let t = info.pointer("/extensions/KHR_texture_transform");
    let coord = t.and_then(|t| t.get("texCoord")).or_else(|| info.get("texCoord")).and_then(Value::as_u64).unwrap_or(0);
    if coord != 0 {
        warnings.push(format!("{what} uses TEXCOORD_{coord}; drawn with TEXCOORD_0"));
    }
    let transform = t.map_or(TextureRef::IDENTITY, |t| {
        // KHR_texture_transform: M = translation · rotation · scale, rotation [[c, s], [−s, c]].
        let [ox, oy] = numbers(t.get("offset").unwrap_or(&Value::Null), [0.0, 0.0]);
        let r = number(t.get("rotation").unwrap_or(&Value::Null), 0.0);
        let [sx, sy] = numbers(t.get("scale").unwrap_or(&Value::Null), [1.0, 1.0]);
        let (s, c) = (r.sin(), r.cos());
        [[c * sx, s * sy, ox], [-s * sx, c * sy, oy]]
    });
    Some(TextureRef { texture, transform, sampler })
}

/// Every material of the document, in order. `slots` maps image indices to decoded textures.
pub(crate) fn read_all(doc: &Value, slots: &HashMap<usize, usize>, warnings: &mut Vec<String>) -> Vec<Material> {
    let Some(materials) = doc.get("materials").and_then(Value::as_array) else { return Vec::new() };
    materials
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let null = Value::Null;
            let field = |v: &'_ Value, k: &str| -> Value { v.get(k).cloned().unwrap_or(Value::Null) };
            let pbr = m.get("pbrMetallicRoughness").unwrap_or(&null);
            let mut tex = |v: &Value, k: &str| texture(v.get(k).unwrap_or(&null), doc, slots, &format!("material {i} {k}"), warnings);
            let base_color_texture = tex(pbr, "baseColorTexture");
            let metallic_roughness_texture = tex(pbr, "metallicRoughnessTexture");
            let normal_texture = tex(m, "normalTexture");
            let occlusion_texture = tex(m, "occlusionTexture");
            let emissive_texture = tex(m, "emissiveTexture");
            let strength = number(m.pointer("/extensions/KHR_materials_emissive_strength/emissiveStrength").unwrap_or(&null), 1.0);
            let alpha = match m.get("alphaMode").and_then(Value::as_str) {
                Some("MASK") => AlphaMode::Mask(number(&field(m, "alphaCutoff"), 0.5)),
                Some("BLEND") => AlphaMode::Blend,
                _ => AlphaMode::Opaque,
            };
            Material {
                base_color: numbers(&field(pbr, "baseColorFactor"), [1.0; 4]),
                base_color_texture,
                metallic: number(&field(pbr, "metallicFactor"), 1.0).clamp(0.0, 1.0),
                roughness: number(&field(pbr, "roughnessFactor"), 1.0).clamp(0.0, 1.0),
                metallic_roughness_texture,
                normal_texture,
                normal_scale: number(&field(m.get("normalTexture").unwrap_or(&null), "scale"), 1.0),
                occlusion_texture,
                occlusion_strength: number(&field(m.get("occlusionTexture").unwrap_or(&null), "strength"), 1.0).clamp(0.0, 1.0),
                emissive: numbers(&field(m, "emissiveFactor"), [0.0; 3]).map(|c| c * strength.max(0.0)),
                emissive_texture,
                alpha,
                double_sided: m.get("doubleSided").and_then(Value::as_bool).unwrap_or(false),
                name: m.get("name").and_then(Value::as_str).map(str::to_owned),
            }
        })
        .collect()
}
