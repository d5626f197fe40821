azt_test(models angle DEPS azt::models)
azt_test(models rotation DEPS azt::models Ceres::ceres)
azt_test(models earth DEPS azt::models)
azt_test(models imu_noise DEPS azt::models)
