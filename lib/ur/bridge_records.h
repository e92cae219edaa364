#pragma once
/// @file
/// The records unveil-ur's two processes exchange through pipes: the Python
/// bridge on ur_rtde (scripts/unveil_ur.py) writes one state record per RTDE
/// period to the C++ node's standard input, and reads one command record back
/// from its standard output. Little-endian, fixed size:
///
///   state, 128 bytes:   char magic[4] "UVUS"; uint32 version (1); int64 utime (µs, the host's clock);
///                       float64 q[6] (rad); float64 qdot[6] (rad/s);
///                       int32 safety_mode, robot_mode (UR's RTDE codes); uint32 reserved[2] (0)
///   command, 72 bytes:  char magic[4] "UVUC"; uint32 version (1); int64 utime (the state's it answers);
///                       int32 kind (0 stop: speedStop, 1 speed: speedJ(qdot), 2 halted: speedStop, for good);
///                       uint32 reserved (0); float64 qdot[6] (rad/s; 0 unless speed)

#include <cstdint>
#include <optional>
#include <string>

#include "lib/common/byte_source.h"
#include "lib/robot/ur_driver.h"

namespace unveil {

inline constexpr std::size_t kUrStateRecordBytes = 128;
inline constexpr std::size_t kUrCommandRecordBytes = 72;

enum class UrCommandKind : std::int32_t { kStop = 0, kSpeed = 1, kHalted = 2 };
UrCommandKind KindOf(const UrCommand& command);

class UrStateReader {
 public:
  explicit UrStateReader(ByteSource source) : source_(std::move(source)) {}
  /// The next state, or nothing when the stream ends between records;
  /// InputError "NAME: state N: ..." for a bad record or one cut short.
  std::optional<UrState> Next();
  long long states_read() const { return states_; }

 private:
  ByteSource source_;
  long long states_{0};
};

std::string EncodeUrState(const UrState& state);
std::string EncodeUrCommand(const UrCommand& command);
/// A command record's kind, utime and speeds; InputError "NAME: ..." for
/// bytes that are not one (the tests' and tools' reader).
struct UrCommandRecord {
  std::int64_t utime{0};
  UrCommandKind kind{UrCommandKind::kStop};
  Joints qdot{Joints::Zero()};
};
UrCommandRecord DecodeUrCommand(const std::string& bytes, const std::string& name);

}  // namespace unveil
