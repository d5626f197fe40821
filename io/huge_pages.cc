#include "io/huge_pages.h"

#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace azt {

void AdviseHugePages(const void* data, std::size_t bytes) {
#ifdef __linux__
  // The pages holding the buffer's first and last bytes included: a large
  // allocation is a mapping of its own that begins a few bytes before the
  // buffer, at a 2 MiB boundary where the kernel aligns large mappings, so
  // its first 2 MiB can be a huge page too (the advice on a neighbour's
  // bytes in a shared page is harmless).
  if (bytes == 0) return;
  constexpr std::uintptr_t kPage = 4096;
  const auto b = reinterpret_cast<std::uintptr_t>(data) & ~(kPage - 1);
  const std::uintptr_t e =
      (reinterpret_cast<std::uintptr_t>(data) + bytes + kPage - 1) &
      ~(kPage - 1);
  ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace azt
