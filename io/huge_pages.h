// Transparent huge pages for large fresh buffers (Linux, "madvise" mode):
// the first touch of such a buffer then costs one page fault per 2 MiB
// instead of one per 4 KiB, which is most of the time of filling it on the
// development machine (a VM: 190 ms -> 20 ms for 72 MB).
#ifndef AZT_IO_HUGE_PAGES_H_
#define AZT_IO_HUGE_PAGES_H_

#include <cstddef>
#include <vector>

namespace azt {

// Only a hint, for the 4 KiB pages that hold [data, data + bytes); no-op
// where the system has no such advice.
void AdviseHugePages(const void* data, std::size_t bytes);

// The same for a vector's reserved memory (data() .. capacity()).
template <typename T>
void AdviseHugePagesOfCapacity(const std::vector<T>& v) {
  AdviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace azt

#endif  // AZT_IO_HUGE_PAGES_H_
