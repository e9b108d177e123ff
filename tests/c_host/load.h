/* Loading an FMU's shared library on Linux (dlopen) and Windows (LoadLibrary), so that the C
 * hosts build natively, with mingw (run under wine) and for aarch64 (run under qemu). */
#ifndef C_HOST_LOAD_H
#define C_HOST_LOAD_H

#include <stdint.h>
#include <stdio.h>

#ifdef _WIN32
#include <windows.h>
static void *lib_open(const char *path) { return (void *)LoadLibraryA(path); }
static void *lib_sym(void *lib, const char *name) {
    return (void *)(uintptr_t)GetProcAddress((HMODULE)lib, name);
}
static const char *lib_error(void) {
    static char buf[64];
    snprintf(buf, sizeof buf, "LoadLibrary failed: error %lu", (unsigned long)GetLastError());
    return buf;
}
static void lib_close(void *lib) { FreeLibrary((HMODULE)lib); }
#else
#include <dlfcn.h>
static void *lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(void *lib, const char *name) { return dlsym(lib, name); }
static const char *lib_error(void) { return dlerror(); }
static void lib_close(void *lib) { dlclose(lib); }
#endif

#endif
