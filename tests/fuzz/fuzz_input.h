// Shared by the fuzz targets: the input as a file for the readers that take a path, the
// contract every reader is held to, and a reader of typed values for the structured targets.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace dualpick::fuzz {

// The input written to a file of this process (targets run one input at a time); the name
// ends in `extension` because the mesh and cloud readers choose their parser by it.
inline std::string writeInput(const uint8_t* data, size_t size, const std::string& extension) {
  static const std::string stem = "/tmp/dualpick_fuzz_" + std::to_string(::getpid()) + "_input";
  const std::string path = stem + extension;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

// The house rule for bad input: a std::exception whose message names the file it came from.
// Anything else (another exception type, an error that does not say which file, a crash or a
// sanitizer report) is a finding: abort so that libFuzzer keeps the input.
template <class Read>
void expectNamedError(const std::string& path, Read&& read) {
  try {
    read();
  } catch (const std::exception& e) {
    if (std::string(e.what()).find(path) == std::string::npos) {
      std::fprintf(stderr, "fuzz: the error does not name '%s': %s\n", path.c_str(), e.what());
      std::abort();
    }
  }
}

// Typed values drawn from the front of the input; zeros once it is used up.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  template <class T>
  T take() {
    T v{};
    const size_t n = std::min(sizeof(T), size_ - pos_);
    std::memcpy(&v, data_ + pos_, n);
    pos_ += n;
    return v;
  }
  // An integer in [0, bound) (0 when bound is 0).
  uint32_t below(uint32_t bound) { return bound == 0 ? 0 : take<uint32_t>() % bound; }
  std::string text(size_t max_length) {
    const size_t n = std::min<size_t>(below(static_cast<uint32_t>(max_length + 1)), size_ - pos_);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::vector<uint8_t> bytes(size_t max_length) {
    const size_t n = std::min<size_t>(below(static_cast<uint32_t>(max_length + 1)), size_ - pos_);
    std::vector<uint8_t> b(data_ + pos_, data_ + pos_ + n);
    pos_ += n;
    return b;
  }
  bool empty() const { return pos_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace dualpick::fuzz
