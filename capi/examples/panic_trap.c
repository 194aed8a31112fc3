/*
 * The panic handler of libgrasp_capi.a calls gk_reachable_panic, defined
 * nowhere in the library, so that a reachable panic fails to link. One
 * kernel function (Grasp::system_into, the G and J of a grasp given by its
 * geometry) still keeps two nalgebra panic branches the optimiser cannot
 * remove in the C library's call context (they cannot fire: both check a
 * 3x3 matrix's column count). Until the kernel removes them, the examples
 * link this trap, and scripts/capi.sh instead checks that no OTHER function
 * of the whole-program-optimised library can reach a panic.
 */
#include <stdlib.h>

void gk_reachable_panic(void);

void gk_reachable_panic(void) { abort(); }
