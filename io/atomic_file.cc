#include "io/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace azt {

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)),
      tmp_path_(path_ + ".tmp." + std::to_string(::getpid())),
      out_(tmp_path_, std::ios::binary | std::ios::trunc) {
  if (!out_) {
    throw std::runtime_error("cannot open " + tmp_path_ + " for writing");
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicOutputFile::Commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw std::runtime_error("error while writing " + path_);
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw std::runtime_error("cannot rename " + tmp_path_ + " to " + path_);
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicOutputFile file(path);
  file.stream().write(content.data(),
                      static_cast<std::streamsize>(content.size()));
  file.Commit();
}

}  // namespace azt
