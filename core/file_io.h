// tthex -- atomic, buffered file output and whole-file input.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace tthex {

//! Writes to "<path>.tmp-<pid>" in the target folder and renames onto path in
//! commit(); destroyed without commit() it removes the temporary, so a failed
//! write never leaves a half-written file. Output is buffered; numbers are
//! formatted with std::to_chars (shortest round-trip form for doubles).
class AtomicWriter {
 public:
  //! \throw IoError when the temporary cannot be created.
  explicit AtomicWriter(std::string path);
  ~AtomicWriter();
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;

  AtomicWriter& operator<<(std::string_view s) {
    put(s.data(), s.size());
    return *this;
  }
  AtomicWriter& operator<<(char c) {
    if (len_ == kBuf) flush();
    buf_[len_++] = c;
    return *this;
  }
  AtomicWriter& operator<<(double v) { return num(v); }
  AtomicWriter& operator<<(float v) { return num(v); }
  AtomicWriter& operator<<(int v) { return num(v); }
  AtomicWriter& operator<<(long v) { return num(v); }
  AtomicWriter& operator<<(long long v) { return num(v); }
  AtomicWriter& operator<<(unsigned v) { return num(v); }
  AtomicWriter& operator<<(unsigned long v) { return num(v); }
  AtomicWriter& operator<<(unsigned long long v) { return num(v); }
  void put(const char* p, std::size_t n);
  //! Flushes, closes and renames onto the target. \throw IoError
  void commit();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kBuf = 1 << 20;
  template <class T>
  AtomicWriter& num(T v) {
    if (len_ + 32 > kBuf) flush();
    auto r = std::to_chars(buf_ + len_, buf_ + len_ + 32, v);
    len_ = static_cast<std::size_t>(r.ptr - buf_);
    return *this;
  }
  void flush();
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  char* buf_ = nullptr;
  std::size_t len_ = 0;
  bool failed_ = false;
};

//! Reads a whole file. \throw IoError naming the file when it cannot be read.
std::string read_file(const std::string& path);

//! Lower-case extension of a path including the dot (".vtu"), or "".
std::string extension(const std::string& path);

}  // namespace tthex
