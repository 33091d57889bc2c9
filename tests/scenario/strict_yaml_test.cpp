// strict_yaml_test.cpp — the generic strict YAML reader (sim/src/yaml/strict_yaml.hpp), apart from
// any scenario: every class of malformed input gives its InputErrorKind with the 1-based line and
// key path, read through a small schema of its own.
#include "yaml/strict_yaml.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <string>

namespace mer::sim::yaml {
namespace {

using Kind = InputErrorKind;

// A small schema: `size: [x, y]` (required), `count` (integer >= 1), `ratio` in [0, 1], `name`,
// `flag`, `speed` > 0, `offset` >= 0, `colour` from a closed set, `items` (a non-empty list of
// {a, b}), and exactly one of `left` / `right`.
struct Thing {
  std::array<double, 2> size{};
  std::uint64_t count = 1;
  int side = -1;
  std::size_t items = 0;
};

tl::expected<Thing, InputError> read(const std::string& text) {
  return read_document<Thing>(text, "t.yaml", [](const Value& root) {
    const Mapping m = root.mapping();
    m.allow({"size", "count", "ratio", "name", "flag", "speed", "offset", "colour", "items", "left", "right", "any"});
    Thing t;
    t.size = m.require("size").numbers<2>("[x, y]");
    if (const auto v = m.get("count")) t.count = v->unsigned_integer(1);
    if (const auto v = m.get("ratio")) static_cast<void>(v->in_range(0.0, 1.0));
    if (const auto v = m.get("name")) static_cast<void>(v->string());
    if (const auto v = m.get("flag")) static_cast<void>(v->boolean());
    if (const auto v = m.get("speed")) static_cast<void>(v->positive());
    if (const auto v = m.get("offset")) static_cast<void>(v->non_negative());
    if (const auto v = m.get("any")) static_cast<void>(v->number());
    if (const auto v = m.get("colour")) {
      static constexpr std::array<std::string_view, 2> kColours = {"red", "green"};
      static_cast<void>(v->name_in<int>("colour", kColours, [](std::string_view c) {
        return c == "red" ? std::optional(0) : c == "green" ? std::optional(1) : std::nullopt;
      }));
    }
    if (const auto v = m.get("items")) {
      for (const Value& item : v->non_empty_list("at least one item")) {
        const Mapping i = item.mapping();
        i.allow({"a", "b"});
        static_cast<void>(i.require("a").finite());
        ++t.items;
      }
    }
    t.side = m.one_of("left", "right", /*neither_ok=*/true);
    return t;
  });
}

void expect_error(const std::string& text, Kind kind, int line, const std::string& key = "") {
  const auto r = read(text);
  ASSERT_FALSE(r.has_value()) << "read but should not:\n" << text;
  EXPECT_EQ(r.error().kind, kind) << name(r.error().kind) << ": " << r.error().text();
  EXPECT_EQ(r.error().line, line) << r.error().text();
  EXPECT_EQ(r.error().key, key) << r.error().text();
  EXPECT_EQ(r.error().file, "t.yaml");
  EXPECT_EQ(r.error().text().find('\n'), std::string::npos) << r.error().text();
}

TEST(StrictYaml, AWellFormedDocumentReads) {
  const auto r = read("size: [2, 3.5]\ncount: 4\nratio: 0.5\nname: \"x\"\nflag: true\nspeed: 1e-3\n"
                      "offset: 0\ncolour: green\nitems:\n  - {a: 1}\n  - {a: 2, b: x}\nright: 1\nany: .nan\n");
  ASSERT_TRUE(r.has_value()) << r.error().text();
  EXPECT_EQ(r->size[1], 3.5);
  EXPECT_EQ(r->count, 4U);
  EXPECT_EQ(r->items, 2U);
  EXPECT_EQ(r->side, 1);
}

TEST(StrictYaml, TheFileAsText) {
  expect_error(std::string("size: [1, 2]\nname: \0\n", 21), Kind::not_text, 2);
  expect_error("size: [1, 2]\n\x07\n", Kind::not_text, 2);
  expect_error("size: [1, 2]\nname: \xc3\x28\n", Kind::not_text, 2);   // invalid continuation
  expect_error("name: \xf4\x90\x80\x80\n", Kind::not_text, 1);          // above U+10FFFF
  expect_error(std::string(kMaxFileBytes + 1, '#'), Kind::too_large, 0);
  expect_error("", Kind::empty, 0);
  expect_error("# nothing but a comment\n", Kind::empty, 0);
}

TEST(StrictYaml, TheDocument) {
  expect_error("size: [1, 2\n", Kind::yaml_syntax, 1);  // the end of input is the last line
  expect_error("a: 1\n b: 2\n", Kind::yaml_syntax, 2);
  expect_error("size: [1, 2]\n---\nsize: [1, 2]\n", Kind::several_documents, 3);
  expect_error("- 1\n- 2\n", Kind::wrong_type, 1);  // the top level must be a mapping
}

TEST(StrictYaml, Keys) {
  expect_error("size: [1, 2]\nsizes: 3\n", Kind::unknown_key, 2, "sizes");
  expect_error("size: [1, 2]\ncount: 2\ncount: 3\n", Kind::duplicate_key, 3, "count");
  expect_error("count: 2\n", Kind::missing_key, 1, "");
  expect_error("size: [1, 2]\nitems:\n  - {b: 1}\n", Kind::missing_key, 3, "items[0]");
  expect_error("size: [1, 2]\nitems:\n  - {a: 1, c: 2}\n", Kind::unknown_key, 3, "items[0].c");
  expect_error("size: [1, 2]\nleft: 1\nright: 2\n", Kind::conflicting_keys, 3, "");
  expect_error("? [a, b]\n: 1\nsize: [1, 2]\n", Kind::wrong_type, 1, "");  // a key that is a list
}

TEST(StrictYaml, EmptyValues) {
  expect_error("size: [1, 2]\ncount:\n", Kind::empty_value, 2, "count");
  // An empty item is reported at its list's line (yaml-cpp marks it at the next token).
  expect_error("size: [1, 2]\nitems:\n  -\n  - {a: 1}\n", Kind::empty_value, 3, "items[0]");
  expect_error("size: [1, 2]\nitems: []\n", Kind::empty_value, 2, "items");
}

TEST(StrictYaml, Types) {
  expect_error("size: 3\n", Kind::wrong_type, 1, "size");
  expect_error("size: [1, 2, 3]\n", Kind::wrong_type, 1, "size");
  expect_error("size: [1, \"2\"]\n", Kind::wrong_type, 1, "size[1]");      // a quoted number
  expect_error("size: [1, two]\n", Kind::wrong_type, 1, "size[1]");
  expect_error("size: [1, 2]\ncount: 1.5\n", Kind::wrong_type, 2, "count");
  expect_error("size: [1, 2]\ncount: -1\n", Kind::wrong_type, 2, "count");
  expect_error("size: [1, 2]\nname: [a]\n", Kind::wrong_type, 2, "name");
  expect_error("size: [1, 2]\nflag: yes\n", Kind::wrong_type, 2, "flag");  // YAML 1.1 booleans: no
  expect_error("size: [1, 2]\nflag: \"true\"\n", Kind::wrong_type, 2, "flag");
  expect_error("size: [1, 2]\nitems: {a: 1}\n", Kind::wrong_type, 2, "items");
  expect_error("size: [1, 2]\nitems: [3]\n", Kind::wrong_type, 2, "items[0]");
}

TEST(StrictYaml, NumbersAndRanges) {
  expect_error("size: [1, .nan]\n", Kind::non_finite, 1, "size[1]");
  expect_error("size: [-.inf, 1]\n", Kind::non_finite, 1, "size[0]");
  expect_error("size: [1, 1e999]\n", Kind::out_of_range, 1, "size[1]");
  expect_error("size: [1, 2]\nratio: 1.5\n", Kind::out_of_range, 2, "ratio");
  expect_error("size: [1, 2]\nspeed: 0\n", Kind::out_of_range, 2, "speed");
  expect_error("size: [1, 2]\noffset: -0.1\n", Kind::out_of_range, 2, "offset");
  expect_error("size: [1, 2]\ncount: 0\n", Kind::out_of_range, 2, "count");
  expect_error("size: [1, 2]\ncount: 18446744073709551616\n", Kind::wrong_type, 2, "count");
  EXPECT_TRUE(read("size: [+1, -2.5e-3]\nany: .inf\n").has_value());
}

TEST(StrictYaml, ClosedSets) {
  expect_error("size: [1, 2]\ncolour: blue\n", Kind::unknown_name, 2, "colour");
  const auto r = read("size: [1, 2]\ncolour: blue\n");
  EXPECT_EQ(r.error().message, "colour: unknown colour 'blue' (colours: red, green)");
}

TEST(StrictYaml, Files) {
  const auto missing = read_file("/nonexistent/t.yaml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().kind, Kind::unreadable);
  EXPECT_EQ(missing.error().line, 0);
  const auto dir = read_file("/tmp");
  ASSERT_FALSE(dir.has_value());
  EXPECT_EQ(dir.error().kind, Kind::unreadable);
  const std::string big = ::testing::TempDir() + "/strict_yaml_big.yaml";
  std::ofstream(big) << std::string(kMaxFileBytes + 10, '#');
  const auto large = read_file(big);
  ASSERT_FALSE(large.has_value());
  EXPECT_EQ(large.error().kind, Kind::too_large);
  std::remove(big.c_str());
}

TEST(StrictYaml, MessagePieces) {
  EXPECT_EQ(excerpt("a\tb"), "'a\\x09b'");
  EXPECT_EQ(excerpt(std::string(50, 'x')), "'" + std::string(40, 'x') + "...'");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(join({"a", "b"}), "a, b");
}

}  // namespace
}  // namespace mer::sim::yaml
