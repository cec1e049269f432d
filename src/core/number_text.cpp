#include "cmpcc/core/number_text.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace cmpcc {
namespace {

bool equalsIgnoringCase(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c =
        text[i] >= 'A' && text[i] <= 'Z' ? static_cast<char>(text[i] - 'A' + 'a') : text[i];
    if (c != lower[i]) return false;
  }
  return true;
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// The decimal exponent of the leading significant digit of a number from_chars reported out of
// range: positive for an overflow, otherwise an underflow. The exponent saturates, so that
// 1e99999999999999999999 is still an overflow.
bool overflows(std::string_view body) {
  const std::size_t e = body.find_first_of("eE");
  const std::string_view mantissa = body.substr(0, e);
  long long exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view digits = body.substr(e + 1);
    bool negative = false;
    if (!digits.empty() && (digits.front() == '+' || digits.front() == '-')) {
      negative = digits.front() == '-';
      digits.remove_prefix(1);
    }
    constexpr long long kCap = 1000000000LL;
    for (const char c : digits) exponent = exponent < kCap ? exponent * 10 + (c - '0') : kCap;
    if (negative) exponent = -exponent;
  }
  std::size_t point = mantissa.find('.');
  if (point == std::string_view::npos) point = mantissa.size();
  const std::size_t first = mantissa.find_first_of("123456789");
  if (first == std::string_view::npos) return false;
  const long long position = first < point ? static_cast<long long>(point - first - 1)
                                           : -static_cast<long long>(first - point);
  return exponent + position > 0;
}

}  // namespace

NumberParse parseNumber(std::string_view text, double& value, NonFiniteNumbers allowed) {
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body.empty()) return NumberParse::not_a_number;
  if (equalsIgnoringCase(body, "inf") || equalsIgnoringCase(body, "infinity") ||
      equalsIgnoringCase(body, ".inf")) {
    if (!allowed.infinity) return NumberParse::not_finite;
    value = negative ? -std::numeric_limits<double>::infinity()
                     : std::numeric_limits<double>::infinity();
    return NumberParse::ok;
  }
  if (equalsIgnoringCase(body, "nan") || equalsIgnoringCase(body, ".nan")) {
    if (!allowed.nan) return NumberParse::not_finite;
    value = std::numeric_limits<double>::quiet_NaN();
    return NumberParse::ok;
  }
  // from_chars takes no sign of its own here (it was taken above: "+-1" is not a number) and,
  // in the general format, neither white space nor hexadecimal.
  if (!isDigit(body.front()) && body.front() != '.') return NumberParse::not_a_number;
  double magnitude = 0.0;
  const char* end = body.data() + body.size();
  const auto [stop, error] =
      std::from_chars(body.data(), end, magnitude, std::chars_format::general);
  if (stop != end) return NumberParse::not_a_number;
  if (error == std::errc::result_out_of_range) {
    if (overflows(body)) {
      if (!allowed.infinity) return NumberParse::not_finite;
      magnitude = std::numeric_limits<double>::infinity();
    } else {
      magnitude = 0.0;
    }
  } else if (error != std::errc()) {
    return NumberParse::not_a_number;
  }
  value = negative ? -magnitude : magnitude;
  return NumberParse::ok;
}

bool parseInteger(std::string_view text, std::int64_t& value) {
  if (text.empty() || !(isDigit(text.front()) || text.front() == '-')) return false;
  std::int64_t parsed = 0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (error != std::errc() || stop != text.data() + text.size()) return false;
  value = parsed;
  return true;
}

bool parseUnsigned(std::string_view text, std::uint64_t& value) {
  if (text.empty() || !isDigit(text.front())) return false;
  std::uint64_t parsed = 0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (error != std::errc() || stop != text.data() + text.size()) return false;
  value = parsed;
  return true;
}

std::string shortestNumberText(double value) {
  if (value == 0.0) return "0";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string logNumberText(double value) {
  if (value == 0.0) return "0";
  // The fewest %g digits from 6 up that read back as the value; 17 always do.
  for (int digits = 6; digits < 17; ++digits) {
    const std::string text = generalNumberText(value, digits);
    double parsed = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), parsed, std::chars_format::general);
    if (parsed == value) return text;
  }
  return generalNumberText(value, 17);
}

std::string generalNumberText(double value, int digits) {
  if (value == 0.0) return "0";
  char buffer[40];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, digits);
  return std::string(buffer, result.ptr);
}

std::string fullPrecisionNumberText(double value) { return generalNumberText(value, 17); }

}  // namespace cmpcc
