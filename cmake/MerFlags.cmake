# MerFlags.cmake — the project's warning and code-generation flags, as two functions.
#
#   mer_strict_flags(<target>)  every target of ours: warnings as errors, no FMA contraction.
#   mer_kernel_flags(<target>)  kernel/ only: strict, plus the kernel's subset (no exceptions,
#                               no RTTI, every enumerator handled in every switch).
#
# Both are PRIVATE: they govern how our code is compiled, never what a consumer must use.
# -ffp-contract=off is not optional: the Z3 proofs of the guard arithmetic assume IEEE-754
# binary64 with round-to-nearest and no fused multiply-add, so the flight build must not contract
# a*b+c either. For the same reason nothing here ever adds -ffast-math or -march=native.
# Works with g++ 12 and clang++ 14. Third-party headers arrive through imported targets, whose
# include directories CMake marks SYSTEM, so these warnings apply to our code alone.
include_guard(GLOBAL)

set(MER_STRICT_FLAGS
  -Wall
  -Wextra
  -Wpedantic
  -Wconversion
  -Wsign-conversion
  -Wshadow
  -Wdouble-promotion
  -Wcast-qual
  -Wimplicit-fallthrough
  -Wundef
  -Werror
  -ffp-contract=off)

# -Wswitch-enum: a switch over a closed enum lists every enumerator and has no default (STYLE.md),
# so a new fault type or state cannot be silently unhandled. No -Wfloat-equal: the kernel compares
# with 0.0 on purpose (exact sentinel values, sign tests).
set(MER_KERNEL_FLAGS
  -fno-exceptions
  -fno-rtti
  -Wswitch
  -Wswitch-enum)

function(mer_strict_flags target)
  target_compile_options(${target} PRIVATE ${MER_STRICT_FLAGS})
endfunction()

function(mer_kernel_flags target)
  mer_strict_flags(${target})
  target_compile_options(${target} PRIVATE ${MER_KERNEL_FLAGS})
endfunction()
