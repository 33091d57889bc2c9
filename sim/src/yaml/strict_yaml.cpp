// strict_yaml.cpp — the strict reader over yaml-cpp (strict_yaml.hpp).
#include "strict_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/depthguard.h>

#include "mer/sim/utf8.hpp"

namespace mer::sim::yaml {

namespace {

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

bool is_yaml_nan(std::string_view t) { return t == ".nan" || t == ".NaN" || t == ".NAN"; }
bool is_yaml_inf(std::string_view t) {
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  return t == ".inf" || t == ".Inf" || t == ".INF";
}

int line_at(std::string_view text, std::size_t offset) {
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

// The offset of the first byte that makes this not a UTF-8 text file (a NUL or a C0 control other
// than tab/LF/CR, or invalid UTF-8: overlong, surrogate, above U+10FFFF, truncated), with what is
// wrong; npos if clean. DEL is allowed.
std::pair<std::size_t, std::string> first_binary_byte(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const Utf8Char c = decode_utf8(text, i);
    if (!c.valid) return {i, "invalid UTF-8"};
    if (c.code_point == 0) return {i, "a NUL byte"};
    if (c.code_point < 0x20 && c.code_point != '\t' && c.code_point != '\n' && c.code_point != '\r') {
      std::array<char, 8> hex{};
      std::snprintf(hex.data(), hex.size(), "0x%02x", static_cast<unsigned>(c.code_point));
      return {i, std::string("control character ") + hex.data()};
    }
    // A CR not followed by LF: old Mac line endings, which yaml-cpp reads as one long line (a
    // CR-only file looked empty).
    if (c.code_point == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n')) {
      return {i, "a carriage return without a line feed (CR line endings; use LF or CRLF)"};
    }
    i += c.length;
  }
  return {std::string_view::npos, {}};
}

std::string too_large_message() {
  return "file is larger than " + std::to_string(kMaxFileBytes) +
         " bytes; a scenario is a small text file";
}

}  // namespace

// ---- message pieces --------------------------------------------------------------------------

std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc{}) return "?";
  return {buffer.data(), end};
}

std::string excerpt(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      std::array<char, 8> hex{};
      std::snprintf(hex.data(), hex.size(), "\\x%02x", static_cast<unsigned>(c));
      out += hex.data();
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > kMax) out += "...";
  out += "'";
  return out;
}

std::string join(std::span<const std::string_view> names) {
  std::string out;
  for (const std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string join(std::initializer_list<std::string_view> names) {
  return join(std::span<const std::string_view>(names.begin(), names.size()));
}

void fail_at(InputErrorKind kind, int line, const std::string& path, const std::string& what) {
  throw Failure{kind, line, path, (path.empty() ? std::string("(top level)") : path) + ": " + what};
}

// ---- Value -----------------------------------------------------------------------------------

int Value::line() const { return line_of(node_); }

void Value::fail(InputErrorKind kind, const std::string& what) const {
  fail_at(kind, line(), path_, what);
}

std::string Value::describe() const {
  switch (node_.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar:
      return (node_.Tag() == "!" ? "the quoted string " : "") + excerpt(node_.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
  }
  return "?";
}

bool Value::plain_number_tag() const {
  const std::string& tag = node_.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

double Value::number() const {
  if (!node_.IsScalar() || !plain_number_tag()) {
    fail(InputErrorKind::wrong_type, "expected a number, got " + describe());
  }
  const std::string& text = node_.Scalar();
  if (is_yaml_nan(text)) return std::numeric_limits<double>::quiet_NaN();
  if (is_yaml_inf(text)) {
    return text.front() == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    fail(InputErrorKind::out_of_range, "number " + excerpt(text) + " is out of the range of a double");
  }
  if (error != std::errc{} || end != digits.data() + digits.size() || digits.empty() ||
      std::isalpha(static_cast<unsigned char>(digits.front())) != 0) {
    fail(InputErrorKind::wrong_type, "expected a number, got " + describe());
  }
  return value;
}

double Value::finite() const {
  const double v = number();
  if (!std::isfinite(v)) {
    fail(InputErrorKind::non_finite, "must be a finite number, got " + excerpt(node_.Scalar()));
  }
  return v;
}

double Value::positive() const {
  const double v = finite();
  if (!(v > 0.0)) fail(InputErrorKind::out_of_range, "must be > 0, got " + format_number(v));
  return v;
}

double Value::non_negative() const {
  const double v = finite();
  if (!(v >= 0.0)) fail(InputErrorKind::out_of_range, "must be >= 0, got " + format_number(v));
  return v;
}

double Value::in_range(double lo, double hi) const {
  const double v = finite();
  if (!(v >= lo && v <= hi)) {
    fail(InputErrorKind::out_of_range, "must be in [" + format_number(lo) + ", " +
                                           format_number(hi) + "], got " + format_number(v));
  }
  return v;
}

std::uint64_t Value::unsigned_integer(std::uint64_t min_value) const {
  if (!node_.IsScalar() || !plain_number_tag()) {
    fail(InputErrorKind::wrong_type, "expected a non-negative integer, got " + describe());
  }
  std::string_view text = node_.Scalar();
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty()) {
    fail(InputErrorKind::wrong_type, "expected a non-negative integer, got " + describe());
  }
  if (value < min_value) {
    fail(InputErrorKind::out_of_range,
         "must be >= " + std::to_string(min_value) + ", got " + std::to_string(value));
  }
  return value;
}

std::string Value::string() const {
  if (!node_.IsScalar()) fail(InputErrorKind::wrong_type, "expected a string, got " + describe());
  return node_.Scalar();
}

bool Value::boolean() const {
  if (node_.IsScalar() && node_.Tag() != "!") {
    const std::string& t = node_.Scalar();
    if (t == "true" || t == "True" || t == "TRUE") return true;
    if (t == "false" || t == "False" || t == "FALSE") return false;
  }
  fail(InputErrorKind::wrong_type, "expected true or false, got " + describe());
}

std::vector<Value> Value::list() const {
  if (!node_.IsSequence()) fail(InputErrorKind::wrong_type, "expected a list, got " + describe());
  std::vector<Value> items;
  items.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    Value item(node_[i], index(path_, i));
    // An empty item ("- " alone) is marked at the next token; the list's own line is nearer.
    if (item.node().IsNull()) fail_at(InputErrorKind::empty_value, line(), item.path(), "is an empty item");
    items.push_back(std::move(item));
  }
  return items;
}

std::vector<Value> Value::non_empty_list(std::string_view what) const {
  std::vector<Value> items = list();
  if (items.empty()) fail(InputErrorKind::empty_value, "must hold " + std::string(what));
  return items;
}

Mapping Value::mapping() const { return Mapping(*this); }

// ---- Mapping ---------------------------------------------------------------------------------

Mapping::Mapping(const Value& self) : self_(self) {
  const YAML::Node& node = self.node();
  if (!node.IsMap()) self.fail(InputErrorKind::wrong_type, "expected a mapping, got " + self.describe());
  for (const auto& kv : node) {
    const Value key(kv.first, self.path());
    if (!kv.first.IsScalar()) {
      key.fail(InputErrorKind::wrong_type, "a key must be a plain name, got " + key.describe());
    }
    const std::string& key_text = kv.first.Scalar();
    for (const Entry& e : entries_) {
      if (e.key == key_text) {
        fail_at(InputErrorKind::duplicate_key, line_of(kv.first), child(self.path(), key_text),
                "duplicate key (first given on line " + std::to_string(line_of(e.key_node)) + ")");
      }
    }
    // No value position of a strict schema takes null, and yaml-cpp marks an empty value at the
    // next token (possibly lines later), so an empty value is reported at its key.
    if (kv.second.IsNull()) {
      fail_at(InputErrorKind::empty_value, line_of(kv.first), child(self.path(), key_text),
              "has no value (write [] or {} for an empty list or mapping)");
    }
    entries_.push_back(Entry{key_text, kv.first, kv.second});
  }
}

void Mapping::allow(std::span<const std::string_view> allowed, std::string_view where) const {
  for (const Entry& e : entries_) {
    if (std::find(allowed.begin(), allowed.end(), e.key) == allowed.end()) {
      fail_at(InputErrorKind::unknown_key, line_of(e.key_node), child(self_.path(), e.key),
              "unknown key" + (where.empty() ? std::string() : " for " + std::string(where)) +
                  " (allowed: " + join(allowed) + ")");
    }
  }
}

const Mapping::Entry* Mapping::find(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

std::optional<Value> Mapping::get(std::string_view key) const {
  const Entry* e = find(key);
  if (e == nullptr) return std::nullopt;
  return Value(e->value, child(self_.path(), key));
}

Value Mapping::require(std::string_view key) const {
  const Entry* e = find(key);
  if (e == nullptr) {
    self_.fail(InputErrorKind::missing_key, "missing required key '" + std::string(key) + "'");
  }
  return {e->value, child(self_.path(), key)};
}

int Mapping::key_line(std::string_view key) const {
  const Entry* e = find(key);
  return e == nullptr ? self_.line() : line_of(e->key_node);
}

std::string Mapping::path(std::string_view key) const { return child(self_.path(), key); }

std::vector<std::pair<Value, Value>> Mapping::entries() const {
  std::vector<std::pair<Value, Value>> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) {
    out.emplace_back(Value(e.key_node, child(self_.path(), e.key)),
                     Value(e.value, child(self_.path(), e.key)));
  }
  return out;
}

int Mapping::one_of(std::string_view a, std::string_view b, bool neither_ok) const {
  const Entry* ea = find(a);
  const Entry* eb = find(b);
  if (ea != nullptr && eb != nullptr) {
    const Entry* later = line_of(eb->key_node) >= line_of(ea->key_node) ? eb : ea;
    fail_at(InputErrorKind::conflicting_keys, line_of(later->key_node), self_.path(),
            "give only one of '" + std::string(a) + "' and '" + std::string(b) + "', not both");
  }
  if (ea != nullptr) return 0;
  if (eb != nullptr) return 1;
  if (!neither_ok) {
    self_.fail(InputErrorKind::missing_key,
               "needs one of '" + std::string(a) + "' or '" + std::string(b) + "'");
  }
  return -1;
}

// ---- documents and files ---------------------------------------------------------------------

int clamp_error_line(std::string_view text, int line) {
  // yaml-cpp marks an error at end of input one line past the last one; such a line is reported as
  // the file's last line.
  const int last_line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) +
                        (text.empty() || text.back() == '\n' ? 0 : 1);
  return std::min(line, std::max(last_line, 1));
}

tl::expected<YAML::Node, InputError> parse_document(std::string_view text, const std::string& file) {
  auto error = [&](InputErrorKind kind, int line, std::string message) {
    return tl::unexpected(InputError{kind, file, clamp_error_line(text, line), "", std::move(message)});
  };
  if (text.size() > kMaxFileBytes) return error(InputErrorKind::too_large, 0, too_large_message());
  if (const auto [offset, what] = first_binary_byte(text); offset != std::string_view::npos) {
    return error(InputErrorKind::not_text, line_at(text, offset),
                 "not a text file: " + what + " at byte " + std::to_string(offset) +
                     " (a scenario is UTF-8 YAML)");
  }
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own text for this is "bad file".
    return error(InputErrorKind::too_deep, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                 "lists or mappings nested " + std::to_string(e.depth()) +
                     " levels deep; a scenario nests a few levels");
  } catch (const YAML::Exception& e) {
    // e.msg is yaml-cpp's text without its own "yaml-cpp: error at line ..." prefix.
    return error(InputErrorKind::yaml_syntax, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                 "YAML syntax error: " + e.msg);
  }
  if (documents.empty() || (documents.size() == 1 && documents[0].IsNull())) {
    return error(InputErrorKind::empty, 0,
                 "empty file: no YAML document (a scenario is a mapping with name, terrain, "
                 "sequence, ...)");
  }
  if (documents.size() > 1) {
    return error(InputErrorKind::several_documents, line_of(documents[1]),
                 "the file holds " + std::to_string(documents.size()) +
                     " YAML documents; a scenario is exactly one");
  }
  const Value root(documents[0], "");
  if (!root.node().IsMap()) {
    return error(InputErrorKind::wrong_type, root.line(),
                 "the top level must be a mapping (name:, terrain:, sequence:, ...), got " +
                     root.describe());
  }
  return documents[0];
}

tl::expected<std::string, InputError> read_file(const std::string& path) {
  auto error = [&](InputErrorKind kind, std::string message) {
    return tl::unexpected(InputError{kind, path, 0, "", std::move(message)});
  };
  // Opened without blocking and checked to be a regular file before any read: a FIFO with no
  // writer, a terminal or a device would block or never end.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return error(InputErrorKind::unreadable, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool dir = S_ISDIR(st.st_mode);
    ::close(fd);
    return error(InputErrorKind::unreadable, dir ? "is a directory, not a scenario file"
                                                 : "is not a regular file (a FIFO, socket or device); a "
                                                   "scenario is a file");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "rb");
  if (f == nullptr) {
    ::close(fd);
    return error(InputErrorKind::unreadable, std::string("cannot open: ") + std::strerror(errno));
  }
  std::string text;
  std::array<char, 65536> buffer{};
  bool too_large = false;
  for (;;) {
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), f);
    text.append(buffer.data(), n);
    if (text.size() > kMaxFileBytes) {
      too_large = true;
      break;
    }
    if (n < buffer.size() || std::feof(f) != 0 || std::ferror(f) != 0) break;
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) return error(InputErrorKind::unreadable, "cannot read the file");
  if (too_large) return error(InputErrorKind::too_large, too_large_message());
  return text;
}

}  // namespace mer::sim::yaml
