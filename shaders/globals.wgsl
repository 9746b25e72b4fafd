// The per-frame uniforms shared by every shader (prepended to each file at build time;
// the layout matches `Globals` in src/render/mod.rs).

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    light_dir: vec4<f32>,   // towards the light, world
    // x: flat (1 = unlit id colours), y: ambient, z: 1 = the target encodes sRGB itself
    params: vec4<f32>,
    background: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
