#pragma once

// METAPG_CHECK(cond) << "context": throws InternalError naming the file, line and condition.

#include <sstream>
#include <string>

#include "metapg/core/error.h"

namespace metapg::internal {

class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition) {
    stream_ << file << ":" << line << ": check failed: " << condition << " ";
  }
  [[noreturn]] ~CheckFailure() noexcept(false) { throw InternalError(stream_.str()); }
  template <typename T>
  CheckFailure& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  std::ostringstream stream_;
};

}  // namespace metapg::internal

#define METAPG_CHECK(condition) \
  if (condition) {              \
  } else                        \
    ::metapg::internal::CheckFailure(__FILE__, __LINE__, #condition)
