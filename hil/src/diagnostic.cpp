#include "airtube/hil/diagnostic.hpp"

#include <cstdarg>
#include <cstdio>
#include <vector>

namespace airtube::hil {

// C variadics on purpose (cert-dcl50-cpp): printf's interface, so that the compiler checks every
// format against its arguments (the format attribute in the header).
void printDiagnostic(const char* format, ...) {  // NOLINT(cert-dcl50-cpp)
  std::va_list args;
  va_start(args, format);
  // Nothing to do when standard error cannot be written (see the header).
  static_cast<void>(std::vfprintf(stderr, format, args));
  va_end(args);
}

std::string formatText(const char* format, ...) {  // NOLINT(cert-dcl50-cpp)
  std::va_list args;
  va_start(args, format);
  std::va_list again;
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string text;
  if (size > 0) {
    std::vector<char> buffer(static_cast<std::size_t>(size) + 1);
    if (std::vsnprintf(buffer.data(), buffer.size(), format, again) == size) {
      text.assign(buffer.data(), static_cast<std::size_t>(size));
    }
  }
  va_end(again);
  return text;
}

}  // namespace airtube::hil
