#pragma once
// A program's copies of the match stream it plays or watches: `--publish redis://HOST[:PORT]/MATCH`
// appends the entries to a Redis stream (RedisPublisher: its own thread, so the match never
// waits; an outage is logged once and retried), `--record FILE` keeps them as a match record
// (saved at the end, atomically). The host hands it its delayed stream, a spectator every
// entry it receives, the headless runner the entries it cuts.

#include <boost/program_options.hpp>
#include <chrono>
#include <memory>
#include <string>

#include "game/match_recorder.h"
#include "game/redis_publisher.h"
#include "game/stream_sink.h"

namespace kumite::app {

/// Where the copies go.
struct StreamOutputsConfig {
  /// Only published to `url`.
  static StreamOutputsConfig publishing(std::string url, std::string who, bool quiet) {
    StreamOutputsConfig c;
    c.publish_url = std::move(url);
    c.who = std::move(who);
    c.quiet = quiet;
    return c;
  }

  std::string publish_url;     ///< redis://HOST[:PORT]/MATCH (empty: not published)
  std::string record_path;     ///< a record file (empty: not recorded)
  std::string replay_folder;   ///< a window's replays folder: the record is kept there too (empty: not kept)
  std::string who = "kumite";  ///< log lines start with "WHO: "
  bool quiet = false;          ///< only failures are logged
};

/// Publishes and/or records one match stream.
class StreamOutputs final : public StreamSink {
 public:
  /// Starts publishing (in the background) when asked; throws UsageError for a malformed
  /// address. `model` must outlive it.
  StreamOutputs(const Model& model, StreamOutputsConfig config);
  /// finish() if not done yet.
  ~StreamOutputs() override;

  void put(const StreamEntry& entry) override;
  /// True when anything is published or recorded.
  bool active() const { return publisher_ || recording(); }
  /// Gives Redis up to `drain` for what is still queued (says what could not be sent), then
  /// saves the record if it has a match; idempotent.
  void finish(std::chrono::milliseconds drain = std::chrono::milliseconds(3000));

 private:
  void log(const std::string& line, bool failure) const;
  bool recording() const { return !config_.record_path.empty() || !config_.replay_folder.empty(); }

  StreamOutputsConfig config_;
  std::unique_ptr<RedisPublisher> publisher_;
  MatchRecorder recorder_;
  bool finished_ = false;
};

/// Adds --publish to `o`; `what` is what gets published ("the match", "the match as you watch it").
void addPublishOption(boost::program_options::options_description& o, const std::string& what);
/// Adds --record to `o` (the same words).
void addRecordOption(boost::program_options::options_description& o, const std::string& what);
/// The outputs --publish and --record in `vm` ask for, and with `window` the replays folder
/// (null when there is nothing to write).
std::unique_ptr<StreamOutputs> streamOutputsFrom(const boost::program_options::variables_map& vm, const Model& model,
                                                 const std::string& who, bool quiet, bool window);

}  // namespace kumite::app
