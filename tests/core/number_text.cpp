// The one number text: parse and format, on seeded random doubles and the texts that break
// naive parsers (strtod takes " 1", "0x10" and "nan"; stod takes "1 "; %.17g writes -0).
#include "cmpcc/core/number_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace cmpcc {
namespace {

double fromBits(std::uint64_t bits) {
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Random finite doubles of every binade: random bit patterns (so a share are subnormal, their
// exponent field 0), plus values drawn as subnormals outright.
std::vector<double> randomDoubles(std::uint64_t seed, int count) {
  std::mt19937_64 random(seed);
  std::vector<double> values;
  while (static_cast<int>(values.size()) < count) {
    const std::uint64_t bits = random();
    double value = fromBits(bits);
    if (values.size() % 8 == 0) value = fromBits(bits & 0x800fffffffffffffULL);  // subnormal
    if (std::isfinite(value)) values.push_back(value);
  }
  return values;
}

// The flight logs' formatter before this one: the fewest %g digits from 6 up that read back.
std::string oldLogText(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  for (int digits = 6; digits < 17; ++digits) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", digits, value);
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return buffer;
}

double parsed(const std::string& text, NonFiniteNumbers allowed = {}) {
  double value = 12345.0;
  EXPECT_EQ(parseNumber(text, value, allowed), NumberParse::ok) << text;
  return value;
}

TEST(NumberText, ShortestTextReadsBackBitForBit) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    int subnormals = 0;
    for (const double value : randomDoubles(seed, 20000)) {
      const std::string text = shortestNumberText(value);
      const double back = parsed(text);
      // Bit for bit, except that -0 is written 0 on purpose.
      if (value == 0.0) {
        EXPECT_EQ(text, "0");
      } else {
        ASSERT_EQ(std::memcmp(&back, &value, sizeof value), 0) << text;
      }
      subnormals += std::fpclassify(value) == FP_SUBNORMAL ? 1 : 0;
      // The log notation reads back too, and is what the logs wrote before (but for -0).
      const std::string log = logNumberText(value);
      ASSERT_EQ(parsed(log), value) << log;
      ASSERT_EQ(log, oldLogText(value)) << log;
    }
    EXPECT_GT(subnormals, 2000);  // the generator covers them (1 in 8 is drawn subnormal)
  }
}

TEST(NumberText, KnownTexts) {
  EXPECT_EQ(shortestNumberText(1e-9), "1e-09");
  EXPECT_EQ(shortestNumberText(1e300), "1e+300");
  EXPECT_EQ(shortestNumberText(0.1), "0.1");
  EXPECT_EQ(shortestNumberText(-0.0), "0");
  EXPECT_EQ(shortestNumberText(0.0), "0");
  EXPECT_EQ(shortestNumberText(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(shortestNumberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(shortestNumberText(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(logNumberText(-0.0), "0");
  EXPECT_EQ(oldLogText(-0.0), "-0");  // the disagreement fixed: logs wrote -0
  EXPECT_EQ(logNumberText(1e-9), "1e-09");
  EXPECT_EQ(logNumberText(0.0001), "0.0001");
  EXPECT_EQ(shortestNumberText(0.0001), "1e-04");
  EXPECT_EQ(logNumberText(1234567.0), "1234567");
  EXPECT_EQ(logNumberText(std::numeric_limits<double>::infinity()), "inf");
}

TEST(NumberText, ParsesTheNumberForms) {
  EXPECT_EQ(parsed("1e-9"), 1e-9);
  EXPECT_EQ(parsed("1e300"), 1e300);
  EXPECT_EQ(parsed("+2.5"), 2.5);
  EXPECT_EQ(parsed("-.5"), -0.5);
  EXPECT_EQ(parsed("5."), 5.0);
  EXPECT_EQ(parsed("1E3"), 1000.0);
  EXPECT_EQ(parsed("4.9406564584124654e-324"), std::numeric_limits<double>::denorm_min());
  const double negative_zero = parsed("-0");
  EXPECT_EQ(negative_zero, 0.0);
  EXPECT_TRUE(std::signbit(negative_zero));
  // Below the double range: rounds to a signed zero, as any correct rounding does.
  EXPECT_EQ(parsed("1e-400"), 0.0);
  EXPECT_TRUE(std::signbit(parsed("-1e-400")));
  EXPECT_EQ(parsed("0.0000000000000000000001e-330"), 0.0);
}

TEST(NumberText, RejectsWhatIsNotWhollyANumber) {
  for (const char* text :
       {"",    "1e", "1e+", "0x10", " 1", "1 ",  "\t1",   "1\n", "abc", "1.5.2", "+-1",
        "--1", "+",  "-",   ".",    "e5", "1,5", "1_000", "0b1", "1f",  "١"}) {
    double value = 7.0;
    EXPECT_EQ(parseNumber(text, value), NumberParse::not_a_number) << "'" << text << "'";
    EXPECT_EQ(value, 7.0) << text;
  }
}

TEST(NumberText, NonFiniteOnlyWhereTheCallerAllowsIt) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const char* text : {"nan", "NaN", ".nan", ".NaN", "-nan", "inf", "-inf", "+inf", ".inf",
                           "-.Inf", "Infinity", "1e999", "-1e400000000000000000000"}) {
    double value = 7.0;
    EXPECT_EQ(parseNumber(text, value), NumberParse::not_finite) << text;
    EXPECT_EQ(value, 7.0) << text;
  }
  EXPECT_EQ(parsed("inf", {true, false}), inf);
  EXPECT_EQ(parsed("-.inf", {true, false}), -inf);
  EXPECT_EQ(parsed("1e999", {true, false}), inf);
  EXPECT_EQ(parsed("-1e999", {true, false}), -inf);
  double value = 0.0;
  EXPECT_EQ(parseNumber("nan", value, {true, false}), NumberParse::not_finite);
  EXPECT_EQ(parseNumber("inf", value, {false, true}), NumberParse::not_finite);
  EXPECT_TRUE(std::isnan(parsed("NaN", {false, true})));
}

TEST(NumberText, Integers) {
  std::int64_t signed_value = 0;
  EXPECT_TRUE(parseInteger("-42", signed_value));
  EXPECT_EQ(signed_value, -42);
  EXPECT_TRUE(parseInteger("9223372036854775807", signed_value));
  EXPECT_EQ(signed_value, std::numeric_limits<std::int64_t>::max());
  for (const char* text :
       {"", "+1", " 1", "1 ", "1.0", "1e3", "9223372036854775808", "0x10", "-"}) {
    signed_value = 5;
    EXPECT_FALSE(parseInteger(text, signed_value)) << text;
    EXPECT_EQ(signed_value, 5);
  }
  std::uint64_t unsigned_value = 0;
  EXPECT_TRUE(parseUnsigned("18446744073709551615", unsigned_value));
  EXPECT_EQ(unsigned_value, std::numeric_limits<std::uint64_t>::max());
  for (const char* text : {"", "-1", "+1", "18446744073709551616", "1.5", " 7"}) {
    EXPECT_FALSE(parseUnsigned(text, unsigned_value)) << text;
  }
}

}  // namespace
}  // namespace cmpcc
