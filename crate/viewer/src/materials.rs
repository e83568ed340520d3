//! A scene's glTF materials on the GPU: each material's uniform (layout of `Material` in
//! `shaders/scene.wgsl`) at its own offset in one buffer, bound with a dynamic offset, and its five
//! maps, each with its glTF sampler, in a bind group shared by every material with the same maps
//! (all untextured materials share one). A draw then sets one offset, and binds maps only where
//! they change: on WebGL2 a bind group of five textures and samplers was eleven calls a draw.
//! Colour maps (base, emissive) are uploaded as sRGB textures so sampling decodes them; data maps
//! (metallic-roughness, normal, occlusion) as linear ones. An image used both ways is uploaded twice.

use std::collections::HashMap;

use physcam_scene::{AlphaMode, Material, Sampler, Scene, TextureRef, Wrap};
use wgpu::util::DeviceExt as _;

/// Bytes of one material's uniform (16 vec4s).
const UNIFORM_BYTES: u64 = 256;

/// How a mesh's material draws (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Draw {
    /// With depth writes and a shader without `discard` (depth tested before shading).
    Opaque = 0,
    /// With depth writes, discarded below the alpha cutoff.
    Masked = 1,
    /// Blended after the opaque meshes and the sky, far to near, without depth writes.
    Blended = 2,
}

impl Draw {
    fn of(alpha: AlphaMode) -> Self {
        match alpha {
            AlphaMode::Opaque => Self::Opaque,
            AlphaMode::Mask(_) => Self::Masked,
            AlphaMode::Blend => Self::Blended,
        }
    }
}

/// What every scene's materials share.
pub struct MaterialShared {
    /// Group 1: the material's uniform, at a dynamic offset.
    pub uniform_layout: wgpu::BindGroupLayout,
    /// Group 2: the five maps and their samplers.
    pub maps_layout: wgpu::BindGroupLayout,
    /// 1×1 white, bound where a map is absent (the shader ignores it then).
    white: wgpu::TextureView,
}

impl MaterialShared {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let texture = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(UNIFORM_BYTES),
                },
                count: None,
            }],
        });
        let maps_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material maps"),
            entries: &[
                texture(0),
                texture(1),
                texture(2),
                texture(3),
                texture(4),
                sampler(5),
                sampler(6),
                sampler(7),
                sampler(8),
                sampler(9),
            ],
        });
        let white = texture_view(device, queue, 1, 1, 1, &[255; 4], false);
        Self { uniform_layout, maps_layout, white }
    }
}

fn sampler(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// The wgpu sampler for a glTF one.
fn gpu_sampler(device: &wgpu::Device, s: Sampler) -> wgpu::Sampler {
    let wrap = |w| match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
    };
    let filter = |linear| if linear { wgpu::FilterMode::Linear } else { wgpu::FilterMode::Nearest };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("material map"),
        address_mode_u: wrap(s.wrap_u),
        address_mode_v: wrap(s.wrap_v),
        mag_filter: filter(s.mag_linear),
        min_filter: filter(s.min_linear),
        mipmap_filter: if s.mipmaps == Some(true) { wgpu::MipmapFilterMode::Linear } else { wgpu::MipmapFilterMode::Nearest },
        // Without mipmaps: the base level only.
        lod_max_clamp: if s.mipmaps.is_some() { 32.0 } else { 0.0 },
        ..Default::default()
    })
}

/// A texture with `levels` mip levels whose data `rgba` holds all levels, largest first.
fn texture_view(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    width: u32,
    height: u32,
    levels: u32,
    rgba: &[u8],
    srgb: bool,
) -> wgpu::TextureView {
    let tex = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(if srgb { "colour map" } else { "data map" }),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: if srgb { wgpu::TextureFormat::Rgba8UnormSrgb } else { wgpu::TextureFormat::Rgba8Unorm },
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        rgba,
    );
    tex.create_view(&wgpu::TextureViewDescriptor::default())
}

/// The material's uniform: 16 vec4s (see `Material` in `shaders/scene.wgsl`).
fn uniform(m: &Material, bound: [bool; 5]) -> [f32; 64] {
    let mut u = [0f32; 64];
    let on = |b: bool| if b { 1.0 } else { 0.0 };
    let (mode, cutoff) = match m.alpha {
        AlphaMode::Opaque => (0.0, 0.0),
        AlphaMode::Mask(c) => (1.0, c),
        AlphaMode::Blend => (2.0, 0.0),
    };
    u[0..4].copy_from_slice(&m.base_color);
    u[4..7].copy_from_slice(&m.emissive);
    u[8..12].copy_from_slice(&[m.metallic, m.roughness, m.normal_scale, m.occlusion_strength]);
    u[12..16].copy_from_slice(&[mode, cutoff, on(m.double_sided), 0.0]);
    u[16..20].copy_from_slice(&[on(bound[0]), on(bound[1]), on(bound[2]), on(bound[3])]);
    u[20] = on(bound[4]);
    let maps = [m.base_color_texture, m.metallic_roughness_texture, m.normal_texture, m.occlusion_texture, m.emissive_texture];
    for (i, t) in maps.iter().enumerate() {
        let rows = t.map_or(TextureRef::IDENTITY, |t| t.transform);
        u[24 + 8 * i..27 + 8 * i].copy_from_slice(&rows[0]);
        u[28 + 8 * i..31 + 8 * i].copy_from_slice(&rows[1]);
    }
    u
}

/// Where a mesh's material is: its uniform's offset, its maps' bind group, and how it draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialSlot {
    /// Byte offset of its uniform in [`GpuMaterials::uniforms`]' buffer.
    pub offset: u32,
    /// Index into [`GpuMaterials::maps`].
    pub maps: usize,
    pub draw: Draw,
    /// Both faces drawn (no culling).
    pub double_sided: bool,
}

/// A scene's materials on the GPU, by material index, and what their buffer and textures take.
pub struct GpuMaterials {
    /// Every material's uniform, one after another at the device's offset alignment.
    pub uniforms: wgpu::BindGroup,
    /// One bind group per distinct set of maps and samplers.
    pub maps: Vec<wgpu::BindGroup>,
    slots: HashMap<usize, MaterialSlot>,
    pub bytes: u64,
}

impl GpuMaterials {
    /// The slot of material `index` (`None` for one the scene's meshes do not use).
    #[must_use]
    pub fn slot(&self, index: usize) -> Option<MaterialSlot> {
        self.slots.get(&index).copied()
    }
}

/// A material's maps as its bind group is keyed: each bound texture (index, sRGB), and samplers.
type MapsKey = ([Option<(usize, bool)>; 5], [Sampler; 5]);

/// Uploads the materials `scene`'s meshes use, and their textures. Textures larger than the device
/// allows are left out (warnings say so).
pub fn upload_materials(device: &wgpu::Device, queue: &wgpu::Queue, shared: &MaterialShared, scene: &Scene) -> (GpuMaterials, Vec<String>) {
    let mut warnings = Vec::new();
    let mut bytes = 0u64;
    let max_side = device.limits().max_texture_dimension_2d;
    // (texture index, sRGB) → view, made the first time a material needs it.
    let mut views: HashMap<(usize, bool), Option<wgpu::TextureView>> = HashMap::new();
    let mut view = |t: Option<TextureRef>, srgb: bool| -> Option<wgpu::TextureView> {
        let t = t?;
        views
            .entry((t.texture, srgb))
            .or_insert_with(|| {
                let image = scene.textures.get(t.texture)?;
                if image.width == 0 || image.height == 0 || image.width > max_side || image.height > max_side {
                    warnings.push(format!(
                        "texture {} ({}×{}) exceeds this device's limit of {max_side}; drawn without it",
                        t.texture, image.width, image.height
                    ));
                    return None;
                }
                let (levels, chain) = image.mip_chain();
                bytes += chain.len() as u64;
                Some(texture_view(device, queue, image.width, image.height, levels, &chain, srgb))
            })
            .clone()
    };
    let align = u64::from(device.limits().min_uniform_buffer_offset_alignment.max(1));
    let stride = UNIFORM_BYTES.div_ceil(align) * align;
    let mut samplers: HashMap<Sampler, wgpu::Sampler> = HashMap::new();
    let mut maps_groups: HashMap<MapsKey, usize> = HashMap::new();
    let mut maps: Vec<wgpu::BindGroup> = Vec::new();
    let mut slots: HashMap<usize, MaterialSlot> = HashMap::new();
    let mut data: Vec<u8> = Vec::new();
    for m in &scene.meshes {
        if slots.contains_key(&m.material) {
            continue;
        }
        let material = scene.materials.get(m.material).cloned().unwrap_or_default();
        let refs = [
            (material.base_color_texture, true),
            (material.metallic_roughness_texture, false),
            (material.normal_texture, false),
            (material.occlusion_texture, false),
            (material.emissive_texture, true),
        ];
        let bound = refs.map(|(t, srgb)| view(t, srgb));
        let wanted_samplers = refs.map(|(t, _)| t.map_or_else(Sampler::default, |t| t.sampler));
        let key: MapsKey = (std::array::from_fn(|i| bound[i].as_ref().and(refs[i].0).map(|t| (t.texture, refs[i].1))), wanted_samplers);
        let group = *maps_groups.entry(key).or_insert_with(|| {
            let views = bound.each_ref().map(|v| v.clone().unwrap_or_else(|| shared.white.clone()));
            let map_samplers = wanted_samplers.map(|s| samplers.entry(s).or_insert_with(|| gpu_sampler(device, s)).clone());
            let mut entries: Vec<wgpu::BindGroupEntry> = views
                .iter()
                .enumerate()
                .map(|(i, v)| wgpu::BindGroupEntry { binding: i as u32, resource: wgpu::BindingResource::TextureView(v) })
                .collect();
            entries.extend(
                map_samplers
                    .iter()
                    .enumerate()
                    .map(|(i, s)| wgpu::BindGroupEntry { binding: 5 + i as u32, resource: wgpu::BindingResource::Sampler(s) }),
            );
            maps.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("material maps"),
                layout: &shared.maps_layout,
                entries: &entries,
            }));
            maps.len() - 1
        });
        let offset = data.len();
        data.extend_from_slice(bytemuck::cast_slice(&uniform(&material, bound.each_ref().map(Option::is_some))));
        data.resize(offset + stride as usize, 0);
        slots.insert(
            m.material,
            MaterialSlot {
                offset: u32::try_from(offset).unwrap_or(u32::MAX),
                maps: group,
                draw: Draw::of(material.alpha),
                double_sided: material.double_sided,
            },
        );
    }
    if data.is_empty() {
        data.resize(stride as usize, 0); // a scene without meshes: the group still needs a buffer
    }
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("materials"),
        contents: &data,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    bytes += buffer.size();
    let uniforms = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("materials"),
        layout: &shared.uniform_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &buffer,
                offset: 0,
                size: wgpu::BufferSize::new(UNIFORM_BYTES),
            }),
        }],
    });
    (GpuMaterials { uniforms, maps, slots, bytes }, warnings)
}
