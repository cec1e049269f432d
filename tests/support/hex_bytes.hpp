#pragma once
// Bytes written as hex for the tests of binary formats (ROS messages, bags).

#include <cctype>
#include <string>

namespace cmpcc::test {

// "01 02 ff" -> the bytes 0x01 0x02 0xff (spaces ignored).
inline std::string hexBytes(const std::string& hex) {
  std::string bytes;
  std::string digits;
  for (const char c : hex) {
    if (std::isxdigit(static_cast<unsigned char>(c)) == 0) continue;
    digits += c;
    if (digits.size() == 2) {
      bytes.push_back(static_cast<char>(std::stoi(digits, nullptr, 16)));
      digits.clear();
    }
  }
  return bytes;
}

}  // namespace cmpcc::test
