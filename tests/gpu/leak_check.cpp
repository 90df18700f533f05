// The tm* API and the pipeline under LeakSanitizer: 200 init/teardown cycles with frames in
// between must leave no CPU memory of ours behind (GL objects are counted by tm_test). The
// driver's own allocations are suppressed (lsan.supp); `--leak` leaks on purpose, to show the
// checker is really watching.
#include <GLES3/gl3.h>

#include <cstdio>
#include <cstring>

#include "tonemap/gpu.hpp"
#include "tonemap/tm.h"

namespace {

// Allocations nothing points to once these return (the leak the checker must see).
__attribute__((noinline)) void leak_one() {
  volatile char* leaked = new char[4096];
  leaked[0] = 1;
}

__attribute__((noinline)) void scrub_stack() {
  volatile char zeros[65536];
  for (size_t i = 0; i < sizeof zeros; ++i) zeros[i] = 0;
}

}  // namespace

int main(int argc, char** argv) {
  auto context = tonemap::gpu::HeadlessContext::create();
  const auto loader = reinterpret_cast<TMloader>(context->loader());
  for (int i = 0; i < 200; ++i) {
    if (tmInit(loader, 32 + i % 7, 16 + i % 5) != TM_OK || tmSetZones(i % 3) != TM_OK ||
        tmEnable() != TM_OK || tmDisable() != TM_OK || tmCompress(1.0 / 60) != TM_OK) {
      std::fprintf(stderr, "leak_check: cycle %d: %s\n", i, tmGetErrorMessage());
      return 1;
    }
    tmShutdown();
  }
  for (int i = 0; i < 20; ++i) {
    auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
    tonemap::ToneMapParams params;
    params.zones = i % 4;
    pipeline->set_parameters(params);
    tonemap::Image image(24, 12, 3);
    pipeline->process_linear(image, 0.0, true);
  }
  if (argc > 1 && std::strcmp(argv[1], "--leak") == 0) {
    for (int i = 0; i < 16; ++i) leak_one();
    scrub_stack();  // no stale copy of a pointer left for the checker to find
    std::printf("leak_check: leaked on purpose\n");
  }
  std::printf("leak_check: done\n");
  return 0;
}
