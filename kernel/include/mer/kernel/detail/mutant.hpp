// mer/kernel/detail/mutant.hpp — seeded-mutant selection for the `mutation` check.
//
// The flight build defines nothing and gets MER_KERNEL_MUTANT 0: every MER_MUTANT(k) is false
// and the preprocessor removes the mutated code entirely. tests/mutation/ builds the kernel once
// per mutant with -DMER_KERNEL_MUTANT=k and runs the checks against each; every mutant must be
// killed. The catalogue (number, kind of bug, where) is tests/mutation/mutants.txt.
#pragma once

#ifndef MER_KERNEL_MUTANT
#define MER_KERNEL_MUTANT 0
#endif

#define MER_MUTANT(k) (MER_KERNEL_MUTANT == (k))
