#include "c2c/io/atomic_file.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "c2c/core/error.h"

namespace c2c::io {

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  // The temporary file sits beside the target (same file system, so the rename is atomic) and
  // carries the process id so that concurrent runs do not collide.
  temp_ = target_;
  temp_ += ".c2c-tmp-" + std::to_string(::getpid()) + target_.extension().string();
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

std::ofstream& AtomicFile::stream() {
  if (!out_.is_open()) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_)
      throw Error(ErrorCode::kIo, target_.string() + ": cannot write: " + std::strerror(errno));
  }
  return out_;
}

void AtomicFile::commit() {
  const bool by_name = !out_.is_open();  // written by another writer through temp_path()
  if (out_.is_open()) {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw Error(ErrorCode::kIo, target_.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  if (!std::filesystem::exists(temp_, ec))
    throw Error(ErrorCode::kIo, target_.string() + ": nothing was written");
  // Writers that open the file by name (OCCT's) do not report a write the file size limit cut
  // short (SIGXFSZ is ignored by the CLI, so write() fails with EFBIG instead of killing it): a
  // file that reached the limit is taken as cut short.
  // (Our own stream reports EFBIG as a failed write above.)
  rlimit limit{};
  if (by_name && ::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
      std::filesystem::file_size(temp_, ec) >= limit.rlim_cur && !ec)
    throw Error(ErrorCode::kIo, target_.string() + ": write failed: the file size limit (" +
                                    std::to_string(limit.rlim_cur) + " bytes) was reached");
  std::filesystem::rename(temp_, target_, ec);
  if (ec)
    throw Error(ErrorCode::kIo, target_.string() + ": cannot rename into place: " + ec.message());
  committed_ = true;
}

namespace {

void check_output(const std::filesystem::path& out,
                  const std::vector<std::filesystem::path>& inputs, bool force,
                  std::string_view force_name) {
  std::error_code ec;
  for (const auto& in : inputs)
    if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, in, ec))
      throw Error(ErrorCode::kExists, out.string() + ": is an input; refusing to overwrite it");
  if (!force && std::filesystem::exists(out, ec))
    throw Error(ErrorCode::kExists, out.string() + ": already exists (use " +
                                        std::string(force_name) + " to overwrite)");
  const auto dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(ErrorCode::kIo, out.string() + ": folder " + dir.string() + " does not exist");
}

}  // namespace

void check_outputs(const std::vector<std::filesystem::path>& outs,
                   const std::vector<std::filesystem::path>& inputs, bool force,
                   std::string_view force_name) {
  std::vector<std::filesystem::path> seen;
  for (const auto& out : outs) {
    if (out.empty()) continue;
    std::error_code ec;
    std::filesystem::path canonical =
        std::filesystem::weakly_canonical(std::filesystem::absolute(out), ec);
    if (ec)
      canonical = std::filesystem::absolute(out).lexically_normal();  // a folder we may not read
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end())
      throw Error(ErrorCode::kUsage, out.string() + ": named for two outputs");
    seen.push_back(canonical);
  }
  for (const auto& out : outs)
    if (!out.empty()) check_output(out, inputs, force, force_name);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  AtomicFile out(path);
  out.stream() << text;
  out.commit();
}

}  // namespace c2c::io
