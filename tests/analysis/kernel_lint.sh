#!/usr/bin/env bash
# kernel_lint.sh [--self-test] DIR... — the kernel's coding rules that a pattern can check
# (JPL D-60411 / Power of Ten, DESIGN.md "Bounded"), over every .hpp/.cpp under DIR, with comments
# and string/character literals blanked out first (line numbers are kept). Exit 1 on any finding.
#
#   tests/analysis/kernel_lint.sh kernel                          the ctest analysis_kernel_lint
#   tests/analysis/kernel_lint.sh --self-test tests/analysis/fixtures/lint
#         every rule must fire at least once on the fixture (the lint has teeth); exit 1 otherwise
#
# Rules (name: what is rejected):
#   goto            goto                                       P10 1, JPL 11
#   setjmp          setjmp / longjmp / sigsetjmp / siglongjmp  P10 1, JPL 11
#   infinite-loop   while (true), while (1), for (;;)          P10 2, JPL 3
#   while-loop      any while or do loop: kernel loops are `for` over a constexpr bound or a
#                   fixed-capacity container                   P10 2, JPL 3
#   heap            new, delete (other than `= delete`), malloc/calloc/realloc/free
#                                                              P10 3, JPL 5
#   heap-type       std::vector, string, map, set, list, deque, function, unique_ptr, shared_ptr,
#                   make_unique, make_shared, any, streams     P10 3 (no heap, no I/O)
#   exceptions      throw, try, catch                          DESIGN.md (no exceptions)
#   rtti            dynamic_cast, typeid                       built with -fno-rtti
#   virtual         virtual                                    no dynamic dispatch in the decision path
#   std-function    std::function                              (type-erased, may allocate)
#   preprocessor    #undef, ## token pasting, asm              JPL 20-22
#   threads         thread_local, std::thread/mutex/atomic/condition_variable/async
#                                                              DESIGN.md (no threads)
#   include         #include of anything but a C++ standard library header or a header of kernel/
#                                                              DESIGN.md (standard library only)
set -euo pipefail

self_test=0
if [ "${1:-}" = "--self-test" ]; then
  self_test=1
  shift
fi
[ $# -ge 1 ] || { echo "usage: $0 [--self-test] DIR..." >&2; exit 2; }

# The C++20 standard library headers (ISO/IEC 14882:2020 [headers] tables 21-24), C++ forms only.
std_headers=" algorithm any array atomic barrier bit bitset charconv chrono codecvt compare complex
concepts condition_variable coroutine deque exception execution filesystem format forward_list
fstream functional future initializer_list iomanip ios iosfwd iostream istream iterator latch
limits list locale map memory memory_resource mutex new numbers numeric optional ostream queue
random ranges ratio regex scoped_allocator semaphore set shared_mutex source_location span
sstream stack stdexcept stop_token streambuf string string_view strstream syncstream
system_error thread tuple type_traits typeindex typeinfo unordered_map unordered_set utility
valarray variant vector version cassert cctype cerrno cfenv cfloat cinttypes climits clocale
cmath csetjmp csignal cstdarg cstddef cstdint cstdio cstdlib cstring ctime cuchar cwchar cwctype "
std_headers=" $(echo $std_headers) "  # one line, single spaces

# Blanks comments, string literals and character literals, keeping every line (and so the line
# numbers). Knows digit separators (88'775'244) and escapes; the kernel has no raw strings.
strip() {
  awk '
  BEGIN { in_block = 0 }
  {
    line = $0; out = ""; n = length(line); i = 1
    while (i <= n) {
      c = substr(line, i, 1); d = substr(line, i, 2)
      if (in_block) {
        if (d == "*/") { in_block = 0; out = out "  "; i += 2 } else { out = out " "; i++ }
        continue
      }
      if (d == "//") break
      if (d == "/*") { in_block = 1; out = out "  "; i += 2; continue }
      if (c == "\"" || (c == "\047" && !(i > 1 && substr(line, i - 1, 1) ~ /[0-9A-Fa-f]/))) {
        q = c; out = out q; i++
        while (i <= n) {
          e = substr(line, i, 1)
          if (e == "\\") { out = out "  "; i += 2; continue }
          if (e == q) { out = out q; i++; break }
          out = out " "; i++
        }
        continue
      }
      out = out c; i++
    }
    print out
  }' "$1"
}

declare -A hits=()
findings=0
report() {  # rule file line text
  hits[$1]=$(( ${hits[$1]:-0} + 1 ))
  findings=$((findings + 1))
  [ "$self_test" = 1 ] || printf '%s:%s: [%s] %s\n' "$2" "$3" "$1" "$(echo "$4" | sed 's/^ *//')"
}

check() {  # rule ERE [exclude-ERE]
  local rule=$1 re=$2 ex=${3:-} f=$4 s=$5
  while IFS= read -r m; do
    local ln=${m%%:*} text=${m#*:}
    if [ -n "$ex" ] && echo "$text" | grep -qE -- "$ex"; then continue; fi
    report "$rule" "$f" "$ln" "$text"
  done < <(grep -nE -- "$re" "$s" || true)
}

files=()
for dir in "$@"; do
  while IFS= read -r f; do files+=("$f"); done < <(find "$dir" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) | sort)
done
[ ${#files[@]} -gt 0 ] || { echo "kernel_lint: no sources under $*" >&2; exit 1; }

tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
for f in "${files[@]}"; do
  strip "$f" > "$tmp"
  check goto           '\bgoto\b'                                              '' "$f" "$tmp"
  check setjmp         '\b(setjmp|longjmp|sigsetjmp|siglongjmp|_setjmp|_longjmp)\b' '' "$f" "$tmp"
  check infinite-loop  '\bwhile[[:space:]]*\([[:space:]]*(true|1)[[:space:]]*\)|\bfor[[:space:]]*\([[:space:]]*;[[:space:]]*;[[:space:]]*\)' '' "$f" "$tmp"
  check while-loop     '\bwhile\b|\bdo[[:space:]]*(\{|$)'                     '' "$f" "$tmp"
  check heap           '\bnew\b|\bdelete\b|\b(malloc|calloc|realloc|free|aligned_alloc)[[:space:]]*\(' '=[[:space:]]*delete\b[^a-zA-Z_]*$' "$f" "$tmp"
  check heap-type      'std::(vector|string|basic_string|wstring|map|multimap|unordered_map|set|multiset|unordered_set|list|forward_list|deque|queue|stack|priority_queue|unique_ptr|shared_ptr|weak_ptr|make_unique|make_shared|any|stringstream|ostringstream|istringstream|ostream|istream|cout|cerr|clog|printf|fprintf)\b' '' "$f" "$tmp"
  check exceptions     '\b(throw|try|catch)\b'                                 '' "$f" "$tmp"
  check rtti           '\b(dynamic_cast|typeid)\b'                             '' "$f" "$tmp"
  check virtual        '\bvirtual\b'                                           '' "$f" "$tmp"
  check std-function   'std::function\b'                                       '' "$f" "$tmp"
  check preprocessor   '^[[:space:]]*#[[:space:]]*undef\b|##|\b(asm|__asm__)\b' '' "$f" "$tmp"
  check threads        '\bthread_local\b|std::(thread|jthread|mutex|recursive_mutex|shared_mutex|atomic|condition_variable|async|future|promise)\b' '' "$f" "$tmp"
  # Includes: read from the original file (the stripper blanks the quoted name).
  while IFS= read -r m; do
    ln=${m%%:*}
    text=${m#*:}
    if [[ $text =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\<([^>]+)\> ]]; then
      h=${BASH_REMATCH[1]}
      [[ $std_headers == *" $h "* ]] || report include "$f" "$ln" "$text (not a C++ standard library header)"
    elif [[ $text =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([^\"]+)\" ]]; then
      h=${BASH_REMATCH[1]}
      ok=0
      for root in "$@"; do
        if [ -f "$root/include/$h" ] || [ -f "$(dirname "$f")/$h" ]; then ok=1; fi
      done
      [ "$ok" = 1 ] || report include "$f" "$ln" "$text (not a header of ${*})"
    else
      report include "$f" "$ln" "$text (unrecognised #include)"
    fi
  done < <(grep -nE '^[[:space:]]*#[[:space:]]*include' "$f" || true)
done

rules="goto setjmp infinite-loop while-loop heap heap-type exceptions rtti virtual std-function preprocessor threads include"
if [ "$self_test" = 1 ]; then
  missed=""
  for r in $rules; do
    printf '  %-14s %s hit(s)\n' "$r" "${hits[$r]:-0}"
    [ "${hits[$r]:-0}" -gt 0 ] || missed="$missed $r"
  done
  if [ -n "$missed" ]; then
    echo "kernel_lint self-test: FAILED, these rules found nothing in the fixture:$missed"
    exit 1
  fi
  echo "kernel_lint self-test: every rule fired ($findings findings in ${#files[@]} fixture files)"
  exit 0
fi
echo "kernel_lint: ${#files[@]} files, $findings finding(s)"
[ "$findings" -eq 0 ]
