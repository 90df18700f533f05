/* The tone-mapping library's C API for HDR-aware programs (Goodnight et al. 2003, Table 1).
 * All calls act on the calling thread's current GL context (OpenGL 3.3 / GLES 3.0 or newer)
 * and on one library instance per thread. Errors are return codes; tmGetErrorMessage() says
 * what went wrong. Nothing aborts and no C++ exception crosses this boundary. */
#ifndef TONEMAP_TM_H
#define TONEMAP_TM_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum TMstatus {
  TM_OK = 0,
  TM_ERROR_NOT_INITIALISED = 1, /* tmInit has not succeeded on this thread */
  TM_ERROR_INVALID_VALUE = 2,   /* a parameter out of its range; nothing changed */
  TM_ERROR_INVALID_STATE = 3,   /* e.g. tmEnable twice, tmDisable without tmEnable */
  TM_ERROR_UNSUPPORTED = 4,     /* the context lacks what the pipeline needs */
  TM_ERROR_GL = 5,              /* a GL failure (out of memory, incomplete framebuffer) */
  TM_ERROR_INTERNAL = 6
} TMstatus;

typedef void (*TMproc)(void);
typedef TMproc (*TMloader)(const char* name); /* eglGetProcAddress, glXGetProcAddress, ... */

/* Statistics reach the CPU without stalling the GPU (pixel-pack buffers and fences): they are
 * the newest frame's that have arrived, usually the frame before the last tmCompress. */
typedef struct TMstatistics {
  double log_average;   /* Eq. 1 */
  double key_luminance; /* the adapted value used in Eq. 2 */
  double max_luminance;
  double min_luminance;
  /* R, G and B samples sanitising replaced (docs/operator.md section 1) */
  unsigned long long nan_samples;
  unsigned long long positive_infinity_samples;
  unsigned long long negative_infinity_samples;
  unsigned long long negative_samples;
} TMstatistics;

/* Allocates the float render buffer (width x height, RGBA16F or RGBA32F by the precision,
 * with a depth/stencil buffer) and the pipeline in the current context. */
TMstatus tmInit(TMloader loader, int width, int height);
/* Frees everything tmInit made; safe to call at any time. */
void tmShutdown(void);
/* Retargets rendering into the float buffer: binds it as draw and read framebuffer and sets
 * the viewport to its size, remembering the previous bindings and viewport. */
TMstatus tmEnable(void);
/* Returns the context to exactly the framebuffer bindings and viewport it had at tmEnable. */
TMstatus tmDisable(void);
/* Tone-maps the float buffer into the library's result texture (8-bit sRGB), advancing the
 * adaptation by dt seconds (the first frame adopts the scene). GL state is left unchanged. */
TMstatus tmCompress(double dt);
/* Binds the result texture to GL_TEXTURE0 + unit (the active texture unit is kept). */
TMstatus tmBind(int unit);

/* The ranges are the parameter table's (docs/parameters.md), as hdrtm and the shim take them:
 * a value outside returns TM_ERROR_INVALID_VALUE and changes nothing. */
TMstatus tmSetKey(double key);
/* 0 = global, 1..8 local, TM_ZONES_AUTO: up to 8, only those a frame needs. */
#define TM_ZONES_AUTO (-1)
TMstatus tmSetZones(int zones);
TMstatus tmSetEpsilon(double epsilon);
TMstatus tmSetPhi(double phi);
TMstatus tmSetSaturation(double saturation);
TMstatus tmSetTau(double tau_up, double tau_down);
TMstatus tmSetWhite(double white); /* scaled luminance; 0 = infinite (Eq. 3), < 0 = max */
TMstatus tmSetPrecision(int fp32); /* 0: fp16 (default), 1: fp32 */
/* The largest a / L̄w (Eq. 2): a dark frame is lifted no further; INFINITY (default): no cap. */
TMstatus tmSetMaxLift(double max_lift);
/* A colour with a channel past 1 after colour recovery: "clip" (default) each channel,
 * "scale" by the largest (hue kept), or "desaturate" at constant luminance. */
TMstatus tmSetGamut(const char* gamut);
/* The operator from the next tmCompress (docs/operators.md): "reinhard" (the default),
 * Reinhard's global or local operator set by the calls above; or a global operator of the
 * parameter table's list ("drago03", "ward97", ...) through the sampled path of Artusi et
 * al. 2003: its curve fitted to samples of the frame before, read back without a stall. */
TMstatus tmSetOperator(const char* name);
TMstatus tmSetSampling(const char* strategy); /* "halton" (default), "downsample", "random" */
TMstatus tmSetSamples(int samples);           /* 256..65536, default 16384 */
TMstatus tmSetSegments(int segments);         /* of the fitted curve, 1..4096, default 32 */
TMstatus tmSetSampleRefresh(double refresh);  /* drawn anew each frame, (0, 1], 0.125 */
/* One of an operator's own parameters by its key ("drago03-bias"; docs/parameters.md);
 * kept for when that operator is chosen. */
TMstatus tmSetOperatorParameter(const char* key, double value);
/* The operator's name ("reinhard" for Reinhard's), valid until the next tmSetOperator. */
const char* tmGetOperator(void);
double tmGetKey(void);
int tmGetZones(void); /* TM_ZONES_AUTO for auto */
double tmGetEpsilon(void);
double tmGetPhi(void);
double tmGetSaturation(void);
TMstatus tmGetStatistics(TMstatistics* statistics);
/* The message of the last error on this thread ("" if none). */
const char* tmGetErrorMessage(void);

#ifdef __cplusplus
}
#endif

#endif /* TONEMAP_TM_H */
