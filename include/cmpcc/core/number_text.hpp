#pragma once
/// @file
/// Numbers as text: the one parser and the one formatter of every loader, scenario file, command
/// option, writer and settings message. Locale-independent (std::from_chars / std::to_chars), so
/// that the same text reads as the same double on every machine.

#include <cstdint>
#include <string>
#include <string_view>

namespace cmpcc {

/// How a text read as a number.
enum class NumberParse {
  ok,            ///< the whole text is a number the caller accepts
  not_a_number,  ///< not a number at all ("abc", "1e", "0x10", " 1", "1 ", "")
  not_finite,    ///< an infinity or NaN the caller did not allow, or beyond the double range
};

/// Which non-finite values a caller takes. Infinity is written inf, infinity or YAML's .inf
/// (any case, with a sign); NaN nan or .nan (any case).
struct NonFiniteNumbers {
  bool infinity = false;  ///< e.g. the unbounded sides of a QP's bounds
  bool nan = false;       ///< e.g. a point cloud's "no return" rows
};

/// Reads the whole `text` as a decimal number: an optional sign, digits with an optional point,
/// an optional exponent. No white space, no hexadecimal, no locale. A magnitude above the double
/// range is not finite (or an infinity, when allowed); one below it rounds to a signed zero, as
/// every decimal-to-binary rounding does. On anything but ok, `value` is left as it was.
NumberParse parseNumber(std::string_view text, double& value, NonFiniteNumbers allowed = {});

/// The whole `text` as a decimal integer in the type's range (an optional '-', then digits);
/// false otherwise, `value` then left as it was.
bool parseInteger(std::string_view text, std::int64_t& value);
/// The whole `text` as decimal digits in [0, 2^64); false otherwise (also for any sign).
bool parseUnsigned(std::string_view text, std::uint64_t& value);

/// The shortest text that reads back as the same double (std::to_chars' shortest form, which
/// picks fixed or exponent notation by length: 1e-09, 0.25, 1e+300); a negative zero is written
/// as 0, so that a value and its negation of zero never read differently in a file. Infinities
/// and NaN are inf, -inf and nan.
std::string shortestNumberText(double value);

/// The shortest round-trip text in printf's %g notation (at least 6 significant digits are
/// tried first, exponent notation below 1e-4 and from 1e(digits)): the notation of the flight
/// logs' CSV columns, which must not change text. A negative zero is written as 0.
std::string logNumberText(double value);

/// printf's %.{digits}g (`digits` significant digits, 1 to 17; fewer do not read back in
/// general): the report's rounding of numbers it shows. A negative zero is written as 0.
std::string generalNumberText(double value, int digits);

/// Exactly printf's %.17g (17 significant digits, which always read back): the notation corridor
/// files and QP exports have been written in, kept so that they do not change text. A negative
/// zero is written as 0.
std::string fullPrecisionNumberText(double value);

}  // namespace cmpcc
