// SPDX-License-Identifier: Apache-2.0
/*
 * fja_compiler.h - the few compiler attributes the firmware uses, defined once.
 *
 * FJA_NOINLINE keeps a function with a large stack frame out of its
 * caller, so that the frames of phases that never nest (the boot's
 * parameter load, the application's init and a parameter save, all under
 * main) are not added up in main's frame.
 */
#ifndef FJA_COMPILER_H
#define FJA_COMPILER_H

#if defined(__GNUC__)
#define FJA_NOINLINE __attribute__((noinline))
#else
#define FJA_NOINLINE
#endif

#endif /* FJA_COMPILER_H */
