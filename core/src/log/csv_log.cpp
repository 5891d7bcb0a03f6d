#include "log/csv_log.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "haptel/sdk/output_file.hpp"

namespace haptel::log {

CsvLog::CsvLog(const std::string& path, double flush_period_s, std::size_t ring_rows)
    : flush_period_s_(flush_period_s), ring_(ring_rows), path_(path) {
  file_ = sdk::open_output_file(path);
  std::string header;
  const auto names = column_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) header += ',';
    header += names[i];
  }
  header += '\n';
  write_out(header);
  writer_ = std::thread([this] { writer_loop(); });
}

CsvLog::~CsvLog() { close(); }

void CsvLog::close() {
  if (closing_.exchange(true)) return;
  if (writer_.joinable()) writer_.join();
  std::string buffer;
  drain(buffer);
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (file_ != nullptr) {
    std::fflush(file_);
    std::fclose(file_);
    file_ = nullptr;
  }
}

void CsvLog::push(const LogRow& row) {
  const uint64_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
    stalls_.fetch_add(1, std::memory_order_relaxed);
    while (head - tail_.load(std::memory_order_acquire) >= ring_.size()) std::this_thread::yield();
  }
  ring_[head % ring_.size()] = row;
  head_.store(head + 1, std::memory_order_release);
}

void CsvLog::format_row(const LogRow& row, std::string& out) {
  char cell[40];
  for (int i = 0; i < col::count; ++i) {
    if (i) out += ',';
    const double v = row[i];
    if (std::isnan(v)) continue;
    // %.9g: enough digits for sub-micro resolution of every logged quantity, and deterministic.
    // std::to_chars with a precision prints exactly what printf's %.9g does, several times faster
    // (glibc's printf formats doubles with multi-precision arithmetic).
    const auto r = std::to_chars(cell, cell + sizeof(cell), v == 0.0 ? 0.0 : v, std::chars_format::general, 9);
    out.append(cell, static_cast<std::size_t>(r.ptr - cell));
  }
  out += '\n';
}

void CsvLog::drain(std::string& buffer) {
  // One consumer at a time (the writer thread, or flush()/close() from the owner): io_mutex_ is held
  // throughout. The producer never takes it.
  std::lock_guard<std::mutex> lock(io_mutex_);
  buffer.clear();
  uint64_t tail = tail_.load(std::memory_order_relaxed);
  const uint64_t head = head_.load(std::memory_order_acquire);
  uint64_t n = 0;
  while (tail != head) {
    format_row(ring_[tail % ring_.size()], buffer);
    ++tail;
    ++n;
    if (buffer.size() > (1u << 20)) {  // release ring slots as we go so the producer never waits long
      tail_.store(tail, std::memory_order_release);
      write_out(buffer);
      buffer.clear();
    }
  }
  tail_.store(tail, std::memory_order_release);
  if (!buffer.empty()) write_out(buffer);
  if (!failed()) written_.fetch_add(n);
}

void CsvLog::write_out(const std::string& buffer) {
  if (file_ == nullptr || failed()) return;
  if (std::fwrite(buffer.data(), 1, buffer.size(), file_) == buffer.size()) {
    bytes_ += buffer.size();
    return;
  }
  error_ = path_ + ": write failed: " + std::strerror(errno);
  // A write the disk cut short leaves part of a row: cut the file back to the rows written whole.
  if (::ftruncate(::fileno(file_), static_cast<off_t>(bytes_)) != 0) error_ += " (and the last row is torn)";
  failed_.store(true, std::memory_order_release);
}

std::string CsvLog::error() const { return failed() ? error_ : std::string(); }

void CsvLog::flush() {
  std::string buffer;
  drain(buffer);
  std::lock_guard<std::mutex> lock(io_mutex_);
  if (file_) std::fflush(file_);
}

void CsvLog::writer_loop() {
  using clock = std::chrono::steady_clock;
  std::string buffer;
  buffer.reserve(1 << 21);
  auto last_flush = clock::now();
  while (!closing_.load()) {
    drain(buffer);
    if (std::chrono::duration<double>(clock::now() - last_flush).count() >= flush_period_s_) {
      std::lock_guard<std::mutex> lock(io_mutex_);
      if (file_ && !failed()) ::fdatasync(::fileno(file_));  // on the disk, not only in the page cache
      last_flush = clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace haptel::log
