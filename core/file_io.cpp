#include "core/file_io.h"

#include "core/error.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace tthex {

AtomicWriter::AtomicWriter(std::string path) : path_(std::move(path)) {
  tmp_ = path_ + ".tmp-" + std::to_string(::getpid());
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw IoError(path_ + ": cannot write: " + std::strerror(errno));
  buf_ = new char[kBuf];
}

AtomicWriter::~AtomicWriter() {
  delete[] buf_;
  if (f_) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicWriter::put(const char* p, std::size_t n) {
  while (n > 0) {
    if (len_ == kBuf) flush();
    const std::size_t k = std::min(n, kBuf - len_);
    std::memcpy(buf_ + len_, p, k);
    len_ += k;
    p += k;
    n -= k;
  }
}

void AtomicWriter::flush() {
  if (len_ && std::fwrite(buf_, 1, len_, f_) != len_) failed_ = true;
  len_ = 0;
}

void AtomicWriter::commit() {
  flush();
  const bool bad = failed_ || std::ferror(f_) != 0;
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (bad || rc != 0) {
    std::remove(tmp_.c_str());
    throw IoError(path_ + ": write failed: " + std::strerror(errno));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp_.c_str());
    throw IoError(path_ + ": cannot rename temporary file: " + why);
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path + ": is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError(path + ": cannot open: " + std::strerror(errno));
  std::string s;
  char tmp[1 << 16];
  std::size_t n;
  while ((n = std::fread(tmp, 1, sizeof tmp, f)) > 0) s.append(tmp, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) throw IoError(path + ": read error");
  return s;
}

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace tthex
