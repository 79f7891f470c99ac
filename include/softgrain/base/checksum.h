#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace softgrain
{
  /// The CRC-32 (IEEE, as zlib and boost::crc_32_type compute it) of @p size bytes at
  /// @p data: the checksum of the checkpoints and the contact problem files.
  std::uint32_t
  crc32(const char *data, std::size_t size);

  inline std::uint32_t
  crc32(const std::string &bytes)
  {
    return crc32(bytes.data(), bytes.size());
  }
} // namespace softgrain
