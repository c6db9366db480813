/*
 * fja_compiler.h - the few compiler attributes the firmware uses, defined once.
 *
 * FJA_MEASURED marks a function that the cost report (tools/pil/cost_report.py)
 * times as a whole through the linker's --wrap: the cross build links with
 * link-time optimisation, which would otherwise inline it into its caller
 * (or clone it) and leave nothing to wrap.  Its own callees are still inlined
 * into it; the one call per tick it keeps costs a handful of instructions.
 *
 * FJA_NOINLINE keeps a function with a large stack frame out of its
 * caller, so that the frames of phases that never nest (the boot's
 * parameter load, the application's init and a parameter save, all under
 * main) are not added up in main's frame.
 */
#ifndef FJA_COMPILER_H
#define FJA_COMPILER_H

#if defined(__GNUC__) && !defined(__clang__)
#define FJA_MEASURED __attribute__((noipa))
#elif defined(__GNUC__)
#define FJA_MEASURED __attribute__((noinline))
#else
#define FJA_MEASURED
#endif

#if defined(__GNUC__)
#define FJA_NOINLINE __attribute__((noinline))
#else
#define FJA_NOINLINE
#endif

#endif /* FJA_COMPILER_H */
