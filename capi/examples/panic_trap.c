/*
 * The panic handler of libgrasp_capi.a calls gk_reachable_panic, defined
 * nowhere in the library. scripts/capi.sh proves that no function of the
 * library (the kernel and the C API, merged into one LTO module) calls a
 * panicking function of core. The archive still carries core's precompiled
 * object, whose own panic_fmt keeps a reference to the handler alive in a
 * plain `gcc ... libgrasp_capi.a` link, so the examples link this trap: it
 * is never called (the check above), and aborts if it ever were.
 */
#include <stdlib.h>

void gk_reachable_panic(void);

void gk_reachable_panic(void) { abort(); }
