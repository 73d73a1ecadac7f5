// The shared YAML reader (geometry/src/yaml_reader.cpp): typed access, the
// line each problem is reported on, unknown-key suggestions and the exact
// wrong-type messages, on small hand-written documents.

#include "vantage/geometry/detail/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "vantage/errors.hpp"

namespace vantage::geometry::detail {
namespace {

// A document read as the file `file`; `top` is its root.
struct Doc {
  explicit Doc(const std::string& text, std::string file = "t.yaml")
      : source{std::move(file), ""},
        top(&source, LoadYaml(text, source.file, "syntax: ", "yaml: "), "", 1) {}
  Doc(const Doc&) = delete;  // `top` points at `source`
  Doc& operator=(const Doc&) = delete;

  Source source;
  Value top;
};

// The message of the InputError that `f` throws.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The message of the InputError that LoadYaml throws on `text` read as
// "f.yaml" ("": none).
std::string LoadError(const std::string& text) {
  try {
    LoadYaml(text, "f.yaml", "syntax: ", "yaml: ");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The message of the InputError that checking the keys of `v` throws.
std::string MapError(const Value& v, std::initializer_list<const char*> allowed,
                     MapStyle style = {}) {
  return ErrorOf([&] { Map(v, allowed, style); });
}

// Lines (1-based, as messages give them): name 1, step 2, count 3, enabled 4,
// mode 5, size 6, xy 7, range 8, nested 9 (inner 10), items 11 (its items 12-14),
// empty 15.
constexpr const char* kDoc = R"(name: lab
step: 0.25
count: 7
enabled: false
mode: fast
size: [1.5, 2, 3]
xy: [-1, 4]
range: [2, 5]
nested:
  inner: 1
items:
  - 10
  - twenty
  - "30"
empty:
)";
constexpr std::initializer_list<const char*> kKeys = {
    "name", "step",  "count",  "enabled", "mode",  "size",
    "xy",   "range", "nested", "items",   "empty", "unused"};

TEST(YamlReader, TypedAccess) {
  const Doc doc(kDoc, "doc.yaml");
  const Map m(doc.top, kKeys);
  EXPECT_EQ(m.Need("name").String(), "lab");
  EXPECT_EQ(m.Need("step").Number(), 0.25);
  EXPECT_EQ(m.Need("step").Positive(), 0.25);
  EXPECT_EQ(m.Need("step").NumberIn(0.0, 0.25, /*hi_inclusive=*/true, " m"), 0.25);
  EXPECT_EQ(m.Need("step").NumberAtLeast(0.25), 0.25);
  EXPECT_EQ(m.Need("count").Integer(), 7);
  EXPECT_EQ(m.Need("count").Number(), 7.0);
  EXPECT_FALSE(m.Need("enabled").Bool());
  EXPECT_EQ(m.Need("mode").OneOf({"slow", "fast"}), "fast");
  EXPECT_EQ(m.Need("size").Vec3(), Eigen::Vector3d(1.5, 2, 3));
  EXPECT_EQ(m.Need("xy").Vec2(), Eigen::Vector2d(-1, 4));
  EXPECT_EQ(m.Need("range").Range(/*strict=*/true), std::make_pair(2.0, 5.0));
  EXPECT_EQ(m.Need("size").Numbers(3), (std::vector<double>{1.5, 2, 3}));

  const Map nested(m.Need("nested"), {"inner"});
  EXPECT_EQ(nested.Need("inner").Integer(), 1);
  EXPECT_EQ(nested.Need("inner").path(), "nested.inner");

  const std::vector<Value> items = m.Need("items").List(3);
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[0].Integer(), 10);
  EXPECT_EQ(items[1].String(), "twenty");
  EXPECT_EQ(items[2].String(), "30");
  EXPECT_EQ(items[2].path(), "items[2]");

  EXPECT_TRUE(m.Has("empty"));
  EXPECT_FALSE(m.Has("unused"));
  EXPECT_FALSE(m.Get("unused").has_value());
  ASSERT_TRUE(m.Get("mode").has_value());
  EXPECT_EQ(m.Get("mode")->path(), "mode");

  // Entries keep the file's order, not the allowed list's.
  std::vector<std::string> keys;
  for (const auto& [key, value] : m.entries()) keys.push_back(key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"name", "step", "count", "enabled", "mode", "size",
                                      "xy", "range", "nested", "items", "empty"}));
}

TEST(YamlReader, LinesInErrors) {
  const Doc doc(kDoc, "doc.yaml");
  const Map m(doc.top, kKeys);
  EXPECT_EQ(m.Need("name").line(), 1);
  EXPECT_EQ(m.Need("range").line(), 8);
  // List items are reported on their own lines.
  const std::vector<Value> items = m.Need("items").List();
  EXPECT_EQ(items[0].line(), 12);
  EXPECT_EQ(items[1].line(), 13);
  EXPECT_EQ(ErrorOf([&] { items[1].Number(); }),
            "doc.yaml:13: items[1]: expected a number (got twenty)");
  // A block value is reported on its key's line by default...
  EXPECT_EQ(ErrorOf([&] { m.Need("nested").Number(); }),
            "doc.yaml:9: nested: expected a number (got a map)");
  EXPECT_EQ(ErrorOf([&] { m.Need("items").Numbers(2); }),
            "doc.yaml:11: items: expected a list of 2 numbers (got a list of 3 items)");
  // ...and on its own first line when the style asks for it.
  const Map own(doc.top, kKeys,
                MapStyle{.suggest_key = true, .value_on_key_line = false});
  EXPECT_EQ(ErrorOf([&] { own.Need("nested").Number(); }),
            "doc.yaml:10: nested: expected a number (got a map)");
  EXPECT_EQ(ErrorOf([&] { own.Need("items").Numbers(2); }),
            "doc.yaml:12: items: expected a list of 2 numbers (got a list of 3 items)");
  // A null value has no position of its own: its key's line, in both styles.
  EXPECT_EQ(ErrorOf([&] { m.Need("empty").String(); }),
            "doc.yaml:15: empty: expected a text value (got nothing)");
  EXPECT_EQ(ErrorOf([&] { own.Need("empty").String(); }),
            "doc.yaml:15: empty: expected a text value (got nothing)");
  // A missing key is reported on the map's line, with the key's full path.
  EXPECT_EQ(ErrorOf([&] { m.Need("unused"); }),
            "doc.yaml:1: unused: required key is missing");
  const Map nested(m.Need("nested"), {"inner", "outer"});
  EXPECT_EQ(ErrorOf([&] { nested.Need("outer"); }),
            "doc.yaml:9: nested.outer: required key is missing");
  // Failures raised by the caller use the value's path and line.
  EXPECT_EQ(ErrorOf([&] { m.Need("size").Fail("too big"); }),
            "doc.yaml:6: size: too big");
}

// One accessor applied to the value of `key`, and the whole message it throws.
struct WrongType {
  const char* key;
  std::function<void(const Value&)> read;
  const char* message;
};

TEST(YamlReader, WrongTypeMessages) {
  const std::vector<WrongType> cases = {
      // Quoted scalars are text, never numbers.
      {"items", [](const Value& v) { v.List()[2].Number(); },
       "doc.yaml:14: items[2]: expected a number (got \"30\")"},
      {"items", [](const Value& v) { v.List()[2].Integer(); },
       "doc.yaml:14: items[2]: expected an integer (got \"30\")"},
      {"count", [](const Value& v) { v.Bool(); },
       "doc.yaml:3: count: expected true or false (got 7)"},
      {"step", [](const Value& v) { v.Integer(); },
       "doc.yaml:2: step: expected an integer (got 0.25)"},
      {"size", [](const Value& v) { v.String(); },
       "doc.yaml:6: size: expected a text value (got a list of 3 items)"},
      {"name", [](const Value& v) { v.List(); },
       "doc.yaml:1: name: expected a list (got lab)"},
      {"items", [](const Value& v) { v.List(4); },
       "doc.yaml:11: items: expected at least 4 items (got a list of 3 items)"},
      {"xy", [](const Value& v) { v.Vec3(); },
       "doc.yaml:7: xy: expected a list of 3 numbers (got a list of 2 items)"},
      {"mode",
       [](const Value& v) {
         v.OneOf({"slow", "medium"});
       },
       "doc.yaml:5: mode: expected one of: slow, medium (got fast)"},
      {"step", [](const Value& v) { v.NumberIn(0.5, 1.0, false, " m"); },
       "doc.yaml:2: step: must be in (0.5, 1) m (got 0.25)"},
      {"step", [](const Value& v) { v.NumberIn(0.25, 1.0, true, " deg"); },
       "doc.yaml:2: step: must be in (0.25, 1] deg (got 0.25)"},
      {"step", [](const Value& v) { v.NumberAtLeast(1.5); },
       "doc.yaml:2: step: must be >= 1.5 (got 0.25)"},
      {"items", [](const Value& v) { Map(v, {"a"}); },
       "doc.yaml:11: items: expected a map of keys (got a list of 3 items)"},
  };
  const Doc doc(kDoc, "doc.yaml");
  const Map m(doc.top, kKeys);
  for (const WrongType& c : cases)
    EXPECT_EQ(ErrorOf([&] { c.read(m.Need(c.key)); }), c.message) << c.key;
}

TEST(YamlReader, OddValues) {
  const Doc odd(
      "a: .nan\nb: -.inf\nc: 0\nd: [3, 3]\ne: \"\"\nf: "
      "\"0123456789012345678901234567890123456789x\"\ng: [5, 2]\n");
  const Map o(odd.top, {"a", "b", "c", "d", "e", "f", "g"});
  EXPECT_EQ(ErrorOf([&] { o.Need("a").Number(); }),
            "t.yaml:1: a: must be a finite number (got .nan)");
  EXPECT_EQ(ErrorOf([&] { o.Need("b").Number(); }),
            "t.yaml:2: b: must be a finite number (got -.inf)");
  EXPECT_EQ(ErrorOf([&] { o.Need("c").Positive(); }), "t.yaml:3: c: must be > 0 (got 0)");
  EXPECT_EQ(o.Need("d").Range(/*strict=*/false), std::make_pair(3.0, 3.0));
  EXPECT_EQ(ErrorOf([&] { o.Need("d").Range(/*strict=*/true); }),
            "t.yaml:4: d: the range is empty: the first value must be < the second "
            "(got [3, 3])");
  EXPECT_EQ(ErrorOf([&] { o.Need("g").Range(/*strict=*/false); }),
            "t.yaml:7: g: the range is empty: the first value must be <= the second "
            "(got [5, 2])");
  EXPECT_EQ(ErrorOf([&] { o.Need("e").String(); }),
            "t.yaml:5: e: must not be empty (got \"\")");
  // Long scalars are cut to 40 characters.
  EXPECT_EQ(ErrorOf([&] { o.Need("f").Number(); }),
            "t.yaml:6: f: expected a number (got "
            "\"0123456789012345678901234567890123456789...\")");
}

TEST(YamlReader, UnknownKeySuggestion) {
  // One transposition away: suggested.
  const Doc close("vfov_deg: 40\nhfov_dge: 60\n");
  EXPECT_EQ(MapError(close.top, {"hfov_deg", "vfov_deg"}),
            "t.yaml:2: hfov_dge: unknown key (got \"hfov_dge\", did you mean "
            "\"hfov_deg\"?)");
  // Nothing within two edits: the allowed keys are listed.
  const Doc far("colour: red\n");
  EXPECT_EQ(MapError(far.top, {"min", "max"}),
            "t.yaml:1: colour: unknown key (got \"colour\", expected one of: min, max)");
  // The closest of several is named, with the nested path and the key's line.
  const Doc nested("a:\n  b: 1\n  colr: 2\n");
  const Map top(nested.top, {"a"});
  EXPECT_EQ(MapError(top.Need("a"), {"b", "cool", "color"}),
            "t.yaml:3: a.colr: unknown key (got \"colr\", did you mean \"color\"?)");
  // A one-letter key is two edits from "id": no silly suggestion, the list.
  const Doc one("z: 1\n");
  EXPECT_EQ(MapError(one.top, {"id", "vertices"}),
            "t.yaml:1: z: unknown key (got \"z\", expected one of: id, vertices)");
  // One edit is close for any length; a third of the letters for long keys.
  EXPECT_STREQ(ClosestKey("x", {"id", "y"}), "y");
  EXPECT_STREQ(ClosestKey("heigth", {"id", "height"}), "height");
  EXPECT_EQ(ClosestKey("hfov", {"hfov_deg"}), nullptr);  // 4 edits of 8 letters
  EXPECT_EQ(ClosestKey("ab", {"xy"}), nullptr);
  // Without suggestions (the as-built style) only the list is given.
  EXPECT_EQ(MapError(top.Need("a"), {"b", "color"}, MapStyle{.suggest_key = false}),
            "t.yaml:3: a.colr: unknown key (expected one of: b, color)");
}

TEST(YamlReader, BadKeys) {
  const Doc dup("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(MapError(dup.top, {"a", "b"}),
            "t.yaml:3: a: duplicate key (first given on line 1)");
  // The first key's line, also when its value starts on a later line.
  const Doc block("a:\n  - 1\nb: 2\na: 3\n");
  EXPECT_EQ(MapError(block.top, {"a", "b"}, MapStyle{.value_on_key_line = false}),
            "t.yaml:4: a: duplicate key (first given on line 1)");
  const Doc list_key("b: 1\n? [x]\n: 1\n");
  EXPECT_EQ(MapError(list_key.top, {"b"}),
            "t.yaml:2: keys must be plain names (got a list of 1 item)");
}

TEST(YamlReader, LoadYamlReportsSyntaxErrorsWithALine) {
  try {
    Doc doc("a: 1\n  b: 2\nc: 3\n");  // `b:` cannot follow a scalar
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.yaml");
    EXPECT_EQ(e.field(), "");
    EXPECT_EQ(e.problem().rfind("syntax: ", 0), 0u) << e.what();
    EXPECT_EQ(e.line(), 2) << e.what();
  }
  const Doc empty("");
  EXPECT_TRUE(empty.top.node().IsNull());
  EXPECT_EQ(MapError(empty.top, {"a"}), "t.yaml:1: expected a map of keys (got nothing)");
}

TEST(YamlReader, Helpers) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("flaw", "lawn"), 2u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("same", "same"), 0u);
  EXPECT_EQ(Num(1.0 / 3.0), "0.333333");
  EXPECT_EQ(Num(1.0 / 3.0, 10), "0.3333333333");
  EXPECT_EQ(Num(2.5), "2.5");
  EXPECT_EQ(Quoted("ab"), "\"ab\"");
  EXPECT_EQ(Quoted(std::string(41, 'x')), "\"" + std::string(40, 'x') + "...\"");
  EXPECT_EQ(Quoted(std::string(40, 'x')), "\"" + std::string(40, 'x') + "\"");
  const YAML::Node n = YAML::Load("[plain, \"quoted\", [1], {a: 1}, ~]");
  EXPECT_FALSE(IsQuoted(n[0]));
  EXPECT_TRUE(IsQuoted(n[1]));
  EXPECT_EQ(Describe(n[0]), "plain");
  EXPECT_EQ(Describe(n[1]), "\"quoted\"");
  EXPECT_EQ(Describe(n[2]), "a list of 1 item");
  EXPECT_EQ(Describe(n[3]), "a map");
  EXPECT_EQ(Describe(n[4]), "nothing");
  EXPECT_EQ(Describe(n), "a list of 5 items");
}

// What yaml-cpp would read wrongly or never finish is refused with its line: a
// NUL byte (yaml-cpp 0.7 looped forever on a fuzzed scene with one), a second
// document after `---` (silently ignored), and `!!str 57` is text.
TEST(YamlReader, RefusesNulBytesAndSecondDocuments) {
  const char with_nul[] = "a: 1\n# bl\0ck\nb: 2\n";
  EXPECT_EQ(LoadError(std::string(with_nul, sizeof with_nul - 1)),
            "f.yaml:2: contains a NUL byte: not a text file");
  EXPECT_EQ(LoadError("a: 1\n---\nb: 2\n"),
            "f.yaml:2: a second YAML document (after ---): a file holds one document");
  EXPECT_EQ(LoadError("---\na: 1\n"), "");  // a leading marker is one document
  // Found by fuzzing: YAML::LoadAll never returned on this one.
  EXPECT_EQ(LoadError("v 1\n---\n,ersio"),
            "f.yaml:2: a second YAML document (after ---): a file holds one document");
  const Doc doc("n: !!str 57\n");
  EXPECT_THROW(Map(doc.top, {"n"}).Need("n").Number(), InputError);
}

// A tab in the indentation makes yaml-cpp say "illegal map value" or the like:
// the message names the tab and its line instead.
TEST(YamlReader, TabIndentationIsNamed) {
  EXPECT_EQ(
      LoadError("camera:\n  hfov_deg: 60\n\tvfov_deg: 40\n"),
      "f.yaml:3: syntax: tabs are not allowed in YAML (line 3): indent with spaces");
  EXPECT_EQ(
      LoadError("a:\n\tb: 1\n"),
      "f.yaml:2: syntax: tabs are not allowed in YAML (line 2): indent with spaces");
  // A tab after the indentation is legal YAML and stays accepted.
  EXPECT_EQ(LoadError("a:\t1\nb: [1,\t2]\n"), "");
  // A syntax error without a tab keeps yaml-cpp's own words.
  EXPECT_EQ(LoadError("a: 1\n  b: 2\n").find("tabs"), std::string::npos);
}

// A forgotten closing quote: YAML reads the following keys into the text, and
// the error came as a missing key further down. It is reported at the quote.
TEST(YamlReader, UnclosedQuoteIsReportedAtItsLine) {
  const std::string expected =
      "syntax: unclosed quote: the quoted text starting on this line runs on over "
      "the next keys (close it on its line)";
  EXPECT_EQ(LoadError("version: 1\nname: \"unclosed\nrails: []\n"),
            "f.yaml:2: " + expected);
  EXPECT_EQ(LoadError("a:\n  - 'x\n  - b: 1\nc: 'y'\n"), "f.yaml:2: " + expected);
  // Closed further down after swallowing a key line: still the opening line.
  EXPECT_EQ(LoadError("a: \"one\nb: two\"\n"), "f.yaml:1: " + expected);
  // Legal quoting stays accepted: escapes, quotes inside plain text and
  // comments, a quoted text folded over lines that are not keys.
  EXPECT_EQ(LoadError("a: \"say \\\"hi\\\"\"\nb: 'it''s'\nc: it's \"x\n"), "");
  EXPECT_EQ(LoadError("a: 1  # don't \"quote\nb: [\"x\", 'y']\n"), "");
  EXPECT_EQ(LoadError("a: \"one\n  two\"\nb: 1\n"), "");
  const Doc doc("a: \"one\n  two\"\n");
  EXPECT_EQ(Map(doc.top, {"a"}).Need("a").String(), "one two");
}

}  // namespace
}  // namespace vantage::geometry::detail
