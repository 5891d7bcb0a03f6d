// log.csv writer: the control loop pushes rows into a preallocated single-producer/single-consumer ring
// (no allocation, no lock, no I/O in the cycle); a writer thread formats them and writes whole rows, one
// write(2) per batch, every 2 ms, and syncs the file every flush_period_s of wall time. A crash loses the
// rows not yet written; a write the disk cuts short is cut back to the last whole row. NaN cells are empty.
// The first write error stops the writing and is kept: the loop reads failed() and ends the trial.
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
  // Opens `path` (a regular file, haptel/sdk/output_file.hpp) and writes the header. Throws
  // sdk::OutputFileError.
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
  // True once a write failed; error() says which and why. Real-time safe.
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  std::string error() const;
  uint64_t stalls() const { return stalls_.load(); }

  // Formats one row exactly as the file holds it (deterministic: same values, same bytes).
  static void format_row(const LogRow& row, std::string& out);

 private:
  void writer_loop();
  void drain(std::string& buffer);
  void write_out(const std::string& buffer);  // under io_mutex_

  std::FILE* file_ = nullptr;
  double flush_period_s_;
  std::vector<LogRow> ring_;
  std::atomic<uint64_t> head_{0};  // next slot the producer writes
  std::atomic<uint64_t> tail_{0};  // next slot the consumer reads
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> stalls_{0};
  std::atomic<bool> closing_{false};
  std::atomic<bool> failed_{false};
  std::string path_, error_;  // error_: written once, before failed_ is set
  uint64_t bytes_ = 0;        // written whole so far (under io_mutex_)
  std::mutex io_mutex_;
  std::thread writer_;
};

}  // namespace haptel::log
