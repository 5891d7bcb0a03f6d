// log.csv writer: the control loop pushes rows into a preallocated single-producer/single-consumer ring
// (no allocation, no lock, no I/O in the cycle); a writer thread formats and writes them and flushes at
// least every flush_period_s of wall time, so a crash loses at most that much. NaN cells are empty.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "log/log_row.hpp"

namespace haptel::log {

class CsvLog {
 public:
  // Opens `path` and writes the header. Throws std::runtime_error if the file cannot be created.
  // The writer drains the ring every 2 ms, so 2048 rows (2.6 MB) are seconds of headroom even for a
  // --fast loop; a bigger ring only costs start-up time (its pages are touched when it is zeroed).
  CsvLog(const std::string& path, double flush_period_s, std::size_t ring_rows = 2048);
  ~CsvLog();  // drains, flushes and closes
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Real-time safe. If the writer has fallen a full ring behind, waits for it (counted in stalls()).
  void push(const LogRow& row);
  // Drains everything pushed so far to the file and flushes it.
  void flush();
  void close();
  uint64_t rows_written() const { return written_.load(); }
  uint64_t stalls() const { return stalls_.load(); }

  // Formats one row exactly as the file holds it (deterministic: same values, same bytes).
  static void format_row(const LogRow& row, std::string& out);

 private:
  void writer_loop();
  void drain(std::string& buffer);

  std::FILE* file_ = nullptr;
  double flush_period_s_;
  std::vector<LogRow> ring_;
  std::atomic<uint64_t> head_{0};  // next slot the producer writes
  std::atomic<uint64_t> tail_{0};  // next slot the consumer reads
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> stalls_{0};
  std::atomic<bool> closing_{false};
  std::mutex io_mutex_;
  std::thread writer_;
};

}  // namespace haptel::log
