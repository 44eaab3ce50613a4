#include "stream_outputs.h"

#include <cstdio>
#include <ctime>

#include "cli.h"
#include "game/replay_folder.h"

namespace po = boost::program_options;

namespace kumite::app {

StreamOutputs::StreamOutputs(const Model& model, StreamOutputsConfig config)
    : config_(std::move(config)), recorder_(model, RecorderSetup{}) {
  if (config_.publish_url.empty()) return;
  RedisTarget target;
  try {
    target = parseRedisUrl(config_.publish_url);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--publish: ") + e.what());
  }
  RedisPublisherOptions o;
  const std::string who = config_.who;
  const bool quiet = config_.quiet;
  o.log = [who, quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "%s: redis: %s\n", who.c_str(), line.c_str());
  };
  publisher_ = std::make_unique<RedisPublisher>(target, o);
}

StreamOutputs::~StreamOutputs() { finish(std::chrono::milliseconds(1000)); }

void StreamOutputs::put(const StreamEntry& entry) {
  if (finished_) return;
  if (publisher_) publisher_->publish(entry);
  if (recording()) recorder_.add(entry);
}

void StreamOutputs::log(const std::string& line, bool failure) const {
  if (!config_.quiet || failure) std::fprintf(stderr, "%s: %s\n", config_.who.c_str(), line.c_str());
}

void StreamOutputs::finish(std::chrono::milliseconds drain) {
  if (finished_) return;
  finished_ = true;
  if (publisher_) {
    const bool all = publisher_->flush(drain);
    const RedisPublisherStatus s = publisher_->status();
    publisher_->close(std::chrono::milliseconds(0));
    const std::string url = publisher_->target().url();
    if (all)
      log("redis: published " + std::to_string(s.sent) + " entries to " + url, false);
    else
      log("redis: could not publish all entries: " + std::to_string(s.sent) + " entries to " + url + ", " +
              std::to_string(s.queued) + " still queued, " + std::to_string(s.dropped) + " dropped",
          true);
  }
  if (!recording()) return;
  if (!recorder_.hasMatch()) {
    if (!config_.record_path.empty()) log("no match record saved: the stream never started", true);
    return;
  }
  if (!config_.record_path.empty()) {
    try {
      recorder_.save(config_.record_path);
      log("match record saved to " + config_.record_path, false);
    } catch (const std::exception& e) {
      log(std::string("could not save the match record: ") + e.what(), true);
    }
  }
  if (!config_.replay_folder.empty() && recorder_.framesStepped() > 0) {
    try {
      log("replay kept as " + saveToReplayFolder(config_.replay_folder, recorder_.record(), std::time(nullptr)).string(), false);
    } catch (const std::exception& e) {
      log(std::string("could not keep the replay: ") + e.what(), true);
    }
  }
}

void addPublishOption(po::options_description& o, const std::string& what) {
  o.add_options()(
      "publish", po::value<std::string>()->value_name("redis://HOST[:PORT]/MATCH"),
      ("also append " + what + " to a Redis stream (kumite spectate redis://... watches it); Redis failing never stops it")
          .c_str());
}

void addRecordOption(po::options_description& o, const std::string& what) {
  o.add_options()(
      "record", po::value<std::string>()->value_name("FILE"),
      ("save " + what + " as a match record in FILE when it ends, however it ends (kumite replay FILE plays it)").c_str());
}

std::unique_ptr<StreamOutputs> streamOutputsFrom(const po::variables_map& vm, const Model& model, const std::string& who,
                                                 bool quiet, bool window) {
  StreamOutputsConfig c;
  if (vm.count("publish")) c.publish_url = vm["publish"].as<std::string>();
  if (vm.count("record")) c.record_path = vm["record"].as<std::string>();
  if (window)
    if (const auto folder = replayFolder()) c.replay_folder = folder->string();
  c.who = who;
  c.quiet = quiet;
  if (c.publish_url.empty() && c.record_path.empty() && c.replay_folder.empty()) return nullptr;
  return std::make_unique<StreamOutputs>(model, c);
}

}  // namespace kumite::app
