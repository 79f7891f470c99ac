#include <softgrain/base/checksum.h>

#include <zlib.h>

namespace softgrain
{
  std::uint32_t
  crc32(const char *data, const std::size_t size)
  {
    // zlib's, ~10x faster than a bytewise table (a level-30 contact problem of
    // N_p = 1500 has 110 MB)
    return ::crc32_z(
        ::crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef *>(data), size);
  }
} // namespace softgrain
