// The per-frame uniforms and colour helpers shared by every shader (prepended to each
// file at build time; the layout matches `Globals` in src/render/mod.rs).

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    light_dir: vec4<f32>,   // towards the light, world
    // y: ambient (x, z, w unused)
    params: vec4<f32>,
    background: vec4<f32>,
    // The section cut: what lies where dot(xyz, p) > w is removed (the section pipelines
    // only).
    clip: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// True when the target is an sRGB format (the GPU encodes on store): shaders then output
// linear colour. Set per pipeline, so the branch costs nothing at run time.
override SRGB_TARGET: bool = false;

// Whether a world point lies on the removed side of the section cut.
fn clipped(p: vec3<f32>) -> bool {
    return dot(globals.clip.xyz, p) > globals.clip.w;
}

// Linear colour → what the target stores. For a linear-format target this is the sRGB
// encode, computed with three square roots instead of a pow per channel (a software
// rasteriser pays dearly for pow): within 0.4/255 of the exact curve.
fn linear_to_target(c: vec3<f32>) -> vec3<f32> {
    if (SRGB_TARGET) {
        return c;
    }
    let s1 = sqrt(c);
    let s2 = sqrt(s1);
    let s3 = sqrt(s2);
    let hi = 0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3;
    return select(hi, c * 12.92, c <= vec3<f32>(0.0031308));
}

// sRGB-encoded colour → what the target stores.
fn srgb_to_target(c: vec3<f32>) -> vec3<f32> {
    if (SRGB_TARGET) {
        let lo = c / 12.92;
        let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
        return select(hi, lo, c <= vec3<f32>(0.04045));
    }
    return c;
}
