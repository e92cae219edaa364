#include "lib/replay/lcm_log_replay.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <ostream>
#include <thread>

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

  LogReplaySummary summary;
  std::map<std::int64_t, twist_t> logged;  // the run's twists, by utime
  CsvTableWriter<StepRecord> writer(csv, StepFieldsWithOwn(ReplayCsvColumns(), config.task.controller), "the CSV");
  StepRecord row;
  bool have_row = false;
  auto flush_row = [&]() {
    if (have_row) writer.Write(row);
  };
  const auto wall_start = std::chrono::steady_clock::now();
  std::int64_t first_timestamp = -1;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (first_timestamp < 0) first_timestamp = event->timestamp;
    if (options.realtime) {
      std::this_thread::sleep_until(wall_start + std::chrono::microseconds(event->timestamp - first_timestamp));
    }
    if (event->channel == kTwistChannel) {
      twist_t m;
      if (event->datalen >= 0 && DecodeMessage(event->data, static_cast<std::size_t>(event->datalen), &m, nullptr)) {
        logged[m.utime] = m;
      }
      continue;
    }
    if (event->channel != kCloudChannel && event->channel != kRobotStateChannel) continue;
    const bool is_cloud = event->channel == kCloudChannel;
    if (is_cloud) {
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
    // Re-publish the recorded bytes as they were, and let the servo handle them.
    bus.publish(event->channel, event->data, static_cast<unsigned>(event->datalen));
    while (bus.handleTimeout(0) > 0) {
    }
    if (have_row) RecordController(servo.task(), &row);
  }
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
