// Placeholder translation unit so that the library exists before its first
// algorithm lands; removed when estimator/ has real sources.
namespace azt {
const char* EstimatorVersion() { return "0.1.0"; }
}  // namespace azt
