/**
 * \file config_error.h
 * \brief The one exception type the io module throws: bad files, keys and values.
 */
#pragma once

#include <stdexcept>
#include <string>

namespace edgegrasp {
namespace io {

/** A file could not be read or holds a bad value; what() names file, key and
 * expectation. */
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace io
} // namespace edgegrasp
