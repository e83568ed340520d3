//! A parsed [`Scene`] as one byte buffer, for a scene read in a Web Worker and handed to the page
//! (a big file is parsed off the main thread). The page's side only copies arrays: no glTF,
//! no image decoding, no normals.
//!
//! Layout: `PCS1`, the header's length (u32 LE), the header (JSON: meshes' counts and materials,
//! textures' sizes, materials, viewpoints, warnings), padding to 4 bytes, then each mesh's positions,
//! normals, uvs (f32 LE) and indices (u32 LE), then each texture's RGBA bytes padded to 4.

use serde::{Deserialize, Serialize};

use crate::{Bounds, Material, Mesh, Scene, SceneError, Texture, Viewpoint};

const MAGIC: &[u8; 4] = b"PCS1";

#[derive(Serialize, Deserialize)]
struct Header {
    meshes: Vec<MeshHeader>,
    textures: Vec<(u32, u32)>,
    materials: Vec<Material>,
    viewpoints: Vec<Viewpoint>,
    warnings: Vec<String>,
}

#[derive(Serialize, Deserialize)]
struct MeshHeader {
    vertices: usize,
    indices: usize,
    material: usize,
}

fn put_f32s<const N: usize>(out: &mut Vec<u8>, items: &[[f32; N]]) {
    out.reserve(items.len() * N * 4);
    items.iter().flatten().for_each(|c| out.extend_from_slice(&c.to_le_bytes()));
}

fn pad4(out: &mut Vec<u8>) {
    out.resize(out.len().next_multiple_of(4), 0);
}

impl Scene {
    /// The scene as one buffer ([`Scene::from_transfer`] reads it back).
    #[must_use]
    pub fn to_transfer(&self) -> Vec<u8> {
        let header = Header {
            meshes: self
                .meshes
                .iter()
                .map(|m| MeshHeader { vertices: m.positions.len(), indices: m.indices.len(), material: m.material })
                .collect(),
            textures: self.textures.iter().map(|t| (t.width, t.height)).collect(),
            materials: self.materials.clone(),
            viewpoints: self.viewpoints.clone(),
            warnings: self.warnings.clone(),
        };
        let json = serde_json::to_vec(&header).unwrap_or_default();
        let mut out =
            Vec::with_capacity(16 + json.len() + self.meshes.iter().map(|m| m.positions.len() * 32 + m.indices.len() * 4).sum::<usize>());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(&json);
        pad4(&mut out);
        for m in &self.meshes {
            put_f32s(&mut out, &m.positions);
            put_f32s(&mut out, &m.normals);
            put_f32s(&mut out, &m.uvs);
            m.indices.iter().for_each(|i| out.extend_from_slice(&i.to_le_bytes()));
        }
        for t in &self.textures {
            out.extend_from_slice(&t.rgba);
            pad4(&mut out);
        }
        out
    }

    /// Reads [`Scene::to_transfer`]'s buffer, checking what the renderer relies on (indices in
    /// range, materials and textures that exist, finite positions).
    ///
    /// # Errors
    /// The buffer is not a transfer buffer, is cut short, or refers to what it does not hold.
    pub fn from_transfer(bytes: &[u8]) -> Result<Scene, SceneError> {
        Self::from_transfer_in(bytes)
    }

    /// [`Scene::from_transfer`] from bytes the reader copies out a piece at a time: the page reads
    /// the worker's buffer straight from JS into the scene's arrays, so the wasm heap never holds
    /// the whole buffer beside the scene made from it (a big model's peak memory).
    ///
    /// # Errors
    /// As [`Scene::from_transfer`].
    pub fn from_transfer_in(bytes: &(impl TransferSource + ?Sized)) -> Result<Scene, SceneError> {
        let fail = |what: String| SceneError(format!("the parsed scene cannot be read: {what}"));
        let mut reader = Reader { bytes, at: 0 };
        if reader.take(4).as_deref() != Some(MAGIC) {
            return Err(fail("it does not start with PCS1".into()));
        }
        let len = reader.take(4).map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        let json = reader.take(len).ok_or_else(|| fail("its header is cut short".into()))?;
        let header: Header = serde_json::from_slice(&json).map_err(|e| fail(format!("its header: {e}")))?;
        reader.at = reader.at.next_multiple_of(4);
        let mut scene = Scene { materials: header.materials, viewpoints: header.viewpoints, warnings: header.warnings, ..Scene::default() };
        for (i, m) in header.meshes.iter().enumerate() {
            let cut = || fail(format!("mesh {i} is cut short"));
            let positions: Vec<[f32; 3]> = reader.f32s(m.vertices).ok_or_else(cut)?;
            let normals = reader.f32s(m.vertices).ok_or_else(cut)?;
            let uvs = reader.f32s(m.vertices).ok_or_else(cut)?;
            let indices: Vec<u32> = reader
                .take(m.indices.checked_mul(4).ok_or_else(cut)?)
                .ok_or_else(cut)?
                .chunks_exact(4)
                .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
            if indices.iter().any(|&k| k as usize >= m.vertices) || !indices.len().is_multiple_of(3) {
                return Err(fail(format!("mesh {i}'s indices do not fit its {} vertices", m.vertices)));
            }
            if m.material >= scene.materials.len() {
                return Err(fail(format!("mesh {i} uses material {}, which it does not hold", m.material)));
            }
            scene.meshes.push(Mesh { positions, normals, uvs, indices, material: m.material });
        }
        for (i, &(width, height)) in header.textures.iter().enumerate() {
            let n = (width as usize)
                .checked_mul(height as usize)
                .and_then(|p| p.checked_mul(4))
                .ok_or_else(|| fail(format!("texture {i} is too large")))?;
            let rgba = reader.take(n).ok_or_else(|| fail(format!("texture {i} is cut short")))?;
            reader.at = reader.at.next_multiple_of(4);
            scene.textures.push(Texture { width, height, rgba });
        }
        let textures = scene.textures.len();
        for (i, material) in scene.materials.iter().enumerate() {
            let maps = [
                &material.base_color_texture,
                &material.metallic_roughness_texture,
                &material.normal_texture,
                &material.occlusion_texture,
                &material.emissive_texture,
            ];
            if maps.iter().any(|t| t.is_some_and(|t| t.texture >= textures)) {
                return Err(fail(format!("material {i} uses a texture it does not hold")));
            }
        }
        let mut bounds = Bounds::EMPTY;
        for m in &scene.meshes {
            m.positions.iter().for_each(|p| bounds.add(glam::Vec3::from(*p)));
        }
        if !bounds.min.is_finite() || !bounds.max.is_finite() {
            return Err(fail("its positions are not finite (or it has none)".into()));
        }
        scene.bounds = bounds;
        Ok(scene)
    }
}

/// What [`Scene::from_transfer_in`] reads from: a byte slice, or memory outside the wasm heap.
pub trait TransferSource {
    /// Its length in bytes.
    fn byte_len(&self) -> usize;

    /// Copies `out.len()` bytes from offset `at` into `out`; the reader keeps to the length.
    fn copy_into(&self, at: usize, out: &mut [u8]);
}

impl TransferSource for [u8] {
    fn byte_len(&self) -> usize {
        self.len()
    }

    fn copy_into(&self, at: usize, out: &mut [u8]) {
        out.copy_from_slice(&self[at..at + out.len()]);
    }
}

struct Reader<'a, S: TransferSource + ?Sized> {
    bytes: &'a S,
    at: usize,
}

impl<S: TransferSource + ?Sized> Reader<'_, S> {
    /// The next `n` bytes, or `None` past the end. Meshes arrive split into parts of at most
    /// [`crate::MAX_MESH_TRIANGLES`], so one array's copy here stays a few MB at most.
    fn take(&mut self, n: usize) -> Option<Vec<u8>> {
        let end = self.at.checked_add(n)?;
        if end > self.bytes.byte_len() {
            return None;
        }
        let mut out = vec![0; n];
        self.bytes.copy_into(self.at, &mut out);
        self.at = end;
        Some(out)
    }

    fn f32s<const N: usize>(&mut self, count: usize) -> Option<Vec<[f32; N]>> {
        let raw = self.take(count.checked_mul(N * 4)?)?;
        Some(
            raw.chunks_exact(N * 4)
                .map(|v| std::array::from_fn(|k| f32::from_le_bytes([v[4 * k], v[4 * k + 1], v[4 * k + 2], v[4 * k + 3]])))
                .collect(),
        )
    }
}
