haptel_core_library(haptel_log log_row.cpp csv_log.cpp log_reader.cpp summary.cpp machine.cpp)
target_link_libraries(haptel_log PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
