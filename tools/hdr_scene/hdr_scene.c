/* hdr_scene: a small OpenGL program that renders linear HDR radiance and knows nothing of
 * hdrshim. The camera pans from a sunlit outdoor view (sky ~5000, sun 2e5 cd/m^2-like units)
 * through a doorway into a dim interior (walls ~1, a lamp, a window onto the sky) over a few
 * seconds. It renders headlessly with OSMesa, one glFinish per frame, and writes every
 * `step`-th frame of what it sees in its own buffer into a contact sheet PNG: under the shim,
 * tone-mapped frames with the eye adapting; without it, clipped radiance.
 *   hdr_scene SHEET.png [seconds] [fps] [step] [width] [height] */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <stb/stb_image_write.h>
#include <stdio.h>
#include <stdlib.h>

static const char* vertex_source =
    "#version 330 core\n"
    "void main() {\n"
    "  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
    "  gl_Position = vec4(p, 0.0, 1.0);\n"
    "}\n";

/* The panorama u in [0, 1] (0.5 of it on screen), v in [0, 1] up. Radiance is linear. */
static const char* fragment_source =
    "#version 330 core\n"
    "uniform vec2 u_size;\n"
    "uniform float u_pan;\n"
    "out vec4 o;\n"
    "vec3 outdoor(vec2 q) {\n"
    "  if (q.y < 0.38) return vec3(220.0, 260.0, 120.0) * (0.7 + 0.3 * fract(q.x * 37.0));\n"
    "  vec3 sky = mix(vec3(9000.0, 8000.0, 7000.0), vec3(2500.0, 3500.0, 6000.0), (q.y - 0.38) / "
    "0.62);\n"
    "  vec2 sun = vec2(0.18, 0.78);\n"
    "  float d = length((q - sun) * vec2(2.0, 1.0));\n"
    "  return d < 0.025 ? vec3(2e5, 1.9e5, 1.6e5) : sky + vec3(4e3) * exp(-d * 30.0);\n"
    "}\n"
    "vec3 interior(vec2 q) {\n"
    "  if (q.x > 0.76 && q.x < 0.86 && q.y > 0.45 && q.y < 0.8) return outdoor(vec2(q.x - 0.6, "
    "q.y));\n"
    "  vec2 lamp = vec2(0.66, 0.86);\n"
    "  float d = length((q - lamp) * vec2(2.0, 1.0));\n"
    "  if (d < 0.02) return vec3(600.0, 500.0, 300.0);\n"
    "  vec3 wall = q.y < 0.3 ? vec3(0.5, 0.35, 0.2) : vec3(1.6, 1.4, 1.1);\n"
    "  return wall * (1.0 + 4.0 * exp(-d * 8.0));\n"
    "}\n"
    "void main() {\n"
    "  vec2 s = gl_FragCoord.xy / u_size;\n"
    "  vec2 q = vec2(u_pan + 0.5 * s.x, s.y);\n"
    "  vec3 c = q.x < 0.5 ? outdoor(q) : q.x < 0.53 ? vec3(0.3, 0.25, 0.2) : interior(q);\n"
    "  o = vec4(c, 1.0);\n"
    "}\n";

static GLuint shader(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, NULL);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, NULL, log);
    fprintf(stderr, "hdr_scene: shader: %s\n", log);
    exit(1);
  }
  return s;
}

static float smooth(float t) {
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return t * t * (3 - 2 * t);
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: hdr_scene SHEET.png [seconds] [fps] [step] [width] [height]\n");
    return 2;
  }
  const double seconds = argc > 2 ? atof(argv[2]) : 4.0;
  const int fps = argc > 3 ? atoi(argv[3]) : 30;
  const int step = argc > 4 ? atoi(argv[4]) : 10;
  const int w = argc > 5 ? atoi(argv[5]) : 320, h = argc > 6 ? atoi(argv[6]) : 180;
  const int frames = (int)(seconds * fps);
  if (fps <= 0 || step <= 0 || w <= 0 || h <= 0 || frames <= 0) {
    fprintf(stderr, "hdr_scene: seconds, fps, step and the size must be positive\n");
    return 2;
  }
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attributes, NULL);
  unsigned char* buffer = calloc((size_t)w * h, 4);
  if (!ctx || !buffer || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, w, h)) {
    fprintf(stderr, "hdr_scene: cannot make an OSMesa 3.3 core context current\n");
    return 1;
  }
  GLuint program = glCreateProgram(), vao = 0;
  glAttachShader(program, shader(GL_VERTEX_SHADER, vertex_source));
  glAttachShader(program, shader(GL_FRAGMENT_SHADER, fragment_source));
  glLinkProgram(program);
  glUseProgram(program);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glUniform2f(glGetUniformLocation(program, "u_size"), (float)w, (float)h);
  const GLint pan_at = glGetUniformLocation(program, "u_pan");
  glEnable(GL_FRAMEBUFFER_SRGB); /* the values are linear radiance */

  const int tiles = (frames + step - 1) / step, columns = 4;
  const int rows = (tiles + columns - 1) / columns;
  unsigned char* sheet = calloc((size_t)columns * w * rows * h, 3);
  for (int f = 0; f < frames; ++f) {
    /* Hold outdoors for a quarter of the time, pan, hold indoors. */
    const float t = (float)f / (float)frames;
    glUniform1f(pan_at, 0.5f * smooth((t - 0.2f) / 0.35f));
    glViewport(0, 0, w, h);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish(); /* the frame is done: what the buffer holds now is what a viewer sees */
    if (f % step) continue;
    const int tile = f / step, tx = tile % columns, ty = tile / columns;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const unsigned char* src = &buffer[((size_t)(h - 1 - y) * w + x) * 4];
        unsigned char* dst = &sheet[(((size_t)ty * h + y) * columns * w + (size_t)tx * w + x) * 3];
        dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
      }
    }
  }
  const int ok = stbi_write_png(argv[1], columns * w, rows * h, 3, sheet, columns * w * 3);
  free(sheet);
  free(buffer);
  OSMesaDestroyContext(ctx);
  if (!ok) {
    fprintf(stderr, "hdr_scene: cannot write %s\n", argv[1]);
    return 1;
  }
  printf("hdr_scene: %d frames, %d in %s\n", frames, tiles, argv[1]);
  return 0;
}
