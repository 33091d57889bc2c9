// strict_yaml.hpp — a strict reader over yaml-cpp, apart from any schema: the file checked as text
// (size, NUL and control bytes, UTF-8), YAML syntax with yaml-cpp's line, one document, then typed
// accessors that refuse what they do not expect — unknown and duplicate keys, empty values, wrong
// types, NaN/inf, out-of-range numbers — each failure an InputError with its kind, 1-based line,
// key path and a one-line message. Nothing is clamped or defaulted here: an absent optional key is
// std::nullopt and the schema decides.
//
// Internal to the sim libraries (yaml-cpp stays behind this adapter; public headers speak
// InputError only). A schema is a function of the root Value; a failure anywhere in it unwinds to
// read_document() through a private exception and comes back as a value:
//
//   auto r = mer::sim::yaml::read_document<Thing>(text, "t.yaml", [](const yaml::Value& root) {
//     const yaml::Mapping m = root.mapping();
//     m.allow({"name", "size_m"});
//     Thing t;
//     t.name = m.require("name").string();
//     t.size = m.require("size_m").numbers<2>("[x, y] in metres");
//     return t;
//   });
//
// Key paths: `a.b`, `list[3].key` (indices 0-based); messages read "<path>: <problem>".
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <tl/expected.hpp>

#include "mer/sim/input_error.hpp"

namespace mer::sim::yaml {

// Files larger than this are refused before parsing (scenarios are small; a bigger file would only
// cost memory).
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;

// ---- message pieces --------------------------------------------------------------------------

// Shortest round-trip text of a number ("2", "0.5", "1e+300").
[[nodiscard]] std::string format_number(double value);
// A scalar as it may appear in a one-line message: quoted, control bytes escaped, long text cut.
[[nodiscard]] std::string excerpt(std::string_view text);
// "a, b, c".
[[nodiscard]] std::string join(std::span<const std::string_view> names);
[[nodiscard]] std::string join(std::initializer_list<std::string_view> names);

// The failure that unwinds a schema to read_document(); never leaves the sim libraries.
struct Failure {
  InputErrorKind kind = InputErrorKind::wrong_type;
  int line = 0;
  std::string key;
  std::string message;
};

class Mapping;

// One node of the document and where it is: its key path and line.
class Value {
 public:
  Value(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

  [[nodiscard]] int line() const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }
  // "the quoted string '2'", "a list", "a mapping", "nothing (null)", "'text'".
  [[nodiscard]] std::string describe() const;

  // Ends the schema with an error at this node: "<path>: <what>".
  [[noreturn]] void fail(InputErrorKind kind, const std::string& what) const;

  [[nodiscard]] bool is_scalar() const { return node_.IsScalar(); }
  [[nodiscard]] const std::string& scalar() const { return node_.Scalar(); }

  // Numbers: plain (unquoted) scalars only. number() also takes .nan/.inf; the others refuse them.
  [[nodiscard]] double number() const;
  [[nodiscard]] double finite() const;
  [[nodiscard]] double positive() const;      // > 0
  [[nodiscard]] double non_negative() const;  // >= 0
  [[nodiscard]] double in_range(double lo, double hi) const;  // [lo, hi]
  [[nodiscard]] std::uint64_t unsigned_integer(std::uint64_t min_value = 0) const;
  [[nodiscard]] std::string string() const;  // any scalar, quoted or not
  [[nodiscard]] bool boolean() const;        // true/True/TRUE, false/False/FALSE, unquoted
  // A list of exactly N finite numbers; `shape` names them in the message ("[x, y] in metres").
  template <std::size_t N>
  [[nodiscard]] std::array<double, N> numbers(std::string_view shape) const;

  // A list whose items are all present (an empty "- " item is an error at that item).
  [[nodiscard]] std::vector<Value> list() const;
  // ... that must not be empty: `what` says what it must hold.
  [[nodiscard]] std::vector<Value> non_empty_list(std::string_view what) const;
  [[nodiscard]] Mapping mapping() const;

  // A name from a closed set: `parse` maps the text to the value; `kind` names the set in the
  // message ("command"), `names` lists it.
  template <typename T, typename Parse>
  [[nodiscard]] T name_in(std::string_view kind, std::span<const std::string_view> names,
                          Parse&& parse) const;

 private:
  [[nodiscard]] bool plain_number_tag() const;
  YAML::Node node_;
  std::string path_;
};

// A mapping's entries, checked on construction for plain keys, duplicates and empty values.
class Mapping {
 public:
  explicit Mapping(const Value& self);

  // Every key must be one of `allowed`; `where` qualifies the message ("for ARC").
  void allow(std::span<const std::string_view> allowed, std::string_view where = {}) const;
  void allow(std::initializer_list<std::string_view> allowed, std::string_view where = {}) const {
    allow(std::span<const std::string_view>(allowed.begin(), allowed.size()), where);
  }

  [[nodiscard]] bool has(std::string_view key) const { return find(key) != nullptr; }
  [[nodiscard]] std::optional<Value> get(std::string_view key) const;
  [[nodiscard]] Value require(std::string_view key) const;
  // The line of `key` (of the mapping itself when absent).
  [[nodiscard]] int key_line(std::string_view key) const;
  [[nodiscard]] std::string path(std::string_view key) const;
  [[nodiscard]] const Value& self() const { return self_; }
  // Each entry as (key, value), in file order.
  [[nodiscard]] std::vector<std::pair<Value, Value>> entries() const;

  // Exactly one of two alternative keys. 0 for `a`, 1 for `b`, -1 for neither (only when
  // neither_ok); both is a conflicting_keys error, neither (unless neither_ok) missing_key.
  [[nodiscard]] int one_of(std::string_view a, std::string_view b, bool neither_ok = false) const;

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };
  [[nodiscard]] const Entry* find(std::string_view key) const;
  Value self_;
  std::vector<Entry> entries_;
};

[[noreturn]] void fail_at(InputErrorKind kind, int line, const std::string& path,
                          const std::string& what);

// The text checks (size, binary, UTF-8) and the YAML parse of exactly one document whose top level
// is a mapping. Errors carry `file`.
[[nodiscard]] tl::expected<YAML::Node, InputError> parse_document(std::string_view text,
                                                                  const std::string& file);

// Reads a whole file (at most kMaxFileBytes) into memory.
[[nodiscard]] tl::expected<std::string, InputError> read_file(const std::string& path);

// parse_document, then schema(root): the schema's Failure, and any exception of yaml-cpp or the
// standard library, become the InputError. The line of an error past the end of the text is the
// file's last line (yaml-cpp marks end-of-input one line further).
template <typename T, typename Schema>
[[nodiscard]] tl::expected<T, InputError> read_document(std::string_view text, const std::string& file,
                                                        Schema&& schema);

// ---- templates -------------------------------------------------------------------------------

template <std::size_t N>
std::array<double, N> Value::numbers(std::string_view shape) const {
  if (!node_.IsSequence() || node_.size() != N) {
    fail(InputErrorKind::wrong_type,
         "expected a list of " + std::to_string(N) + " numbers " + std::string(shape) + ", got " +
             (node_.IsSequence() ? "a list of " + std::to_string(node_.size()) : describe()));
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = Value(node_[i], path_ + "[" + std::to_string(i) + "]").finite();
  }
  return out;
}

template <typename T, typename Parse>
T Value::name_in(std::string_view kind, std::span<const std::string_view> names, Parse&& parse) const {
  const std::string text = string();
  const std::optional<T> value = parse(std::string_view(text));
  if (!value) {
    fail(InputErrorKind::unknown_name, "unknown " + std::string(kind) + " " + excerpt(text) + " (" +
                                           std::string(kind) + "s: " + join(names) + ")");
  }
  return *value;
}

int clamp_error_line(std::string_view text, int line);

template <typename T, typename Schema>
tl::expected<T, InputError> read_document(std::string_view text, const std::string& file,
                                          Schema&& schema) {
  auto error = [&](InputErrorKind kind, int line, std::string key, std::string message) {
    return tl::unexpected(
        InputError{kind, file, clamp_error_line(text, line), std::move(key), std::move(message)});
  };
  try {
    auto root = parse_document(text, file);
    if (!root) return tl::unexpected(root.error());
    return schema(Value(*root, ""));
  } catch (const Failure& f) {
    return error(f.kind, f.line, f.key, f.message);
  } catch (const YAML::Exception& e) {
    return error(InputErrorKind::yaml_syntax, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                 "YAML syntax error: " + e.msg);
  } catch (const std::exception& e) {
    return error(InputErrorKind::unreadable, 0, "", std::string("cannot load: ") + e.what());
  }
}

}  // namespace mer::sim::yaml
