// llvmcount: counts the LLVM modules a process creates. Mesa's llvmpipe and lavapipe
// compile one module per shader (and per shader variant), so the count tells whether a
// render compiles shaders while it runs instead of once at the start. This is how the
// Vulkan leak of docs/performance.md was found.
//
//   gcc -shared -fPIC -O2 -o /tmp/llvmcount.so tools/llvmcount.c -ldl
//   LD_PRELOAD=/tmp/llvmcount.so footlight render scripts/bench_scene.rhai --backend vulkan -q
//   -> "[llvm] 3 modules created" at exit; LLVMCOUNT_VERBOSE=1 prints each with the RSS.
//
// It interposes LLVMModuleCreateWithNameInContext, which gallivm calls once per module.
// The driver loads libLLVM privately (RTLD_LOCAL), so the real function is looked up in
// that library by name when RTLD_NEXT does not find it.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *(*create_fn)(const char *, void *);
static long count;

static create_fn real_create(void) {
    create_fn real = (create_fn)dlsym(RTLD_NEXT, "LLVMModuleCreateWithNameInContext");
    const char *names[] = {"libLLVM-15.so.1", "libLLVM-14.so.1", "libLLVM.so", NULL};
    for (int i = 0; !real && names[i]; i++) {
        void *lib = dlopen(names[i], RTLD_NOW | RTLD_NOLOAD);
        if (lib) real = (create_fn)dlsym(lib, "LLVMModuleCreateWithNameInContext");
    }
    return real;
}

void *LLVMModuleCreateWithNameInContext(const char *name, void *context) {
    static create_fn real;
    if (!real) real = real_create();
    if (!real) {
        fprintf(stderr, "[llvm] cannot find the real LLVMModuleCreateWithNameInContext\n");
        abort();
    }
    count++;
    if (getenv("LLVMCOUNT_VERBOSE")) {
        long pages = 0, rss = 0;
        FILE *statm = fopen("/proc/self/statm", "r");
        if (statm) {
            if (fscanf(statm, "%ld %ld", &pages, &rss) != 2) rss = 0;
            fclose(statm);
        }
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        fprintf(stderr, "[llvm] module %ld '%s', RSS %ld MB, t %.3f s\n", count, name,
                rss * 4096 / 1000000, now.tv_sec + now.tv_nsec * 1e-9);
    }
    return real(name, context);
}

__attribute__((destructor)) static void report(void) {
    fprintf(stderr, "[llvm] %ld modules created\n", count);
}
