#include "lib/ur/bridge_records.h"

#include "lib/common/check.h"

namespace unveil {
namespace {

constexpr char kStateMagic[4] = {'U', 'V', 'U', 'S'};
constexpr char kCommandMagic[4] = {'U', 'V', 'U', 'C'};
constexpr std::uint32_t kVersion = 1;

void PutJoints(std::string* out, const Joints& q) {
  for (int i = 0; i < 6; ++i) PutLittleEndian(out, q[i]);
}
Joints GetJoints(const char* bytes, std::size_t offset) {
  Joints q;
  for (int i = 0; i < 6; ++i) q[i] = GetLittleEndian<double>(bytes, offset + 8 * static_cast<std::size_t>(i));
  return q;
}

}  // namespace

UrCommandKind KindOf(const UrCommand& command) {
  if (command.speed) return UrCommandKind::kSpeed;
  return command.mode == UrDriverMode::kHalted ? UrCommandKind::kHalted : UrCommandKind::kStop;
}

std::optional<UrState> UrStateReader::Next() {
  char record[kUrStateRecordBytes];
  const std::size_t have = source_.Fill(record, sizeof(record));
  if (have == 0) return std::nullopt;
  const std::string where = source_.name() + ": state " + std::to_string(states_);
  UNVEIL_THROW_UNLESS(have == sizeof(record),
                      where << ": the stream ends inside it (" << have << " of " << sizeof(record) << " bytes)");
  UNVEIL_THROW_UNLESS(std::memcmp(record, kStateMagic, 4) == 0, where << ": not a state record (no UVUS at its start)");
  const auto version = GetLittleEndian<std::uint32_t>(record, 4);
  UNVEIL_THROW_UNLESS(version == kVersion, where << ": version " << version << ", this reader reads " << kVersion);
  UrState state;
  state.utime = GetLittleEndian<std::int64_t>(record, 8);
  state.q = GetJoints(record, 16);
  state.qdot = GetJoints(record, 64);
  state.safety_mode = GetLittleEndian<std::int32_t>(record, 112);
  state.robot_mode = GetLittleEndian<std::int32_t>(record, 116);
  ++states_;
  return state;
}

std::string EncodeUrState(const UrState& state) {
  std::string out(kStateMagic, 4);
  PutLittleEndian(&out, kVersion);
  PutLittleEndian(&out, static_cast<std::int64_t>(state.utime));
  PutJoints(&out, state.q);
  PutJoints(&out, state.qdot);
  PutLittleEndian(&out, static_cast<std::int32_t>(state.safety_mode));
  PutLittleEndian(&out, static_cast<std::int32_t>(state.robot_mode));
  PutLittleEndian(&out, std::uint32_t{0});
  PutLittleEndian(&out, std::uint32_t{0});
  return out;
}

std::string EncodeUrCommand(const UrCommand& command) {
  std::string out(kCommandMagic, 4);
  PutLittleEndian(&out, kVersion);
  PutLittleEndian(&out, static_cast<std::int64_t>(command.state_utime));
  PutLittleEndian(&out, static_cast<std::int32_t>(KindOf(command)));
  PutLittleEndian(&out, std::uint32_t{0});
  PutJoints(&out, command.speed ? command.qdot : Joints::Zero());
  return out;
}

UrCommandRecord DecodeUrCommand(const std::string& bytes, const std::string& name) {
  UNVEIL_THROW_UNLESS(bytes.size() == kUrCommandRecordBytes && std::memcmp(bytes.data(), kCommandMagic, 4) == 0,
                      name << ": not a command record (" << bytes.size() << " bytes)");
  UrCommandRecord record;
  record.utime = GetLittleEndian<std::int64_t>(bytes.data(), 8);
  const auto kind = GetLittleEndian<std::int32_t>(bytes.data(), 16);
  UNVEIL_THROW_UNLESS(kind >= 0 && kind <= 2, name << ": command kind " << kind << ", expected 0, 1 or 2");
  record.kind = static_cast<UrCommandKind>(kind);
  record.qdot = GetJoints(bytes.data(), 24);
  return record;
}

}  // namespace unveil
