#!/usr/bin/env bash
# object_check.sh [--self-test] NM LIBRARY — checks the kernel's object code (the static library
# the linker would use) for what DESIGN.md rules out. Mechanical, so it also covers what the
# compiler generated behind the source's back (a hidden allocation, an exception path, RTTI).
#
#   1. deny-list, over every symbol (defined or referenced, demangled with nm -C):
#        heap        operator new/delete, malloc, calloc, realloc, free, aligned_alloc, ...
#        exceptions  __cxa_throw, __cxa_allocate_exception, __cxa_begin_catch, __cxa_end_catch,
#                    __cxa_rethrow, _Unwind_*, __gxx_personality_v0, std::__throw_*, std::terminate
#        abort       abort, exit, _exit, _Exit, quick_exit, __assert_fail (a kernel assertion must
#                    return a typed fault, never stop the flight software)
#        rtti        typeinfo / typeinfo name / vtable / VTT for ... (no RTTI, no virtual)
#        io          printf family, puts, fwrite, fopen, read, write, std::cout / ostream (pure)
#        clock       clock_gettime, gettimeofday, time, clock, std::chrono (time arrives in events)
#        statics     __cxa_guard_acquire/release, __cxa_atexit, __tls_get_addr, pthread_* (no
#                    hidden mutable statics, no threads)
#        setjmp      setjmp, longjmp and their variants
#   2. allow-list, over the undefined symbols: each must be a libm function, memcpy / memmove /
#      memset / memcmp, a sanitizer or coverage runtime hook (in an instrumented build), or a symbol
#      the library defines itself. Anything else fails: review it, then extend ALLOWED below.
#   3. no recursion across translation units: the "object A calls a kernel function defined in
#      object B" graph must be acyclic (tsort). Recursion inside one translation unit is
#      clang-tidy's misc-no-recursion (kernel/.clang-tidy).
# Prints the undefined symbols it found. --self-test: runs on a library built to break every
# rule (tests/analysis/fixtures/object/) and fails unless every deny rule, the allow-list and
# the cycle check all fire.
set -euo pipefail

self_test=0
if [ "${1:-}" = "--self-test" ]; then
  self_test=1
  shift
fi
[ $# -eq 2 ] || { echo "usage: $0 [--self-test] NM LIBRARY" >&2; exit 2; }
nm=$1
lib=$2
[ -f "$lib" ] || { echo "object_check: no library $lib (build it first)" >&2; exit 1; }

deny_rules=(
  "heap|^operator (new|delete)|^(malloc|calloc|realloc|reallocarray|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc)$"
  "exceptions|^__cxa_(throw|allocate_exception|free_exception|begin_catch|end_catch|rethrow|call_unexpected)$|^_Unwind_|^__gxx_personality_v0$|^std::__throw_|^std::terminate"
  "abort|^(abort|exit|_exit|_Exit|quick_exit|__assert_fail|__assert_perror_fail|__assert)$"
  "rtti|^(typeinfo|typeinfo name|vtable|VTT|construction vtable) for |^__cxa_(pure|deleted)_virtual$|^__dynamic_cast$"
  "io|^(printf|fprintf|sprintf|snprintf|vprintf|vfprintf|puts|fputs|putchar|fputc|fwrite|fread|fopen|fclose|fflush|read|write|open|close|perror|__printf_chk|__fprintf_chk|__sprintf_chk|__snprintf_chk)$|^std::(cout|cerr|clog|basic_ostream|basic_istream|ios_base)"
  "clock|^(clock_gettime|gettimeofday|time|clock|localtime|gmtime|localtime_r|gmtime_r)$|^std::chrono::"
  "statics|^__cxa_(guard_acquire|guard_release|guard_abort|atexit|thread_atexit)$|^__tls_get_addr$|^pthread_"
  "setjmp|^(setjmp|_setjmp|__sigsetjmp|sigsetjmp|longjmp|_longjmp|siglongjmp|__longjmp_chk)$"
)
# Undefined symbols the kernel may reference.
ALLOWED='^(sin|cos|tan|sincos|asin|acos|atan|atan2|sinh|cosh|tanh|sqrt|cbrt|hypot|floor|ceil|round|lround|llround|trunc|nearbyint|rint|fmod|remainder|remquo|exp|exp2|expm1|log|log2|log10|log1p|pow|fabs|copysign|nextafter|nexttoward|fmin|fmax|fdim|fma|frexp|ldexp|modf|scalbn|ilogb|logb)f?$|^(memcpy|memmove|memset|memcmp)$|^_GLOBAL_OFFSET_TABLE_$|^__(asan|ubsan|sanitizer|sancov|lsan|msan|tsan)_|^__sanitizer_cov_'

all=$("$nm" -C "$lib" 2>/dev/null | awk 'NF >= 2 && $0 !~ /:$/ { sub(/^[0-9a-fA-F]* *[A-Za-z] /, ""); sub(/^ *[A-Za-z] /, ""); print }' | sort -u)
undefined=$("$nm" -C -u "$lib" 2>/dev/null | awk 'NF >= 2 && $0 !~ /:$/ { sub(/^ *U /, ""); print }' | sort -u)
defined=$("$nm" -C --defined-only "$lib" 2>/dev/null | awk 'NF >= 3 && $0 !~ /:$/ { sub(/^[0-9a-fA-F]+ [A-Za-z] /, ""); print }' | sort -u)

fired=()
bad=0
echo "object_check: $lib"
for rule in "${deny_rules[@]}"; do
  name=${rule%%|*}
  re=${rule#*|}
  hits=$(printf '%s\n' "$all" | grep -E -- "$re" || true)
  if [ -n "$hits" ]; then
    fired+=("$name")
    bad=$((bad + $(printf '%s\n' "$hits" | wc -l)))
    [ "$self_test" = 1 ] || printf '%s\n' "$hits" | sed "s/^/  FORBIDDEN [$name] /"
  fi
done

echo "  undefined symbols referenced:"
unexpected=0
while IFS= read -r u; do
  [ -n "$u" ] || continue
  if printf '%s\n' "$defined" | grep -qxF -- "$u"; then
    note="(defined in the library)"
  elif printf '%s\n' "$u" | grep -qE -- "$ALLOWED"; then
    note="(allowed)"
  else
    note="(NOT ALLOWED)"
    unexpected=$((unexpected + 1))
  fi
  [ "$self_test" = 1 ] || printf '    %-70s %s\n' "$u" "$note"
done <<< "$undefined"
[ "$unexpected" -eq 0 ] || fired+=("allow-list")

# Cross-TU call graph over mangled names (no spaces): member -> member that defines the callee.
graph=$("$nm" -A "$lib" 2>/dev/null | awk '
  { n = split($0, parts, ":"); member = parts[2]; rest = $NF; type = $(NF - 1) }
  type == "U" && rest ~ /^_ZN3mer6kernel/ { use[member, rest] = 1; users[rest] = users[rest] " " member }
  type ~ /^[TW]$/ && rest ~ /^_ZN3mer6kernel/ { def[rest] = member }
  END {
    for (sym in users) {
      if (!(sym in def)) continue
      m = split(users[sym], who, " ")
      for (i = 1; i <= m; i++) if (who[i] != def[sym]) print who[i], def[sym]
    }
  }' | sort -u)
cycle=0
if [ -n "$graph" ]; then
  echo "  calls between translation units:"
  printf '%s\n' "$graph" | awk '{ print "    " $1 " -> " $2 }'
  if ! printf '%s\n' "$graph" | tsort > /dev/null 2>&1; then
    cycle=1
    fired+=("cycle")
    [ "$self_test" = 1 ] || echo "  FORBIDDEN [recursion] the calls between translation units form a cycle"
  fi
fi

if [ "$self_test" = 1 ]; then
  want="heap exceptions abort rtti io clock statics setjmp allow-list cycle"
  missed=""
  for w in $want; do
    [[ " ${fired[*]} " == *" $w "* ]] || missed="$missed $w"
  done
  if [ -n "$missed" ]; then
    echo "object_check self-test: FAILED, these checks did not fire on the fixture:$missed"
    exit 1
  fi
  echo "object_check self-test: every check fired (${fired[*]})"
  exit 0
fi
echo "object_check: $bad forbidden symbol(s), $unexpected undefined symbol(s) outside the allow-list, cross-TU cycle: $cycle"
[ "$bad" -eq 0 ] && [ "$unexpected" -eq 0 ] && [ "$cycle" -eq 0 ]
