// input_error.hpp — what is wrong with a file a user gave (a scenario today), as a value: a closed
// kind that programs and tests match on, and the file, 1-based line, key path and one-line
// message a person reads. SPEC.md: bad input is exit 2 with a message naming file, line and
// problem.
//
//   auto s = mer::sim::load_scenario("s.yaml");
//   if (!s && s.error().kind == mer::sim::InputErrorKind::unknown_key) { ... }
//   std::cerr << s.error().text() << "\n";   // "s.yaml:7: sequence[1].radius: unknown key for ARC ..."
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace mer::sim {

enum class InputErrorKind : std::uint8_t {
  unreadable,         // the file cannot be opened or read, or is a directory
  too_large,          // larger than a scenario can be
  not_text,           // a NUL byte, a control character or invalid UTF-8
  empty,              // no YAML document at all
  yaml_syntax,        // YAML that does not parse (the line is yaml-cpp's)
  several_documents,  // more than one YAML document
  unknown_key,        // a key the schema does not have at this place
  duplicate_key,      // the same key twice in one mapping
  missing_key,        // a required key (or both of two alternatives) absent
  empty_value,        // a key or list item without a value, or a list that must not be empty
  wrong_type,         // a mapping, list, number, integer, string, boolean or time of the wrong kind
  non_finite,         // NaN or an infinity where a finite number is required
  out_of_range,       // a number outside its documented range
  unknown_name,       // a name outside its closed set (command, mode, fault kind, motor, ...)
  not_allowed,        // a known name or key this place refuses (a mode for this command, ...)
  conflicting_keys,   // two keys of which at most one may be given
  inconsistent,       // values that contradict each other (a TOD limit before the start, ...)
  too_deep,           // lists or mappings nested deeper than the YAML reader goes
};
inline constexpr std::size_t kInputErrorKindCount = 18;

[[nodiscard]] constexpr std::string_view name(InputErrorKind k) noexcept {
  switch (k) {
    case InputErrorKind::unreadable: return "unreadable";
    case InputErrorKind::too_large: return "too_large";
    case InputErrorKind::not_text: return "not_text";
    case InputErrorKind::empty: return "empty";
    case InputErrorKind::yaml_syntax: return "yaml_syntax";
    case InputErrorKind::several_documents: return "several_documents";
    case InputErrorKind::unknown_key: return "unknown_key";
    case InputErrorKind::duplicate_key: return "duplicate_key";
    case InputErrorKind::missing_key: return "missing_key";
    case InputErrorKind::empty_value: return "empty_value";
    case InputErrorKind::wrong_type: return "wrong_type";
    case InputErrorKind::non_finite: return "non_finite";
    case InputErrorKind::out_of_range: return "out_of_range";
    case InputErrorKind::unknown_name: return "unknown_name";
    case InputErrorKind::not_allowed: return "not_allowed";
    case InputErrorKind::conflicting_keys: return "conflicting_keys";
    case InputErrorKind::inconsistent: return "inconsistent";
    case InputErrorKind::too_deep: return "too_deep";
  }
  return "?";
}

struct InputError {
  InputErrorKind kind = InputErrorKind::unreadable;
  std::string file;
  int line = 0;         // 1-based; 0 when the problem is the file as a whole
  std::string key;      // the key path, as in `sequence[2].radius_m` (list indices 0-based);
                        // empty when the problem is not at a key
  std::string message;  // one line; starts with the key path when there is one

  // "file:line: message" (or "file: message" when line == 0).
  [[nodiscard]] std::string text() const {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
  }
};

}  // namespace mer::sim
