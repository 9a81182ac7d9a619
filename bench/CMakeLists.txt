message(STATUS "bench later")
