// The one YAML reader: every error names the file, the line, the dotted field path and the
// value; absent fields are reported at the line of the mapping that lacks them.
#include "cmpcc/io/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace cmpcc::io {
namespace {

// The error of `read` on the document `text` of "doc.yaml", as what() reads.
template <class Read>
std::string errorOf(const std::string& text, Read read) {
  try {
    const YamlReader reader(text, "doc.yaml");
    YamlReader::guard("doc.yaml", [&] {
      read(reader.root());
      return 0;
    });
  } catch (const LoadError& error) {
    EXPECT_EQ(error.file(), "doc.yaml");
    return error.what();
  }
  ADD_FAILURE() << "no LoadError for:\n" << text;
  return {};
}

const char* const kDocument =
    "planner:\n"            // 1
    "  dt: 0.05\n"          // 2
    "  speed: fast\n"       // 3
    "  corridor: box\n"     // 4
    "path:\n"               // 5
    "  closed: maybe\n"     // 6
    "  waypoints:\n"        // 7
    "    - [1, 2, 3]\n"     // 8
    "    - [4, 5]\n"        // 9
    "    - [7, .inf, 9]\n"  // 10
    "laps: 2.5\n"           // 11
    "count: 12x\n"          // 12
    "big: 99\n";            // 13

TEST(YamlReader, TypedFieldsReadTheirValues) {
  const YamlReader reader(kDocument, "doc.yaml");
  const YamlField root = reader.root();
  EXPECT_EQ(root["planner"]["dt"].number(), 0.05);
  EXPECT_EQ(root["planner"]["corridor"].string(), "box");
  EXPECT_EQ(root["path"]["waypoints"][0].vector3(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.number("laps", 1.0), 2.5);
  EXPECT_EQ(root.number("no_such", 7.0), 7.0);
  EXPECT_EQ(root["big"].integer(0, 100), 99);
  EXPECT_EQ(root["path"]["waypoints"].size(), 3u);
  EXPECT_EQ(root["path"]["waypoints"][1].path(), "path.waypoints[1]");
  EXPECT_FALSE(root["path"]["nothing"]["deeper"][3].present());
  EXPECT_EQ(root["path"]["nothing"]["deeper"][3].path(), "path.nothing.deeper[3]");
  EXPECT_EQ(YamlReader("flag: true\n", "f").root()["flag"].boolean(), true);
}

TEST(YamlReader, ErrorsNameFileLineFieldAndValue) {
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["planner"]["speed"].number(); }),
            "doc.yaml: line 3, planner.speed: not a number (value: 'fast')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["path"]["closed"].boolean(); }),
            "doc.yaml: line 6, path.closed: expected true or false (value: 'maybe')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["path"]["waypoints"][1].vector3(); }),
            "doc.yaml: line 9, path.waypoints[1]: expected 3 numbers [x, y, z], got 2 "
            "(value: '[4, 5]')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["path"]["waypoints"][2].vector3(); }),
            "doc.yaml: line 10, path.waypoints[2][1]: not a finite number (value: '.inf')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["count"].integer(0, 100); }),
            "doc.yaml: line 12, count: not an integer (value: '12x')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["big"].integer(0, 10); }),
            "doc.yaml: line 13, big: must be in [0, 10] (value: '99')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["planner"].number(); }),
            "doc.yaml: line 2, planner: expected a number, got a mapping (value: '{dt: 0.05, "
            "speed: fast, corridor: box}')");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["path"]["closed"].requireSequence(); }),
            "doc.yaml: line 6, path.closed: expected a sequence, got a scalar (value: 'maybe')");
}

TEST(YamlReader, MissingFieldsAtTheLineOfTheirMapping) {
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["path"].require("name"); }),
            "doc.yaml: line 6, path.name: missing field 'name'");
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r.require("world"); }),
            "doc.yaml: line 1, world: missing field 'world'");
  // Absent below absent: the line of the last mapping that is there.
  EXPECT_EQ(errorOf(kDocument, [](const YamlField& r) { r["planner"]["a"]["b"].string(); }),
            "doc.yaml: line 2, planner.a.b: missing");
  EXPECT_EQ(errorOf("a:\n  b:\n", [](const YamlField& r) { r["a"].require("b"); }),
            "doc.yaml: line 2, a.b: missing field 'b'");
}

TEST(YamlReader, UnknownKeysAtTheirLine) {
  EXPECT_EQ(errorOf(kDocument,
                    [](const YamlField& r) {
                      r["planner"].checkKeys({"dt", "corridor"});
                    }),
            "doc.yaml: line 3, planner.speed: unknown field (value: 'speed')");
  EXPECT_EQ(errorOf(kDocument,
                    [](const YamlField& r) {
                      r.checkKeys({"planner", "path", "laps", "count"});
                    }),
            "doc.yaml: line 13, big: unknown field (value: 'big')");
}

TEST(YamlReader, EmptyAndBrokenDocuments) {
  for (const char* text : {"", "  \n\n", "# only a comment\n"}) {
    EXPECT_EQ(errorOf(text, [](const YamlField&) {}), "doc.yaml: the file is empty") << text;
  }
  const std::string broken = errorOf("a: [1, 2\nb: 3\n", [](const YamlField&) {});
  EXPECT_EQ(broken.rfind("doc.yaml: line 2, column ", 0), 0u) << broken;
  EXPECT_NE(broken.find("not valid YAML: "), std::string::npos) << broken;
  EXPECT_EQ(errorOf("- 1\n- 2\n", [](const YamlField& r) { r.requireMap("a mapping of keys"); }),
            "doc.yaml: line 1, top level: expected a mapping of keys, got a sequence "
            "(value: '[1, 2]')");
  // Keys of a sequence or a scalar are absent, not a yaml-cpp exception.
  EXPECT_EQ(errorOf("- 1\n", [](const YamlField& r) { r.require("a"); }),
            "doc.yaml: line 1, a: missing field 'a'");
  EXPECT_EQ(errorOf("a: 3\n", [](const YamlField& r) { r["a"][std::size_t{2}].number(); }),
            "doc.yaml: line 1, a[2]: expected a number, got nothing");
}

// Documents from a seed: a mapping of nested mappings and lists of numbers, one value made bad.
// The error must name that value's line, path and text, wherever the generator put it.
TEST(YamlReader, GeneratedDocumentsNameTheBadValue) {
  const char* const kBad[] = {"abc", "1e", "0x10", "nan", ".inf", "1.5.2", "--1", "1e999"};
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 random(seed);
    const auto pick = [&](int n) { return static_cast<int>(random() % static_cast<unsigned>(n)); };
    std::string text;
    int line = 0;
    std::vector<std::tuple<std::string, std::vector<std::size_t>, int>> numbers;
    const int groups = 1 + pick(4);
    for (int g = 0; g < groups; ++g) {
      const std::string group = "g" + std::to_string(g);
      text += group + ":\n";
      ++line;
      const int keys = 1 + pick(4);
      for (int k = 0; k < keys; ++k) {
        const std::string key = "k" + std::to_string(k);
        if (pick(2) == 0) {
          text += "  " + key + ": " + std::to_string(pick(1000)) + "\n";
          numbers.push_back({group + "." + key, {}, ++line});
        } else {
          text += "  " + key + ":\n";
          ++line;
          const int entries = 1 + pick(3);
          for (int e = 0; e < entries; ++e) {
            text += "    - " + std::to_string(pick(1000)) + "." + std::to_string(pick(100)) + "\n";
            numbers.push_back({group + "." + key, {static_cast<std::size_t>(e)}, ++line});
          }
        }
      }
    }
    const auto& [path, index, bad_line] =
        numbers[static_cast<std::size_t>(pick(static_cast<int>(numbers.size())))];
    const std::string bad = kBad[pick(8)];
    // Replace the number at the chosen line by the bad text.
    std::size_t start = 0;
    for (int l = 1; l < bad_line; ++l) start = text.find('\n', start) + 1;
    const std::size_t end = text.find('\n', start);
    const std::size_t value_at =
        text.find_first_of("0123456789", text.find_first_of(":-", start) + 1);
    text.replace(value_at, end - value_at, bad);
    const std::string message = std::string(
        bad == "nan" || bad == ".inf" || bad == "1e999" ? "not a finite number" : "not a number");
    const std::string field = path + (index.empty() ? "" : "[" + std::to_string(index[0]) + "]");
    EXPECT_EQ(errorOf(text,
                      [&](const YamlField& r) {
                        for (int g = 0; g < groups; ++g) {
                          const YamlField group = r["g" + std::to_string(g)];
                          for (const auto& entry : group.node()) {
                            const YamlField value = group[entry.first.Scalar()];
                            if (value.isSequence()) {
                              for (std::size_t e = 0; e < value.size(); ++e) value[e].number();
                            } else {
                              value.number();
                            }
                          }
                        }
                      }),
              "doc.yaml: line " + std::to_string(bad_line) + ", " + field + ": " + message +
                  " (value: '" + bad + "')")
        << "seed " << seed << ":\n"
        << text;
  }
}

}  // namespace
}  // namespace cmpcc::io
