#pragma once

// The archives of a checkpoint's payload and the serialisation of the standard
// containers the state is made of. Included only by the files that write or read a
// checkpoint; the classes themselves declare serialize() templates (as deal.II's
// Vector and Tensor do), instantiated there.
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/array.hpp>
#include <boost/serialization/deque.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

namespace softgrain
{
  /// The flags of a checkpoint's archives: no boost header (the file has its own),
  /// so that the payload is only the state.
  constexpr unsigned int state_archive_flags = boost::archive::no_header;
} // namespace softgrain
