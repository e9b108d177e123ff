/* Test-only stand-in for Windows' bcryptprimitives.dll, which wine 8.0 lacks: Rust's standard
 * library (in the FMUs' DLLs) imports ProcessPrng from it, so without it the DLL does not load
 * under wine. This forwards ProcessPrng to advapi32's RtlGenRandom (SystemFunction036), which
 * wine has. It lies beside the test hosts only; the FMUs never carry it (Windows 10 and later
 * have the real DLL). Built by tests/test_platforms.py with x86_64-w64-mingw32-gcc. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
