// Scene meshes: base colour (factor × texture), ambient + one directional light, distance fog,
// and a tint where the viscosity field acts (surfaces within the field's reach of the camera).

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

struct Material {
    base_color: vec4<f32>,
    // x: 1 when a base colour texture is bound.
    flags: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_texture: texture_2d<f32>;
@group(1) @binding(2) var base_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.uv = v.uv;
    return out;
}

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

fn finish(color: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(select(color, encode_srgb(color), globals.eye.w > 0.5), 1.0);
}

fn shade(world: vec3<f32>, albedo: vec3<f32>, normal_in: vec3<f32>) -> vec3<f32> {
    var n = normalize(normal_in);
    let to_eye = globals.eye.xyz - world;
    // Light both faces: thin walls and open meshes are common in glTF files.
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    let diffuse = max(dot(n, normalize(globals.light.xyz)), 0.0);
    var color = albedo * (globals.light.w + (1.0 - globals.light.w) * diffuse);
    let d = length(to_eye);
    if (globals.field.z > 0.0) {
        let near = globals.field.x;
        let far = globals.field.y;
        let s = clamp((log(far) - log(max(d, 1e-6))) / (log(far) - log(near)), 0.0, 1.0);
        let w = s * s * (3.0 - 2.0 * s);
        color = mix(color, vec3<f32>(0.25, 0.55, 1.0), w * globals.field.z * 0.5);
    }
    let fog = 1.0 - exp(-d / max(globals.field.w, 1e-6));
    return mix(color, sky_color(normalize(-to_eye)), clamp(fog, 0.0, 0.85));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var albedo = material.base_color;
    if (material.flags.x > 0.5) {
        albedo = albedo * textureSample(base_texture, base_sampler, in.uv);
    }
    return finish(shade(in.world, albedo.rgb, in.normal));
}
