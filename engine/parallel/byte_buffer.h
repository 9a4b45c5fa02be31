#pragma once
// Flat byte encoding of plain values for messages between processes (MPI, engine/parallel):
// numbers are copied bit for bit (NaN payloads, -0 and infinities survive), strings and
// vectors carry a uint64 length. Both ends are the same buckle build on the same kind of host
// (a cluster job), so no byte-order or width conversion is done.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace buckle::parallel {

using Bytes = std::vector<char>;

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "ByteWriter::put needs a trivially copyable type");
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void put_string(const std::string& s) {
    put<uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "ByteWriter::put_vector needs a trivially copyable type");
    put<uint64_t>(v.size());
    const size_t at = bytes_.size();
    bytes_.resize(at + v.size() * sizeof(T));
    if (!v.empty()) std::memcpy(bytes_.data() + at, v.data(), v.size() * sizeof(T));
  }
  const Bytes& bytes() const { return bytes_; }
  Bytes take() { return std::move(bytes_); }

 private:
  Bytes bytes_;
};

// Throws std::runtime_error when a message is shorter than what is read from it.
class ByteReader {
 public:
  ByteReader(const char* data, size_t size) : data_(data), size_(size) {}
  explicit ByteReader(const Bytes& b) : ByteReader(b.data(), b.size()) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>, "ByteReader::get needs a trivially copyable type");
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  std::string get_string() {
    const uint64_t n = get<uint64_t>();
    const char* p = take(n);
    return std::string(p, p + n);
  }
  template <class T>
  std::vector<T> get_vector() {
    const uint64_t n = get<uint64_t>();
    if (n > (size_ - at_) / (sizeof(T) ? sizeof(T) : 1)) truncated();
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    return v;
  }
  bool at_end() const { return at_ == size_; }

 private:
  const char* take(uint64_t n) {
    if (n > size_ - at_) truncated();
    const char* p = data_ + at_;
    at_ += n;
    return p;
  }
  [[noreturn]] void truncated() const {
    throw std::runtime_error("message truncated: " + std::to_string(size_) + " bytes");
  }
  const char* data_;
  size_t size_;
  size_t at_ = 0;
};

}  // namespace buckle::parallel
