#include "lib/common/byte_source.h"

#include <cerrno>

#include <unistd.h>

#include "lib/common/check.h"

namespace unveil {

bool HostIsLittleEndian() {
  const std::uint16_t one = 1;
  char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

ByteSource::ByteSource(Read read, std::string name) : read_(std::move(read)), name_(std::move(name)) {
  UNVEIL_THROW_UNLESS(HostIsLittleEndian(), name_ << ": the records are little-endian; this host is not");
}

ByteSource ByteSource::FromDescriptor(int fd, std::string name) {
  const std::string who = name;
  return ByteSource(
      [fd, who](char* buffer, std::size_t n) -> std::size_t {
        for (;;) {
          const ssize_t got = ::read(fd, buffer, n);
          if (got >= 0) return static_cast<std::size_t>(got);
          UNVEIL_THROW_UNLESS(errno == EINTR, who << ": read failed: " << std::strerror(errno));
        }
      },
      std::move(name));
}

std::size_t ByteSource::Fill(char* buffer, std::size_t n) {
  std::size_t have = 0;
  while (have < n) {
    const std::size_t got = read_(buffer + have, n - have);
    if (got == 0) break;
    have += got;
  }
  return have;
}

}  // namespace unveil
