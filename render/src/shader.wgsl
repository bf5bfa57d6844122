// Shoal's one shader: skinned fish, static meshes (terrain, rocks) and debug lines, lit by
// a sun from above with underwater fog.

struct Globals {
    view_proj: mat4x4<f32>,
    camera: vec4<f32>,
    light: vec4<f32>,
    // rgb: water colour; a: fog density.
    fog: vec4<f32>,
    // x: 1 for flat (unlit, unfogged) colours, used by tests that read pixels.
    flags: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;
// Per fish, 16 joints of (x, z, angle, rest x): the backbone chain the CPU solved, read
// by `joint(index)`, which the renderer prepends from a storage buffer where the vertex
// stage has them (joints.storage.wgsl) or from a float texture (joints.texture.wgsl).

struct Instance {
    @location(5) m0: vec4<f32>,
    @location(6) m1: vec4<f32>,
    @location(7) m2: vec4<f32>,
    @location(8) m3: vec4<f32>,
    // rgb: tint; a: how much of it (state colours).
    @location(9) tint: vec4<f32>,
    // x: 1 when the wave bends the body vertically (flukes), 0 sideways.
    @location(10) params: vec4<f32>,
};

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
};

// Rotates about the bending axis: y for a sideways wave, z for an up-and-down one.
fn bend(v: vec3<f32>, t: f32, vertical: bool) -> vec3<f32> {
    let c = cos(t);
    let s = sin(t);
    if vertical {
        return vec3<f32>(v.x * c - v.y * s, v.x * s + v.y * c, v.z);
    }
    return vec3<f32>(v.x * c - v.z * s, v.y, v.x * s + v.z * c);
}

fn model(i: Instance) -> mat4x4<f32> {
    return mat4x4<f32>(i.m0, i.m1, i.m2, i.m3);
}

@vertex
fn vs_fish(
    @builtin(instance_index) ii: u32,
    @location(0) pos: vec3<f32>,
    @location(1) nrm: vec3<f32>,
    @location(2) col: vec3<f32>,
    @location(3) jn: vec4<u32>,
    @location(4) wt: vec4<f32>,
    inst: Instance,
) -> VOut {
    let vertical = inst.params.x > 0.5;
    var p = vec3<f32>(0.0);
    var n = vec3<f32>(0.0);
    for (var k = 0u; k < 4u; k = k + 1u) {
        let w = wt[k];
        if w <= 0.0 {
            continue;
        }
        let j = joint(ii * 16u + min(jn[k], 15u));
        let local = pos - vec3<f32>(j.w, 0.0, 0.0);
        var offset = vec3<f32>(j.x, 0.0, j.y);
        if vertical {
            offset = vec3<f32>(j.x, j.y, 0.0);
        }
        p = p + w * (bend(local, j.z, vertical) + offset);
        n = n + w * bend(nrm, j.z, vertical);
    }
    let m = model(inst);
    let world = m * vec4<f32>(p, 1.0);
    var out: VOut;
    out.clip = g.view_proj * world;
    out.world = world.xyz;
    out.normal = normalize((m * vec4<f32>(n, 0.0)).xyz);
    out.color = mix(col, inst.tint.rgb, inst.tint.a);
    return out;
}

@vertex
fn vs_static(
    @location(0) pos: vec3<f32>,
    @location(1) nrm: vec3<f32>,
    @location(2) col: vec3<f32>,
    inst: Instance,
) -> VOut {
    let m = model(inst);
    let world = m * vec4<f32>(pos, 1.0);
    var out: VOut;
    out.clip = g.view_proj * world;
    out.world = world.xyz;
    out.normal = normalize((m * vec4<f32>(nrm, 0.0)).xyz);
    out.color = mix(col, inst.tint.rgb, inst.tint.a);
    return out;
}

@fragment
fn fs_lit(in: VOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if g.flags.x > 0.5 {
        return vec4<f32>(in.color, 1.0);
    }
    var n = normalize(in.normal);
    if !front {
        n = -n;
    }
    let l = normalize(g.light.xyz);
    let diffuse = max(dot(n, l), 0.0);
    // Sky light from above, bounce from the sand below.
    let hemi = mix(0.25, 0.55, n.y * 0.5 + 0.5);
    let lit = in.color * (hemi + 0.8 * diffuse);
    let d = distance(in.world, g.camera.xyz);
    let fog = 1.0 - exp(-g.fog.a * d);
    return vec4<f32>(mix(lit, g.fog.rgb, fog), 1.0);
}

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
};

@vertex
fn vs_line(@location(0) pos: vec3<f32>, @location(1) col: vec3<f32>) -> LineOut {
    var out: LineOut;
    out.clip = g.view_proj * vec4<f32>(pos, 1.0);
    out.color = col;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}
