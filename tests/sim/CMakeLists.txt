azt_test(sim trajectory DEPS azt::sim)
azt_test(sim imu_errors DEPS azt::sim)
