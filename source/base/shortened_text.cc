#include <softgrain/base/shortened_text.h>

namespace softgrain
{
  std::string
  shortened(const std::string &text, const std::size_t max_length)
  {
    if (text.size() <= max_length)
      return text;
    // room for the "... (N characters)" that follows
    const std::size_t kept = max_length > 70 ? max_length - 30 : 40;
    return text.substr(0, kept) + "... (" + std::to_string(text.size()) + " characters)";
  }
} // namespace softgrain
