#include "daemon/spool.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "base/error.hpp"
#include "base/files.hpp"
#include "daemon/record.hpp"
#include "io/model_files.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

// "<id>.<format>" and "<id>.json": IDs hold no dot, so the stem before the first dot is the ID.
std::string id_of(const std::string& file_name) { return file_name.substr(0, file_name.find('.')); }

// Every record and status.json is written through this. JSON text is UTF-8, but inbox names (and
// the error messages naming them) are whatever bytes a writer chose: an invalid sequence becomes
// U+FFFD instead of an exception that would stop the daemon on every restart.
std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace

Spool::Spool(fs::path root) : root_(std::move(root)) {
  for (const fs::path& dir : {root_, out(), tmp(), failed(), processing(), done()})
    ensure_directory(dir);
  std::error_code ec;
  for (fs::directory_iterator it(tmp(), ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
  std::vector<std::string> names;
  for (fs::directory_iterator it(out(), ec), end; !ec && it != end; it.increment(ec))
    names.push_back(it->path().filename().string());
  if (ec) throw Error(ErrorKind::io, "cannot list " + out().string() + ": " + ec.message());
  // Records of earlier runs, in the order they were written (the daemon set their mtime, not a
  // writer), ID breaking ties.
  std::vector<std::pair<fs::file_time_type, std::string>> records;
  for (const std::string& name : names) {
    if (!name.ends_with(".json") || id_of(name) + ".json" != name) continue;
    const fs::file_time_type written = fs::last_write_time(out() / name, ec);
    records.emplace_back(ec ? fs::file_time_type{} : written, id_of(name));
  }
  std::sort(records.begin(), records.end());
  for (const auto& [written, id] : records) remember(id);
  for (const std::string& name : names) {
    if (!ids_.contains(id_of(name))) {
      std::error_code ignored;
      fs::remove(out() / name, ignored);
    }
  }
  // A spool mounted read-only would otherwise look healthy until the first frame.
  write_file_atomic(tmp() / ".writable", "", tmp());
  fs::remove(tmp() / ".writable", ec);
}

void Spool::remember(const std::string& id) {
  forget(id);
  ids_[id] = next_order_;
  by_order_[next_order_++] = id;
}

void Spool::forget(const std::string& id) {
  const auto at = ids_.find(id);
  if (at == ids_.end()) return;
  by_order_.erase(at->second);
  ids_.erase(at);
}

void Spool::remove_id_files(const std::string& id, bool record_too) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(out(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (id_of(name) == id && (record_too || name != id + ".json")) files.push_back(it->path());
  }
  for (const fs::path& f : files) fs::remove(f, ec);
}

void Spool::publish(const FrameResult& result, const std::vector<std::string>& formats,
                    const cv::Mat& texture) {
  const std::string& id = result.id;
  const fs::path stage = tmp() / id;
  std::error_code ec;
  fs::remove_all(stage, ec);
  std::vector<fs::path> staged;
  bool touched_out = false;
  try {
    if (!fs::create_directory(stage, ec) && ec)
      throw Error(ErrorKind::io, "cannot create " + stage.string() + ": " + ec.message());
    if (result.model) {
      for (const std::string& format : formats) {
        for (fs::path& f : write_model(*result.model, stage, id, format, texture))
          staged.push_back(std::move(f));
      }
    }
    nlohmann::json record = record_json(result);
    nlohmann::json files = nlohmann::json::array();
    for (const fs::path& f : staged) files.push_back(f.filename().string());
    record["files"] = files;
    // write_model fsynced the model files; the record is staged the same way.
    StagedFile staged_record(out() / (id + ".json"), json_text(record), stage);

    // A record left from an earlier publish of this ID must not outlive the files it names.
    if (ids_.contains(id)) {
      fs::remove(out() / (id + ".json"), ec);
      forget(id);
    }
    touched_out = true;
    for (const fs::path& f : staged) commit_file(f, out() / f.filename());
    // Last: the record's presence means the model is complete.
    staged_record.commit();
  } catch (const Error&) {
    if (touched_out) remove_id_files(id, true);
    fs::remove_all(stage, ec);
    throw;
  } catch (const std::exception& e) {
    if (touched_out) remove_id_files(id, true);
    fs::remove_all(stage, ec);
    throw Error(ErrorKind::io, "publish " + id + ": " + e.what());
  }
  fs::remove_all(stage, ec);
  remember(id);
}

std::string Spool::write_failure(const std::string& name, const FrameResult& result) {
  static constexpr std::string_view suffixes[] = {"", ".json"};
  const std::string as = unused_name(failed(), name, suffixes);
  nlohmann::json record = record_json(result);
  record["quarantined_as"] = as;
  write_file_atomic(failed() / (as + ".json"), json_text(record), tmp());
  return as;
}

void Spool::retain(int keep) {
  if (keep <= 0) return;
  while (ids_.size() > static_cast<std::size_t>(keep)) {
    const std::string oldest = by_order_.begin()->second;
    forget(oldest);
    // The record goes first: a consumer that sees it may still rely on the files.
    std::error_code ec;
    fs::remove(out() / (oldest + ".json"), ec);
    remove_id_files(oldest, false);
  }
}

void Spool::write_status(const nlohmann::json& status) {
  write_file_atomic(root_ / "status.json", json_text(status), tmp());
}

}  // namespace shadescan
