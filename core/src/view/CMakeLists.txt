# The view channels of a trial (channels.cpp: Foxglove + haptel JSON messages), the loop's hand-over to
# the view thread (publisher.cpp), the camera's frames (image_queue.cpp, camera_channel.cpp: JPEG by
# libjpeg, not OpenCV, whose load a run without a camera should not pay) and the MCAP recorder and reader
# (zstd-compressed chunks).
find_package(PkgConfig REQUIRED)
find_package(JPEG REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)  # the CRC-32 of chunks and the summary
haptel_core_library(haptel_view schemas.cpp channels.cpp publisher.cpp mcap_format.cpp mcap_writer.cpp
  mcap_reader.cpp mcap_replay.cpp image_queue.cpp camera_channel.cpp)
target_link_libraries(haptel_view PUBLIC haptel_model haptel_log haptel::scene Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::ZSTD ZLIB::ZLIB JPEG::JPEG)
