// Placeholder translation unit so that the library exists before its first
// source lands; removed when sim/ has real sources.
namespace azt {
const char* SimVersion() { return "0.1.0"; }
}  // namespace azt
