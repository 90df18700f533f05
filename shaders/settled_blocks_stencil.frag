// zones = auto, full resolution, colour writes off: with u_mark, the pixels of settled
// blocks survive (and the stencil operation marks them); without, every fragment survives
// the shader and the stencil test alone decides (an occlusion query counts the pixels
// still without their zone).
uniform sampler2D u_unsettled;  // settled_blocks.frag's output, one texel per 8x8 block
uniform bool u_mark;
layout(location = 0) out vec4 o_color;

void main() {
  if (u_mark && texelFetch(u_unsettled, ivec2(gl_FragCoord.xy) / 8, 0).x > 0.5) discard;
  o_color = vec4(0.0);
}
