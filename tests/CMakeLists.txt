add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(estimator)
add_subdirectory(apps)
