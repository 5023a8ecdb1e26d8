#pragma once
// For tests that check which kind of shadescan::Error a call throws.

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "base/error.hpp"

namespace shadescan::test {

// The kind of the Error that `f` throws (its message into `message` when given); nullopt, and a
// test failure, when it throws none.
inline std::optional<ErrorKind> thrown_kind(const std::function<void()>& f,
                                            std::string* message = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no shadescan::Error thrown";
  return std::nullopt;
}

}  // namespace shadescan::test
