#include "decision_log.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "haptel/sdk/output_file.hpp"

namespace haptel::op {

void DecisionLog::add(double t_s, const std::string& event, const std::string& detail) {
  std::string safe = detail;
  for (char& c : safe)
    if (c == '"') c = '\'';
  char t[32];
  std::snprintf(t, sizeof t, "%.3f", t_s);
  rows_.push_back(std::string(t) + "," + event + ",\"" + safe + "\"");
}

bool DecisionLog::write(const std::string& path, std::string& why) const {
  std::FILE* f = nullptr;
  try {
    f = sdk::open_output_file(path);  // a regular file: no link followed, no FIFO waited on
  } catch (const sdk::OutputFileError& e) {
    why = e.what();
    return false;
  }
  bool ok = std::fputs("t_s,event,detail\n", f) >= 0;
  for (const auto& row : rows_) ok = ok && std::fputs(row.c_str(), f) >= 0 && std::fputc('\n', f) != EOF;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) why = path + ": write failed";
  return ok;
}

}  // namespace haptel::op
