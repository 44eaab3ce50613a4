#include "game/record_file.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <system_error>
#include <unistd.h>

#include "kumite/sim/bytes.h"
#include "kumite/sim/hash.h"
#include "kumite/version.h"
#include "net/wire.h"

namespace kumite {
namespace {

constexpr std::size_t kPrefixBytes = 4 + 2;  // magic and version: the same in every version
constexpr std::size_t kV1BatchFrames = 240;

std::string hex(std::span<const std::uint8_t> bytes) {
  std::string s;
  char buf[4];
  for (std::uint8_t b : bytes) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    s += buf;
  }
  return s;
}

Record decodeV2(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < kPrefixBytes + 8) throw RecordError(name + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  const std::size_t body = bytes.size() - 8;
  ByteReader tail(bytes.subspan(body), name);
  const std::uint64_t checksum = tail.u64();
  ByteReader r(bytes.first(body), name);
  Record rec;
  try {
    r.u32();
    rec.version = r.u16();
    rec.program_version = r.str(kMaxStreamProgramBytes);
    rec.model_hash = r.u64();
    rec.recorder = r.u8();
    if (rec.recorder > kRecordNoFighter) r.fail("recorder " + std::to_string(rec.recorder) + " is not 0, 1 or 2");
    const std::uint32_t count = r.u32();
    if (count == 0 || count > kMaxRecordEntries) r.fail("entry count " + std::to_string(count) + " is out of range");
    // Each entry takes at least 5 bytes: a count the file cannot hold is truncation, found
    // before anything is allocated for it.
    if (static_cast<std::uint64_t>(count) * 5 > r.remaining())
      throw RecordError(name + ": truncated: " + std::to_string(count) + " entries announced, " + std::to_string(r.remaining()) +
                        " bytes left");
    rec.entries.reserve(count);
    for (std::uint32_t i = 0; i < count; ++i) {
      if (r.remaining() < 4)
        throw RecordError(name + ": truncated after entry " + std::to_string(i) + " of " + std::to_string(count));
      const std::uint32_t length = r.u32();
      if (length == 0 || length > kMaxStreamEntryBytes)
        r.fail("entry " + std::to_string(i) + " has length " + std::to_string(length));
      if (length > r.remaining())
        throw RecordError(name + ": truncated inside entry " + std::to_string(i) + " of " + std::to_string(count));
      try {
        rec.entries.push_back(decodeStreamEntry(r.raw(length)));
      } catch (const DecodeError& e) {
        throw RecordError(name + ": entry " + std::to_string(i) + ": " + e.what());
      }
    }
    r.expectEnd();
  } catch (const DecodeError& e) {
    throw RecordError(e.what());
  }
  if (hashBytes(bytes.first(body)) != checksum) throw RecordError(name + ": damaged (the checksum does not match its bytes)");
  if (!std::holds_alternative<StreamHeader>(rec.entries.front())) throw RecordError(name + ": the first entry is not the header");
  if (std::get<StreamHeader>(rec.entries.front()).model_hash != rec.model_hash)
    throw RecordError(name + ": the header's model hash differs from the file's");
  return rec;
}

}  // namespace

const StreamHeader& Record::header() const {
  if (entries.empty() || !std::holds_alternative<StreamHeader>(entries.front()))
    throw RecordError("match record: the first entry is not the header");
  return std::get<StreamHeader>(entries.front());
}

std::vector<std::uint8_t> encodeRecord(const Record& record) {
  if (record.entries.empty() || !std::holds_alternative<StreamHeader>(record.entries.front()))
    throw std::invalid_argument("a match record starts with its header");
  if (record.entries.size() > kMaxRecordEntries) throw std::invalid_argument("a match record holds at most 2^20 entries");
  if (record.recorder > kRecordNoFighter) throw std::invalid_argument("recorder must be 0, 1 or 2");
  ByteWriter w;
  w.u32(MatchRecord::kMagic);
  w.u16(kRecordVersion);
  w.str(record.program_version.substr(0, kMaxStreamProgramBytes));
  w.u64(record.model_hash);
  w.u8(record.recorder);
  w.u32(static_cast<std::uint32_t>(record.entries.size()));
  for (const StreamEntry& e : record.entries) {
    const std::vector<std::uint8_t> bytes = encodeStreamEntry(e);
    w.u32(static_cast<std::uint32_t>(bytes.size()));
    w.raw(bytes);
  }
  w.u64(hashBytes(w.bytes()));
  return w.take();
}

Record decodeRecord(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < kPrefixBytes) {
    if (bytes.empty()) throw RecordError(name + ": empty file, not a match record");
    throw RecordError(name + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  }
  ByteReader prefix(bytes, name);
  const std::uint32_t magic = prefix.u32();
  const std::uint16_t version = prefix.u16();
  if (magic != MatchRecord::kMagic)
    throw RecordError(name + ": not a Kumite match record (it starts with " + hex(bytes.first(4)) +
                      ", a record with 4b4d5243 \"KMRC\")");
  if (version == 0 || version > kRecordVersion)
    throw RecordError(name + ": record version " + std::to_string(version) + " is newer than this build reads (1 to " +
                      std::to_string(kRecordVersion) + "); a later Kumite wrote it");
  if (version == 2) return decodeV2(bytes, name);
  Record rec;
  try {
    rec = recordFromV1(MatchRecord::fromBytes(bytes));
  } catch (const DecodeError& e) {
    throw RecordError(name + " (version 1): " + e.what());
  }
  // Version 1 checked less than the stream does (action ranges, for one): what the stream
  // codec refuses is refused here too, so every record read can be replayed and saved again.
  for (const StreamEntry& e : rec.entries) {
    try {
      encodeStreamEntry(e);
    } catch (const std::invalid_argument& err) {
      throw RecordError(name + " (version 1): " + err.what());
    }
  }
  return rec;
}

void writeFileAtomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  // The temporary name is unique per process, so two programs saving to one folder never
  // write the same temporary file.
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + path.string() + " (cannot create " + tmp.string() + ")");
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error("error writing " + path.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

void saveRecord(const std::filesystem::path& path, const Record& record) { writeFileAtomically(path, encodeRecord(record)); }

Record loadRecord(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw RecordError(path.string() + ": is a folder, not a match record");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordError("cannot read " + path.string());
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return decodeRecord(bytes, path.string());
}

namespace {

// A version-1 text as the stream carries it: cut to `max` bytes at a character boundary; one
// the stream would refuse (version 1 never checked its texts) becomes a note, so the record
// still reads and can be saved again.
std::string streamText(const std::string& s, std::size_t max) {
  std::string t = s.substr(0, max);
  while (!t.empty() && t.size() < s.size() && (static_cast<unsigned char>(s[t.size()]) & 0xC0) == 0x80) t.pop_back();
  return net::textProblem(t, max).empty() ? t : std::string("(unreadable text)");
}

// The stream of a version-1 record; with `model`, snapshots of the start and of `keyframes`
// (batches are cut at them).
// A task the stream can carry (a Move target further than the codec allows is shown as guard).
Task streamable(const Task& t) {
  if (t.kind == TaskKind::Move && t.position.cwiseAbs().maxCoeff() > kMaxStreamTaskPosition) return Task{};
  if (t.kind == TaskKind::Punch && t.target != HitTarget::Head && t.target != HitTarget::Chest) return Task{};
  if (t.kind != TaskKind::Punch && t.target != HitTarget::None) return Task{};
  return t;
}

Record convertV1(const MatchRecord& v1, const Model* model, const std::map<std::uint32_t, MatchState>& keyframes,
                 std::span<const std::array<FighterTasks, 2>> tasks) {
  Record rec;
  rec.version = 1;
  rec.model_hash = v1.model_hash;
  rec.recorder = v1.local_fighter;
  StreamHeader h;
  h.model_hash = v1.model_hash;
  h.seed = v1.seed;
  h.start_distance = v1.start_distance;
  h.names = v1.names;
  for (auto& n : h.names) n = streamText(n, kMaxStreamNameBytes);
  h.hash_interval = std::max<std::uint16_t>(1, v1.hash_interval);
  h.input_delay = std::min<std::uint8_t>(v1.input_delay, 30);
  rec.entries.emplace_back(h);
  if (model) rec.entries.emplace_back(snapshotOf(initialState(*model, v1.start_distance), *model));

  // The host's hash of each checked frame: the recorder's own if it was the host, else the
  // one the host sent (the stream's Hash entries are the host's).
  std::map<std::uint32_t, std::uint64_t> host_hashes;
  for (const MatchRecord::Check& c : v1.checks) host_hashes.emplace(c.frame, v1.local_fighter == 0 ? c.own : c.peer);
  auto next_hash = host_hashes.begin();
  auto next_desync = v1.desyncs.begin();
  auto next_key = keyframes.upper_bound(0);
  const auto entriesAt = [&](std::uint32_t frame) {
    // What belongs to the state of `frame` goes before the frames that step past it: its
    // hash, the desyncs logged there, its keyframe.
    for (; next_hash != host_hashes.end() && next_hash->first <= frame; ++next_hash)
      rec.entries.emplace_back(StreamHash{next_hash->first, next_hash->second});
    for (; next_desync != v1.desyncs.end() && next_desync->frame <= frame; ++next_desync)
      rec.entries.emplace_back(StreamDesync{next_desync->frame, streamText(next_desync->text, kMaxStreamTextBytes)});
    for (; model && next_key != keyframes.end() && next_key->first <= frame; ++next_key)
      if (next_key->first == frame && next_key->second.frame == frame)
        rec.entries.emplace_back(snapshotOf(next_key->second, *model));
  };
  const std::size_t n = v1.actions.size();
  for (std::size_t first = 0; first < n;) {
    entriesAt(static_cast<std::uint32_t>(first));
    std::size_t end = std::min(n, first + kV1BatchFrames);
    if (model && next_key != keyframes.end() && next_key->first > first) end = std::min<std::size_t>(end, next_key->first);
    StreamFrames batch;
    batch.first_frame = static_cast<std::uint32_t>(first);
    for (std::size_t f = first; f < end; ++f) {
      StreamFrame frame{v1.actions[f], {}};
      if (f < tasks.size())
        for (std::size_t i = 0; i < 2; ++i)
          for (std::size_t hand = 0; hand < 2; ++hand) frame.tasks[i][hand] = streamable(tasks[f][i][hand]);
      batch.frames.push_back(frame);
    }
    rec.entries.emplace_back(std::move(batch));
    first = end;
  }
  entriesAt(static_cast<std::uint32_t>(n));  // the final state's hash, desyncs and snapshot
  entriesAt(UINT32_MAX);
  StreamEnd end;
  end.final_frame = v1.final_frame;
  end.final_hash = v1.final_hash;
  end.score = v1.score;
  end.result = v1.result;
  end.end = v1.end;
  end.agreed = v1.agreed;
  end.reason = streamText(v1.reason, kMaxStreamTextBytes);
  rec.entries.emplace_back(end);
  return rec;
}

}  // namespace

Record recordFromV1(const MatchRecord& v1) { return convertV1(v1, nullptr, {}, {}); }

Record recordOfNetworkMatch(const Model& model, const MatchRecord& match, const std::map<std::uint32_t, MatchState>& keyframes,
                            std::span<const std::array<FighterTasks, 2>> tasks) {
  Record r = convertV1(match, &model, keyframes, tasks);
  r.version = kRecordVersion;
  r.program_version = programVersion();
  return r;
}

std::string modelMismatch(const Model& model, const Record& record, std::uint64_t hash) {
  if (hash == model.hash()) return "";
  std::string why;
  for (const StreamEntry& e : record.entries)
    if (const auto* s = std::get_if<StreamSnapshot>(&e)) {
      const int v = MatchState::versionOf(s->state);
      if (v >= 0 && v != MatchState::kVersion)
        why = "its states are state version " + std::to_string(v) + ", this build reads " + std::to_string(MatchState::kVersion) +
              " (it was written by " + (record.program_version.empty() ? std::string("another build") : record.program_version) +
              (v < MatchState::kVersion ? ", an older build" : "") + "); ";
      break;
    }
  return why + "the record was played with another model (hash " + hashHex(hash) + "; this program's data has " +
         hashHex(model.hash()) + "): use --data with the data folder it was played with" +
         (why.empty() ? "" : ", and a build that reads its states");
}

std::string programVersion() { return versionLine("kumite"); }

}  // namespace kumite
