// Output files written atomically: the data go to a temporary file beside
// the target, which is renamed onto the target only on Commit(). Bad input
// discovered half-way therefore never leaves a partial output behind.
#ifndef AZT_IO_ATOMIC_FILE_H_
#define AZT_IO_ATOMIC_FILE_H_

#include <fstream>
#include <string>

namespace azt {

class AtomicOutputFile {
 public:
  // Opens "<path>.tmp.<pid>"; throws std::runtime_error when it cannot.
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();  // removes the temporary file unless committed
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, closes and renames onto the target; throws on failure.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes the whole content atomically.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace azt

#endif  // AZT_IO_ATOMIC_FILE_H_
