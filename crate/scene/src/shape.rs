//! The shapes the `.glb` writer makes (boxes, cylinders, a torus knot …) and a node's placement.

use std::f32::consts::{PI, TAU};

use glam::{Quat, Vec3};

/// Vertex data of one shape.
#[derive(Clone, Debug, Default)]
pub struct Shape {
    /// Positions, m.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates.
    pub uvs: Vec<[f32; 2]>,
    /// Triangle indices (counter-clockwise seen from outside).
    pub indices: Vec<u32>,
}

impl Shape {
    fn quad(&mut self, corner: Vec3, u: Vec3, v: Vec3, uv_scale: [f32; 2]) {
        let n = u.cross(v).normalize();
        let base = self.positions.len() as u32;
        for (du, dv) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            self.positions.push((corner + u * du + v * dv).to_array());
            self.normals.push(n.to_array());
            self.uvs.push([du * uv_scale[0], dv * uv_scale[1]]);
        }
        self.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }

    /// An axis-aligned box centred on the origin.
    #[must_use]
    pub fn cuboid(size: Vec3) -> Self {
        let h = size * 0.5;
        let mut s = Self::default();
        let (x, y, z) = (Vec3::X * size.x, Vec3::Y * size.y, Vec3::Z * size.z);
        s.quad(Vec3::new(-h.x, -h.y, h.z), x, y, [1.0, 1.0]); // +z
        s.quad(Vec3::new(h.x, -h.y, -h.z), -x, y, [1.0, 1.0]); // −z
        s.quad(Vec3::new(h.x, -h.y, h.z), -z, y, [1.0, 1.0]); // +x
        s.quad(Vec3::new(-h.x, -h.y, -h.z), z, y, [1.0, 1.0]); // −x
        s.quad(Vec3::new(-h.x, h.y, h.z), x, -z, [1.0, 1.0]); // +y
        s.quad(Vec3::new(-h.x, -h.y, -h.z), x, z, [1.0, 1.0]); // −y
        s
    }

    /// A flat square on y = 0 facing up, `size` metres across, texture repeated `repeat` times.
    #[must_use]
    pub fn ground(size: f32, repeat: f32) -> Self {
        let mut s = Self::default();
        let h = size * 0.5;
        s.quad(Vec3::new(-h, 0.0, h), Vec3::X * size, Vec3::NEG_Z * size, [repeat, repeat]);
        s
    }

    /// A UV sphere.
    #[must_use]
    pub fn sphere(radius: f32, segments: u32, rings: u32) -> Self {
        let mut s = Self::default();
        for r in 0..=rings {
            let phi = PI * r as f32 / rings as f32;
            for k in 0..=segments {
                let theta = TAU * k as f32 / segments as f32;
                let n = Vec3::new(phi.sin() * theta.cos(), phi.cos(), -phi.sin() * theta.sin());
                s.positions.push((n * radius).to_array());
                s.normals.push(n.to_array());
                s.uvs.push([k as f32 / segments as f32, r as f32 / rings as f32]);
            }
        }
        let w = segments + 1;
        for r in 0..rings {
            for k in 0..segments {
                let (a, b) = (r * w + k, (r + 1) * w + k);
                // At the poles one triangle of each quad has no area (two corners at the pole): left out.
                if r > 0 {
                    s.indices.extend([a, b, a + 1]);
                }
                if r + 1 < rings {
                    s.indices.extend([a + 1, b, b + 1]);
                }
            }
        }
        s
    }

    /// A vertical cylinder standing on y = 0.
    #[must_use]
    pub fn cylinder(radius: f32, height: f32, segments: u32) -> Self {
        let mut s = Self::default();
        for k in 0..=segments {
            let theta = TAU * k as f32 / segments as f32;
            let n = Vec3::new(theta.cos(), 0.0, -theta.sin());
            for y in [0.0, height] {
                s.positions.push((n * radius + Vec3::Y * y).to_array());
                s.normals.push(n.to_array());
                s.uvs.push([k as f32 / segments as f32, y / height]);
            }
        }
        for k in 0..segments {
            let a = 2 * k;
            s.indices.extend([a, a + 2, a + 1, a + 1, a + 2, a + 3]);
        }
        // Top cap.
        let centre = s.positions.len() as u32;
        s.positions.push([0.0, height, 0.0]);
        s.normals.push([0.0, 1.0, 0.0]);
        s.uvs.push([0.5, 0.5]);
        for k in 0..=segments {
            let theta = TAU * k as f32 / segments as f32;
            s.positions.push([radius * theta.cos(), height, -radius * theta.sin()]);
            s.normals.push([0.0, 1.0, 0.0]);
            s.uvs.push([0.5 + 0.5 * theta.cos(), 0.5 + 0.5 * theta.sin()]);
        }
        for k in 0..segments {
            s.indices.extend([centre, centre + 1 + k, centre + 2 + k]);
        }
        s
    }

    /// A (p, q) torus knot tube: a detailed object to inspect close up.
    #[must_use]
    pub fn torus_knot(radius: f32, tube: f32, p: f32, q: f32, segments: u32, sides: u32) -> Self {
        let curve = |t: f32| {
            let r = radius * (2.0 + (q * t).cos()) / 3.0;
            Vec3::new(r * (p * t).cos(), radius * (q * t).sin() / 3.0, r * (p * t).sin())
        };
        let mut s = Self::default();
        for i in 0..=segments {
            let t = TAU * i as f32 / segments as f32;
            let c = curve(t);
            let tangent = (curve(t + 1e-3) - curve(t - 1e-3)).normalize();
            let normal = (curve(t + 1e-3) + curve(t - 1e-3) - 2.0 * c).normalize_or(Vec3::Y);
            let binormal = tangent.cross(normal).normalize();
            let normal = binormal.cross(tangent);
            for j in 0..=sides {
                let a = TAU * j as f32 / sides as f32;
                let n = normal * a.cos() + binormal * a.sin();
                s.positions.push((c + n * tube).to_array());
                s.normals.push(n.to_array());
                s.uvs.push([i as f32 / segments as f32 * 8.0, j as f32 / sides as f32]);
            }
        }
        let w = sides + 1;
        for i in 0..segments {
            for j in 0..sides {
                let (a, b) = (i * w + j, (i + 1) * w + j);
                s.indices.extend([a, a + 1, b, a + 1, b + 1, b]);
            }
        }
        s
    }
}

/// A node's transform.
#[derive(Clone, Copy, Debug)]
pub struct Place {
    /// Translation, m.
    pub at: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

impl Place {
    /// Translation only.
    #[must_use]
    pub fn at(at: Vec3) -> Self {
        Self { at, rotation: Quat::IDENTITY, scale: Vec3::ONE }
    }

    /// Translation and a rotation about +y (rad).
    #[must_use]
    pub fn at_yaw(at: Vec3, yaw: f32) -> Self {
        Self { at, rotation: Quat::from_rotation_y(yaw), scale: Vec3::ONE }
    }
}
