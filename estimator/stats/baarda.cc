#include "estimator/stats/baarda.h"

namespace azt {
namespace batch {

double BaardaNonCentrality(double alpha0, double beta) {
  return NormalQuantile(1.0 - 0.5 * alpha0) + NormalQuantile(beta);
}

}  // namespace batch
}  // namespace azt
