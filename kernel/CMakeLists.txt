# The safety kernel: standard library only, no exceptions, no RTTI, no heap after init,
# warnings as errors, -ffp-contract=off (cmake/MerFlags.cmake: mer_kernel_flags).
set(MER_KERNEL_SOURCES src/params.cpp src/gate.cpp src/kernel.cpp)

# MER_MUTATION_BUILD (tests/mutation only): the kernel becomes a shared library, and each seeded
# mutant of tests/mutation/mutants.txt is built as a drop-in replacement of it in
# mutants/<k>/libmer_kernel.so, so every check is compiled once and run against each mutant
# through LD_LIBRARY_PATH. Inline functions stay hidden so a check's own copy of a header
# function can never stand in for the mutant's.
option(MER_MUTATION_BUILD "Shared kernel plus one drop-in shared library per seeded mutant" OFF)

function(mer_kernel_library name)
  if(MER_MUTATION_BUILD)
    add_library(${name} SHARED ${MER_KERNEL_SOURCES})
    target_compile_options(${name} PRIVATE -fvisibility-inlines-hidden)
  else()
    add_library(${name} STATIC ${MER_KERNEL_SOURCES})
  endif()
  target_include_directories(${name} PUBLIC include)
  target_compile_features(${name} PUBLIC cxx_std_20)
  mer_kernel_flags(${name})
endfunction()

mer_kernel_library(mer_kernel)

if(MER_MUTATION_BUILD)
  file(STRINGS "${PROJECT_SOURCE_DIR}/tests/mutation/mutants.txt" _mutants REGEX "^[0-9]+ \\|")
  set(MER_KERNEL_MUTANTS "")
  foreach(_line IN LISTS _mutants)
    string(REGEX REPLACE "^([0-9]+) .*" "\\1" _k "${_line}")
    mer_kernel_library(mer_kernel_m${_k})
    target_compile_definitions(mer_kernel_m${_k} PRIVATE MER_KERNEL_MUTANT=${_k})
    set_target_properties(mer_kernel_m${_k} PROPERTIES
      OUTPUT_NAME mer_kernel
      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/mutants/${_k}")
    list(APPEND MER_KERNEL_MUTANTS ${_k})
  endforeach()
  set(MER_KERNEL_MUTANTS "${MER_KERNEL_MUTANTS}" PARENT_SCOPE)
endif()
