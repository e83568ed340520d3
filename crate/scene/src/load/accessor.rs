//! Reading a primitive's accessors: positions, normals, texture coordinates and indices, quantized
//! or not, each checked against its buffer first.

use super::*;

/// An accessor's element shape and component type.
pub(super) type Layout = (gltf::accessor::Dimensions, gltf::accessor::DataType);

pub(super) fn read_primitive(
    primitive: &gltf::Primitive<'_>,
    buffers: &[Cow<'_, [u8]>],
    world: Mat4,
    quantized: bool,
) -> Result<Mesh, String> {
    use gltf::Semantic;
    use gltf::accessor::{DataType as T, Dimensions as D};
    for (semantic, accessor) in primitive.attributes() {
        check_accessor(&accessor, buffers).map_err(|e| format!("attribute {semantic:?}: {e}"))?;
        // The layouts glTF allows (gltf's readers panic on others), and KHR_mesh_quantization's
        // integer ones where the file declares it.
        let (core, quantization): (&[Layout], &[Layout]) = match semantic {
            Semantic::Positions => (&[(D::Vec3, T::F32)], &[(D::Vec3, T::I8), (D::Vec3, T::U8), (D::Vec3, T::I16), (D::Vec3, T::U16)]),
            Semantic::Normals => (&[(D::Vec3, T::F32)], &[(D::Vec3, T::I8), (D::Vec3, T::I16)]),
            Semantic::Tangents => (&[(D::Vec4, T::F32)], &[(D::Vec4, T::I8), (D::Vec4, T::I16)]),
            Semantic::TexCoords(_) => (&[(D::Vec2, T::F32), (D::Vec2, T::U8), (D::Vec2, T::U16)], &[(D::Vec2, T::I8), (D::Vec2, T::I16)]),
            _ => (&[], &[]),
        };
        check_layout(&accessor, core, quantization, quantized).map_err(|e| format!("attribute {semantic:?}: {e}"))?;
    }
    if let Some(a) = primitive.indices() {
        check_accessor(&a, buffers).map_err(|e| format!("indices: {e}"))?;
        check_layout(&a, &[(D::Scalar, T::U8), (D::Scalar, T::U16), (D::Scalar, T::U32)], &[], quantized)
            .map_err(|e| format!("indices: {e}"))?;
    }
    let attribute = |s: Semantic| primitive.get(&s);
    let positions: Vec<[f32; 3]> =
        read_f32(attribute(Semantic::Positions).ok_or("has no POSITION attribute")?, buffers).ok_or("its POSITION data cannot be read")?;
    let n = positions.len();
    let indices: Vec<u32> = read_indices(primitive, buffers).unwrap_or_else(|| (0..n as u32).collect());
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(format!("index {bad} is out of range for {n} vertices"));
    }
    let normals = attribute(Semantic::Normals).and_then(|a| read_f32::<3>(a, buffers));
    let uvs: Vec<[f32; 2]> = match attribute(Semantic::TexCoords(0)) {
        Some(a) => read_f32(a, buffers).ok_or("its TEXCOORD_0 data cannot be read")?,
        None => vec![[0.0, 0.0]; n],
    };
    world_mesh(positions, normals, uvs, indices, world)
}

/// A primitive's arrays (indices in range) placed in the world by `world`: normals transformed (or
/// made, where the file has none), and the winding kept counter-clockwise under a mirroring.
pub(crate) fn world_mesh(
    positions: Vec<[f32; 3]>,
    normals: Option<Vec<[f32; 3]>>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
    world: Mat4,
) -> Result<Mesh, String> {
    let n = positions.len();
    if !indices.len().is_multiple_of(3) {
        return Err(format!("{} indices is not a whole number of triangles", indices.len()));
    }
    // In place, and not at all under the identity (a node without a transform): in the page
    // these loops run once, in V8's baseline code, so each pass over a model's vertices shows.
    let identity = world == Mat4::IDENTITY;
    let mut world_positions = positions;
    if !identity {
        world_positions.iter_mut().for_each(|p| *p = world.transform_point3(Vec3::from(*p)).to_array());
    }
    let mut farthest = 0.0_f32;
    for &c in world_positions.iter().flatten() {
        if !c.is_finite() {
            return Err("vertex positions are not finite".into());
        }
        farthest = farthest.max(c.abs());
    }
    if farthest > crate::MAX_EXTENT_M {
        return Err(format!(
            "a vertex lies {farthest:e} m from the origin, beyond the {:e} m physcam can fly (its size would overflow)",
            crate::MAX_EXTENT_M
        ));
    }
    let normals: Vec<[f32; 3]> = match normals {
        Some(mut ns) if n > 0 => {
            // Two loops rather than a branch in one: with the branch, `normalize_or_zero` was
            // left a call per normal, which the page's baseline code pays for.
            if identity {
                ns.iter_mut().for_each(|v| *v = unit_or_zero(Vec3::from(*v)));
            } else {
                let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
                ns.iter_mut().for_each(|v| *v = unit_or_zero(normal_matrix * Vec3::from(*v)));
            }
            ns
        }
        _ => smooth_normals(&world_positions, &indices),
    };
    if normals.len() != n {
        return Err(format!("{} normals for {n} positions", normals.len()));
    }
    if uvs.len() != n {
        return Err(format!("{} texture coordinates for {n} positions", uvs.len()));
    }
    // A mirroring transform flips the winding; keep triangles counter-clockwise from outside.
    let mut indices = indices;
    if world.determinant() < 0.0 {
        indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    }
    Ok(Mesh { positions: world_positions, normals, uvs, indices, material: 0 })
}

/// `v` scaled to unit length, or zero where it has none (glam's `normalize_or_zero`, inlined).
#[inline(always)]
fn unit_or_zero(v: Vec3) -> [f32; 3] {
    let rcp = 1.0 / v.dot(v).sqrt();
    if rcp.is_finite() && rcp > 0.0 { (v * rcp).to_array() } else { [0.0; 3] }
}

pub(super) fn check_accessor(a: &gltf::Accessor<'_>, buffers: &[Cow<'_, [u8]>]) -> Result<(), String> {
    let Some(view) = a.view() else { return Ok(()) }; // sparse-only accessors read as zeros
    let elem = a.size();
    let stride = view.stride().unwrap_or(elem);
    let needed = if a.count() == 0 { 0 } else { a.offset() + stride * (a.count() - 1) + elem };
    if needed > view.length() {
        return Err(format!("accessor {} needs {needed} bytes but its buffer view has {}", a.index(), view.length()));
    }
    if buffers.get(view.buffer().index()).is_none() {
        return Err(format!("accessor {} refers to a missing buffer", a.index()));
    }
    Ok(())
}

/// Whether accessor `a` has one of the `core` layouts, or of the `quantization` ones in a file that
/// declares KHR_mesh_quantization (any layout when both are empty).
pub(super) fn check_layout(a: &gltf::Accessor<'_>, core: &[Layout], quantization: &[Layout], quantized: bool) -> Result<(), String> {
    let layout = (a.dimensions(), a.data_type());
    if (core.is_empty() && quantization.is_empty()) || core.contains(&layout) || (quantized && quantization.contains(&layout)) {
        Ok(())
    } else if quantization.contains(&layout) {
        Err(format!(
            "accessor {} holds {:?} of {:?}, which glTF allows only with KHR_mesh_quantization (not declared)",
            a.index(),
            layout.0,
            layout.1
        ))
    } else {
        Err(format!("accessor {} holds {:?} of {:?}, which glTF does not allow here", a.index(), layout.0, layout.1))
    }
}

/// An accessor's elements as floats: `f32` as stored, integers as their value, normalized integers
/// mapped to [0, 1] (unsigned) or [−1, 1] (signed) as glTF §3.11 says (`max(c / 127, −1)` for
/// bytes). `None` when the data is missing or of another width than `N`.
pub(super) fn read_f32<const N: usize>(a: gltf::Accessor<'_>, buffers: &[Cow<'_, [u8]>]) -> Option<Vec<[f32; N]>>
where
    [f32; N]: gltf::accessor::Item,
    [i8; N]: gltf::accessor::Item,
    [u8; N]: gltf::accessor::Item,
    [i16; N]: gltf::accessor::Item,
    [u16; N]: gltf::accessor::Item,
    [u32; N]: gltf::accessor::Item,
    [f32; N]: bytemuck::Pod,
{
    use gltf::accessor::{DataType as T, Iter};
    if a.dimensions().multiplicity() != N {
        return None;
    }
    if a.data_type() == T::F32
        && let Some(bytes) = packed(&a, buffers)
    {
        return Some(bytemuck::pod_collect_to_vec(bytes));
    }
    let get = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(|c| &**c);
    let norm = a.normalized();
    fn each<E: Copy, const N: usize>(items: impl Iterator<Item = [E; N]>, f: impl Fn(E) -> f32) -> Vec<[f32; N]> {
        items.map(|v| v.map(&f)).collect()
    }
    Some(match a.data_type() {
        T::F32 => Iter::<[f32; N]>::new(a, get)?.collect(),
        T::I8 => each(Iter::<[i8; N]>::new(a, get)?, |c| if norm { (f32::from(c) / 127.0).max(-1.0) } else { f32::from(c) }),
        T::U8 => each(Iter::<[u8; N]>::new(a, get)?, |c| if norm { f32::from(c) / 255.0 } else { f32::from(c) }),
        T::I16 => each(Iter::<[i16; N]>::new(a, get)?, |c| if norm { (f32::from(c) / 32767.0).max(-1.0) } else { f32::from(c) }),
        T::U16 => each(Iter::<[u16; N]>::new(a, get)?, |c| if norm { f32::from(c) / 65535.0 } else { f32::from(c) }),
        T::U32 => each(Iter::<[u32; N]>::new(a, get)?, |c| c as f32),
    })
}

/// A dense accessor's bytes where its elements lie back to back, on a little-endian machine (the
/// usual layout): read with one copy, as iterating element by element is slow in the page (wasm's
/// baseline tier runs each of the iterator's calls). `None` otherwise
/// (strided, sparse, without a view): the iterator, the reference this fast path is tested against.
pub(super) fn packed<'b>(a: &gltf::Accessor<'_>, buffers: &'b [Cow<'_, [u8]>]) -> Option<&'b [u8]> {
    let view = a.view()?;
    if !cfg!(target_endian = "little") || a.sparse().is_some() || view.stride().is_some_and(|s| s != a.size()) {
        return None;
    }
    let start = view.offset().checked_add(a.offset())?;
    let len = a.count().checked_mul(a.size())?;
    // In range: `check_accessor` and `buffers` checked the accessor against its view and buffer.
    buffers.get(view.buffer().index())?.get(start..start.checked_add(len)?)
}

/// A primitive's indices as `u32` (`None`: no index accessor).
pub(super) fn read_indices(primitive: &gltf::Primitive<'_>, buffers: &[Cow<'_, [u8]>]) -> Option<Vec<u32>> {
    use gltf::accessor::DataType as T;
    let a = primitive.indices()?;
    match (a.data_type(), packed(&a, buffers)) {
        (T::U32, Some(bytes)) => Some(bytemuck::pod_collect_to_vec(bytes)),
        (T::U16, Some(bytes)) => Some(bytes.chunks_exact(2).map(|b| u32::from(u16::from_le_bytes([b[0], b[1]]))).collect()),
        _ => primitive.reader(|b| buffers.get(b.index()).map(|c| &**c)).read_indices().map(|i| i.into_u32().collect()),
    }
}

pub(super) fn smooth_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(positions[t[k] as usize]));
        let n = (b - a).cross(c - a); // area-weighted
        for k in t {
            acc[*k as usize] += n;
        }
    }
    acc.into_iter().map(|n| n.normalize_or(Vec3::Y).to_array()).collect()
}
