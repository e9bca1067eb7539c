// Numbers in messages: the one way coray writes a value into an error message, the
// shortest text that reads back to the same float or double (std::to_chars), so a
// message names the exact value the caller gave ("position[2] = 1e+20", "0.1",
// "2e+06").
#pragma once
#include <charconv>
#include <string>

namespace coray {

inline std::string number_text(double v) {
  char buffer[40];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

inline std::string number_text(float v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// "(x, y, z)" of three numbers.
template <class T>
std::string vector_text(const T v[3]) {
  // Appended piece by piece: "(" + std::string&& trips GCC 12's false -Wrestrict.
  std::string text = "(";
  text += number_text(v[0]);
  text += ", ";
  text += number_text(v[1]);
  text += ", ";
  text += number_text(v[2]);
  text += ")";
  return text;
}

}  // namespace coray
