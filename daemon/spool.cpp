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
#include "base/text.hpp"
#include "daemon/record.hpp"
#include "io/model_files.hpp"
#include "io/png_file.hpp"
#include "render/render.hpp"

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
  std::map<std::string, std::vector<std::string>> files;
  for (const std::string& name : names) {
    if (name != id_of(name) + ".json") files[id_of(name)].push_back(name);
  }
  for (const auto& [written, id] : records) remember(id, std::move(files[id]));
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

void Spool::remember(const std::string& id, std::vector<std::string> files) {
  if (const auto at = ids_.find(id); at != ids_.end()) {
    by_order_.erase(at->second.order);
    ids_.erase(at);
  }
  ids_[id] = Entry{next_order_, std::move(files)};
  by_order_[next_order_++] = id;
}

// The record first: a consumer that sees it may still rely on the files.
void Spool::remove_id(const std::string& id) noexcept {
  std::error_code ec;
  fs::remove(out() / (id + ".json"), ec);
  const auto at = ids_.find(id);
  if (at == ids_.end()) return;
  for (const std::string& f : at->second.files) fs::remove(out() / f, ec);
  by_order_.erase(at->second.order);
  ids_.erase(at);
}

StagedPublish::StagedPublish(StagedPublish&& other) noexcept
    : id_(std::move(other.id_)), dir_(std::move(other.dir_)), files_(std::move(other.files_)) {
  other.dir_.clear();
}

StagedPublish& StagedPublish::operator=(StagedPublish&& other) noexcept {
  if (this != &other) {
    discard();
    id_ = std::move(other.id_);
    dir_ = std::move(other.dir_);
    files_ = std::move(other.files_);
    other.dir_.clear();
  }
  return *this;
}

StagedPublish::~StagedPublish() { discard(); }

void StagedPublish::discard() noexcept {
  if (dir_.empty()) return;
  std::error_code ec;
  fs::remove_all(dir_, ec);
  dir_.clear();
}

StagedPublish Spool::stage(const FrameResult& result, const std::vector<std::string>& formats,
                           const cv::Mat& texture, cv::Size preview_size) const {
  const auto listed = [&](std::string_view f) {
    return std::find(formats.begin(), formats.end(), f) != formats.end();
  };
  if (listed("obj") && listed(preview_format))
    throw Error(ErrorKind::usage, "\"obj\" and \"png\" both write <id>.png");
  StagedPublish staged;
  staged.id_ = result.id;
  staged.dir_ = tmp() / (result.id + "." + std::to_string(next_stage_++));
  std::error_code ec;
  try {
    if (!fs::create_directory(staged.dir_, ec))
      throw Error(ErrorKind::io, "cannot create " + staged.dir_.string() + ": " +
                                     (ec ? ec.message() : std::string("it exists")));
    if (result.model) {
      for (const std::string& format : formats) {
        if (format == preview_format) {
          const fs::path preview = staged.dir_ / (result.id + ".png");
          const std::string png =
              encode_png(render::render_model(*result.model, render::View::iso, preview_size),
                         PngEffort::fast);
          write_file(preview, std::string_view(png), /*durable=*/false);
          staged.files_.push_back(preview);
          continue;
        }
        for (fs::path& f : write_model(*result.model, staged.dir_, result.id, format, texture,
                                       /*durable=*/false))
          staged.files_.push_back(std::move(f));
      }
    }
    nlohmann::json record = record_json(result);
    nlohmann::json files = nlohmann::json::array();
    for (const fs::path& f : staged.files_) files.push_back(f.filename().string());
    record["files"] = files;
    const fs::path record_file = staged.dir_ / (result.id + ".json");
    const std::string text = json_text(record);
    write_file(record_file, std::string_view(text), /*durable=*/false);
    staged.files_.push_back(record_file);
  } catch (const Error&) {
    throw;  // staged's destructor removes the folder
  } catch (const fs::filesystem_error& e) {
    throw Error(ErrorKind::io, "publish " + result.id + ": " + e.what());
  } catch (const std::exception& e) {
    throw Error(ErrorKind::internal, "publish " + result.id + ": " + e.what());
  }
  return staged;
}

StagedPublish stage_frame(const Spool& spool, FrameResult& result,
                          const std::vector<std::string>& formats, const cv::Mat& texture,
                          cv::Size preview_size) {
  try {
    return spool.stage(result, formats, texture, preview_size);
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::io || !result.ok()) throw;
    result.model.reset();
    result.vertices = 0;
    result.faces = 0;
    result.objects.clear();
    result.light.reset();
    result.error_kind = ErrorKind::internal;
    result.error = std::string("the model could not be written: ") + e.what();
  }
  return spool.stage(result, formats, texture, preview_size);
}

void Spool::commit(StagedPublish staged) {
  const std::string& id = staged.id_;
  // A record left from an earlier publish of this ID must not outlive the files it names.
  if (ids_.contains(id)) remove_id(id);
  std::vector<std::string> names;
  try {
    const auto move_in = [&](const fs::path& from) {
      const fs::path to = out() / from.filename();
      if (::rename(from.c_str(), to.c_str()) != 0)
        throw Error(ErrorKind::io, "cannot rename " + from.string() + " to " + to.string() + ": " +
                                       errno_text(errno));
    };
    const auto sync_out = [&] {
      if (const int err = fsync_directory(out()); err != 0)
        throw Error(ErrorKind::io, "cannot fsync " + out().string() + ": " + errno_text(err));
    };
    // Staging leaves the files to the page cache and the fsyncs to this thread: a worker waiting
    // on the disk would leave its core idle (measured: an eighth of a worker's time in fsync).
    for (const fs::path& f : staged.files_) {
      if (const int err = fsync_file(f); err != 0)
        throw Error(ErrorKind::io, "cannot fsync " + f.string() + ": " + errno_text(err));
    }
    for (std::size_t i = 0; i + 1 < staged.files_.size(); ++i) {
      move_in(staged.files_[i]);
      names.push_back(staged.files_[i].filename().string());
    }
    sync_out();  // the model files are in out/ for good before their record appears
    move_in(staged.files_.back());
    sync_out();
  } catch (const Error&) {
    ids_[id] = Entry{next_order_, names};  // so that remove_id finds what got in
    by_order_[next_order_++] = id;
    remove_id(id);
    throw;
  }
  remember(id, std::move(names));
}

void Spool::publish(const FrameResult& result, const std::vector<std::string>& formats,
                    const cv::Mat& texture, cv::Size preview_size) {
  commit(stage(result, formats, texture, preview_size));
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
  while (ids_.size() > static_cast<std::size_t>(keep)) remove_id(by_order_.begin()->second);
}

void Spool::write_status(const nlohmann::json& status) {
  write_file_atomic(root_ / "status.json", json_text(status), tmp());
}

}  // namespace shadescan
