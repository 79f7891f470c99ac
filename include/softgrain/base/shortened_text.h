#pragma once

#include <cstddef>
#include <string>

namespace softgrain
{
  /// @p text, or its first characters and its length when it is longer than
  /// @p max_length: a value echoed in a message stays short.
  std::string
  shortened(const std::string &text, std::size_t max_length = 60);
} // namespace softgrain
