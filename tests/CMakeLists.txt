add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(apps)
add_subdirectory(estimator)
