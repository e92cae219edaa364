#pragma once
/// @file
/// Fixed-layout little-endian records from a source of bytes (a pipe): how
/// the Python processes on the vendors' SDKs (scripts/) hand camera frames
/// (lib/perception/rgbd_frame_stream.h) and arm states (lib/ur/bridge_records.h)
/// to unveil's C++ nodes.

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

namespace unveil {

/// The value of type T at `offset` of little-endian `bytes` (the hosts unveil
/// runs on are little-endian: HostIsLittleEndian()).
template <typename T>
T GetLittleEndian(const char* bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes + offset, sizeof(T));
  return value;
}
/// Appends `value`'s little-endian bytes to `out`.
template <typename T>
void PutLittleEndian(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}
bool HostIsLittleEndian();

class ByteSource {
 public:
  /// read(buffer, n) returns how many bytes it gave (at most n), 0 at the end.
  using Read = std::function<std::size_t(char* buffer, std::size_t n)>;
  /// `name` names the source in errors ("camera pipe"). Throws InputError on a
  /// host that is not little-endian.
  ByteSource(Read read, std::string name);
  /// A file descriptor's bytes (a pipe), read again on EINTR; InputError
  /// "NAME: read failed: ..." for another error.
  static ByteSource FromDescriptor(int fd, std::string name);
  /// Reads until `n` bytes are in `buffer` or the source ends; how many came.
  std::size_t Fill(char* buffer, std::size_t n);
  const std::string& name() const { return name_; }

 private:
  Read read_;
  std::string name_;
};

}  // namespace unveil
