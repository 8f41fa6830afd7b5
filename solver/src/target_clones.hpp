// Instruction-set clones of a hot loop, chosen once at load time by the CPU (GCC's
// target_clones: an ifunc resolver). A portable build thus runs AVX-512 or AVX2 code where the
// CPU has it. The solver is compiled with -ffp-contract=off (solver/CMakeLists.txt): no clone
// fuses a multiply and an add, so every clone computes the same IEEE operations and gives the
// portable build's bits. Put the attribute on the function that holds the loop: a function that
// an OpenMP loop outlines is not cloned, so the loop calls a cloned block function.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(FLUIDBED_NO_TARGET_CLONES)
#define FLUIDBED_HAVE_CLONES 1
#define FLUIDBED_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define FLUIDBED_HAVE_CLONES 0
#define FLUIDBED_CLONES
#endif
