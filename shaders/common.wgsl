// Shared by every shader: the per-frame globals, sRGB encoding and the sky colour. The renderer and
// the naga test prepend this file to each shader (WGSL has no includes).

struct Globals {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    // xyz: camera position (world, m); w: 1 when the target needs manual sRGB encoding.
    eye: vec4<f32>,
    // xyz: direction towards the light (world); w: ambient level.
    light: vec4<f32>,
    // x: field near (m), y: field far (m), z: tint strength 0..1 (0 = off), w: fog distance (m).
    field: vec4<f32>,
    // x: grid height (m), y: grid spacing (m), z: grid extent (m), w: unused.
    grid: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

fn encode_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn sky_color(dir: vec3<f32>) -> vec3<f32> {
    let up = clamp(dir.y, -1.0, 1.0);
    let horizon = vec3<f32>(0.74, 0.80, 0.86);
    let zenith = vec3<f32>(0.28, 0.45, 0.72);
    let below = vec3<f32>(0.42, 0.44, 0.44);
    return select(mix(horizon, below, clamp(-up * 4.0, 0.0, 1.0)), mix(horizon, zenith, pow(max(up, 0.0), 0.6)), up >= 0.0);
}

// Output in the target's encoding.
fn to_target(color: vec3<f32>) -> vec3<f32> {
    return select(color, encode_srgb(color), globals.eye.w > 0.5);
}
