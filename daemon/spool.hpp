#pragma once
// The spool protocol, the daemon's only interface to its consumers (README-daemon.md):
//   out/<id>.<format>  model files, complete before their record appears
//   out/<id>.json      the record, renamed into out/ last: its presence means the model is complete
//   failed/<name>      a quarantined watch input, failed/<name>.json saying why (<name>~N when
//                      the name is taken: nothing in failed/ is ever replaced)
//   processing/        watch inputs claimed and not yet retired; done/ kept inputs (after = "keep")
//   attempts/          per input in processing/, the runs that died on it (the crash-loop guard)
//   tmp/               staging; nothing in it is ever read by consumers, emptied at start
//   status.json        replaced atomically at least once a second

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "daemon/frame_result.hpp"

namespace shadescan {

class Spool {
 public:
  // Creates the folders that are missing and empties tmp/; removes model files in out/ that have
  // no record (a publish cut short by a crash). Throws Error(io) naming the path that fails.
  explicit Spool(std::filesystem::path root);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path out() const { return root_ / "out"; }
  std::filesystem::path tmp() const { return root_ / "tmp"; }
  std::filesystem::path failed() const { return root_ / "failed"; }
  std::filesystem::path processing() const { return root_ / "processing"; }
  std::filesystem::path done() const { return root_ / "done"; }

  // Writes one file per format of result.model (none for a failed frame: a failure record) and
  // then the record, with "files" added, into out/<result.id>.*. Publishing an ID again replaces
  // it. Throws Error(io) on any failure, leaving no file of this ID in out/ and nothing in tmp/.
  void publish(const FrameResult& result, const std::vector<std::string>& formats,
               const cv::Mat& texture);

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
  void remove_id_files(const std::string& id, bool record_too);
  void forget(const std::string& id);
  void remember(const std::string& id);

  std::filesystem::path root_;
  std::map<std::string, std::uint64_t> ids_;       // records in out/ -> when published
  std::map<std::uint64_t, std::string> by_order_;  // the same, oldest publish first
  std::uint64_t next_order_ = 0;
};

}  // namespace shadescan
