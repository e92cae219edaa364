#include "lib/replay/lcm_log_replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <ostream>
#include <thread>
#include <vector>

#include "lib/common/check.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "lib/loop/step_record.h"

namespace unveil {
namespace {

// Collects the twists the replayed servo publishes.
struct TwistSink {
  std::vector<twist_t> twists;
  void Handle(const lcm::ReceiveBuffer*, const std::string&, const twist_t* m) { twists.push_back(*m); }
};

}  // namespace

LogReplaySummary ReplayLcmLog(const std::string& path, const ServoNodeConfig& config, std::ostream* csv,
                              const LogReplayOptions& options) {
  UNVEIL_THROW_UNLESS(std::filesystem::is_regular_file(path), path << ": cannot open: no such file");
  lcm::LogFile log(path, "r");
  UNVEIL_THROW_UNLESS(log.good(), path << ": not an LCM log");
  lcm::LCM bus("memq://");
  UNVEIL_THROW_UNLESS(bus.good(), "memq:// LCM failed");
  ServoNode servo(&bus, config);
  TwistSink sink;
  bus.subscribe(kTwistChannel, &TwistSink::Handle, &sink);
  while (bus.handleTimeout(0) > 0) {  // (the servo's first parameters)
  }

  LogReplaySummary summary;
  std::map<std::int64_t, twist_t> logged;  // the run's twists, by utime
  CsvTableWriter<StepRecord> writer(csv, StepFieldsWithOwn(ReplayCsvColumns(), config.task.controller), "the CSV");
  StepRecord row;
  bool have_row = false;
  auto flush_row = [&]() {
    if (have_row) writer.Write(row);
  };
  // The servo answers a robot state when nothing waits behind it on its
  // bus; its log has the twist right after the input it had handled then.
  // So the input between two logged twists goes to the replayed servo in
  // one batch, which it handles as the run's servo did: the states in it
  // run through the task, the newest is answered with the map of the whole
  // batch. A log without twists (no servo ran) has every state answered.
  const bool has_twists = [&path]() {
    lcm::LogFile scan(path, "r");
    while (const lcm::LogEvent* event = scan.readNextEvent()) {
      if (event->channel == kTwistChannel) return true;
    }
    return false;
  }();
  struct Input {
    bool is_cloud;
    std::int64_t timestamp;
    std::vector<char> data;
  };
  std::vector<Input> batch;
  const auto wall_start = std::chrono::steady_clock::now();
  std::int64_t first_timestamp = -1;
  auto hand_over = [&]() {
    if (batch.empty()) return;
    if (options.realtime) {
      std::this_thread::sleep_until(wall_start +
                                    std::chrono::microseconds(batch.back().timestamp - first_timestamp));
    }
    // Re-publish the recorded bytes as they were, all queued before the servo handles the first.
    for (const Input& input : batch) {
      bus.publish(input.is_cloud ? kCloudChannel : kRobotStateChannel, input.data.data(),
                  static_cast<unsigned>(input.data.size()));
    }
    for (const Input& input : batch) {
      if (input.is_cloud) {
        flush_row();
        row = StepRecord();
        row.new_frame = true;
        row.frame = static_cast<int>(summary.clouds);
        row.file = path;
        have_row = true;
        ++summary.clouds;
      } else {
        ++summary.states;
      }
      bus.handleTimeout(0);  // (memq: this input; the servo's answer is queued after the batch's last)
      if (have_row) RecordController(servo.task(), &row);
    }
    while (bus.handleTimeout(0) > 0) {  // the answer, to the sink
    }
    batch.clear();
  };
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (first_timestamp < 0) first_timestamp = event->timestamp;
    if (event->channel == kTwistChannel) {
      hand_over();
      twist_t m;
      if (event->datalen >= 0 && DecodeMessage(event->data, static_cast<std::size_t>(event->datalen), &m, nullptr)) {
        logged[m.utime] = m;
      }
      continue;
    }
    if (event->channel != kCloudChannel && event->channel != kRobotStateChannel) continue;
    const char* bytes = static_cast<const char*>(event->data);
    batch.push_back({event->channel == kCloudChannel, event->timestamp,
                     std::vector<char>(bytes, bytes + std::max(0, event->datalen))});
    if (!has_twists) hand_over();
  }
  hand_over();
  flush_row();
  summary.bad_events = servo.counters().bad_clouds + servo.counters().bad_states;
  summary.twists_replayed = static_cast<long long>(sink.twists.size());
  for (const twist_t& t : sink.twists) {
    const auto found = logged.find(t.utime);
    if (found == logged.end()) continue;
    ++summary.twists_compared;
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
      worst = std::max({worst, std::abs(t.v[i] - found->second.v[i]), std::abs(t.w[i] - found->second.w[i])});
    }
    summary.max_difference = std::max(summary.max_difference, worst);
    if (worst > 1e-12) ++summary.twists_differing;
  }
  return summary;
}

}  // namespace unveil
