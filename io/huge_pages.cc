#include "io/huge_pages.h"

#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace azt {

void AdviseHugePages(const void* data, std::size_t bytes) {
#ifdef __linux__
  constexpr std::uintptr_t kPage = 4096;
  const auto b = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t e = b + bytes;
  const std::uintptr_t ab = (b + kPage - 1) & ~(kPage - 1);
  if (e > ab + kPage) {
    ::madvise(reinterpret_cast<void*>(ab), (e - ab) & ~(kPage - 1),
              MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace azt
