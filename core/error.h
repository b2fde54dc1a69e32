// tthex -- errors. A library function that cannot do its job throws a
// tthex::Error naming what was wrong and where; asserts are for our own bugs.
#pragma once

#include <stdexcept>
#include <string>

namespace tthex {

//! Base of every error tthex throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Bad input data: malformed file, NaN coordinates, missing node, ...
class InvalidInput : public Error {
 public:
  using Error::Error;
};

//! A bound the caller set would be exceeded (a point or element budget):
//! the request is refused rather than run without end.
class LimitExceeded : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

//! A file could not be opened, read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

//! Mesh topology violates a requirement (open surface, non-manifold face...).
class TopologyError : public Error {
 public:
  using Error::Error;
};

//! A third-party backend (TetGen, CGAL) failed.
class BackendError : public Error {
 public:
  using Error::Error;
};

}  // namespace tthex

//! Always-on check (MFEM_VERIFY): throws tthex::Error with the message.
#define TTHEX_CHECK(cond, msg)                           \
  do {                                                   \
    if (!(cond)) throw ::tthex::Error(std::string(msg)); \
  } while (false)
