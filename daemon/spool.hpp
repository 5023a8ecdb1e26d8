#pragma once
// The spool protocol, the daemon's only interface to its consumers (README-daemon.md):
//   out/<id>.<format>  model files (and <id>.png, the preview), complete before their record
//                      appears
//   out/<id>.json      the record, renamed into out/ last: its presence means the model is complete
//   failed/<name>      a quarantined watch input, failed/<name>.json saying why (<name>~N when
//                      the name is taken: nothing in failed/ is ever replaced)
//   processing/        watch inputs claimed and not yet retired; done/ kept inputs (after = "keep")
//   attempts/          per input in processing/, the runs that died on it (the crash-loop guard)
//   tmp/               staging; nothing in it is ever read by consumers, emptied at start
//   status.json        replaced atomically at least once a second

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "daemon/frame_result.hpp"

namespace shadescan {

// A result's files written and fsynced in a staging folder of tmp/, not yet in out/. Staging is
// the expensive part of a publish (encoding, writing, fsync) and runs on the pipeline's workers;
// committing is renames and two directory fsyncs, in capture order on the daemon's thread. A
// staged publish never committed removes its folder.
class StagedPublish {
 public:
  StagedPublish() = default;
  StagedPublish(StagedPublish&& other) noexcept;
  StagedPublish& operator=(StagedPublish&& other) noexcept;
  ~StagedPublish();

 private:
  friend class Spool;
  void discard() noexcept;
  std::string id_;
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;  // model files, then the record last
};

class Spool {
 public:
  // Creates the folders that are missing and empties tmp/; removes model files in out/ that have
  // no record (a publish cut short by a crash). Throws Error(io) naming the path that fails, also
  // when the spool cannot be written (a read-only mount).
  explicit Spool(std::filesystem::path root);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path out() const { return root_ / "out"; }
  std::filesystem::path tmp() const { return root_ / "tmp"; }
  std::filesystem::path failed() const { return root_ / "failed"; }
  std::filesystem::path processing() const { return root_ / "processing"; }
  std::filesystem::path done() const { return root_ / "done"; }

  // Writes one file per format of result.model (none for a failed frame: a failure record) and
  // the record, with "files" added, into a folder of tmp/: a model file per model format, and
  // for "png" (preview_format) <id>.png, the model drawn from three-quarters (render's iso
  // view) at `preview_size`. Safe to call from several threads at once. Throws Error(io) when
  // the file system fails, leaving nothing behind; Error(usage) for an unknown format, or "obj"
  // with "png"; Error(bad_input) or Error(internal) for a model the writers refuse.
  StagedPublish stage(const FrameResult& result, const std::vector<std::string>& formats,
                      const cv::Mat& texture,
                      cv::Size preview_size = OutputConfig{}.preview_size) const;
  // Fsyncs the staged files (staging does not, so that a worker never waits on the disk), then
  // moves them into out/<id>.*, the record last. Publishing an ID again replaces it. Throws
  // Error(io) on any failure, a full disk's ENOSPC at fsync included, leaving no file of this ID
  // in out/.
  void commit(StagedPublish staged);
  // stage, then commit.
  void publish(const FrameResult& result, const std::vector<std::string>& formats,
               const cv::Mat& texture, cv::Size preview_size = OutputConfig{}.preview_size);

  // failed/<as>.json, atomically, and returns <as>: `name` (cut to 240 bytes), or name~N when
  // failed/ already holds that name or its record. The record's "input" is the full name.
  // Throws Error(io).
  std::string write_failure(const std::string& name, const FrameResult& result);

  // Removes the records published longest ago (then their files) beyond `keep`; 0 keeps
  // everything. Publish order, not capture time: an input's time is its writer's choice.
  void retain(int keep);

  // status.json, atomically. Throws Error(io).
  void write_status(const nlohmann::json& status);

  std::size_t records() const { return ids_.size(); }

 private:
  struct Entry {
    std::uint64_t order = 0;         // when published
    std::vector<std::string> files;  // its model files in out/, the record not included
  };
  void remove_id(const std::string& id) noexcept;
  void remember(const std::string& id, std::vector<std::string> files);

  std::filesystem::path root_;
  std::map<std::string, Entry> ids_;               // records in out/
  std::map<std::uint64_t, std::string> by_order_;  // the same, oldest publish first
  std::uint64_t next_order_ = 0;
  mutable std::atomic<std::uint64_t> next_stage_{0};  // names staging folders apart
};

// Spool::stage, except that a model the writers refuse (an Error of any kind but io: a vertex
// that is not a finite point, say) makes the frame a failure, kind internal, staged as its
// record: written again, the same model would be refused again, and a frame retried as if the
// disk were full would hold every later frame back for good. Throws what staging the record
// throws: Error(io), or Error(usage) for formats stage refuses whatever the frame.
StagedPublish stage_frame(const Spool& spool, FrameResult& result,
                          const std::vector<std::string>& formats, const cv::Mat& texture,
                          cv::Size preview_size = OutputConfig{}.preview_size);

}  // namespace shadescan
