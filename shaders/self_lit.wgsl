// self_lit.wgsl: a surface that gives off its own light (a sun, a lamp's bulb, a screen):
// it shows its diffuse colour (times its diffuse map, or its vertex colours with
// vertex_colors) whatever the lights, unshaded, and the lights do not change it.
// docs/scripting.md, "Self-lit objects":
//     material(#{ shader: "../shaders/self_lit.wgsl", diffuse: rgb(1, 0.85, 0.5) })
// It lights nothing else: put a light where it is for that.

fn shade_material(s: Surface) -> vec3<f32> {
    return s.diffuse;
}
