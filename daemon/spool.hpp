#pragma once
// The spool protocol, the daemon's only interface to its consumers (README-daemon.md):
//   out/<id>.<format>  model files, complete before their record appears
//   out/<id>.json      the record, renamed into out/ last: its presence means the model is complete
//   failed/<name>      a quarantined watch input, failed/<name>.json saying why
//   processing/        watch inputs claimed and not yet retired; done/ kept inputs (after = "keep")
//   tmp/               staging; nothing in it is ever read by consumers, emptied at start
//   status.json        replaced atomically at least once a second

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <set>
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

  // failed/<name>.json, atomically. Throws Error(io).
  void write_failure(const std::string& name, const FrameResult& result);

  // Removes the oldest records (then their files) beyond `keep`; 0 keeps everything.
  void retain(int keep);

  // status.json, atomically. Throws Error(io).
  void write_status(const nlohmann::json& status);

  std::size_t records() const { return ids_.size(); }

 private:
  void remove_id_files(const std::string& id, bool record_too);

  std::filesystem::path root_;
  std::set<std::string> ids_;  // records in out/, oldest first since IDs sort by capture time
};

}  // namespace shadescan
