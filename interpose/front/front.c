/* libhdrshim.so: what LD_PRELOAD puts in front of the program. It depends on libc alone, so
 * preloading it into every process on the way to a GL program (shells, launchers) costs
 * nothing and clashes with nothing. The first call of a hooked name loads the implementation,
 * libhdrshim_impl.so from the same folder, privately (RTLD_LOCAL | RTLD_DEEPBIND), and
 * forwards to it; if it cannot be loaded, every hook forwards to the real function. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hooks.h"

#define EXPORT __attribute__((visibility("default")))

/* Hooked names, in the order of hooks.h, and what each resolves to. */
enum {
#define HDRSHIM_INDEX(ret, name, params, args) HOOK_##name,
#define HDRSHIM_INDEX_VOID(name, params, args) HOOK_##name,
  HDRSHIM_HOOKS(HDRSHIM_INDEX, HDRSHIM_INDEX_VOID) HOOK_COUNT
};
static const char* const hook_names[HOOK_COUNT] = {
#define HDRSHIM_NAME(ret, name, params, args) #name,
#define HDRSHIM_NAME_VOID(name, params, args) #name,
    HDRSHIM_HOOKS(HDRSHIM_NAME, HDRSHIM_NAME_VOID)};

/* The real dlsym, found without asking dlsym (ours is exported). */
void* (*hdrshim_real_dlsym)(void*, const char*)__attribute__((visibility("hidden")));

/* Pointers the program's own dlopen()ed libraries gave for hooked names (see dlsym below):
 * the real functions of programs that bypass the dynamic linker's binding, as SDL does. */
static void* captured[HOOK_COUNT];

static int hook_index(const char* name) {
  if (!name || (name[0] != 'g' && name[0] != 'e' && name[0] != 'O' && name[0] != 'X')) return -1;
  for (int i = 0; i < HOOK_COUNT; ++i) {
    if (strcmp(hook_names[i], name) == 0) return i;
  }
  return -1;
}

static int is_front(const void* address) {
  Dl_info self, other;
  if (!dladdr((const void*)&is_front, &self) || !dladdr(address, &other)) return 0;
  return self.dli_fbase == other.dli_fbase;
}

static void* real_function(const char* name) {
  const int i = hook_index(name);
  void* p = i >= 0 ? __atomic_load_n(&captured[i], __ATOMIC_ACQUIRE) : NULL;
  if (!p && hdrshim_real_dlsym) p = hdrshim_real_dlsym(RTLD_NEXT, name);
  return p && !is_front(p) ? p : NULL;
}

static const struct hdrshim_front front = {HDRSHIM_FRONT_VERSION, real_function, is_front};

static hdrshim_impl_hook_fn impl;
static pthread_once_t impl_once = PTHREAD_ONCE_INIT;

static void load_impl(void) {
  if (!hdrshim_real_dlsym) return;
  const char* path = getenv("HDRSHIM_IMPL");
  char buffer[PATH_MAX];
  if (!path || !*path) {
    Dl_info self;
    if (!dladdr((const void*)&load_impl, &self) || !self.dli_fname) return;
    const char* slash = strrchr(self.dli_fname, '/');
    const int folder = slash ? (int)(slash - self.dli_fname) + 1 : 0;
    if (snprintf(buffer, sizeof buffer, "%.*slibhdrshim_impl.so", folder, self.dli_fname) >=
        (int)sizeof buffer)
      return;
    path = buffer;
  }
  /* Private namespace for the implementation's C++ runtime and libraries: the program keeps
   * its own versions of anything we also use. */
  void* handle = dlopen(path, RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
  hdrshim_impl_hook_fn entry =
      handle ? (hdrshim_impl_hook_fn)hdrshim_real_dlsym(handle, HDRSHIM_IMPL_ENTRY) : NULL;
  if (!entry || !entry(&front, NULL)) {
    fprintf(stderr, "hdrshim: cannot load %s (%s); the program runs without tone mapping\n", path,
            handle ? "no usable entry point" : dlerror());
    return;
  }
  impl = entry;
}

/* What a hooked name forwards to: the implementation's hook, else the real function. */
static void* resolve(int index) {
  pthread_once(&impl_once, load_impl);
  void* p = impl ? impl(&front, hook_names[index]) : NULL;
  return p ? p : real_function(hook_names[index]);
}

#define HDRSHIM_FORWARD(ret, name, params, args)                                   \
  EXPORT ret name params {                                                         \
    static ret(*hdrshim_slot) params;                                              \
    ret(*hdrshim_fn) params = __atomic_load_n(&hdrshim_slot, __ATOMIC_ACQUIRE);    \
    if (!hdrshim_fn) {                                                             \
      hdrshim_fn = (ret(*) params)resolve(HOOK_##name);                            \
      __atomic_store_n(&hdrshim_slot, hdrshim_fn, __ATOMIC_RELEASE);               \
    }                                                                              \
    if (!hdrshim_fn) return (ret)0; /* the process has no such function: nor we */ \
    return hdrshim_fn args;                                                        \
  }
#define HDRSHIM_FORWARD_VOID(name, params, args)                                 \
  EXPORT void name params {                                                      \
    static void(*hdrshim_slot) params;                                           \
    void(*hdrshim_fn) params = __atomic_load_n(&hdrshim_slot, __ATOMIC_ACQUIRE); \
    if (!hdrshim_fn) {                                                           \
      hdrshim_fn = (void(*) params)resolve(HOOK_##name);                         \
      __atomic_store_n(&hdrshim_slot, hdrshim_fn, __ATOMIC_RELEASE);             \
    }                                                                            \
    if (hdrshim_fn) hdrshim_fn args;                                             \
  }
HDRSHIM_HOOKS(HDRSHIM_FORWARD, HDRSHIM_FORWARD_VOID)

static void* const hook_exports[HOOK_COUNT] = {
#define HDRSHIM_ADDRESS(ret, name, params, args) (void*)&name,
#define HDRSHIM_ADDRESS_VOID(name, params, args) (void*)&name,
    HDRSHIM_HOOKS(HDRSHIM_ADDRESS, HDRSHIM_ADDRESS_VOID)};

void hdrshim_find_real_dlsym(void) __attribute__((visibility("hidden")));

/* dlsym with a library handle: programs that dlopen() libGL/libEGL/libOSMesa and look their
 * entry points up (SDL, id Tech 3) get our hook for a hooked name, but only when the library
 * really has that function; its own pointer is kept as the real one. Lookups made by the GL
 * implementation itself are left alone. RTLD_DEFAULT and RTLD_NEXT never come here (see the
 * stub below): they must keep the caller's search order. */
__attribute__((visibility("hidden"))) void* hdrshim_dlsym_handle(void* handle, const char* name,
                                                                 const void* caller) {
  void* p = hdrshim_real_dlsym(handle, name);
  const int i = p ? hook_index(name) : -1;
  if (i < 0 || is_front(p)) return p;
  Dl_info info;
  if (caller && dladdr(caller, &info) && info.dli_fname &&
      (strstr(info.dli_fname, "libGL") || strstr(info.dli_fname, "libEGL") ||
       strstr(info.dli_fname, "libOSMesa") || strstr(info.dli_fname, "mesa") ||
       strstr(info.dli_fname, "libgallium") || strstr(info.dli_fname, "_dri.so")))
    return p;
  void* expected = NULL;
  __atomic_compare_exchange_n(&captured[i], &expected, p, 0, __ATOMIC_RELEASE, __ATOMIC_RELAXED);
  return hook_exports[i];
}

/* dlsym itself is a jump, so that glibc sees the program's return address for RTLD_NEXT and
 * RTLD_DEFAULT (it searches relative to the caller) and the handle path gets the caller. */
#if defined(__x86_64__)
/* The GL libraries' own constructors may call dlsym before ours has run: the stub finds the
 * real one first if need be (keeping the argument registers and the stack alignment). */
__asm__(
    ".text\n"
    ".globl dlsym\n"
    ".type dlsym, @function\n"
    "dlsym:\n"
    "  movq hdrshim_real_dlsym(%rip), %rax\n"
    "  testq %rax, %rax\n"
    "  jnz 2f\n"
    "  pushq %rdi\n"
    "  pushq %rsi\n"
    "  subq $8, %rsp\n"
    "  call hdrshim_find_real_dlsym\n"
    "  addq $8, %rsp\n"
    "  popq %rsi\n"
    "  popq %rdi\n"
    "  movq hdrshim_real_dlsym(%rip), %rax\n"
    "2:\n"
    "  cmpq $-1, %rdi\n"
    "  je 1f\n"
    "  testq %rdi, %rdi\n"
    "  je 1f\n"
    "  movq (%rsp), %rdx\n"
    "  jmp hdrshim_dlsym_handle\n"
    "1:\n"
    "  jmp *%rax\n"
    ".size dlsym, .-dlsym\n");
#elif defined(__i386__)
/* The same on 32-bit x86, where the arguments are on the stack: the handle path jumps into a C
 * function that then sees the program's return address as its own. The real dlsym's pointer is
 * read through the GOT register (PIC without a thunk: call, pop). */
__attribute__((visibility("hidden"), used, noinline)) void* hdrshim_dlsym_jumped(void* handle,
                                                                                 const char* name) {
  return hdrshim_dlsym_handle(handle, name, __builtin_return_address(0));
}
__asm__(
    ".text\n"
    ".globl dlsym\n"
    ".type dlsym, @function\n"
    "dlsym:\n"
    "  call 0f\n"
    "0:\n"
    "  popl %ecx\n"
    "  addl $_GLOBAL_OFFSET_TABLE_+[.-0b], %ecx\n"
    "  movl hdrshim_real_dlsym@GOTOFF(%ecx), %eax\n"
    "  testl %eax, %eax\n"
    "  jnz 2f\n"
    "  pushl %ecx\n"
    "  subl $8, %esp\n" /* 16-byte alignment at the call */
    "  call hdrshim_find_real_dlsym\n"
    "  addl $8, %esp\n"
    "  popl %ecx\n"
    "  movl hdrshim_real_dlsym@GOTOFF(%ecx), %eax\n"
    "2:\n"
    "  movl 4(%esp), %edx\n"
    "  cmpl $-1, %edx\n"
    "  je 1f\n"
    "  testl %edx, %edx\n"
    "  je 1f\n"
    "  jmp hdrshim_dlsym_jumped\n"
    "1:\n"
    "  jmp *%eax\n"
    ".size dlsym, .-dlsym\n");
#else
/* Elsewhere a C tail call; RTLD_NEXT from the program then searches after the front library,
 * which is where the program's own next definition is anyway (the front is preloaded first). */
EXPORT void* dlsym(void* handle, const char* name) {
  if (!hdrshim_real_dlsym) hdrshim_find_real_dlsym();
  if (handle == RTLD_NEXT || handle == RTLD_DEFAULT) return hdrshim_real_dlsym(handle, name);
  return hdrshim_dlsym_handle(handle, name, __builtin_return_address(0));
}
#endif

__attribute__((constructor, visibility("hidden"))) void hdrshim_find_real_dlsym(void) {
  static const char* const versions[] = {"GLIBC_2.34", "GLIBC_2.2.5", "GLIBC_2.17", "GLIBC_2.0"};
  for (size_t i = 0; i < sizeof versions / sizeof versions[0] && !hdrshim_real_dlsym; ++i)
    hdrshim_real_dlsym = (void* (*)(void*, const char*))dlvsym(RTLD_NEXT, "dlsym", versions[i]);
}
